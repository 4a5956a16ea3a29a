"""Physics backends by name, as `sim.backend` selects them; make_simulator builds a run's.

- `cpu`: BatchedSim, C MuJoCo's threaded rollout (float64, CPU tensors; the policy may still run on CUDA).
- `warp`: WarpSim, MuJoCo Warp on the run's device: CUDA, or Warp's CPU device (`device: cpu`, for tests).
- `auto`: the first backend of AUTO_ORDER that can run on the run's device: warp where the device is CUDA
  and Warp sees a GPU, else cpu.

A backend is an object in a registry (BACKENDS, eacorl.utils.registry; eacorl's own are entry points of
its pyproject.toml), so another package can add one. Each imports its simulator only when it builds one: a
CPU install never imports Warp.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from eacorl.config.schema import ConfigError
from eacorl.utils.protocols import positional_arity_ok, refused, warn_adapted
from eacorl.utils.registry import Registry

if TYPE_CHECKING:
    import torch

    from eacorl.config.schema import RunCfg
    from eacorl.envs.robot import Robot
    from eacorl.envs.simulator import Simulator
    from eacorl.envs.task import Task

AUTO = "auto"


@dataclass(frozen=True)
class Backend:
    """A physics backend, registered by name (register_backend, or the entry point group eacorl.backends):
    what `sim.backend` selects. Part of the extension protocols (eacorl.utils.protocols.API_VERSION).

    Attributes:
        name: Its name, as sim.backend selects it.
        description: One line: what simulates, and where.
        build: (config, robot, number of environments, the task or None) -> a Simulator
            (eacorl.envs.simulator); the task is there for a backend that sizes its arrays by probing the
            task's start states (Task.reset_state), else unused.
        runs_on: Whether it can run on a run's device ('cpu', 'cuda:0'); sim.backend=auto asks.
        tensors: (config) -> the device and dtype of the simulator's state tensors, on which a task keeps its
            constants: a task is built before its simulator (simulator_tensors). None only in a Backend
            written to API 1, which a run of a task that asks it refuses.
    """

    name: str
    description: str
    build: Callable[[RunCfg, Robot, int, Task | None], Simulator]
    runs_on: Callable[[str], bool]
    tensors: Callable[[RunCfg], tuple[torch.device, torch.dtype]] | None = None


BACKENDS: Registry[Backend] = Registry(
    "eacorl.backends",
    field="sim.backend",
    expected="a Backend (eacorl.envs.backends.Backend)",
    accepts=lambda target: isinstance(target, Backend),
)


def register_backend(backend: Backend) -> Backend:
    if backend.name == AUTO:
        raise ConfigError(f"sim.backend: '{AUTO}' is not a backend's name (it picks one)")
    return BACKENDS.register(backend.name, backend)


def backend_names() -> list[str]:
    return BACKENDS.names()


def resolve_backend(cfg: RunCfg) -> Backend:
    """The backend a run simulates on: sim.backend, with auto resolved for the run's device."""
    if cfg.sim.backend != AUTO:
        return BACKENDS.get(cfg.sim.backend)
    return next(BACKENDS.get(name) for name in AUTO_ORDER if BACKENDS.get(name).runs_on(cfg.device))


def make_simulator(
    cfg: RunCfg, robot: Robot, num_envs: int | None = None, task: Task | None = None
) -> Simulator:
    """The run's simulator of `robot` with cfg.env.num_envs environments (or num_envs). Given the task
    (built first, on simulator_tensors), a backend that sizes its arrays by a probe starts it where the task
    starts its episodes.

    The task is held to its protocol first (eacorl.envs.task.checked_task), and a backend's build of API 1,
    (config, robot, number of environments), is called without it, with a FutureWarning.
    """
    from eacorl.envs.task import checked_task  # here: naming a backend imports no torch

    backend = resolve_backend(cfg)
    n = num_envs or cfg.env.num_envs
    if positional_arity_ok(backend.build, 4) is False:
        if not positional_arity_ok(backend.build, 3):
            raise refused(
                f"backend '{backend.name}'",
                "Backend.build cannot be called as build(cfg, robot, num_envs, task)",
                "give it those arguments (eacorl.envs.backends.Backend)",
            )
        warn_adapted(
            f"backend '{backend.name}'",
            "Backend.build(cfg, robot, num_envs)",
            "passes build(cfg, robot, num_envs, task) (the task, or None, whose start states it may probe)",
            "add the argument task",
        )
        return backend.build(cfg, robot, n)
    return backend.build(cfg, robot, n, None if task is None else checked_task(task, cfg.task))


def simulator_tensors(cfg: RunCfg) -> tuple[torch.device, torch.dtype]:
    """The device and dtype of the state tensors of the run's simulator, before it is built."""
    backend = resolve_backend(cfg)
    if backend.tensors is None:
        raise refused(
            f"backend '{backend.name}'",
            "its Backend has no tensors: since API 2 a task is built before its simulator, on the device "
            "and dtype Backend.tensors(cfg) names",
            "add tensors=(cfg) -> (torch.device, torch.dtype) of its simulator's state",
        )
    return backend.tensors(cfg)


def _cpu_tensors(cfg: RunCfg) -> tuple[torch.device, torch.dtype]:
    import torch

    return torch.device("cpu"), torch.float64


def _warp_tensors(cfg: RunCfg) -> tuple[torch.device, torch.dtype]:
    import torch

    return torch.device(cfg.device), torch.float32


def _build_cpu(cfg: RunCfg, robot: Robot, num_envs: int, task: Task | None) -> Simulator:
    from eacorl.envs.batched_sim import BatchedSim

    return BatchedSim(robot, num_envs, cfg.env.decimation, cfg.env.num_threads)


def warp_installed() -> bool:
    return all(importlib.util.find_spec(name) is not None for name in ("warp", "mujoco_warp"))


def warp_cuda_available() -> bool:
    """Warp is installed and sees a CUDA device (imports Warp, which initialises it: about a second)."""
    if not warp_installed():
        return False
    import warp as wp

    return wp.is_cuda_available()


def _build_warp(cfg: RunCfg, robot: Robot, num_envs: int, task: Task | None) -> Simulator:
    if not warp_installed():
        raise ConfigError(
            "sim.backend: warp needs MuJoCo Warp, which is not installed: pip install -e '.[gpu]' "
            "(mujoco-warp, warp-lang)"
        )
    if cfg.device != "cpu" and not warp_cuda_available():
        raise ConfigError(f"sim.backend: warp on device '{cfg.device}', but Warp sees no CUDA device")
    from eacorl.envs.warp_sim import WarpSim

    return WarpSim(
        robot,
        num_envs,
        cfg.env.decimation,
        cfg.device,
        nconmax=cfg.sim.nconmax,
        njmax=cfg.sim.njmax,
        task=task,
    )


CPU = Backend(
    "cpu",
    "C MuJoCo, threaded rollout on the CPU",
    _build_cpu,
    runs_on=lambda device: True,
    tensors=_cpu_tensors,
)
WARP = Backend(
    "warp",
    "MuJoCo Warp, all environments on the run's device",
    _build_warp,
    # On a CPU device auto keeps C MuJoCo: Warp's CPU device is for tests, far slower.
    runs_on=lambda device: device.startswith("cuda") and warp_cuda_available(),
    tensors=_warp_tensors,
)
# What auto tries, in order; the last runs anywhere.
AUTO_ORDER = ("warp", "cpu")
