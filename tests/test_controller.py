"""The reusable Controller: the same closed loop as cpgwalk's episode, driven from outside."""

from __future__ import annotations

import numpy as np
import pytest

import cpgwalk

ROW_FIELDS = ("joint_targets", "joint_angles", "sole_forces", "torso_pose", "oscillator", "commanded")


def drive(params: cpgwalk.WalkParams, seed: int, ticks: int, **sim_options: float) -> dict[str, np.ndarray]:
    """The episode's loop written in Python: Simulation + Controller, one control period per step."""
    sim = cpgwalk.Simulation(stand_height=params.zc_m, **sim_options)
    sim.reset(seed)
    ctl = cpgwalk.Controller(params)
    ctl.reset(seed)
    forces = sim.sole_forces()
    rows: dict[str, list[np.ndarray]] = {k: [] for k in ROW_FIELDS}
    for _ in range(ticks):
        q = ctl.step(forces, time=sim.time)
        o = sim.step(q)
        forces = o.sole_forces
        for k, v in zip(
            ROW_FIELDS, (q, o.joint_angles, o.sole_forces, o.torso_pose, ctl.outputs, ctl.command), strict=True
        ):
            rows[k].append(v)
    return {k: np.array(v) for k, v in rows.items()}


@pytest.mark.parametrize(("preset", "seed"), [("walk", 3), ("sec3.1", 1), ("sec3.2", 2)])
def test_driving_a_simulation_reproduces_walk_bit_for_bit(preset: str, seed: int) -> None:
    params = cpgwalk.WalkParams.preset(preset)
    r = cpgwalk.walk(params, seed=seed, max_time=3.0, steps=1000, record_links=False, sensor_noise=0.3)
    rows = drive(params, seed, r.n_ticks, sensor_noise=0.3)
    for k in ROW_FIELDS:
        np.testing.assert_array_equal(rows[k], getattr(r, k), err_msg=k)


def test_state_is_readable_and_reset_restarts_the_same_episode() -> None:
    ctl = cpgwalk.Controller("walk", init_perturbation=0.05)
    assert ctl.command is None and ctl.feed is None and ctl.targets is None
    stand = ctl.stand_targets()
    ctl.reset(7)
    u0 = ctl.u.copy()
    forces = np.full((2, 4), ctl.weight / 8)
    first = ctl.step(forces)
    # Standing phase: the network does not run and the targets are the standing posture.
    np.testing.assert_array_equal(first, stand)
    np.testing.assert_array_equal(ctl.u, u0)
    np.testing.assert_array_equal(ctl.feed, np.zeros(6))
    for _ in range(200):
        ctl.step(forces)
    assert ctl.time == pytest.approx(201 * 0.008)
    assert not np.array_equal(ctl.u, u0)
    # Equal loads on all sensors give zero feed (eqs. 9-14 compare loads).
    np.testing.assert_allclose(ctl.feed, 0.0, atol=1e-12)
    after = ctl.u.copy()
    ctl.reset(7)
    np.testing.assert_array_equal(ctl.u, u0)
    for _ in range(201):
        ctl.step(forces)
    np.testing.assert_array_equal(ctl.u, after)
    ctl.reset(8)
    assert not np.array_equal(ctl.u, u0)


def test_uneven_loads_feed_the_network() -> None:
    ctl = cpgwalk.Controller("walk")
    left_heavy = np.array([[10.0, 10.0, 10.0, 10.0], [0.0, 0.0, 0.0, 0.0]])
    for _ in range(200):
        ctl.step(left_heavy)
    assert np.abs(ctl.feed).max() > 0.01


