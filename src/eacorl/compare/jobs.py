"""The work of a comparison as jobs, run one after another here or spread over a Ray cluster.

A job is a top-level function and its arguments, so Ray can ship it to a worker as it is. Every job works
through a run folder, so on a cluster the comparison folder must be on a file system every node shares,
and eacorl must be installed on every node (the `ray` extra).
"""

from __future__ import annotations

import multiprocessing
import os
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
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


@dataclass(frozen=True)
class Job:
    label: str
    fn: Callable[..., Any]
    args: tuple[Any, ...]
    threads: int  # CPU threads it runs; 0: every core of its machine
    num_gpus: float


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
    return Job(f"{spec.method} seed {spec.seed}", execute_run, (spec,), threads, gpus)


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
    return Job(f"sweeps of {folder}", execute_sweep, (folder, pairs, resolution), threads, gpus)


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
        results = []
        for n, job in enumerate(jobs):
            print(f"{prefix}: [{n + 1}/{len(jobs)}] {job.label}", flush=True)
            results.append(job.fn(*job.args))
            if on_done is not None:
                on_done(n)
        return results
    return _run_on_ray(jobs, ray_address, prefix, on_done)


def _run_on_ray(jobs: list[Job], address: str, prefix: str, on_done: OnDone | None) -> list[Any]:
    try:
        import ray
    except ImportError:
        raise ConfigError("--ray needs Ray: pip install 'eacorl[ray]'") from None
    started_here = not ray.is_initialized()
    if started_here:
        # 'local' starts a Ray instance on this machine, 'auto' joins the one running here, else an address.
        ray.init(address=address, include_dashboard=False)
    try:
        largest_node_cpus = max(node["Resources"].get("CPU", 0.0) for node in ray.nodes() if node["Alive"])
        refs = {
            ray.remote(timed)
            .options(num_cpus=ray_num_cpus(job.threads, largest_node_cpus), num_gpus=job.num_gpus)
            .remote(job.fn, *job.args): n
            for n, job in enumerate(jobs)
        }
        results: list[Any] = [None] * len(jobs)
        failed: list[str] = []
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
                failed.append(f"{jobs[n].label}: {err}")
                outcome = "FAILED"
            finished = len(jobs) - len(pending)
            print_finished(prefix, outcome, jobs[n].label, finished, len(jobs), started, took)
            if outcome == "done" and on_done is not None:
                on_done(n)
        if failed:
            raise RuntimeError("Ray jobs failed:\n" + "\n".join(failed))
        return results
    finally:
        if started_here:
            ray.shutdown()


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
    failed: list[str] = []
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
                    failed.append(f"{jobs[n].label}: {err}")
                    outcome = "FAILED"
                finished = len(jobs) - len(queue) - len(running)
                print_finished(prefix, outcome, jobs[n].label, finished, len(jobs), started, took)
                if outcome == "done" and on_done is not None:
                    on_done(n)
    if failed:
        raise RuntimeError("jobs failed:\n" + "\n".join(failed))
    return results


def _cores_of(job: Job, cores: int) -> int:
    return min(job.threads or cores, cores)
