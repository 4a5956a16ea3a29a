"""The swing-up's fastest design by an independent method: minimum-time trajectory optimisation per design.

No learning: for each gear factor d of a grid over the run's bounds, the fastest swing-up any controller
can do, from hanging at rest (the task's noise-free start) into the task's success region (within
success_angle of upright, slower than success_speed), under the drive's exact limits with the `motor`
actuator model (eacorl.design.actuators): MuJoCo's dcmotor at its voltage limit gives

    tau = tau_max(d) (u - qd / qdot_max(d)),   u in [-1, 1] (the voltage over its limit),

the torque-speed line on the driving side, back-EMF on top of tau_max when braking, and the pendulum's
inertia grows by the rotor's reflected armature J_m d^2:

    (I + J_m d^2) qdd = tau - m g l sin q - b qd.

tau_max, qdot_max and the armature come from the design law (DesignSpace.scaled_limits, as the simulation
gets them), I, m g l and b from the compiled model. The problem: free final time T, N shooting intervals
of RK4 with u constant on each, minimise T. Solved with CasADi's Opti and IPOPT: CasADi is maintained,
ships IPOPT in its wheel (nothing to build), and states direct multiple shooting with a free final time
in a few lines, with exact derivatives by automatic differentiation.

The problem is non-convex: each number of pumps is its own local minimum. Each design is solved from
several starts, the swings of an energy-pumping bang-bang controller at full and reduced voltage, and the
neighbouring design's solution (warm start), keeping the fastest that IPOPT solves; a design none solves
is reported with IPOPT's status (e.g. "Infeasible_Problem_Detected at d=0.62"), its fitness NaN. The
grid's best is refined by a bounded 1-D search between its neighbours.

The fitness links to the task's: a policy that swings up at T and holds earns the return
(episode_length - T) + w_energy (1 - Phi(start)) (SwingupRewardWeights), so the fitness -return is
T - episode_length - w_energy (1 - Phi(start)), Phi(start) = 0 from the noise-free start: minimising
either is minimising T. The oracle's fitness is that figure (minus the return of the fastest swing-up
held to the episode's end); a design whose fastest swing-up is longer than the episode cannot succeed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import minimize_scalar

from eacorl.config.schema import ConfigError, RunCfg
from eacorl.design.design_map import design_map_of
from eacorl.envs.robot import Robot
from eacorl.tasks.swingup.config import SwingupCfg
from eacorl.tasks.swingup.task import SITES, PendulumFigures, pendulum_figures
from eacorl.utils.atomic import atomic_save_figure

SOLVED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
PUMP_VOLTAGES = (1.0, 0.7)
# A start that has not converged by then is one of the wrong pump counts: the others are tried instead.
MAX_ITERATIONS = 300  # the bang-bang starts' voltages: a weaker one needs more pumps


@dataclass(frozen=True)
class Drive:
    """One design's drive: tau_max (N m at rest), qdot_max (rad/s, no-load), armature (kg m^2)."""

    torque: float
    speed: float
    armature: float


@dataclass(frozen=True)
class Swingup:
    """The fastest swing-up of one design, or IPOPT's status where none was solved."""

    factor: float
    status: str  # IPOPT's return status (the best start's where one solved)
    time: float  # s; NaN where unsolved
    q: np.ndarray  # [N + 1] at t = linspace(0, time, N + 1)
    qd: np.ndarray  # [N + 1]
    voltage: np.ndarray  # [N] u on each interval

    @property
    def solved(self) -> bool:
        return self.status in SOLVED

    def voltage_at(self, t: float) -> float:
        """u at time t (the interval's; 0 after the end)."""
        if not self.solved or t >= self.time:
            return 0.0
        return float(self.voltage[min(int(t / self.time * len(self.voltage)), len(self.voltage) - 1)])


