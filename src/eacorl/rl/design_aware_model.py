"""Design-aware actor/critic model for rsl_rl (SPEC.md section 3).

The design's gear ratio factors go through an encoder MLP to a latent that is stacked with the
(optionally empirically normalised) proprioceptive features before rsl_rl's usual MLP head. Everything
else (distribution, normaliser, PPO interface) is inherited from `rsl_rl.models.MLPModel`. Select it with
``{"class_name": "eacorl.rl.design_aware_model:DesignAwareMLPModel", ...}`` in the actor/critic cfg.
"""

from __future__ import annotations

import copy

import torch
from rsl_rl.models import MLPModel
from rsl_rl.modules import MLP, HiddenState
from tensordict import TensorDict
from torch import nn


class DesignAwareMLPModel(MLPModel):
    """MLPModel whose input is [normalised other groups, encoder(design group)].

    The design group is taken out of the observation set given to the parent, so the empirical normaliser
    only sees the other groups ("policy", and "privileged" for the critic); the factors are fed raw to
    the encoder (they are bounded, and their scale is what the latent must resolve).
    """

    def __init__(
        self,
        obs: TensorDict,
        obs_groups: dict[str, list[str]],
        obs_set: str,
        output_dim: int,
        hidden_dims: tuple[int, ...] | list[int] = (256, 256, 256),
        activation: str = "elu",
        obs_normalization: bool = False,
        distribution_cfg: dict | None = None,
        design_group: str = "design",
        design_encoder_dims: tuple[int, ...] | list[int] = (64, 32),
        design_latent_dim: int = 8,
    ) -> None:
        # Plain attributes only: the parent's __init__ calls _get_obs_dim/_get_latent_dim, which need them.
        self.design_group = design_group
        self.design_latent_dim = design_latent_dim
        super().__init__(
            obs, obs_groups, obs_set, output_dim, hidden_dims, activation, obs_normalization, distribution_cfg
        )
        self.design_encoder = MLP(self.design_dim, design_latent_dim, design_encoder_dims, activation)
        # Each activation only reads the fresh output of the Linear before it: computed in place it saves an
        # allocation per layer, and ELU's backward then reads its output instead of recomputing exp (about
        # 4 % of a quick-preset update on CPU; the same function, gradients equal to float rounding).
        for module in (*self.mlp, *self.design_encoder):
            if hasattr(module, "inplace"):  # ELU, ReLU, SELU, LeakyReLU (Tanh computes out of place)
                module.inplace = True

    def get_latent(
        self, obs: TensorDict, masks: torch.Tensor | None = None, hidden_state: HiddenState = None
    ) -> torch.Tensor:
        """Concatenate the normalised non-design groups with the design latent."""
        return torch.cat([super().get_latent(obs), self.design_encoder(obs[self.design_group])], dim=-1)

    def as_jit(self) -> nn.Module:
        return _ExportedDesignAwareModel(self)

    def as_onnx(self, verbose: bool = False) -> nn.Module:
        return _OnnxDesignAwareModel(self)

    def _get_obs_dim(
        self, obs: TensorDict, obs_groups: dict[str, list[str]], obs_set: str
    ) -> tuple[list[str], int]:
        """Split the design group off the active groups; the parent normalises and concatenates the rest."""
        active = obs_groups[obs_set]
        if self.design_group not in active:
            raise ValueError(
                f"Observation set '{obs_set}' = {active} lacks the design group '{self.design_group}'."
            )
        design = obs[self.design_group]
        if design.dim() != 2:
            raise ValueError(f"The design group must be [num_envs, G], got shape {tuple(design.shape)}.")
        self.design_dim = int(design.shape[-1])
        others = [group for group in active if group != self.design_group]
        if not others:
            raise ValueError(
                f"Observation set '{obs_set}' needs at least one group besides '{self.design_group}'."
            )
        return super()._get_obs_dim(obs, {obs_set: others}, obs_set)

    def _get_latent_dim(self) -> int:
        return self.obs_dim + self.design_latent_dim


class _ExportedDesignAwareModel(nn.Module):
    """Deterministic inference on two tensors (other groups concatenated, design); TorchScript-friendly."""

    def __init__(self, model: DesignAwareMLPModel) -> None:
        super().__init__()
        self.obs_normalizer = copy.deepcopy(model.obs_normalizer)
        self.design_encoder = copy.deepcopy(model.design_encoder)
        self.mlp = copy.deepcopy(model.mlp)
        if model.distribution is not None:
            self.deterministic_output = model.distribution.as_deterministic_output_module()
        else:
            self.deterministic_output = nn.Identity()
        self.obs_dim = model.obs_dim
        self.design_dim = model.design_dim

    def forward(self, obs: torch.Tensor, design: torch.Tensor) -> torch.Tensor:
        latent = torch.cat([self.obs_normalizer(obs), self.design_encoder(design)], dim=-1)
        return self.deterministic_output(self.mlp(latent))

    @torch.jit.export
    def reset(self) -> None:
        """No recurrent state; deployment code built for rsl_rl exports calls it."""


class _OnnxDesignAwareModel(_ExportedDesignAwareModel):
    """What OnPolicyRunner.export_policy_to_onnx needs: dummy inputs and the graph's input/output names."""

    is_recurrent: bool = False

    def get_dummy_inputs(self) -> tuple[torch.Tensor, torch.Tensor]:
        return torch.zeros(1, self.obs_dim), torch.ones(1, self.design_dim)

    @property
    def input_names(self) -> list[str]:
        return ["obs", "design"]

    @property
    def output_names(self) -> list[str]:
        return ["actions"]
