"""Physics profiles and early ends from Python: the profiles' settings, that ``accurate`` is the default, that
``fast`` still stands and walks, and that an early-ended episode scores as the full episode it stands for."""

from __future__ import annotations

import numpy as np
import pytest

import cpgwalk
from cpgwalk import PHYSICS_PROFILES, Simulation, walk, walking_objective


def test_the_profiles_and_their_settings() -> None:
    assert set(PHYSICS_PROFILES) == {"reference", "accurate", "fast"}
    assert PHYSICS_PROFILES["reference"]["dt"] == 0.0005 and PHYSICS_PROFILES["reference"]["solver_iterations"] == 4
    assert PHYSICS_PROFILES["accurate"] == {
        "dt": 0.001,
        "solver_iterations": 1,
        "stabilization_iterations": 1,
        "servo_solver": "motor",
        "collisions": "all",
    }
    fast = PHYSICS_PROFILES["fast"]
    assert fast["servo_solver"] == "implicit" and fast["collisions"] == "feet" and fast["dt"] > 0.001
    assert Simulation(physics="fast").dt == fast["dt"]
    assert Simulation(physics="fast", dt=0.004).dt == 0.004  # an explicit dt overrides the profile's
    assert Simulation().dt == 0.001


def test_an_unknown_profile_is_refused_by_name() -> None:
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"`physics`.*quick"):
        Simulation(physics="quick")
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"`physics`.*quick"):
        walk("walk", steps=1, physics="quick")


def test_accurate_is_the_default_bit_for_bit() -> None:
    a = walk("walk", steps=3, max_time=3.0, record_links=False)
    b = walk("walk", steps=3, max_time=3.0, record_links=False, physics="accurate")
    assert a.metrics == b.metrics
    assert np.array_equal(a.joint_angles, b.joint_angles)


@pytest.mark.parametrize("physics", ["accurate", "fast"])
def test_standing_sole_forces_sum_to_m_g(physics: str) -> None:
    sim = Simulation(physics=physics)
    q = sim.stand_posture()
    mg = sim.total_mass * 9.81
    sums = []
    while sim.time < 2.0 - 1e-9:
        sums.append(sim.step(q).sole_forces.sum())
    assert np.max(np.abs(np.array(sums[-100:]) - mg)) < 1e-3 * mg


def test_the_fast_profile_walks_the_walk_gait() -> None:
    r = walk("walk", physics="fast", record_links=False)
    assert r.end_reason == "steps" and r.metrics["steps"] == 15
    assert r.metrics["mean_speed"] > 0.05
    # Its servo torque limit never binds on this gait, so the implicit servos are the servo model exactly.
    assert r.metrics["torque_limited_steps"] == 0


def test_a_gait_that_never_steps_stalls_and_scores_as_its_full_episode() -> None:
    # sec3.4 marks no step on this model (README): with early ends it stops 3 s after the ramp.
    early = walk("sec3.4", early_stop=True, record_links=False)
    assert early.end_reason == "stalled" and early.metrics["steps"] == 0
    assert early.metrics["duration"] == pytest.approx(0.5 + 1.0 + 3.0, abs=0.01)
    full = walk("sec3.4", record_links=False)
    assert full.end_reason == "time_limit" and full.metrics["duration"] == pytest.approx(20.0)
    # The fitness projects the stalled episode to its time limit: within 2 % of the full episode's.
    kw = {"params": "sec3.4", "names": ["ax"], "bounds": {"ax": (1.0, 3.0)}, "physics": "accurate"}
    x = np.array([[1.0], [2.0], [3.0]])
    f_early = walking_objective(x, early_stop=True, **kw)
    f_full = walking_objective(x, early_stop=False, **kw)
    np.testing.assert_allclose(f_early, f_full, rtol=0.02)


def test_a_robot_tipping_over_ends_as_falling_with_the_steps_of_its_fall() -> None:
    push = ((3.0, 0.1, (0.0, 60.0, 0.0)),)
    early = walk("walk", early_stop=True, pushes=push, record_links=False)
    full = walk("walk", pushes=push, record_links=False)
    assert (early.end_reason, full.end_reason) == ("falling", "fall")
    assert early.metrics["steps"] == full.metrics["steps"]
    assert early.metrics["duration"] <= full.metrics["duration"]


def test_early_stop_thresholds_are_checked() -> None:
    with pytest.raises(cpgwalk.InvalidParameterError, match="no_step_time"):
        walk("walk", steps=1, early_stop=True, no_step_time=0.0)
    with pytest.raises(cpgwalk.InvalidParameterError, match="falling_tilt"):
        walk("walk", steps=1, early_stop=True, falling_tilt=1.0)  # not below fall_tilt (0.8 rad)


def test_episode_options_carry_the_profile_and_early_ends() -> None:
    o = cpgwalk.EpisodeOptions(physics="fast", early_stop=True, no_step_time=2.0)
    assert o.to_dict()["physics"] == "fast" and o.to_dict()["early_stop"] is True
    r = walk("sec3.4", options=o, record_links=False)
    assert r.end_reason == "stalled" and r.metrics["duration"] == pytest.approx(3.5, abs=0.01)


def test_a_softer_ground_contact_lets_the_standing_robot_sink_deeper_on_the_same_load() -> None:
    heights, loads = [], []
    for hz in (5.0, 10.0, 60.0):
        sim = Simulation(contact_frequency=hz)
        q = sim.stand_posture()
        for _ in range(1000):
            state = sim.step(q)
        heights.append(state.torso_pose[2])
        loads.append(state.sole_forces.sum())
    assert heights[0] < heights[1] < heights[2]
    assert heights[2] - heights[0] > 0.002  # 5 Hz against rapier's 60 Hz: millimetres deeper
    np.testing.assert_allclose(loads, cpgwalk.Model().total_mass * 9.81, rtol=1e-4)  # m g whatever the softness
    # rapier's default is the default: the same rollout bit for bit
    assert (
        walk("walk", seed=1, max_time=2.0, contact_frequency=60.0).metrics == walk("walk", seed=1, max_time=2.0).metrics
    )


def test_the_contact_frequency_is_checked() -> None:
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"contact_frequency.*1.*must be in \[5, 500\] Hz"):
        walk("walk", max_time=0.1, contact_frequency=1.0)
