"""The work of a comparison as jobs, run one after another here or spread over a Ray cluster.

A job is a top-level function and its arguments, so Ray can ship it to a worker as it is. Every job works
through a run folder, so on a cluster the comparison folder must be on a file system every node shares,
and eacorl must be installed on every node (the `ray` extra). Before anything is submitted, the cluster is
checked for what the jobs need: an address that answers, a node with the CPUs and GPUs of each job, and a
study folder that every node with CPUs writes and this machine sees (docs/howto/ray.md). A Ray job adds a
row to its run folder's nodes.csv (RunStore.nodes_path) where it starts: the node that ran it, and the
generations done before, so a run resumed elsewhere (a node lost, the driver killed) shows both nodes.
"""

from __future__ import annotations

import csv
import io
import multiprocessing
import os
import socket
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from datetime import UTC, datetime
from itertools import combinations
from pathlib import Path
from typing import Any

from eacorl.codesign.run_store import RunStore
from eacorl.compare.plan import RunSpec, Status, run_status
from eacorl.config import load_run_config
from eacorl.config.loader import save_config
from eacorl.config.schema import ConfigError, RunCfg
from eacorl.design import design_map_of
from eacorl.runs import resume, sweep
from eacorl.utils.atomic import atomic_write_text
from eacorl.utils.failures import JobsFailed, first_line

# How long an address may take to accept a connection: Ray itself retries one that refuses for many minutes.
CONNECT_TIMEOUT_S = 5.0
# How long the nodes may take to answer the check of the study folder (a worker process starts on each).
FOLDER_CHECK_TIMEOUT_S = 120.0
NODE_COLUMNS = ("started_utc", "generations_done", "job", "hostname", "node_ip", "ray_node_id")


@dataclass(frozen=True)
class Job:
    label: str
    fn: Callable[..., Any]
    args: tuple[Any, ...]
    threads: int  # CPU threads it runs; 0: every core of its machine
    num_gpus: float
    folder: Path  # the run folder it works on, where a Ray job records its node


def resources(cfg: RunCfg, gpus_per_run: float = 1.0) -> tuple[int, float]:
    """(threads, num_gpus) of a run of cfg: the most CPU threads any of its phases runs (MuJoCo's rollout,
    torch, PPO's update; 0 = every core), and `gpus_per_run` GPUs for cuda (a fraction packs several
    runs on one GPU)."""
    counts = (cfg.env.num_threads, cfg.ppo.torch_threads, cfg.ppo.update_torch_threads)
    return (0 if 0 in counts else max(counts)), gpus_per_run if cfg.device.startswith("cuda") else 0.0


def ray_num_cpus(threads: int, largest_node_cpus: float) -> float:
    """The CPUs a job of `threads` declares to Ray: all of them, so that no two runs share a core (two
    2-thread runs on 2 cores were measured 12x slower each); a whole node for 0 (every core), and never
    more than the largest node has, which Ray could not schedule."""
    return min(float(threads) or largest_node_cpus, largest_node_cpus)


def run_job(spec: RunSpec, gpus_per_run: float = 1.0) -> Job:
    threads, gpus = resources(spec.cfg, gpus_per_run)
    return Job(f"{spec.method} seed {spec.seed}", execute_run, (spec,), threads, gpus, spec.folder)


def execute_run(spec: RunSpec) -> Status:
    """Bring one run to its last generation: start it, or continue it exactly as `eacorl resume` does."""
    status = run_status(spec)
    if status == "done":
        return status
    if status == "start":
        # What `eacorl codesign --out` does before training: the run then repeats from config.yaml alone.
        spec.folder.mkdir(parents=True, exist_ok=True)
        save_config(spec.cfg, spec.folder / "config.yaml")
    resume(spec.folder)
    return status


def missing_sweeps(folder: Path) -> list[tuple[str, str]]:
    """Pairs of design groups that have no sweeps/<a>__<b>.npz yet (none when the space has one group)."""
    cfg = load_run_config(folder / "config.yaml")
    space = design_map_of(cfg).space
    store = RunStore(folder)
    return [pair for pair in combinations(space.names, 2) if not store.sweep_path(pair).exists()]


def sweep_job(folder: Path, pairs: list[tuple[str, str]], resolution: int, gpus_per_run: float = 1.0) -> Job:
    threads, gpus = resources(load_run_config(folder / "config.yaml"), gpus_per_run)
    return Job(f"sweeps of {folder}", execute_sweep, (folder, pairs, resolution), threads, gpus, folder)