def test_set_params_keeps_the_state_and_changes_the_gait() -> None:
    ctl = cpgwalk.Controller("walk")
    forces = np.full((2, 4), ctl.weight / 8)
    for _ in range(300):
        ctl.step(forces)
    u = ctl.u.copy()
    ctl.set_params(cpgwalk.WalkParams.preset("walk").replace(a_tau=2.0, ax=2.0))
    np.testing.assert_array_equal(ctl.u, u)
    assert ctl.params.a_tau == 2.0
    ctl.step(forces)
    assert np.abs(ctl.command[:2]).max() <= 0.02 + 1e-12  # AX 2 cm bounds PLX, PRX


def test_bad_input_raises_named_errors() -> None:
    ctl = cpgwalk.Controller()
    with pytest.raises(ValueError, match="sole_forces"):
        ctl.step(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="sole_forces"):
        ctl.step(np.full((2, 4), np.nan))
    with pytest.raises(ValueError, match="time"):
        ctl.step(np.zeros((2, 4)), time=1.0)
    with pytest.raises(ValueError, match="control_period"):
        cpgwalk.Controller(control_period=0.0)
    with pytest.raises(ValueError, match="stand_time"):
        cpgwalk.Controller(stand_time=-1.0)
    with pytest.raises(ValueError, match="params"):
        cpgwalk.Controller("no-such-preset")
    with pytest.raises(TypeError, match="params"):
        cpgwalk.Controller(3)
    with pytest.raises(ValueError, match="a_tau"):
        ctl.set_params(cpgwalk.WalkParams.preset("walk").replace(a_tau=200.0))


def test_the_gyro_balance_moves_the_balance_joints_by_op3s_law_against_the_rotation() -> None:
    plain = cpgwalk.Controller("walk")
    balanced = cpgwalk.Controller("walk", gyro_balance=2.0)
    forces = np.full((2, 4), 4.7)
    gyro = np.array([0.3, -0.2, 0.5])  # roll, pitch, yaw rates, rad/s (torso frame)
    q0 = plain.step(forces)
    q1 = balanced.step(forces, gyro=gyro)
    names = cpgwalk.Model().joint_names
    # 0.05 x gain x rate about the joint's axis (all the built-in model's axes are +x or +y), both legs
    want = {"hip_roll": 0.35 * 0.3, "knee": 0.3 * -0.2, "ankle_pitch": 0.9 * -0.2, "ankle_roll": 0.7 * 0.3}
    for k, name in enumerate(names):
        kind = name[2:]
        assert q1[k] - q0[k] == pytest.approx(2.0 * 0.05 * want.get(kind, 0.0), abs=1e-12), name
    # without a rate, or with the balance off, the paper's controller
    assert np.array_equal(cpgwalk.Controller("walk", gyro_balance=2.0).step(forces), q0)
    assert np.array_equal(cpgwalk.Controller("walk").step(forces, gyro=gyro), q0)
    with pytest.raises(cpgwalk.InvalidParameterError, match="gyro_balance"):
        cpgwalk.Controller("walk", gyro_balance=-1.0)
    with pytest.raises(cpgwalk.InvalidParameterError, match="gyro"):
        balanced.step(forces, gyro=[0.0, float("nan"), 0.0])


def test_the_gyro_balance_damps_the_torsos_roll_under_pushes() -> None:
    # walk, one 1 N s push per episode at 3-6 s: OP3's gains cut the roll rate's RMS after the ramp (measured
    # 0.23 against 0.16 rad/s over seeds 1000-1005) and it falls less.
    pushed = {**cpgwalk.PERTURBATIONS["trials"], "push_count": 1, "push_impulse": 1.0, "push_window": (3.0, 6.0)}
    rms = {}
    for scale in (0.0, 1.0):
        seeds = range(1000, 1004)
        runs = [cpgwalk.walk("walk", seed=s, steps=1000, max_time=8.0, gyro_balance=scale, **pushed) for s in seeds]
        rms[scale] = np.mean([np.sqrt(np.mean(r.imu_gyro[r.time > 1.5, 0] ** 2)) for r in runs])
    assert rms[1.0] < 0.85 * rms[0.0], rms
