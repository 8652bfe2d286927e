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
