"""One run from its config, as the CLI, `compare` and Python scripts all drive it: what the run builds
(design map, env) built once, then start, resume, sweep, or a task's oracle (eacorl.runs.api)."""

from eacorl.runs.api import SWEEP_RESOLUTION, Built, build, oracle, resume, start, sweep

__all__ = ["SWEEP_RESOLUTION", "Built", "build", "oracle", "resume", "start", "sweep"]