@dataclass(frozen=True)
class OracleResult:
    design: dict[str, float]  # the optimum: group -> factor (the refined one)
    best_fitness: float  # fitness at the optimum: minus the return of its fastest swing-up, held
    swingup_time: float  # s: the optimum's fastest swing-up
    grid_axes: dict[str, np.ndarray]  # group -> its [R] grid factors
    fitness: np.ndarray  # [R] fitness of each grid design (NaN: not solved)
    times: np.ndarray  # [R] fastest swing-up of each grid design, s (NaN: not solved)
    statuses: tuple[str, ...]  # [R] IPOPT's status per grid design
    best: Swingup  # the optimum's trajectory

    def line(self) -> str:
        return "optimum: " + ",".join(f"{name}={value:.2f}" for name, value in self.design.items())

    def surface_lines(self) -> list[str]:
        """The fitness surface as text: each grid design's fastest swing-up and fitness, or its status."""
        ((name, axis),) = self.grid_axes.items()
        lines = [f"{name:>8} {'swing-up s':>10} {'fitness':>9}"]
        for d, time, fitness, status in zip(axis, self.times, self.fitness, self.statuses, strict=True):
            solved = f"{time:10.3f} {fitness:9.3f}" if status in SOLVED else f"not solved: {status}"
            lines.append(f"{d:8.3f} {solved}")
        lines.append(f"fastest swing-up {self.swingup_time:.3f} s at {name}={self.design[name]:.3f}")
        return lines

    @property
    def failures(self) -> list[str]:
        """One line per grid design IPOPT did not solve, naming its status."""
        (axis,) = self.grid_axes.values()
        return [f"{s} at d={d:.2f}" for d, s in zip(axis, self.statuses, strict=True) if s not in SOLVED]


