"""Model laws on MuJoCo Warp (Warp's CPU device, and CUDA where there is a GPU): link length, mass and
stiffness, several designs in one WarpSim against C MuJoCo's BatchedSim, checked by motion.

A pendulum (a 1 kg, 0.5 m rod with a 2 kg bob) hangs from a pivot 0.7 m above a floor; a turntable turns
about a vertical hinge on a spring. Each design runs in its own world, all worlds of one WarpSim: every
trajectory must be C MuJoCo's within float32 precision, and each design must move as its physics says (its
small-oscillation half period in closed form; the stretched arm, too long to pass over the floor, landing
on it).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import torch
from stock_robots import PENDULUM_MAP, SPRING

pytest.importorskip("warp")
pytest.importorskip("mujoco_warp")

import warp as wp

from eacorl.config.schema import ConfigError
from eacorl.design.design_map import load_design_map
from eacorl.envs import warp_sim
from eacorl.envs.batched_sim import BatchedSim
from eacorl.envs.robot import Robot
from eacorl.envs.task import ContactSensor
from eacorl.envs.warp_sim import WarpSim

ROD_M, ROD_L, ROD_R2 = 1.0, 0.5, 4e-4  # kg, m, radius² (m²)
ROD_I, ROD_AXIAL_I = ROD_M * (ROD_R2 / 4 + ROD_L**2 / 12), ROD_M * ROD_R2 / 2  # about its centre
BOB_M, BOB_R, BOB_I = 2.0, 0.05, 1e-4
PIVOT = 0.7  # m above the floor: an arm stretched past (PIVOT - BOB_R) / ROD_L = 1.3 cannot pass under it
TURN_I, TURN_K = 0.001 + 0.5 * 0.2**2, 2.0  # about the vertical hinge; the model's own spring
G = 9.81
SWING_XML = f"""
<mujoco model="swing">
  <option timestep="0.002" integrator="implicitfast"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="arm" pos="0 0 {PIVOT}">
      <joint name="swing" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 {-ROD_L / 2}" mass="{ROD_M}" diaginertia="{ROD_I} {ROD_I} {ROD_AXIAL_I}"/>
      <geom type="capsule" fromto="0 0 0 0 0 {-ROD_L}" size="{math.sqrt(ROD_R2)}"/>
      <body name="bob" pos="0 0 {-ROD_L}">
        <inertial pos="0 0 0" mass="{BOB_M}" diaginertia="{BOB_I} {BOB_I} {BOB_I}"/>
        <geom type="sphere" size="{BOB_R}"/>
        <site name="tip"/>
      </body>
    </body>
    <body name="turntable" pos="1 0 1">
      <joint name="turn" type="hinge" axis="0 0 1" stiffness="{TURN_K}"/>
      <inertial pos="0.2 0 0" mass="0.5" diaginertia="0.001 0.001 0.001"/>
    </body>
  </worldbody>