def execute_sweep(folder: Path, pairs: list[tuple[str, str]], resolution: int) -> None:
    """The heat-map sweeps of a finished run, through the same code as `eacorl sweep RUN --grid`."""
    sweep(folder, ";".join(f"{a},{b}" for a, b in pairs), resolution)


# Called here, in the process that runs the jobs, with a job's index as soon as that job has succeeded.
OnDone = Callable[[int], None]


def run_jobs(
    jobs: list[Job], ray_address: str | None, prefix: str = "compare", on_done: OnDone | None = None
) -> list[Any]:
    """Results of the jobs in order: here, one after another, or as Ray tasks when ray_address is given;
    each progress line starts with `prefix:` (the command's name)."""
    if ray_address is None:
        results: list[Any] = [None] * len(jobs)
        failed: list[tuple[str, BaseException]] = []
        for n, job in enumerate(jobs):
            print(f"{prefix}: [{n + 1}/{len(jobs)}] {job.label}", flush=True)
            try:
                results[n] = job.fn(*job.args)
            except Exception as err:  # one failed run must not cost the others, as on the worker pool
                print(f"{prefix}: FAILED {job.label}: {first_line(err)}", flush=True)
                failed.append((job.label, err))
                continue
            if on_done is not None:
                on_done(n)
        if failed:
            raise JobsFailed("jobs", failed)
        return results
    return _run_on_ray(jobs, ray_address, prefix, on_done)


def _run_on_ray(jobs: list[Job], address: str, prefix: str, on_done: OnDone | None) -> list[Any]:
    if not jobs:
        return []  # nothing to run: no cluster to join
    try:
        import ray
    except ImportError:
        raise ConfigError("--ray needs Ray: pip install 'eacorl[ray]'") from None
    started_here = not ray.is_initialized()
    if started_here:
        connect(ray, address)
    try:
        nodes = [node for node in ray.nodes() if node["Alive"]]
        requests = [ray_request(job, nodes, address) for job in jobs]
        check_study_folder(ray, study_folder(jobs), nodes)
        refs = {
            ray.remote(on_node)
            .options(num_cpus=cpus, num_gpus=gpus)
            .remote(job.folder, job.label, job.fn, *job.args): n
            for n, (job, (cpus, gpus)) in enumerate(zip(jobs, requests, strict=True))
        }
        results: list[Any] = [None] * len(jobs)
        failed: list[tuple[str, BaseException]] = []
        pending = list(refs)
        started = time.monotonic()
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            n = refs[done[0]]
            # One failed run must not cost the others: collect every failure and report them together.
            took = None
            try:
                results[n], took = ray.get(done[0])
                outcome = "done"
            except ray.exceptions.RayError as err:
                failed.append((jobs[n].label, err))
                outcome = "FAILED"
            finished = len(jobs) - len(pending)
            print_finished(prefix, outcome, jobs[n].label, finished, len(jobs), started, took)
            if outcome == "done" and on_done is not None:
                on_done(n)
        if failed:
            raise JobsFailed("Ray jobs", failed)
        return results
    finally:
        if started_here:
            ray.shutdown()


def connect(ray: Any, address: str) -> None:
    """ray.init at `address`: 'local' starts a Ray instance on this machine, 'auto' joins the one that
    RAY_ADDRESS names or that runs here, else the cluster whose head listens there (host:port). An address
    where nothing answers is a ConfigError at once, not Ray's minutes of retries."""
    target = os.environ.get("RAY_ADDRESS") if address == "auto" else address
    if address != "local" and target:
        check_answers(address, target)
    try:
        ray.init(address=address, include_dashboard=False)
    except ConnectionError as err:
        raise ConfigError(f"--ray {address}: {err}") from None


def check_answers(address: str, target: str) -> None:
    """A ConfigError unless something accepts a connection at `target` (host:port, or ray://host:port)."""
    host, _, port = target.removeprefix("ray://").rpartition(":")
    host = host.strip("[]")  # an IPv6 address: [::1]:6379
    if not host or not port.isdigit():
        raise ConfigError(
            f"--ray {address}: not a Ray address; give the head node's host:port (as `ray start --head` "
            "prints it, e.g. 10.0.0.1:6379), 'auto' or 'local'"
        )
    try:
        socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as err:
        reason = err.strerror or str(err) or type(err).__name__
        raise ConfigError(
            f"--ray {address}: no Ray cluster answers at {host}:{port} ({reason}); start its head "
            "(`ray start --head`) or give the address it prints"
        ) from None


