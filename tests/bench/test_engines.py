"""``cpgwalk bench engines`` and what it stands on: ``Simulation.replay`` (bit-identical to a ``step`` loop),
both engines standing on m g, the touchdown counter, and the command at a tiny size (not timing-asserted); the
MuJoCo model itself is tested in ``tests/mujoco/test_model.py``."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

import cpgwalk
from cpgwalk.bench.engines import outcome, same_robot
from cpgwalk.cli import main

#: Why a MuJoCo test may skip: MuJoCo is the optional `bench` extra, which `scripts/test.sh` (the README's test
#: command, and CI) installs; a plain `pip install .[dev]` lacks it.
MUJOCO_MISSING = 'MuJoCo is the optional extra `pip install ".[bench]"` (scripts/test.sh installs it)'


@pytest.fixture(scope="module")
def targets() -> np.ndarray:
    """The first 1.2 s of the `walk` episode's servo targets (standing, then the ramp)."""
    r = cpgwalk.walk(cpgwalk.WalkParams.preset("walk"), seed=0, steps=2, max_time=1.2)
    return np.ascontiguousarray(r.joint_targets)


def test_replay_is_a_step_loop(targets: np.ndarray) -> None:
    out = cpgwalk.Simulation().replay(targets)
    assert out.end_reason == "completed" and out.message == ""
    sim = cpgwalk.Simulation()
    obs = [sim.step(q) for q in targets]
    n = len(targets)
    assert out.time.shape == (n,) and out.sole_forces.shape == (n, 2, 4)
    assert out.torso_pose.shape == (n, 7) and out.joint_angles.shape == (n, 12)
    assert np.array_equal(out.time, [o.time for o in obs])
    assert np.array_equal(out.sole_forces, np.stack([o.sole_forces for o in obs]))
    assert np.array_equal(out.torso_pose, np.stack([o.torso_pose for o in obs]))
    assert np.array_equal(out.joint_angles, np.stack([o.joint_angles for o in obs]))
    # It continues from where the simulation is, like step.
    more = sim.replay(targets[:3])
    assert more.time[0] == pytest.approx(obs[-1].time + sim.control_period)


def test_replay_reproduces_the_closed_loop_episode(targets: np.ndarray) -> None:
    p = cpgwalk.WalkParams.preset("walk")
    r = cpgwalk.walk(p, seed=0, steps=2, max_time=1.2)
    out = cpgwalk.Simulation(stand_height=p.zc_m).replay(r.joint_targets)  # an episode stands at its Zc
    assert np.array_equal(out.torso_pose, r.torso_pose)
    assert np.array_equal(out.sole_forces, r.sole_forces)


def test_replay_refuses_bad_targets() -> None:
    sim = cpgwalk.Simulation()
    q = sim.stand_posture()
    for bad in (q, np.zeros((3, 11)), np.zeros((2, 12, 1))):
        with pytest.raises(cpgwalk.InvalidParameterError, match=r"joint_targets.*\(n, 12\)"):
            sim.replay(bad)
    rows = np.tile(q, (5, 1))
    rows[3, 7] = np.nan
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"joint_targets.*row 3.*\[3, 7\]"):
        sim.replay(rows)
    rows[3, 7] = np.inf
    with pytest.raises(cpgwalk.InvalidParameterError, match="row 3"):
        sim.replay(rows)
    assert sim.time == 0.0  # nothing was simulated
    empty = sim.replay(np.zeros((0, 12)))
    assert empty.time.shape == (0,) and empty.sole_forces.shape == (0, 2, 4)


def test_outcome_uses_cpgwalk_rules() -> None:
    w = cpgwalk.Simulation().total_mass * 9.81  # the judge's unit: the model's m g
    t = np.arange(1, 101) * 0.008
    f = np.full((100, 2, 4), w / 8)  # both feet carry half the weight
    f[10:20, 0] = 0.0  # left foot unloaded 80 ms, then loaded: one step
    f[40:45, 1] = 0.0  # right foot unloaded 40 ms < 50 ms: no step
    f[60:70, 1] = 0.2 * w / 4  # 0.2 m g: between off and on, never unloaded: no step
    o = outcome(t, f, np.tile([0.1, 0, 0.3, 0, 0, 0, 1.0], (100, 1)), [0, 0, 0.3, 0, 0, 0, 1])
    assert o["steps"] == 1 and o["distance_x"] == pytest.approx(0.1) and not o["fell"]
    assert o["fall_time"] is None and o["max_tilt"] == 0.0
    tilted = np.tile([0, 0, 0.3, np.sin(0.45), 0, 0, np.cos(0.45)], (100, 1))  # 0.9 rad about x
    o = outcome(t, f, tilted, [0, 0, 0.3, 0, 0, 0, 1])
    assert o["fell"] and o["fall_time"] == t[0] and o["max_tilt"] == pytest.approx(0.9)
    low = np.tile([0, 0, 0.17, 0, 0, 0, 1.0], (100, 1))  # below 0.6 of the start height
    low[:30, 2] = 0.3
    o = outcome(t, f, low, [0, 0, 0.3, 0, 0, 0, 1])
    assert o["fell"] and o["fall_time"] == t[30] and o["steps"] == 1


def test_missing_mujoco_says_how_to_install(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco -> ImportError
    assert main(["bench", "engines", "--ticks", "5", "--repeats", "1"]) == 2
    assert 'pip install "cpgwalk[bench]"' in capsys.readouterr().err


def test_standing_sole_sum_is_body_weight_in_both_engines() -> None:
    pytest.importorskip("mujoco", reason=MUJOCO_MISSING)
    c = same_robot(None, stand_time=1.0)
    assert c["ok"], c
    for e in ("cpgwalk", "mujoco"):
        assert abs(c["sole_sum_rel_error"][e]) < 0.005
    assert c["sensor_max_abs_diff"] < 1.0  # N, per sensor, at about 4.7 N each
    assert abs(c["unsensed_mujoco"]) < 1e-9  # only the sensors touch the ground


def test_cli_bench_engines_tiny(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("mujoco", reason=MUJOCO_MISSING)
    argv = ["bench", "engines", "--dt", "0.004", "--repeats", "1", "--ticks", "40", "--stand-time", "0.5"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "SAME ROBOT" in out and "cpgwalk/MuJoCo" in out and "load average" in out
    assert main([*argv, "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    (r,) = res["results"]
    assert r["dt"] == 0.004 and r["substeps"] == 2
    assert r["ratio_cpgwalk_over_mujoco"]["median"] > 0
    assert r["mujoco"]["force_pass_matches_timed_pass"] and r["cpgwalk"]["repeats_identical"]
    assert res["trajectory"]["ticks"] == 40 and res["trajectory"]["replay_reproduces_closed_loop"]


def test_cli_bench_engines_physics_profile(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("mujoco", reason=MUJOCO_MISSING)
    profiles = cpgwalk.PHYSICS_PROFILES
    argv = ["bench", "engines", "--physics", "fast", "--ticks", "10", "--repeats", "1", "--stand-time", "0.5", "--json"]
    assert main(argv) == 0
    (r,) = json.loads(capsys.readouterr().out)["results"]
    assert r["label"] == "physics fast" and r["options"]["physics"] == "fast"
    assert r["dt"] == pytest.approx(profiles["fast"]["dt"])  # MuJoCo runs at the profile's dt