</mujoco>
"""
# The study of the C MuJoCo law tests on this model (the swing's PD drive negligible: it swings free).
SWING_MAP = PENDULUM_MAP.replace("model: pendulum.xml", "model: swing.xml")
DECIMATION = 5
STEPS = 150  # 1.5 s
# One world per design (drive, arm, bob, spring): the original, then each model law low and high.
DESIGNS = np.array(
    [
        [1.0, 1.0, 1.0, 1.0],
        [1.0, 0.6, 1.0, 1.0],
        [1.0, 1.5, 1.0, 1.0],  # too long to pass over the floor
        [1.0, 1.0, 0.25, 1.0],
        [1.0, 1.0, 4.0, 1.0],
        [1.0, 1.0, 1.0, 0.25],
        [1.0, 1.0, 1.0, 4.0],
    ]
)
WORLDS = {"link_length": [0, 1, 2], "mass": [0, 3, 4], "stiffness": [0, 5, 6]}
SWING_Q0 = np.where(DESIGNS[:, 1] == 1.5, 0.8, 0.05)  # the long arm released high above the floor
TURN_Q0 = 0.1
FIELDS = ("qpos", "qvel", "site_pos", "contact_force")
DEVICES = ["cpu", *(["cuda"] if wp.is_cuda_available() else [])]


def swing_half_period(s: float, d: float, q0: float) -> float:
    """The pendulum's half period with the rod stretched by s (mass s m, length s L) and the bob's mass x d,
    released from q0 (its first amplitude correction, 1 + q0^2 / 16)."""
    rod_m, rod_l = ROD_M * s, ROD_L * s
    inertia = rod_m * (ROD_R2 / 4 + rod_l**2 / 12) + rod_m * (rod_l / 2) ** 2 + d * (BOB_M * rod_l**2 + BOB_I)
    torque = G * (rod_m * rod_l / 2 + d * BOB_M * rod_l)  # per radian
    return math.pi * math.sqrt(inertia / torque) * (1 + q0**2 / 16)


def turn_half_period(d: float) -> float:
    return math.pi * math.sqrt(TURN_I / (TURN_K + SPRING * d))


def half_period(q: np.ndarray, dt: float) -> float:
    """The time between the first two zero crossings of q [T], sampled every dt (interpolated)."""
    crossings = [
        dt * (k + q[k] / (q[k] - q[k + 1])) for k in range(len(q) - 1) if (q[k] > 0) != (q[k + 1] > 0)
    ]
    assert len(crossings) >= 2, "no half period within the run"
    return crossings[1] - crossings[0]


@pytest.fixture(scope="module")
def swing_robot(tmp_path_factory: pytest.TempPathFactory) -> Robot:
    folder = tmp_path_factory.mktemp("swing")
    (folder / "swing.xml").write_text(SWING_XML)
    (folder / "swing.yaml").write_text(SWING_MAP)
    floor = ContactSensor("floor", geom1="floor")
    return Robot(load_design_map(str(folder / "swing.yaml")), sites=("tip",), contact_sensors=(floor,))


@pytest.fixture(scope="module", params=DEVICES)
def runs(request: pytest.FixtureRequest, swing_robot: Robot) -> dict:
    """Both backends stepped with the same (zero) controls from the same states: each field [2, T, N, ...]
    (C, Warp), and the two simulators."""
    n = len(DESIGNS)
    sims = (
        BatchedSim(swing_robot, n, DECIMATION, num_threads=1),
        WarpSim(swing_robot, n, DECIMATION, device=request.param),
    )
    qpos = np.stack([SWING_Q0, np.full(n, TURN_Q0)], axis=1)
    control = swing_robot.control(np.zeros((n, 1)), np.zeros((n, 1)))
    out: dict = {name: [[], []] for name in FIELDS}
    for i, sim in enumerate(sims):
        sim.set_designs(DESIGNS)
        on = {"dtype": sim.dtype, "device": sim.device}
        sim.set_state(
            torch.arange(n, device=sim.device), torch.as_tensor(qpos, **on), torch.zeros((n, 2), **on)
        )
        for _ in range(STEPS):
            sim.step(torch.as_tensor(control, **on))
            for name in FIELDS:
                out[name][i].append(getattr(sim, name).cpu().double().numpy().copy())
    return {"sims": sims, **{name: np.array(values) for name, values in out.items()}}


def _deviation(runs: dict, worlds: list[int]) -> dict[str, float]:
    return {name: float(np.abs(runs[name][0] - runs[name][1])[:, worlds].max()) for name in FIELDS}


def _assert_parity(runs: dict, worlds: list[int]) -> None:
    worst = _deviation(runs, worlds)
    assert worst["qpos"] < 1e-4 and worst["site_pos"] < 1e-4 and worst["qvel"] < 1e-3, worst
    force = np.abs(runs["contact_force"][0][:, worlds]).max()
    assert worst["contact_force"] <= 0.02 * max(force, 1.0), (worst, force)


def _half_periods(runs: dict, worlds: list[int], joint: int) -> np.ndarray:
    """[2, len(worlds)]: each world's half period in C MuJoCo and in MuJoCo Warp."""
    dt = DECIMATION * 0.002
    return np.array([[half_period(runs["qpos"][b][:, w, joint], dt) for w in worlds] for b in (0, 1)])


