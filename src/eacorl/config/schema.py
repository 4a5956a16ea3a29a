"""The run configuration as plain dataclasses. Defaults are the original study's (SPEC.md; `paper` preset).

Each dataclass checks its own fields in `__post_init__`; cross-field rules live in `RunCfg`. Errors are
`ConfigError`s that name the field, so the loader can report the full dotted path.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from eacorl.utils.errors import ConfigError

DEFAULT_TASK = "chinup"


def require(ok: bool, name: str, message: str) -> None:
    if not ok:
        raise ConfigError(f"{name}: {message}")


@dataclass
class DesignCfg:
    """Which robot is co-designed, and over which bounds."""

    robot: str = "rh5"  # a robot shipped with eacorl, or the path of a design map (.yaml)
    bounds: tuple[float, float] | None = (0.5, 4.0)  # common bounds of every group; null keeps the map's own
    # How a design's limits act (eacorl.design.actuators.ActuatorModel): motor, a drive with a voltage
    # limit whose torque falls from tau_max(d) at rest to 0 at qdot_max(d), plus the rotor's inertia d^2;
    # limits, the original's literal reading (qdot_max only clips velocity targets and scores penalties);
    # physical, the former option: armature d^2 and a back-EMF damping that also acts below saturation.
    actuator_model: Literal["motor", "limits", "physical"] = "motor"
    # Costs computed per design beside its fitness, each a generations.csv column cost_<name> (registered
    # names, eacorl.design.costs: parts-changed, price, added-mass, factor-distance, or a package's own).
    costs: tuple[str, ...] = ()
    # Every design joint's default torque limit tau_default (the design map's `limits`, or the model's
    # actuator with model_actuators: use) is multiplied by this before the design's factor applies:
    # tau_max(d) = scale * tau_default * d, in every actuator model (a motor drive's constants follow from
    # it). 1 is the robot as its design map states it; task chinup-weak is RH5 at 0.5.
    torque_limit_scale: float = 1.0

    def __post_init__(self) -> None:
        require(
            self.torque_limit_scale > 0,
            "torque_limit_scale",
            f"must be a positive number, got {self.torque_limit_scale}",
        )
        if self.bounds is not None:
            lo, hi = self.bounds
            require(0 < lo < hi, "bounds", f"need 0 < lower < upper, got [{lo}, {hi}]")
        twice = sorted({c for c in self.costs if self.costs.count(c) > 1})
        require(not twice, "costs", f"each cost once, got {', '.join(twice)} more than once")


@dataclass
class EvolutionCfg:
    """The outer loop in the normalised space [0, 1]^G (see eacorl.design.design_space for the mapping):
    population and generations of whichever optimizer `codesign.optimizer` selects; parents, mean and step
    size of CMA-ES (PyCMA)."""

    population_size: int = 50  # N_pop
    parents: int = 10  # CMA_mu
    initial_mean: float = 0.2  # theta0, normalised: factor lower + 0.2 * (upper - lower)
    initial_sigma: float = 0.3  # sigma0, normalised
    generations: int = 50  # N_evol

    def __post_init__(self) -> None:
        require(
            self.population_size >= 2, "population_size", f"must be at least 2, got {self.population_size}"
        )
        require(
            1 <= self.parents <= self.population_size,
            "parents",
            f"must be between 1 and population_size ({self.population_size}), got {self.parents}",
        )
        require(
            0.0 <= self.initial_mean <= 1.0,
            "initial_mean",
            f"is normalised, must lie in [0, 1], got {self.initial_mean}",
        )
        require(self.initial_sigma > 0, "initial_sigma", f"must be positive, got {self.initial_sigma}")
        require(self.generations >= 1, "generations", f"must be at least 1, got {self.generations}")


@dataclass
class CodesignCfg:
    """The two loops of SPEC.md section 1: how the policy is trained and carried across generations."""

    # Registered names (eacorl.utils.registry), checked when a config is loaded (eacorl.config.loader): the
    # co-design method (ea-corl, pt-ft, fixed, and any registered with register_method or an 'eacorl.methods'
    # entry point), and the outer loop's optimizer (cmaes, optuna-tpe, and 'eacorl.optimizers' entry points);
    # an import path module:attribute names one without registering it.
    method: str = "ea-corl"
    optimizer: str = "cmaes"
    # How a design's evaluation becomes its fitness (eacorl.codesign.fitness): mean-return (the original's,
    # minus the mean return), success-then-return, task-metric, or a registered 'eacorl.fitness' name.
    fitness: str = "mean-return"
    # task-metric: the task's episode metric (a column of generations.csv), and which of its values is better.
    fitness_metric: str | None = None
    fitness_metric_better: Literal["higher", "lower"] = "higher"
    base_iterations: int = 5000  # PPO iterations of the base (pre-trained) policy
    adaptation_iterations: int = 2500  # N_train: PPO iterations per generation
    adaptation_learning_rate: float = 1e-5  # fixed learning rate of the per-generation fine-tuning
    pretrain_resample_interval: int = (
        50  # PT-FT: PPO iterations between redraws of its universal design sample
    )
    # Penalty curriculum (Hwangbo et al. 2019; off in the original, 0): the task's regularisation penalties
    # ramp linearly from 0 to their full weights over a fresh policy's first iterations, so that a short
    # training finds the motion before the costs of moving are paid in full. Adaptation and every fitness
    # evaluation use the full weights; the same ramp for every method (it must end before the shortest
    # pre-training, PT-FT's base - adaptation iterations).
    penalty_curriculum_iterations: int = 0
    # The fixed method's design, group -> factor (null: the original robot). `eacorl verify` trains its
    # specialists as fixed runs on the designs it re-evaluates.
    fixed_design: dict[str, float] | None = None
    # What the outer loop minimises: the fitness alone, or the fitness and costs of design.costs together
    # (multi-objective, e.g. [fitness, factor-distance]: an optimizer of several objectives, optuna-nsga2 or
    # optuna-motpe, and the front of non-dominated designs in pareto.csv). J*, d* and pi* stay the fitness's.
    objectives: tuple[str, ...] = ("fitness",)

    @property
    def multi_objective(self) -> bool:
        return len(self.objectives) > 1

    @property
    def pretrain_iterations(self) -> int:
        """PPO iterations of PT-FT's universal pre-training, so that every method gets the same budget."""
        return max(1, self.base_iterations - self.adaptation_iterations)

    def __post_init__(self) -> None:
        if self.fixed_design is not None:
            require(
                isinstance(self.fixed_design, dict)
                and bool(self.fixed_design)
                and all(
                    isinstance(v, int | float) and not isinstance(v, bool) for v in self.fixed_design.values()
                ),
                "fixed_design",
                f"must map each design group to its factor (e.g. {{left: 1.5, right: 2.6}}), "
                f"got {self.fixed_design!r}",
            )
            self.fixed_design = {str(k): float(v) for k, v in self.fixed_design.items()}
        require(
            self.objectives[:1] == ("fitness",),
            "objectives",
            f"must start with fitness (then costs of design.costs), got {list(self.objectives)}",
        )
        twice = sorted({o for o in self.objectives if self.objectives.count(o) > 1})
        require(not twice, "objectives", f"each objective once, got {', '.join(twice)} more than once")
        require(
            self.fitness != "task-metric" or bool(self.fitness_metric),
            "fitness_metric",
            "fitness 'task-metric' needs the name of one of the task's episode metrics "
            "(e.g. codesign.fitness_metric=head_above_bar)",
        )
        require(
            self.base_iterations >= 1, "base_iterations", f"must be at least 1, got {self.base_iterations}"
        )
        require(
            self.adaptation_iterations >= 1,
            "adaptation_iterations",
            f"must be at least 1, got {self.adaptation_iterations}",
        )
        require(
            self.adaptation_learning_rate > 0,
            "adaptation_learning_rate",
            f"must be positive, got {self.adaptation_learning_rate}",
        )
        require(
            self.pretrain_resample_interval >= 1,
            "pretrain_resample_interval",
            f"must be at least 1, got {self.pretrain_resample_interval}",
        )
        require(
            0 <= self.penalty_curriculum_iterations <= self.pretrain_iterations,
            "penalty_curriculum_iterations",
            f"must lie in [0, base_iterations - adaptation_iterations = {self.pretrain_iterations}] so "
            f"the ramp ends within every method's pre-training, got {self.penalty_curriculum_iterations}",
        )


