"""The simulated HSR-IX through the Python API: model loading and refusal, walking episodes, determinism,
bad input, numerical failure and the control-rate Simulation."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import pickle
from pathlib import Path

import numpy as np
import pytest

import cpgwalk
from cpgwalk import (
    EpisodeOptions,
    InvalidParameterError,
    MissingFileError,
    Model,
    ModelError,
    Simulation,
    WalkParams,
)


@pytest.fixture(scope="module")
def walk_rollout() -> cpgwalk.rollout.Rollout:
    return cpgwalk.walk("walk", seed=0)


def _builtin_urdf() -> str:
    """The repository copy of the built-in model (the extension embeds the same text)."""
    return (Path(__file__).parents[1] / "assets" / "hsr9" / "hsr9.urdf").read_text()


def test_builtin_model() -> None:
    m = Model()
    assert m.source == "builtin:hsr9"
    assert m.total_mass == pytest.approx(3.85)
    assert m.joint_names[3] == "l_knee" and len(m.joint_names) == 12
    assert m.sensor_names[1] == ["r_fsr_fl", "r_fsr_fr", "r_fsr_bl", "r_fsr_br"]
    assert m.legs == pytest.approx({"hip_offset_y": 0.035, "thigh": 0.110, "shank": 0.110, "ankle_height": 0.0305})
    assert m.joint_limits.shape == (12, 2)
    assert len(m.link_names) == 16


def test_models_that_cannot_be_simulated_are_refused(tmp_path) -> None:
    text = _builtin_urdf()
    with pytest.raises(ModelError, match="l_knee"):
        Model.from_string(text.replace('joint name="l_knee"', 'joint name="knee"', 1))
    with pytest.raises(ModelError, match="r_fsr_br"):
        Model.from_string(text.replace('collision name="r_fsr_br"', 'collision name="x"', 1))
    with pytest.raises(ModelError, match=r"l_shank.*mass"):
        Model.from_string(text.replace('<mass value="0.12"/>', '<mass value="-0.12"/>', 1))
    with pytest.raises(ModelError, match="cannot read model"):
        Model.from_string("<robot name='x'><link name='a'>")
    with pytest.raises(MissingFileError):
        Model(tmp_path / "missing.urdf")
    with pytest.raises(ModelError, match="servo"):
        Model(servo='{"kp": 1}')
    assert issubclass(ModelError, ValueError)
    # A user's URDF with the same names loads from a file; its servo.json next to it is used.
    (tmp_path / "robot.urdf").write_text(text.replace('<mass value="1.8"/>', '<mass value="2.0"/>', 1))
    assert Model(tmp_path / "robot.urdf").total_mass == pytest.approx(4.05)


#: ``Model().fingerprint``: a change of the built-in URDF, its servo config or the recipe shows here.
HSR9_FINGERPRINT = "9aff50b826ef637be1177e53ba4b583089b32af8a814fa73520e761058d4b432"


def test_the_model_fingerprint_is_a_sha256_of_urdf_text_and_servo_settings(tmp_path) -> None:
    builtin = Model()
    assert builtin.fingerprint == HSR9_FINGERPRINT
    # The recipe of the docstring, computed here (Python's compact JSON is serde_json's for this text).
    servo = json.loads((Path(__file__).parents[1] / "assets" / "hsr9" / "servo.json").read_text())
    del servo["_doc"]
    canonical = json.dumps({"urdf": _builtin_urdf(), "servo": servo}, separators=(",", ":"), ensure_ascii=False)
    assert hashlib.sha256(canonical.encode()).hexdigest() == HSR9_FINGERPRINT
    # The same URDF file, from the repository (servo.json next to it) and from a copy elsewhere (built-in config).
    assert Model(Path(__file__).parents[1] / "assets" / "hsr9" / "hsr9.urdf").fingerprint == HSR9_FINGERPRINT
    (tmp_path / "copy.urdf").write_text(_builtin_urdf())
    copy = Model(tmp_path / "copy.urdf")
    assert copy.source != builtin.source and copy.fingerprint == HSR9_FINGERPRINT
    assert Model.from_string(_builtin_urdf()).fingerprint == HSR9_FINGERPRINT
    # The same servo settings written otherwise; then one servo setting changed; then the URDF changed.
    same = '{"joints": {}, "torque_model": {"type": "constant"}, "friction": 0.03, "damping": 1.084, ' + (
        '"armature": 0.045, "kd": 0, "kp": 21.1}'
    )
    assert Model(servo=same).fingerprint == HSR9_FINGERPRINT
    changed = {
        Model(servo=same.replace('"kp": 21.1', '"kp": 21.2')).fingerprint,
        Model(servo=same.replace('"joints": {}', '"joints": {"l_knee": {"kd": 0.1}}')).fingerprint,
        Model.from_string(_builtin_urdf().replace("</robot>", "<!-- edited --></robot>")).fingerprint,
    }
    assert len(changed) == 3 and HSR9_FINGERPRINT not in changed
    assert all(len(f) == 64 and set(f) <= set("0123456789abcdef") for f in changed)


def test_presets_and_parameter_checks() -> None:
    assert set(cpgwalk.sim.PRESETS) == {"walk", "sec3.1", "sec3.2", "sec3.4"}
    p = WalkParams.preset("sec3.1")
    assert (p.ax, p.az, p.a_tau, p.feedback) == (2.0, 1.0, 1.5, False)
    assert WalkParams.preset("sec3.4").a_tau == 4.0
    with pytest.raises(InvalidParameterError, match=r"sec3\.2"):
        WalkParams.preset("trot")
    with pytest.raises(InvalidParameterError, match=r"`ay` = NaN"):
        p.replace(ay=math.nan).validate()
    with pytest.raises(InvalidParameterError, match="zc"):
        p.replace(zc=-1.0)
    with pytest.raises(InvalidParameterError, match="variant"):
        p.replace(variant="w42")
    with pytest.raises(InvalidParameterError, match="ax"):
        WalkParams(math.inf, 3.0, 1.0, 20.0, 1.5, 0.0, 0.0, 0.0)  # checked when made
    assert p.validate() == p
    g = WalkParams.preset("walk").commanded_gait()
    assert 0.5 < g["period"] < 1.5


def test_walk_params_are_a_frozen_record_that_round_trips() -> None:
    p = WalkParams.preset("walk")
    assert p.zc_m == pytest.approx(p.zc / 100.0)  # Zc is in cm, zc_m in metres
    assert WalkParams.from_dict(p.to_dict()) == p and hash(WalkParams.from_dict(p.to_dict())) == hash(p)
    assert pickle.loads(pickle.dumps(p)) == p
    q = p.replace(ax=3.0)
    assert (q.ax, p.ax) == (3.0, WalkParams.preset("walk").ax)  # replace makes a new record
    with pytest.raises(AttributeError):
        p.ax = 1.0  # type: ignore[misc]
    assert not dataclasses.is_dataclass(p)


def test_rollout_metrics_are_floats_by_attribute_and_key(walk_rollout) -> None:
    m = walk_rollout.metrics
    assert list(m) == m.keys() == list(cpgwalk._core.METRIC_NAMES)
    assert set(m.keys()) >= {"steps", "T1", "distance", "T1_over_d", "mean_speed", "perr_sum", "duration"}
    for key in m:
        assert m[key] == getattr(m, key) == m.to_dict()[key] and isinstance(m[key], float), key
    assert "steps" in m and "end_reason" not in m and len(m) == len(m.to_dict())


def test_metrics_report_the_foot_clearance(walk_rollout) -> None:
    # The smallest signed distance between the feet after the standing phase, m: the walk gait keeps them
    # apart by more than the physics' 2.5 mm contact distance (crates/hsr_sim/tests/foot_clearance.rs).
    m = walk_rollout.metrics
    assert "foot_clearance_min" in cpgwalk._core.METRIC_NAMES
    assert m.foot_clearance_min == m["foot_clearance_min"] and isinstance(m.foot_clearance_min, float)
    assert m.foot_clearance_min > 0.0025
    assert pickle.loads(pickle.dumps(m)).foot_clearance_min == m.foot_clearance_min


def test_simulation_stands_at_a_height_in_metres() -> None:
    low, high = Simulation(stand_height=0.18), Simulation(stand_height=0.21)
    assert high.observe().torso_pose[2] - low.observe().torso_pose[2] == pytest.approx(0.03, abs=1e-6)
    with pytest.raises(InvalidParameterError, match="leg's reach"):
        Simulation(stand_height=19.8)  # centimetres are refused: beyond the leg's reach


def test_commanded_gait_matches_the_controllers_pattern_and_the_steps(walk_rollout) -> None:
    # Open loop (no feedback), once the ramp is over and the network has settled, the PLX the controller
    # commands has the period and peak-to-peak stride that commanded_gait measures on the network alone.
    p = WalkParams.preset("sec3.1")
    g = p.commanded_gait()
    r = cpgwalk.walk(p, max_time=8.0, options=EpisodeOptions(record_links=False))
    settled = r.time > 3.0
    t, plx = r.time[settled], r.commanded[settled, 0] - r.commanded[settled, 0].mean()
    up = np.flatnonzero((plx[:-1] < 0) & (plx[1:] >= 0))
    crossings = t[up] - plx[up] / (plx[up + 1] - plx[up]) * (t[up + 1] - t[up])
    assert len(crossings) >= 4
    assert np.diff(crossings) == pytest.approx(g["period"], rel=2e-3)
    assert np.ptp(plx) == pytest.approx(g["stride"], rel=2e-3)
    # The speed counts two steps per period: the walking robot's touchdowns come about half a period apart.
    g = WalkParams.preset("walk").commanded_gait()
    assert np.diff(walk_rollout.step_times).mean() == pytest.approx(g["period"] / 2, rel=0.1)


def test_walk_preset_walks_fifteen_steps_forward(walk_rollout) -> None:
    r = walk_rollout
    m = r.metrics
    assert r.end_reason == "steps" and m["steps"] == 15
    assert m["distance"] > 0 and m["mean_speed"] >= 0.25 * m["commanded_speed"]
    # T1 and d against the recorded trajectory: the episode ends on the 15th touchdown, T1 counts from the
    # end of the 0.5 s standing phase, d is the torso's advance along x (the initial heading).
    assert r.time[-1] == r.step_times[-1]
    assert m["T1"] == pytest.approx(r.step_times[-1] - 0.5)
    assert m["distance"] == pytest.approx(r.torso_pose[-1, 0] - r.torso_pose[0, 0], abs=1e-4)
    assert m["T1_over_d"] == pytest.approx((r.time[-1] - 0.5) / (r.torso_pose[-1, 0] - r.torso_pose[0, 0]), rel=1e-3)
    t = r.n_ticks
    assert r.oscillator.shape == (t, 6) and r.commanded.shape == (t, 5)
    assert r.joint_targets.shape == (t, 12) and r.joint_angles.shape == (t, 12)
    assert r.sole_forces.shape == (t, 2, 4) and r.ankle_positions.shape == (t, 2, 3)
    assert r.torso_pose.shape == (t, 7) and r.link_poses.shape == (t, len(r.link_names), 7)
    assert r.perr is not None and r.perr.shape == (t,)
    assert r.step_times.shape == (15,) and r.step_positions.shape == (15, 3)
    assert r.step_feet.dtype == np.int64 and np.all(np.diff(r.step_feet) != 0)
    assert np.all(np.diff(r.time) > 0) and isinstance(r.params, WalkParams)
    # The mean of the sole forces over the walk carries the body weight.
    assert r.sole_forces.sum(axis=(1, 2)).mean() == pytest.approx(3.85 * 9.81, rel=0.05)


def test_same_seed_same_rollout_different_seed_differs() -> None:
    opts = EpisodeOptions(sensor_noise=0.2, record_links=False)
    a = cpgwalk.walk("walk", max_time=2.0, seed=3, options=opts)
    b = cpgwalk.walk("walk", max_time=2.0, seed=3, options=opts)
    c = cpgwalk.walk("walk", max_time=2.0, seed=4, options=opts)
    for name in ("time", "oscillator", "joint_angles", "sole_forces", "torso_pose"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert not np.array_equal(a.sole_forces, c.sole_forces)
    ps = [WalkParams.preset("walk"), WalkParams.preset("sec3.2")]
    one = cpgwalk.walk_many(ps, [1, 2], max_time=1.5, threads=1)
    two = cpgwalk.walk_many(ps, [1, 2], max_time=1.5, threads=2)
    for x, y in zip(one, two, strict=True):
        assert np.array_equal(x.joint_angles, y.joint_angles)


def test_bad_input_gives_clear_errors() -> None:
    with pytest.raises(InvalidParameterError, match="`dt`"):
        cpgwalk.walk("walk", dt=0.0)
    with pytest.raises(InvalidParameterError, match="`dt`"):
        Simulation(dt=-0.001)
    with pytest.raises(InvalidParameterError, match="control_period"):
        cpgwalk.walk("walk", control_period=0.0015)
    with pytest.raises(InvalidParameterError, match="steps"):
        cpgwalk.walk("walk", steps=0)
    with pytest.raises(TypeError):
        cpgwalk.walk("walk", warp_speed=9)
    with pytest.raises(InvalidParameterError, match="a_tau"):
        cpgwalk.walk(WalkParams.preset("walk").replace(a_tau=-1.0))
    with pytest.raises(InvalidParameterError, match="ax"):
        cpgwalk.walk(WalkParams.preset("walk").replace(ax=math.inf))


def test_absurd_gains_end_in_numerical_failure_with_finite_metrics() -> None:
    p = WalkParams.preset("walk").replace(k1=1e308, k2=1e308, k3=1e308)
    r = cpgwalk.walk(p, max_time=3.0)
    assert r.end_reason == "numerical_failure"
    assert all(math.isfinite(v) for v in r.metrics.to_dict().values())


def test_standing_simulation_carries_the_weight() -> None:
    sim = Simulation()
    q = sim.stand_posture()
    forces, positions = [], []
    while sim.time < 10.0 - 1e-9:
        o = sim.step(q)
        if o.time > 1.0:
            forces.append(o.sole_forces)
            positions.append(o.torso_pose[:3])
    f = np.array(forces)
    mg = sim.total_mass * 9.81
    assert f.sum(axis=(1, 2)).mean() == pytest.approx(mg, rel=0.01)
    assert f.min() > 0.02 * mg
    p = np.array(positions)
    assert np.linalg.norm(p - p[0], axis=1).max() < 0.002
    assert sim.link_poses().shape == (len(sim.link_names), 7)
    assert sim.joint_angles().shape == (12,) and sim.sole_forces().shape == (2, 4)
    sim.reset(1)
    assert sim.time == 0.0


def test_fixed_base_mode_holds_the_torso_in_the_air() -> None:
    sim = Simulation(fixed_base=True)
    q = sim.stand_posture()
    z0 = sim.observe().torso_pose[2]
    for _ in range(50):
        o = sim.step(q)
    assert np.all(o.sole_forces == 0.0)
    assert o.torso_pose[2] == z0
    with pytest.raises(InvalidParameterError, match=r"joint_targets\[2\]"):
        sim.step(np.where(np.arange(12) == 2, np.nan, q))
    with pytest.raises(InvalidParameterError, match="joint_targets"):
        sim.step(q[:6])
