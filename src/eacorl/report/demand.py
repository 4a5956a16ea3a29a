"""Actuator demand of a policy on a design: where each joint's torque and speed go against its limits.

For the original design and the best (or a given) one, from the same start states (eacorl.play.demand):
- torque-speed points of every joint, group by group, against each design's envelope: the box
  +-tau_max(d), +-qdot_max(d) and, with the physical actuator model, the torque-speed lines
  tau = +-tau_max - (tau_max / qdot_max) qdot, on which the delivered torque sits while the drive saturates;
  both designs side by side on the same axes, in units of the original design's limits;
- a table per joint: peak and RMS torque and peak speed (over the physics substeps) as fractions of the
  design's limits, the share of the steps at a limit, how close the joint came to an end of its range and
  how much its stop carried (DEFINITION);
- one episode over time: each group's |tau| / tau_max and |qdot| / qdot_max (its most loaded joint),
  beside the task's contact forces (the chin-up's bar forces and the bar's load on the body).

Figures are bare matplotlib Figures (no pyplot): files only, no window and no global state.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from eacorl.design.design_space import DesignSpace
from eacorl.play.demand import DemandRecord, record_demand
from eacorl.utils.atomic import atomic_save_figure, atomic_write_text

AT_LIMIT = 0.02  # a step is at a limit within 2 % of it
SPEED_BOUND = 1.1  # a policy that respects its design's speed limit stays within 10 % of it
STOP_LOAD = 0.1  # a joint leans on its stop at a step where the stop's torque is at least 10 % of tau_max
DEFINITION = (
    "Torque is the drive's: the PD torque clipped to ±τ_max(d), as a fraction |τ| / τ_max(d) (RMS over "
    "the steps); speed is |q̇| / q̇_max(d). A step is at the torque limit when |τ| ≥ "
    f"{1 - AT_LIMIT:.0%} of τ_max(d) (the drive saturates; with the physical actuator model the delivered "
    f"torque is then on the torque–speed line), at the speed limit when |q̇| ≥ {1 - AT_LIMIT:.0%} of "
    "q̇_max(d); the shares are of all policy steps of all episodes. The peak speed is over every physics "
    "substep of those steps, where a speed can peak between two policy steps. The range margin is the "
    "closest the joint came to an end of its range, as a fraction of the range (0: at the end; — for a joint "
    f"without a range); at the range end: the share of steps within {AT_LIMIT:.0%} of the range of an end. "
    "The stop torque is the torque the joint's stop exerts (MuJoCo's joint-limit force, its mean over "
    "each step's substeps) as a fraction of τ_max(d), RMS over the steps; on the stop: the share of steps at "
    f"which it is at least {STOP_LOAD:.0%} of τ_max(d): the stop, not the drive, carries part of the load."
)
_COLUMNS = (  # JointDemand field, table header, format
    ("peak_torque", "peak τ", "{:.2f}"),
    ("rms_torque", "RMS τ", "{:.2f}"),
    ("at_torque_limit", "at τ limit", "{:.0%}"),
    ("peak_speed", "peak q̇", "{:.2f}"),
    ("at_speed_limit", "at q̇ limit", "{:.0%}"),
    ("range_margin", "range margin", "{:.2f}"),
    ("at_range_end", "at range end", "{:.0%}"),
    ("rms_stop_torque", "RMS stop τ", "{:.2f}"),
    ("on_stop", "on the stop", "{:.0%}"),
)


@dataclass(frozen=True)
class JointDemand:
    """Per joint, [J] each, joints in design-space order; fractions of the design's own limits."""

    peak_torque: np.ndarray  # max |tau| / tau_max
    rms_torque: np.ndarray  # sqrt(mean((tau / tau_max)^2))
    at_torque_limit: np.ndarray  # share of steps with |tau| >= (1 - AT_LIMIT) tau_max
    peak_speed: np.ndarray  # max |qd| / qd_max over the physics substeps
    at_speed_limit: np.ndarray  # share of steps with |qd| >= (1 - AT_LIMIT) qd_max
    # The closest q came to an end of its range, as a fraction of the range (0: at the end, 0.5: never
    # left its middle); NaN for a joint without a range. At the end: within AT_LIMIT of the range of one.
    range_margin: np.ndarray
    at_range_end: np.ndarray  # share of steps with q within AT_LIMIT of the range of an end
    # The stop's torque as a fraction of tau_max: RMS, and the share of steps at which it is at least
    # STOP_LOAD; NaN for a joint without a range (no stop).
    rms_stop_torque: np.ndarray
    on_stop: np.ndarray


