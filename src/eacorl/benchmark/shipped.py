"""The suites eacorl ships (src/eacorl/benchmark/suites/*.yaml), listed without loading one: the command
line names them in its help."""

from importlib import resources

SUITES = resources.files("eacorl.benchmark") / "suites"


def shipped_suites() -> list[str]:
    return sorted(p.name.removesuffix(".yaml") for p in SUITES.iterdir() if p.name.endswith(".yaml"))
