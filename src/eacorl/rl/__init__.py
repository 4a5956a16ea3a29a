"""Design-aware PPO (rsl_rl): the actor/critic model, and the trainer the co-design loops call."""

from eacorl.rl.design_aware_model import DesignAwareMLPModel
from eacorl.rl.ppo_trainer import PpoTrainer, runner_cfg

__all__ = ["DesignAwareMLPModel", "PpoTrainer", "runner_cfg"]
