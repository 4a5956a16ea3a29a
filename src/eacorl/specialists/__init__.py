"""Specialist re-evaluation: each design of a run (its best, the original, any given) gets a fresh policy
trained on it alone, evaluated by the run's own fitness, beside the co-design's fitness of it
(eacorl.specialists.api; `eacorl verify RUN`). `verify` and `VerifyResult` are imported when first used,
so that reading DEFAULT_SEEDS (the command line does) costs no training stack."""

from typing import Any

from eacorl.specialists.defaults import DEFAULT_SEEDS

__all__ = ["DEFAULT_SEEDS", "VerifyResult", "verify"]


def __getattr__(name: str) -> Any:
    if name in ("VerifyResult", "verify"):
        from eacorl.specialists import api

        return getattr(api, name)
    raise AttributeError(f"module 'eacorl.specialists' has no attribute '{name}'")