def joint_demand(record: DemandRecord) -> JointDemand:
    """The table's figures over every valid step of every episode of the record."""
    valid = record.valid[..., None]
    steps = record.valid.sum()
    torque = np.abs(record.torque) / record.tau_max
    speed = np.abs(record.qd) / record.qd_max
    substep_speed = _substep_peak_speed(record)
    stop = np.abs(record.stop_torque) / record.tau_max

    def peak(x: np.ndarray) -> np.ndarray:
        return np.where(valid, x, 0.0).max(axis=(0, 1))

    def mean(x: np.ndarray) -> np.ndarray:
        return np.where(valid, x, 0.0).sum(axis=(0, 1)) / steps

    low, high = record.q_range[:, 0], record.q_range[:, 1]
    limited = np.isfinite(low) & np.isfinite(high)
    width = np.where(limited, high - low, 1.0)
    # The distance to the nearer end as a fraction of the range; 1 for an unlimited joint (no end).
    margin = np.where(limited, np.minimum(record.q - low, high - record.q) / width, 1.0)
    return JointDemand(
        peak_torque=peak(torque),
        rms_torque=np.sqrt(mean(torque**2)),
        at_torque_limit=mean(torque >= 1 - AT_LIMIT),
        peak_speed=peak(substep_speed),
        at_speed_limit=mean(speed >= 1 - AT_LIMIT),
        range_margin=np.where(limited, np.where(valid, margin, np.inf).min(axis=(0, 1)), np.nan),
        at_range_end=mean(margin <= AT_LIMIT),
        rms_stop_torque=np.where(limited, np.sqrt(mean(stop**2)), np.nan),
        on_stop=np.where(limited, mean(stop >= STOP_LOAD), np.nan),
    )


def _substep_peak_speed(record: DemandRecord) -> np.ndarray:
    """[T, E, J] each policy step's largest |q̇| / q̇_max(d) over its physics substeps."""
    return np.abs(record.qd_substeps).max(axis=2) / record.qd_max


def demand_table(records: list[DemandRecord]) -> str:
    """Markdown: one row per joint, each figure for every design side by side."""
    space = records[0].space
    demands = [joint_demand(r) for r in records]
    header = ["joint", "group"] + [f"{title} ({r.label})" for _, title, _ in _COLUMNS for r in records]
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for j, joint in enumerate(space.joints):
        cells = [joint, _group_name(space, space.joint_group[j])]
        cells += [_cell(fmt, getattr(d, field)[j]) for field, _, fmt in _COLUMNS for d in demands]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _cell(fmt: str, value: float) -> str:
    return "—" if np.isnan(value) else fmt.format(value)  # a joint without a range has no margin


def peak_speed_table(records: dict[str, DemandRecord]) -> str:
    """Markdown: one row per labelled record (a seed's best policy on its best design); per driving group,
    the peak |q̇| / q̇_max(d) of its joints over the physics substeps, the share of its joints' policy steps
    above q̇_max(d), and how many of those the drive brakes (delivered torque against the motion: the load
    back-drives it, which a motor drive allows; one driving the joint past its no-load speed would be
    motoring). Last, whether every group's peak is within SPEED_BOUND."""
    space = next(iter(records.values())).space
    groups = _driving_groups(space)
    header = ["run", *(f"{_group_name(space, g)}: peak q̇; above q̇_max (braking)" for g, _ in groups)]
    header.append(f"every peak ≤ {SPEED_BOUND}")
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for label, record in records.items():
        speed = np.abs(record.qd) / record.qd_max
        valid = np.broadcast_to(record.valid[..., None], speed.shape)
        above = valid & (speed > 1.0)
        braking = above & (record.output_torque * record.qd < 0)
        substep_speed = _substep_peak_speed(record)
        cells, within = [], True
        for _, joints in groups:
            peak = float(substep_speed[..., joints][valid[..., joints]].max())
            count = int(above[..., joints].sum())
            share = count / valid[..., joints].sum()
            brakes = f"{braking[..., joints].sum() / count:.0%}" if count else "–"
            cells.append(f"{peak:.2f}; {share:.1%} ({brakes})")
            within &= peak <= SPEED_BOUND
        lines.append("| " + " | ".join([label, *cells, "yes" if within else "**no**"]) + " |")
    return "\n".join(lines)


