"""What the PPO trainer needs of an environment: rsl_rl's VecEnv plus the co-design hooks.

`CodesignVecEnv` is the one eacorl builds; a task's own env factory may return any object with these,
which `checked_env` holds to the protocol (public API, eacorl.utils.protocols.API_VERSION).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

from eacorl.utils.protocols import described, refused

if TYPE_CHECKING:  # annotations only: naming the protocol imports no torch
    import numpy as np
    import torch
    from tensordict import TensorDict


class CodesignEnv(Protocol):
    """What the trainer needs of a task's environments: rsl_rl's VecEnv (as OnPolicyRunner and the
    evaluation use it) and the co-design hooks below."""

    num_envs: int
    max_episode_length: int | torch.Tensor
    device: str | torch.device
    cfg: Any

    def get_observations(self) -> TensorDict: ...

    def reset(self) -> TensorDict: ...

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]: ...

    # the co-design hooks
    @property
    def design_index(self) -> np.ndarray:
        """[N] the design each environment runs."""
        ...

    def set_designs(self, designs: np.ndarray) -> None:
        """Give the environments these designs [n, G] (expanded N_env / n each) and reset every one."""
        ...

    def set_penalty_ramp(self, start_step: int, ramp_steps: int) -> None:
        """Ramp the task's penalties over ramp_steps steps, start_step of them already done (0: full)."""
        ...

    def seed(self, seed: int) -> None:
        """Reseed the reset noise."""
        ...

    def episode_log(self) -> dict[str, float]:
        """Mean episode figures (name -> value, TensorBoard tags) over the episodes that ended since the
        last call; read once per PPO iteration, so that a step need not wait on the host for them."""
        ...


_METHODS = ("get_observations", "reset", "step", "set_designs", "set_penalty_ramp", "seed", "episode_log")


def checked_env(env: Any, where: str) -> CodesignEnv:
    """`env` if it has every method of the protocol; a ConfigError of one line naming the first it lacks
    (an env written to API 1 lacks episode_log, which API 2 added)."""
    for name in _METHODS:
        if not callable(getattr(env, name, None)):
            added = ", which API 2 added (mean episode figures read once per PPO iteration)"
            raise refused(
                f"{where}: its env {described(env)}",
                f"it has no method CodesignEnv.{name}{added if name == 'episode_log' else ''}",
                "add it (eacorl.envs.protocol.CodesignEnv; CodesignVecEnv has them all)",
            )
    return env