def ray_request(job: Job, nodes: list[dict[str, Any]], address: str) -> tuple[float, float]:
    """(num_cpus, num_gpus) a job declares to Ray (ray_num_cpus, over the nodes with its GPUs); a
    ConfigError naming the job's request and the cluster's nodes where none could run it, which Ray would
    wait for forever."""
    fitting = [
        node
        for node in nodes
        if node["Resources"].get("GPU", 0.0) >= job.num_gpus and node["Resources"].get("CPU", 0.0) > 0
    ]
    if not fitting:
        gpus = f" and {job.num_gpus:g} GPU(s)" if job.num_gpus else ""
        hint = "device=cpu trains on CPUs alone, or add a node with a GPU" if gpus else "add a node with CPUs"
        raise ConfigError(
            f"--ray {address}: no node of the cluster has what '{job.label}' asks for, "
            f"{job.threads or 'every'} CPU thread(s){gpus} on one node; the cluster has {nodes_text(nodes)} "
            f"({hint})"
        )
    largest_node_cpus = max(node["Resources"]["CPU"] for node in fitting)
    return ray_num_cpus(job.threads, largest_node_cpus), job.num_gpus


def nodes_text(nodes: list[dict[str, Any]]) -> str:
    """The nodes by their CPUs and GPUs: '3 node(s): 1 with 0 CPU(s), 2 with 1 CPU(s), none with a GPU'."""
    counts: dict[tuple[float, float], int] = {}
    for node in nodes:
        key = (node["Resources"].get("CPU", 0.0), node["Resources"].get("GPU", 0.0))
        counts[key] = counts.get(key, 0) + 1
    kinds = [
        f"{count} with {cpus:g} CPU(s)" + (f" and {gpus:g} GPU(s)" if gpus else "")
        for (cpus, gpus), count in sorted(counts.items())
    ]
    gpu_note = "" if any(gpus for _, gpus in counts) else ", none with a GPU"
    return f"{len(nodes)} node(s): {', '.join(kinds)}{gpu_note}"


def study_folder(jobs: list[Job]) -> Path:
    """The folder every job writes below (or in): a comparison's, RUN/verify, a benchmark's."""
    return Path(os.path.commonpath([job.folder for job in jobs]))


def check_study_folder(ray: Any, folder: Path, nodes: list[dict[str, Any]]) -> None:
    """Every node that may run a job (one with CPUs) writes a file into `folder`, and this machine reads
    each back: a ConfigError names the node that cannot write the folder, or whose file this machine does
    not see (the folder is on that node's own disk, not on a file system they share)."""
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    workers = [node for node in nodes if node["Resources"].get("CPU", 0.0) > 0]
    probes = [
        ray.remote(write_node_probe)
        .options(num_cpus=0, scheduling_strategy=NodeAffinitySchedulingStrategy(node["NodeID"], soft=False))
        .remote(folder, node["NodeID"])
        for node in workers
    ]
    try:
        answers = ray.get(probes, timeout=FOLDER_CHECK_TIMEOUT_S)
    except ray.exceptions.GetTimeoutError:
        raise ConfigError(
            f"--ray: the nodes did not answer the check of the study folder '{folder}' within "
            f"{FOLDER_CHECK_TIMEOUT_S:.0f} s"
        ) from None
    try:
        for node, failure in zip(workers, answers, strict=True):
            where = f"node {node['NodeManagerAddress']} ({node['NodeID'][:8]})"
            if failure is not None:
                raise ConfigError(
                    f"--ray: {where} cannot write the study folder '{folder}' ({failure}); every node must "
                    "write it: a folder on a file system they share (docs/howto/ray.md)"
                )
            probe = node_probe_path(folder, node["NodeID"])
            if not probe.is_file() or probe.read_text() != node["NodeID"]:
                raise ConfigError(
                    f"--ray: {where} wrote into '{folder}' on a disk this machine does not see; the study "
                    "folder must be on a file system every node shares (docs/howto/ray.md)"
                )
    finally:
        for node in workers:
            node_probe_path(folder, node["NodeID"]).unlink(missing_ok=True)


def node_probe_path(folder: Path, node_id: str) -> Path:
    return folder / f".node-check-{node_id}"