def write_table_csv(records: list[DemandRecord], path: Path) -> Path:
    """The table in long form, one row per design and joint, with the design's factor and limits."""
    fields = [field for field, _, _ in _COLUMNS]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["design", "group", "joint", "factor", "tau_max", "qd_max", *fields])
    for record in records:
        space, demand = record.space, joint_demand(record)
        for j, joint in enumerate(space.joints):
            g = space.joint_group[j]
            figures = [f"{getattr(demand, field)[j]:.6g}" for field in fields]
            writer.writerow(
                [
                    record.label,
                    _group_name(space, g),
                    joint,
                    f"{record.design[g] if g >= 0 else 1.0:.6g}",
                    f"{record.tau_max[j]:.6g}",
                    f"{record.qd_max[j]:.6g}",
                    *figures,
                ]
            )
    atomic_write_text(path, out.getvalue())
    return path


def torque_speed_figure(records: list[DemandRecord], path: Path, title: str) -> Path:
    """One row per design group, one column per design; axes shared along a row."""
    space = records[0].space
    groups = _driving_groups(space)
    rows, cols = len(groups), len(records)
    fig = Figure(figsize=(4.6 * cols + 0.6, 3.6 * rows + 0.8), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False, sharex="row", sharey="row")
    for row, (g, joints) in enumerate(groups):
        for c, record in enumerate(records):
            ax = axes[row, c]
            speed = record.qd / record.qd_original
            torque = record.output_torque / record.tau_original
            for k, j in enumerate(joints):
                ax.scatter(
                    speed[..., j][record.valid],
                    torque[..., j][record.valid],
                    s=5,
                    alpha=0.4,
                    color=f"C{k % 10}",
                    label=space.joints[j],
                    zorder=3,  # over the envelope: points on a limit are the point of the figure
                )
            _envelope(ax, record, joints)
            ax.axhline(0.0, color="0.7", linewidth=0.8)
            ax.axvline(0.0, color="0.7", linewidth=0.8)
            factor = f"d = {record.design[g]:.2f}" if g >= 0 else "no factor"
            ax.set_title(f"{_group_name(space, g)}: {record.label} design ({factor})")
            ax.set_xlabel("joint speed q̇ / q̇_max at d = 1")
            ax.grid(alpha=0.3)
            if c == 0:
                delivered = "delivered " if space.physical_actuators else ""
                ax.set_ylabel(f"{delivered}torque τ / τ_max at d = 1")
                ax.legend(fontsize=7, markerscale=2, loc="upper right")
    fig.suptitle(title)
    atomic_save_figure(fig, path, dpi=110)
    return path


def _envelope(ax: Axes, record: DemandRecord, joints: np.ndarray) -> None:
    """The design's limits in units of the original's: drawn once per distinct envelope of the joints."""
    box_t = record.tau_max[joints] / record.tau_original[joints]
    box_s = record.qd_max[joints] / record.qd_original[joints]
    slope = record.back_emf[joints] * record.qd_original[joints] / record.tau_original[joints]
    first = True
    for t, s, b in np.unique(np.round(np.stack([box_t, box_s, slope], axis=1), 9), axis=0):
        ax.plot(
            [-s, s, s, -s, -s],
            [-t, -t, t, t, -t],
            color="black",
            linestyle="--",
            linewidth=1.2,
            label="±τ_max(d), ±q̇_max(d)" if first else None,
        )
        if b > 0:
            # Motoring meets zero torque at the no-load speed; braking gets the back-EMF on top of tau_max.
            x = np.array([-s, s])
            ax.plot(
                x, t - b * x, color="tab:red", linewidth=1.4, label="torque–speed line" if first else None
            )
            ax.plot(x, -t - b * x, color="tab:red", linewidth=1.4)
        first = False