class MinimumTimeSwingup:
    """The free-final-time problem, built once; solve() sets a design's drive and starts IPOPT."""

    def __init__(self, figures: PendulumFigures, cfg: SwingupCfg) -> None:
        try:
            import casadi as ca  # the optional extra `oracle`: imported only where an oracle runs
        except ImportError:
            raise ConfigError("swingup oracle: needs CasADi: pip install 'eacorl[oracle]'") from None
        self.figures = figures
        self.cfg = cfg
        n = cfg.oracle_intervals
        opti = ca.Opti()
        x, u, t = opti.variable(2, n + 1), opti.variable(1, n), opti.variable()
        torque, speed, inertia = opti.parameter(), opti.parameter(), opti.parameter()

        def rhs(state: object, voltage: object) -> object:
            q, qd = state[0], state[1]
            tau = torque * (voltage - qd / speed)
            qdd = (tau - figures.gravity_torque * ca.sin(q) - figures.damping * qd) / inertia
            return ca.vertcat(qd, qdd)

        h = t / n
        for k in range(n):
            xk, uk = x[:, k], u[k]
            k1 = rhs(xk, uk)
            k2 = rhs(xk + h / 2 * k1, uk)
            k3 = rhs(xk + h / 2 * k2, uk)
            k4 = rhs(xk + h * k3, uk)
            opti.subject_to(x[:, k + 1] == xk + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4))
        opti.subject_to(opti.bounded(-1, u, 1))
        opti.subject_to(x[:, 0] == 0)
        # The success region around q = +pi (the problem is odd-symmetric: the -pi side is its mirror).
        opti.subject_to(opti.bounded(math.pi - cfg.success_angle, x[0, n], math.pi + cfg.success_angle))
        opti.subject_to(opti.bounded(-cfg.success_speed, x[1, n], cfg.success_speed))
        opti.subject_to(opti.bounded(1e-2, t, cfg.oracle_max_time))
        opti.minimize(t)
        # expand: the MX graph as SX, several times faster to evaluate for a problem this small.
        opti.solver(
            "ipopt",
            {"print_time": False, "expand": True},
            {"print_level": 0, "sb": "yes", "max_iter": MAX_ITERATIONS},
        )
        self.opti, self.x, self.u, self.t = opti, x, u, t
        self.torque, self.speed, self.inertia = torque, speed, inertia

    def solve(self, factor: float, drive: Drive, warm: Swingup | None = None, pump: bool = True) -> Swingup:
        """The fastest of the starts IPOPT solves (the pumping ones unless `pump` is False, and `warm`);
        where none, the first start's status."""
        opti = self.opti
        opti.set_value(self.torque, drive.torque)
        opti.set_value(self.speed, drive.speed)
        opti.set_value(self.inertia, self.figures.inertia + drive.armature)
        starts = [self.pump_start(drive, voltage) for voltage in PUMP_VOLTAGES] if pump else []
        if warm is not None and warm.solved:
            starts.append((warm.time, np.stack([warm.q, warm.qd]), warm.voltage))
        best, first_status = None, None
        for time, states, voltage in starts:
            opti.set_initial(self.t, time)
            opti.set_initial(self.x, states)
            opti.set_initial(self.u, voltage)
            try:
                solution = opti.solve()
            except RuntimeError:  # IPOPT did not converge: its status says why
                status = str(opti.stats()["return_status"])
                first_status = first_status or status
                continue
            status = str(solution.stats()["return_status"])
            found = Swingup(
                factor,
                status,
                float(solution.value(self.t)),
                *np.asarray(solution.value(self.x)),
                np.atleast_1d(solution.value(self.u)),
            )
            if best is None or found.time < best.time:
                best = found
        if best is not None:
            return best
        n = self.cfg.oracle_intervals
        nan = np.full(n + 1, np.nan)
        return Swingup(factor, first_status or "no start", math.nan, nan, nan.copy(), np.full(n, np.nan))

    def pump_start(self, drive: Drive, voltage: float) -> tuple[float, np.ndarray, np.ndarray]:
        """A start from an energy-pumping controller: u = voltage * sign(qd) until the swing has the
        energy to reach the top, then coast; its time, states [2, N + 1] and controls [N] on the grid."""
        fig = self.figures
        inertia = fig.inertia + drive.armature
        top = 2.0 * fig.gravity_torque
        dt = 2e-3
        q, qd, t = 0.0, 0.0, 0.0
        path = [(0.0, 0.0, voltage)]
        while t < self.cfg.oracle_max_time and abs(q) < math.pi - self.cfg.success_angle:
            energy = 0.5 * inertia * qd * qd + fig.gravity_torque * (1.0 - math.cos(q))
            u = math.copysign(voltage, qd if qd != 0.0 else 1.0) if energy < top else 0.0
            tau = drive.torque * (u - qd / drive.speed)
            qdd = (tau - fig.gravity_torque * math.sin(q) - fig.damping * qd) / inertia
            qd += dt * qdd
            q += dt * qd
            t += dt
            path.append((q, qd, u))
        states = np.array(path)
        if states[-1, 0] < 0:  # over the -pi side: its mirror reaches +pi
            states = -states
        n = self.cfg.oracle_intervals
        rows = np.linspace(0, len(states) - 1, n + 1).round().astype(int)
        return max(t, 0.1), states[rows, :2].T.copy(), states[rows[:-1], 2]


def motor_robot(cfg: RunCfg) -> Robot:
    """The run's robot, refused unless the drives are the `motor` model the oracle's dynamics state."""
    design_map = design_map_of(cfg)
    if cfg.design.actuator_model != "motor":
        raise ConfigError(
            "swingup oracle: models design.actuator_model motor (the dcmotor's torque-speed line), "
            f"got '{cfg.design.actuator_model}'"
        )
    return Robot(design_map, sites=SITES)


def drives(robot: Robot, factors: np.ndarray) -> list[Drive]:
    """Each factor's drive, scaled by the design law as the simulation scales it."""
    limits = robot.space.scaled_limits(factors[:, None], robot.torque, robot.velocity, robot.armature)
    columns = (limits.torque[:, 0], limits.velocity[:, 0], limits.armature[:, 0])
    return [Drive(float(tau), float(speed), float(arm)) for tau, speed, arm in zip(*columns, strict=True)]