def write_node_probe(folder: Path, node_id: str) -> str | None:
    """On a node: its id written into `folder` (made if missing); None, or why it could not be written."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        atomic_write_text(node_probe_path(folder, node_id), node_id)
    except OSError as err:
        return err.strerror or str(err)
    return None


def on_node(folder: Path, label: str, fn: Callable[..., Any], *args: Any) -> tuple[Any, float]:
    """A Ray job on its node: a row of the run folder's nodes.csv for where it runs, then timed(fn, *args)."""
    import ray

    store = RunStore(folder)
    row = {
        "started_utc": datetime.now(UTC).isoformat(timespec="seconds"),
        "generations_done": store.completed_generations(),
        "job": label,
        "hostname": socket.gethostname(),
        "node_ip": ray.util.get_node_ip_address(),
        "ray_node_id": ray.get_runtime_context().get_node_id(),
    }
    text = io.StringIO()
    writer = csv.DictWriter(text, NODE_COLUMNS, lineterminator="\n")
    if not store.nodes_path.exists():
        writer.writeheader()
    writer.writerow(row)
    earlier = store.nodes_path.read_text() if store.nodes_path.exists() else ""
    atomic_write_text(store.nodes_path, earlier + text.getvalue())
    return timed(fn, *args)


def timed(fn: Callable[..., Any], *args: Any) -> tuple[Any, float]:
    """fn(*args) and the seconds it ran, measured where it runs (a worker process, a Ray node)."""
    started = time.monotonic()
    return fn(*args), time.monotonic() - started


def print_finished(
    prefix: str, outcome: str, label: str, finished: int, total: int, started: float, took: float | None
) -> None:
    """One progress line of a finished job (its own wall time where known), with the time left at the mean
    pace of the jobs so far."""
    elapsed = time.monotonic() - started
    left = elapsed / finished * (total - finished)
    own = f" in {took:.0f} s" if took is not None else ""
    print(
        f"{prefix}: {outcome} {label}{own} ({finished}/{total}, {elapsed:.0f} s in all, about "
        f"{left / 60:.0f} min left)",
        flush=True,
    )


def run_jobs_packed(
    jobs: list[Job],
    ray_address: str | None,
    prefix: str = "compare",
    cores: int | None = None,
    on_done: OnDone | None = None,
) -> list[Any]:
    """As run_jobs, but without Ray the jobs run several at once here too: in worker processes, packed onto
    this machine's cores (`cores`, default all) by their thread counts as Ray packs them, so that 1-thread
    runs keep every core busy. A job of 0 threads (every core) runs alone. `on_done` runs here while the
    other jobs go on in their workers; new jobs start once it returns."""
    if ray_address is not None:
        return _run_on_ray(jobs, ray_address, prefix, on_done)
    cores = cores or os.cpu_count() or 1
    if all(_cores_of(job, cores) == cores for job in jobs):
        return run_jobs(jobs, None, prefix, on_done)  # one at a time anyway: no worker processes
    results: list[Any] = [None] * len(jobs)
    failed: list[tuple[str, BaseException]] = []
    running: dict[Future, int] = {}
    queue = list(range(len(jobs)))
    started = time.monotonic()
    # spawn, not fork: a forked copy of a process that has started torch's or MuJoCo's threads can hang.
    with ProcessPoolExecutor(cores, mp_context=multiprocessing.get_context("spawn")) as pool:
        while queue or running:
            busy = sum(_cores_of(jobs[n], cores) for n in running.values())
            # In order, so that a job needing many cores is not overtaken forever by small ones.
            while queue and busy + _cores_of(jobs[queue[0]], cores) <= cores:
                n = queue.pop(0)
                print(f"{prefix}: start {jobs[n].label}", flush=True)
                running[pool.submit(timed, jobs[n].fn, *jobs[n].args)] = n
                busy += _cores_of(jobs[n], cores)
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in done:
                n = running.pop(future)
                # One failed run must not cost the others: collect every failure and report them together.
                took = None
                try:
                    results[n], took = future.result()
                    outcome = "done"
                except Exception as err:  # a worker's error of any kind, reported below
                    failed.append((jobs[n].label, err))
                    outcome = "FAILED"
                finished = len(jobs) - len(queue) - len(running)
                print_finished(prefix, outcome, jobs[n].label, finished, len(jobs), started, took)
                if outcome == "done" and on_done is not None:
                    on_done(n)
    if failed:
        raise JobsFailed("jobs", failed)
    return results


def _cores_of(job: Job, cores: int) -> int:
    return min(job.threads or cores, cores)