@dataclass
class PpoCfg:
    """PPO (rsl_rl) and the design-aware actor-critic."""

    num_steps_per_env: int = 24
    learning_rate: float = 1e-3  # of the base policy; adaptation uses codesign.adaptation_learning_rate
    schedule: Literal["adaptive", "fixed"] = "adaptive"
    desired_kl: float = 0.01
    num_learning_epochs: int = 5
    num_mini_batches: int = 4
    clip_param: float = 0.2
    gamma: float = 0.99
    lam: float = 0.95
    entropy_coef: float = 0.005
    value_loss_coef: float = 1.0
    max_grad_norm: float = 1.0
    init_noise_std: float = 1.0
    actor_hidden_dims: tuple[int, ...] = (512, 256, 128)
    critic_hidden_dims: tuple[int, ...] = (512, 256, 128)
    design_encoder_dims: tuple[int, ...] = (64,)
    design_latent_dim: int = 16
    activation: Literal["elu", "relu", "tanh", "selu", "lrelu"] = "elu"
    empirical_normalization: bool = True
    # CPU threads of the networks while collecting: the batches are small, so one thread is fastest, and
    # more spin against MuJoCo's rollout threads for the same cores (65 ms against 1.7 ms per step seen).
    torch_threads: int = 1
    # CPU threads of the PPO update, which runs alone on large batches; 0 = every core. Every core makes the
    # quick preset's update ~35 % faster on a machine to itself, but 7-10x slower beside another busy
    # process (torch's threads wait on the one that lost its core), so the default stays at one.
    update_torch_threads: int = 1

    def __post_init__(self) -> None:
        for name in (
            "num_steps_per_env",
            "torch_threads",
            "num_learning_epochs",
            "num_mini_batches",
            "design_latent_dim",
        ):
            require(getattr(self, name) >= 1, name, f"must be at least 1, got {getattr(self, name)}")
        for name in ("learning_rate", "desired_kl", "clip_param", "max_grad_norm", "init_noise_std"):
            require(getattr(self, name) > 0, name, f"must be positive, got {getattr(self, name)}")
        require(
            self.update_torch_threads >= 0,
            "update_torch_threads",
            f"must be 0 (every core) or more, got {self.update_torch_threads}",
        )
        for name in ("gamma", "lam"):
            require(0.0 < getattr(self, name) <= 1.0, name, f"must lie in (0, 1], got {getattr(self, name)}")
        for name in ("actor_hidden_dims", "critic_hidden_dims", "design_encoder_dims"):
            dims = getattr(self, name)
            require(
                len(dims) > 0 and all(d >= 1 for d in dims), name, f"must be positive layer sizes, got {dims}"
            )