def held_fitness(cfg: RunCfg, time: float) -> float:
    """Minus the return of a swing-up at `time` held to the episode's end, from the noise-free start."""
    task_cfg = cfg.task_cfg if cfg.task_cfg is not None else SwingupCfg()
    upright = task_cfg.rewards.upright * (cfg.env.episode_length_s - time)
    return -(upright + task_cfg.rewards.energy * 1.0)


def oracle_optimum(cfg: RunCfg, resolution: int = 71) -> OracleResult:
    """The fastest swing-up of `resolution` factors over the run's bounds, and the best design, refined."""
    if resolution < 3:
        raise ConfigError(f"swingup oracle: resolution must be at least 3, got {resolution}")
    design_map = design_map_of(cfg)
    space = design_map.space
    if space.dim != 1:
        raise ConfigError(f"swingup oracle: expects one design group, got {list(space.names)}")
    task_cfg = cfg.task_cfg if cfg.task_cfg is not None else SwingupCfg()
    axis = np.linspace(space.lower[0], space.upper[0], resolution)
    robot = motor_robot(cfg)
    problem = MinimumTimeSwingup(pendulum_figures(robot), task_cfg)
    solved: list[Swingup] = []
    warm = None
    for factor, drive in zip(axis, drives(robot, axis), strict=True):
        found = problem.solve(float(factor), drive, warm)
        solved.append(found)
        warm = found if found.solved else warm
    times = np.array([s.time for s in solved])
    if np.all(np.isnan(times)):
        raise ConfigError(
            "swingup oracle: IPOPT solved no design of the grid: "
            + ", ".join(f"{s.status} at d={s.factor:.2f}" for s in solved[:5])
        )
    i = int(np.nanargmin(times))
    best = refine(problem, robot, axis, i, solved[i])
    return OracleResult(
        design={space.names[0]: best.factor},
        best_fitness=held_fitness(cfg, best.time),
        swingup_time=best.time,
        grid_axes={space.names[0]: axis},
        fitness=np.array([held_fitness(cfg, t) for t in times]),
        times=times,
        statuses=tuple(s.status for s in solved),
        best=best,
    )


def refine(problem: MinimumTimeSwingup, robot: Robot, axis: np.ndarray, i: int, start: Swingup) -> Swingup:
    """A bounded 1-D search for the fastest factor between the grid best's neighbours, warm-started from
    the grid best; the grid best where the search finds nothing faster."""
    lo, hi = axis[max(i - 1, 0)], axis[min(i + 1, len(axis) - 1)]
    found = {start.factor: start}

    def time_at(factor: float) -> float:
        (drive,) = drives(robot, np.array([factor]))
        swingup = problem.solve(factor, drive, start, pump=False)  # a neighbour's optimum: the same pumps
        found[factor] = swingup
        return swingup.time if swingup.solved else math.inf

    minimize_scalar(time_at, bounds=(lo, hi), method="bounded", options={"xatol": 2e-3})
    return min((s for s in found.values() if s.solved), key=lambda s: s.time)


def draw_surface(result: OracleResult, path: str | Path) -> None:
    """The fastest swing-up against the gear factor, with the optimum marked, as a PNG (atomic)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ((name, axis),) = result.grid_axes.items()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(axis, result.times, "o-", ms=3, label="minimum-time swing-up (IPOPT)")
    unsolved = ~np.isfinite(result.times)
    if unsolved.any():
        ax.plot(axis[unsolved], np.full(unsolved.sum(), np.nanmax(result.times)), "rx", label="not solved")
    ax.axvline(result.design[name], color="k", ls="--", lw=0.8)
    ax.plot(
        [result.design[name]],
        [result.swingup_time],
        "k*",
        ms=10,
        label=f"optimum {name}={result.design[name]:.3f}",
    )
    ax.set_xlabel(f"gear factor d ({name})")
    ax.set_ylabel("time to upright (s)")
    ax.set_title("swingup: fastest swing-up per design (the oracle)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    atomic_save_figure(fig, path, dpi=120)
    plt.close(fig)
