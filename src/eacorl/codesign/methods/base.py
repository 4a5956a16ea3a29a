"""What a co-design method decides; the defaults are EA-CoRL's (SPEC.md section 1)."""

from __future__ import annotations

import numpy as np

from eacorl.codesign.state import LoopState
from eacorl.config.schema import RunCfg
from eacorl.design.design_space import DesignSpace
from eacorl.evolution.optimizer import DesignSearch
from eacorl.rl.types import Policy, PolicyTrainer

# Policies a checkpoint keeps by name (its <name>.pt files): "best" (pi* of J*, exported), "latest", and
# whatever a method's rule needs, e.g. "start" (where the next generation is fine-tuned from).
Policies = dict[str, Policy]


class Method:
    """One co-design method. Subclass it, override what differs, and register it (register_method, or
    the entry point group eacorl.methods). It is built as `cls(name)`, name as registered.

    Attributes:
        evolves: Whether an optimizer proposes the designs (False: no optimizer, nothing to save).
        label: How reports show it (None: its name).
        color: Its colour in the reports (None: one of the report's spare ones).
        marker: The matplotlib marker of its best design.
        first_phase: What its first training phase is called.
    """

    evolves = True
    label: str | None = None
    color: str | None = None
    marker: str = "o"
    first_phase: str = "base policy π0 (generation 1)"

    def __init__(self, name: str) -> None:
        self.name = name  # as registered, and as codesign.method and the run table record it

    def designs(self, search: DesignSearch | None, space: DesignSpace, population: int) -> np.ndarray:
        """The generation's designs [population, G]."""
        assert search is not None  # an evolving method always has its optimizer
        return search.ask()

    def prepare(
        self, cfg: RunCfg, space: DesignSpace, trainer: PolicyTrainer, state: LoopState, policies: Policies
    ) -> bool:
        """Train what the method needs before generation 1 into `policies` (resumed: what it kept);
        True when it trained anything, which the loop then commits as generation 0."""
        return False

    def start(self, generation: int, policies: Policies) -> Policy | None:
        """Where the generation's training starts: None for fresh networks (the base policy's budget,
        base_iterations at ppo.learning_rate), else a policy to fine-tune (adaptation_iterations at
        codesign.adaptation_learning_rate). EA-CoRL: fresh in generation 1, then pi*."""
        return None if generation == 1 else policies["start"]

    def keep(self, policy: Policy, improved: bool, policies: Policies) -> None:
        """After a generation: EA-CoRL keeps its policy as pi* (the next start) when it improved J*."""
        if improved:
            policies["start"] = policy
