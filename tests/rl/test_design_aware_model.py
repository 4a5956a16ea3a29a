"""DesignAwareMLPModel: shapes, gradients, design conditioning, normalisation and JIT export."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict

from eacorl.rl.design_aware_model import DesignAwareMLPModel

N, P, G, C, A = 8, 5, 4, 3, 2
GROUPS = {"actor": ["policy", "design"], "critic": ["policy", "design", "privileged"]}
DIST = {"class_name": "GaussianDistribution", "init_std": 0.5}


def _obs(design: torch.Tensor | None = None) -> TensorDict:
    gen = torch.Generator().manual_seed(0)
    return TensorDict(
        {
            "policy": torch.randn(N, P, generator=gen),
            "design": torch.rand(N, G, generator=gen) * 3.5 + 0.5 if design is None else design,
            "privileged": torch.randn(N, C, generator=gen),
        },
        batch_size=[N],
    )


def _model(obs_set: str = "actor", **kwargs) -> DesignAwareMLPModel:
    torch.manual_seed(0)
    output_dim = A if obs_set == "actor" else 1
    dist = DIST if obs_set == "actor" else None
    return DesignAwareMLPModel(
        _obs(), GROUPS, obs_set, output_dim, hidden_dims=(32, 32), obs_normalization=True,
        distribution_cfg=dist, design_encoder_dims=(16,), design_latent_dim=6, **kwargs,
    )  # fmt: skip


def test_dims_exclude_design_from_normaliser():
    actor, critic = _model("actor"), _model("critic")
    assert actor.obs_groups == ["policy"] and actor.obs_dim == P
    assert critic.obs_groups == ["policy", "privileged"] and critic.obs_dim == P + C
    assert actor.obs_normalizer.mean.shape == (P,)
    assert actor.mlp[0].in_features == P + 6
    assert actor.design_encoder[0].in_features == G


def test_forward_backward_reaches_encoder():
    actor, critic = _model("actor"), _model("critic")
    obs = _obs()
    actions = actor(obs, stochastic_output=True)
    assert actions.shape == (N, A)
    loss = -actor.get_output_log_prob(actions).mean() + critic(obs).pow(2).mean()
    loss.backward()
    for model in (actor, critic):
        assert model.design_encoder[0].weight.grad.abs().sum() > 0
    assert critic(obs).shape == (N, 1)


@pytest.mark.parametrize("activation", ["elu", "relu", "selu", "lrelu", "tanh"])
def test_in_place_activations_give_the_out_of_place_values_and_gradients(activation):
    in_place = _model("critic", activation=activation)
    assert any(getattr(module, "inplace", False) for module in in_place.mlp) == (activation != "tanh")
    out_of_place = _model("critic", activation=activation)
    for module in (*out_of_place.mlp, *out_of_place.design_encoder):
        if hasattr(module, "inplace"):
            module.inplace = False
    obs = _obs()
    values = [model(obs) for model in (in_place, out_of_place)]
    torch.testing.assert_close(values[0], values[1])
    for value in values:
        value.pow(2).sum().backward()
    for (name, p), q in zip(in_place.named_parameters(), out_of_place.parameters(), strict=True):
        torch.testing.assert_close(p.grad, q.grad, msg=name)


def test_design_changes_action():
    actor = _model()
    obs = _obs(design=torch.ones(N, G))
    stronger = obs.clone()
    stronger["design"] = torch.full((N, G), 3.0)
    assert not torch.allclose(actor(obs), actor(stronger))


def test_normaliser_updates_from_proprioception_only():
    actor = _model()
    obs = _obs()
    actor.train()
    actor.update_normalization(obs)
    torch.testing.assert_close(actor.obs_normalizer.mean, obs["policy"].mean(0))


def test_jit_export_matches():
    actor = _model()
    actor.update_normalization(_obs())
    actor.eval()
    scripted = torch.jit.script(actor.as_jit())
    obs = _obs()
    torch.testing.assert_close(scripted(obs["policy"], obs["design"]), actor(obs))


def test_missing_design_group_is_an_error():
    with pytest.raises(ValueError, match="design group"):
        DesignAwareMLPModel(_obs(), {"actor": ["policy"]}, "actor", A)