def test_link_length_swings_each_world_at_its_own_length_and_lands_the_long_arm(runs: dict) -> None:
    worlds = WORLDS["link_length"]
    _assert_parity(runs, worlds)
    short = worlds[:2]  # s = 1, 0.6: they pass over the floor
    periods = _half_periods(runs, short, joint=0)
    expected = [swing_half_period(DESIGNS[w, 1], 1.0, SWING_Q0[w]) for w in short]
    np.testing.assert_allclose(periods, np.tile(expected, (2, 1)), rtol=2e-4)
    assert periods[1, 1] < 0.8 * periods[1, 0]  # the short arm swings faster
    # The long arm (s = 1.5) falls from 0.8 rad onto the floor, where its bob meets it at
    # acos((PIVOT - BOB_R) / (1.5 L)) = 0.52 rad, and stays on that side; the others never touch it.
    landing = math.acos((PIVOT - BOB_R) / (1.5 * ROD_L))
    long = runs["qpos"][:, :, worlds[2], 0]
    assert long.min() > landing - 0.03 and long[:, -1].max() < landing + 0.03, (long.min(), long[:, -1])
    force = np.linalg.norm(runs["contact_force"][:, :, :, 0], axis=-1)  # [2, T, N]
    assert (force[:, :, worlds[2]].max(axis=1) > 1.0).all() and (force[:, :, short] == 0.0).all()


def test_mass_swings_each_world_at_its_own_bob(runs: dict) -> None:
    worlds = WORLDS["mass"]
    _assert_parity(runs, worlds)
    periods = _half_periods(runs, worlds, joint=0)
    expected = [swing_half_period(1.0, DESIGNS[w, 2], SWING_Q0[w]) for w in worlds]
    np.testing.assert_allclose(periods, np.tile(expected, (2, 1)), rtol=2e-4)
    assert periods[1, 1] < periods[1, 0] < periods[1, 2]  # heavier, slower: the bob sits beyond the rod


def test_stiffness_turns_each_world_at_its_own_spring(runs: dict) -> None:
    worlds = WORLDS["stiffness"]
    _assert_parity(runs, worlds)
    periods = _half_periods(runs, worlds, joint=1)
    expected = [turn_half_period(DESIGNS[w, 3]) for w in worlds]
    np.testing.assert_allclose(periods, np.tile(expected, (2, 1)), rtol=2e-4)
    assert periods[1, 2] < 0.5 * periods[1, 1]  # a stiffer spring oscillates faster


def test_the_model_law_fields_are_c_mujocos_per_world(runs: dict) -> None:
    cpu, warp = runs["sims"]
    changed = {"jnt_stiffness", "body_mass", "body_inertia", "body_subtreemass", "body_invweight0"}
    changed |= {"dof_invweight0", "actuator_acc0", "body_pos", "body_ipos", "geom_size", "geom_pos"}
    changed |= {"geom_aabb", "geom_rbound"}  # what the compiler derives from a stretched geom
    assert changed <= set(warp._batched), warp._batched
    for name in warp._batched:
        expected = np.stack([getattr(cpu.models[k], name) for k in cpu.design_index])
        got = getattr(warp._m, name).numpy().reshape(expected.shape)
        np.testing.assert_allclose(got, expected, rtol=1e-6, atol=1e-7, err_msg=name)


@pytest.mark.parametrize("sleep", [True, False])
def test_a_law_on_a_field_mujoco_warp_shares_is_refused_by_law_and_field(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, sleep: bool
) -> None:
    # Sleeping islands weigh velocities by dof_length, which a link length changes and which MuJoCo Warp
    # holds once for all worlds before 4.2 (per world from 4.2 on): taken out of the per-world fields, as
    # an older MuJoCo Warp has it, it is refused where the model sleeps, and unread (so allowed) where not.
    monkeypatch.setattr(warp_sim, "_BATCHABLE", warp_sim._BATCHABLE - {"dof_length"})
    flags = '><flag sleep="enable"/></option>' if sleep else "/>"
    (tmp_path / "swing.xml").write_text(
        SWING_XML.replace('integrator="implicitfast"/>', f'integrator="implicitfast"{flags}')
    )
    (tmp_path / "swing.yaml").write_text(SWING_MAP)
    robot = Robot(load_design_map(str(tmp_path / "swing.yaml")))
    if not sleep:
        WarpSim(robot, 2, DECIMATION, device="cpu")  # builds: without sleep nothing reads dof_length
        return
    with pytest.raises(
        ConfigError,
        match=r"^sim.backend: law 'link_length' \(group 'arm'\) changes dof_length .*sim.backend=cpu$",
    ):
        WarpSim(robot, 2, DECIMATION, device="cpu")