@dataclass
class EnvCfg:
    """Batched simulation: how many environments, on how many threads, at which rates."""

    num_envs: int = 4000  # N_env
    num_threads: int = 0  # MuJoCo rollout threads; 0 = every core
    decimation: int = 4  # physics steps per policy step
    episode_length_s: float = 5.0

    def __post_init__(self) -> None:
        require(self.num_envs >= 1, "num_envs", f"must be at least 1, got {self.num_envs}")
        require(
            self.num_threads >= 0, "num_threads", f"must be 0 (all cores) or more, got {self.num_threads}"
        )
        require(self.decimation >= 1, "decimation", f"must be at least 1, got {self.decimation}")
        require(
            self.episode_length_s > 0, "episode_length_s", f"must be positive, got {self.episode_length_s}"
        )


@dataclass
class SimCfg:
    """The physics backend (eacorl.envs.backends): cpu (C MuJoCo's threaded rollout), warp (MuJoCo Warp on
    the run's device: CUDA, or Warp's CPU device for tests), auto (warp where the device is CUDA and Warp
    sees it, else cpu)."""

    backend: str = "auto"  # a registered name, checked when a config is loaded (eacorl.config.loader)
    # warp only: contacts and constraint rows allocated per world; null: twice the most a short C MuJoCo
    # probe of the model's designs needed (printed at the start). A world over njmax rows is reset like a
    # blown-up one, counted and printed; the contacts are one pool of nconmax per world, shared by all, and
    # a step that overflows it stops the run with a ConfigError naming the nconmax it needed.
    nconmax: int | None = None
    njmax: int | None = None

    def __post_init__(self) -> None:
        for name in ("nconmax", "njmax"):
            value = getattr(self, name)
            require(
                value is None or value >= 1,
                name,
                f"must be at least 1, or null to size it by a C MuJoCo probe of the model, got {value}",
            )


@dataclass
class RunCfg:
    """Everything a run needs; saved as config.yaml in the run folder, from which the run can be repeated."""

    # The task, as the run folder records it for every later command: a name registered in the entry point
    # group eacorl.tasks, or an import path module:attribute of its eacorl.tasks.TaskDef.
    task: str = DEFAULT_TASK
    seed: int = 0
    device: str = "cpu"
    design: DesignCfg = field(default_factory=DesignCfg)
    # The outer loop (was `cmaes` until it configured every optimizer; a config that says so still loads).
    evolution: EvolutionCfg = field(default_factory=EvolutionCfg)
    codesign: CodesignCfg = field(default_factory=CodesignCfg)
    ppo: PpoCfg = field(default_factory=PpoCfg)
    env: EnvCfg = field(default_factory=EnvCfg)
    sim: SimCfg = field(default_factory=SimCfg)
    task_cfg: Any = None  # the task's own dataclass (rewards, start state, ...): TaskDef.config

    def __post_init__(self) -> None:
        require(
            self.env.num_envs % self.evolution.population_size == 0,
            "env.num_envs",
            f"{self.env.num_envs} must be a multiple of evolution.population_size "
            f"({self.evolution.population_size}) so "
            "that every design runs N_exp = N_env / N_pop environments",
        )
        require(
            self.device == "cpu" or self.device.startswith("cuda"),
            "device",
            f"must be 'cpu' or 'cuda[:N]', got '{self.device}'",
        )
