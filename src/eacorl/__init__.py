"""eacorl: evolutionary continuous adaptive RL-based robot co-design (EA-CoRL) on MuJoCo.

The Python API, the same functions the `eacorl` command calls (each imported when first named, so that
`import eacorl` stays light):

    load_config(task, preset, config_file, overrides) -> RunCfg    # eacorl config
    start(cfg, out) / resume(run) -> CodesignResult                # eacorl codesign / resume
    sweep(run, grid, resolution) / oracle(cfg, resolution)         # eacorl sweep RUN / sweep --oracle
    plan_runs(...) -> [RunSpec]; run_compare(specs, out, ...)      # eacorl compare
    write_report(path) -> report.md                                # eacorl report
    verify(run, designs, iterations, seeds) -> VerifyResult        # eacorl verify

`__version__` is the package's version, written here only (pyproject.toml reads it); `API_VERSION` the
version of the extension protocols a package of tasks, methods or laws is written to
(eacorl.utils.protocols, docs/reference/extension-points.md). CHANGELOG.md says what each release changed.
"""

from importlib import import_module
from typing import Any

__version__ = "0.2.0"

_API = {
    "load_config": "eacorl.config",
    "build": "eacorl.runs",
    "start": "eacorl.runs",
    "resume": "eacorl.runs",
    "sweep": "eacorl.runs",
    "oracle": "eacorl.runs",
    "plan_runs": "eacorl.compare.plan",
    "run_compare": "eacorl.compare.pipeline",
    "write_report": "eacorl.report.write",
    "verify": "eacorl.specialists.api",
    "API_VERSION": "eacorl.utils.protocols",
}

__all__ = [*_API, "__version__"]


def __getattr__(name: str) -> Any:
    if name not in _API:
        raise AttributeError(f"module 'eacorl' has no attribute '{name}'")
    return getattr(import_module(_API[name]), name)