def timeline_figure(records: list[DemandRecord], path: Path, title: str, episode: int = 0) -> Path:
    """Episode `episode` of each design over time: when each group's torque and speed limits bind.

    Each group's line is its most loaded joint at that step; a third row shows the task's contact forces.
    """
    space = records[0].space
    contacts = bool(records[0].contact_names)
    rows, cols = (3 if contacts else 2), len(records)
    fig = Figure(figsize=(5.2 * cols + 0.6, 2.9 * rows + 0.8), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False, sharex=True, sharey="row")
    for c, record in enumerate(records):
        valid = record.valid[:, episode]
        time = (np.arange(len(valid)) + 1) * record.dt
        for row, (values, limit, name) in enumerate(
            (
                (record.torque, record.tau_max, "|τ| / τ_max(d)"),
                (record.qd, record.qd_max, "|q̇| / q̇_max(d)"),
            )
        ):
            ax = axes[row, c]
            fraction = np.abs(values[:, episode]) / limit
            for k, (g, joints) in enumerate(_driving_groups(space)):
                worst = fraction[:, joints].max(axis=1)
                ax.plot(time, np.where(valid, worst, np.nan), color=f"C{k % 10}", label=_group_name(space, g))
            ax.axhline(1.0, color="black", linestyle="--", linewidth=1.0, label="limit")
            ax.set_ylabel(f"{name}, most loaded joint")
            ax.grid(alpha=0.3)
        axes[0, c].set_title(f"{record.label} design ({_factors(record)})", fontsize=10)
        if contacts:
            _contact_panel(axes[2, c], record, episode, time, valid, legend=c == 0)
        axes[-1, c].set_xlabel("time in the episode (s)")
    for row in (0, 1):
        # From zero, with room over the limit: a drive held at its limit must not fill the whole panel.
        axes[row, 0].set_ylim(0.0, max(1.1, axes[row, 0].get_ylim()[1]))
    axes[0, 0].legend(fontsize=8, loc="lower right")
    fig.suptitle(title)
    atomic_save_figure(fig, path, dpi=110)
    return path


def _contact_panel(
    ax: Axes, record: DemandRecord, episode: int, time: np.ndarray, valid: np.ndarray, legend: bool
) -> None:
    for k, name in enumerate(record.contact_names):
        force = record.contact_force[:, episode, k]
        ax.plot(time, np.where(valid, force, np.nan), color=f"C{k % 10}", label=name)
    ax.set_ylabel("contact force norm (N)")
    ax.grid(alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    if record.body_bar_load is not None:
        # Robot weights, not newtons: its own axis, so that it reads against the task's threshold.
        load_ax = ax.twinx()
        load = np.where(valid, record.body_bar_load[:, episode], np.nan)
        (line,) = load_ax.plot(time, load, color="black", linestyle=":", label="bar load on the body")
        load_ax.set_ylabel("bar load on non-hand parts (robot weights)")
        handles, labels = [*handles, line], [*labels, line.get_label()]
    if legend:
        ax.legend(handles, labels, fontsize=8, loc="upper right")


def _driving_groups(space: DesignSpace) -> list[tuple[int, np.ndarray]]:
    """(column, joint indices) of each group that drives joints, in joint order; column -1: fixed joints.

    Groups whose law edits the model (a body's size or mass) drive no joint and have no actuator demand.
    """
    columns = dict.fromkeys(space.joint_group.tolist())  # first appearance order
    return [(g, np.flatnonzero(space.joint_group == g)) for g in columns]


def _group_name(space: DesignSpace, column: int) -> str:
    # Fixed joints are driven but scaled by no group: they keep their default limits.
    return space.names[column] if column >= 0 else "fixed"


def _factors(record: DemandRecord) -> str:
    return ", ".join(f"{k}={v:.2f}" for k, v in record.space.as_dict(record.design).items())


@dataclass(frozen=True)
class DemandFiles:
    records: list[DemandRecord]
    designs: str  # "the original design and the best design"
    episodes: str  # how many episodes of what length
    table: str  # markdown (also in the .md file)
    csv: Path
    markdown: Path
    torque_speed: Path
    timeline: Path


def write_demand(
    run: Path, out: Path, stem: str, design: np.ndarray | None = None, seed: int | None = None
) -> DemandFiles:
    """Record RUN's best policy on the original and the best design (or `design`) and write, in `out`,
    <stem>_torque_speed.png, <stem>_timeline.png, and the table as <stem>.csv and <stem>.md."""
    records = record_demand(run, design, seed)
    out.mkdir(parents=True, exist_ok=True)
    steps, count = records[0].valid.shape
    designs = " and ".join(f"the {r.label} design" for r in records)
    episodes = (
        f"{count} deterministic episodes of {steps * records[0].dt:.2f} s each, from the same start states"
    )
    what = f"{run}'s best policy on {designs}"
    table = demand_table(records)
    markdown = out / f"{stem}.md"
    atomic_write_text(markdown, f"Actuator demand of {what}; {episodes}.\n\n{table}\n\n{DEFINITION}\n")
    return DemandFiles(
        records=records,
        designs=designs,
        episodes=episodes,
        table=table,
        csv=write_table_csv(records, out / f"{stem}.csv"),
        markdown=markdown,
        torque_speed=torque_speed_figure(
            records, out / f"{stem}_torque_speed.png", f"Torque–speed points of each joint: {what}"
        ),
        timeline=timeline_figure(records, out / f"{stem}_timeline.png", f"Limits over episode 1: {what}"),
    )
