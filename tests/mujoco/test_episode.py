"""``cpgwalk sim2sim``: the MuJoCo closed loop (standing on m g, judged by the Rust core's episode judge and
its FSR model, seeded repeatability, the rapier episode's start, a slope judged from the true vertical), its
options, and the command at a tiny size."""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

import numpy as np
import pytest

import cpgwalk
from cpgwalk.cli import main
from cpgwalk.mujoco.episode import Settings, mujoco_episode, settings_of
from cpgwalk.mujoco.model import MujocoMissingError, import_mujoco, true_vertical
from cpgwalk.sim import EpisodeJudge

#: MuJoCo is the optional `mujoco` (or `bench`) extra, which `scripts/test.sh` installs.
pytest.importorskip("mujoco", reason='MuJoCo is the optional extra `pip install ".[mujoco]"`')

TRIALS = cpgwalk.EpisodeOptions(perturbations="trials")


def test_standing_under_the_controller_the_soles_carry_m_g() -> None:
    # The controller's standing phase (0.5 s) on the standing posture at the walk gait's Zc.
    e = mujoco_episode("walk", seed=0, max_time=0.5)
    assert e.end_reason == "time_limit" and len(e.time) == 63
    np.testing.assert_array_equal(e.joint_targets, np.tile(cpgwalk.Controller("walk").stand_targets(), (63, 1)))
    total = e.sole_forces[-1].sum()
    # Measured: within 1.4e-5 of m g after 0.5 s (MuJoCo's soft contact settles from the start pose in about
    # 0.1 s); 1e-3 is the stated tolerance.
    assert total == pytest.approx(e.weight, rel=1e-3)
    assert e.weight == pytest.approx(cpgwalk.Simulation().total_mass * 9.81, rel=1e-9)
    # Symmetric posture, symmetric loads: left foot's corners mirror the right's.
    np.testing.assert_allclose(e.sole_forces[-1, 0], e.sole_forces[-1, 1][[1, 0, 3, 2]], atol=1e-3)
    # It stands: no step; the torso settles back by 2.5 mm, pitching by 0.024 rad (rapier: 4.4 mm, 0.022 rad).
    assert e.metrics["steps"] == 0 and -0.005 < e.metrics["distance"] < 0.0


def _ideal_per_step_forces(targets: np.ndarray, zc: float) -> np.ndarray:
    """rapier's contact force of every physics step, (T, 8, 2, 4) N: a 1 ms control period and the ideal
    sensor make each reading one physics step's force."""
    sim = cpgwalk.Simulation(stand_height=zc, control_period=0.001, fsr_time_constant=0.0, fsr_saturation=0.0)
    return np.array([[sim.step(q).sole_forces for _ in range(8)] for q in targets])


def _judge(**options: float) -> EpisodeJudge:
    return EpisodeJudge("walk", cpgwalk.EpisodeOptions(**options))  # type: ignore[arg-type]


@pytest.mark.parametrize(("tau", "cap"), [(None, None), (0.02, 6.0)])
def test_judge_reads_the_sensors_as_the_rust_simulation_on_the_same_forces(
    tau: float | None, cap: float | None
) -> None:
    # The same physics read twice by rapier: per physics step with the ideal sensor, and per 8 ms tick with
    # the FSR model (default 10 ms / 30 N; and 20 ms / 6 N, where the saturation binds standing); the judge
    # the MuJoCo episode reads its sensors with is fed the first and must give the second.
    p = cpgwalk.WalkParams.preset("walk")
    targets = cpgwalk.walk(p, seed=0, max_time=1.6, record_links=False).joint_targets
    raw = _ideal_per_step_forces(targets, p.zc_m)
    fsr_options: dict[str, float] = {
        k: v for k, v in (("fsr_time_constant", tau), ("fsr_saturation", cap)) if v is not None
    }
    sim = cpgwalk.Simulation(None, stand_height=p.zc_m, **fsr_options)
    obs = [sim.step(q) for q in targets]
    rust = np.array([o.sole_forces for o in obs])
    judge = _judge(**fsr_options)
    mine = np.array([judge.observe(o.time, o.torso_pose, x) for o, x in zip(obs, raw, strict=True)])
    assert judge.end_reason is None and judge.ticks == len(targets)
    # Equal to rounding: the 1 ms ideal readings are the contact force after one filter step with a = 1,
    # y + (f - y), which can differ from f by an ulp.
    np.testing.assert_allclose(mine, rust, rtol=1e-14, atol=1e-14)
    if cap is not None:
        assert (rust == cap).any() and raw.max() > cap  # the saturation bound


def test_judge_sensor_constant_step_saturation_and_noise() -> None:
    dt, tau = 0.001, 0.010
    a = dt / (tau + dt)
    start = cpgwalk.Simulation(stand_height=cpgwalk.WalkParams.preset("walk").zc_m).observe().torso_pose
    m = _judge()
    load = np.full((8, 2, 4), 4.72)
    # A constant load passes unchanged (the response starts at the first step's force).
    np.testing.assert_allclose(m.observe(0.008, start, load), 4.72, rtol=1e-15)
    # A step from 4.72 N to 20 N: backward Euler, y_n = 20 - 15.28 (1 - a)^n, averaged over the tick.
    n = np.arange(1, 9)
    expected = np.mean(20.0 - 15.28 * (1.0 - a) ** n)
    np.testing.assert_allclose(m.observe(0.016, start, np.full((8, 2, 4), 20.0)), expected, rtol=1e-12)
    # Saturation bounds the output, not the state: after 100 N the reading stays at 30 N while the state
    # decays from above 30 N.
    m = _judge()
    assert m.observe(0.008, start, np.full((8, 2, 4), 100.0)).max() == 30.0
    np.testing.assert_array_equal(m.observe(0.016, start, np.zeros((8, 2, 4))), 30.0)
    # Noise: Gaussian of the given s.d., clipped at 0 N.
    m = _judge(fsr_time_constant=0.0, fsr_saturation=0.0, sensor_noise=0.5, max_time=100.0)
    x = np.array([m.observe(0.008 * (k + 1), start, np.full((8, 2, 4), 4.0)) for k in range(2000)])
    assert abs(x.mean() - 4.0) < 0.01 and abs(x.std() - 0.5) < 0.01
    m = _judge(fsr_time_constant=0.0, fsr_saturation=0.0, sensor_noise=0.5)
    assert min(m.observe(0.008 * (k + 1), start, np.zeros((8, 2, 4))).min() for k in range(50)) == 0.0
    # Bad input is named.
    with pytest.raises(cpgwalk.InvalidParameterError, match="contact_forces"):
        m.observe(1.0, start, np.zeros((3, 2, 4)))
    with pytest.raises(cpgwalk.InvalidParameterError, match="contact_forces"):
        m.observe(1.0, start, np.zeros((8, 4)))
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"torso_pose\[2\]"):
        m.observe(1.0, [0, 0, np.nan, 0, 0, 0, 1], np.zeros((8, 2, 4)))
    with pytest.raises(cpgwalk.InvalidParameterError, match="torso_pose"):
        m.observe(1.0, [0, 0, 0.3, 0, 0, 0, 2.0], np.zeros((8, 2, 4)))
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"contact_forces\[5\]"):
        m.observe(1.0, start, np.where(np.arange(64).reshape(8, 2, 4) == 5, np.inf, 0.0))
    with pytest.raises(cpgwalk.InvalidParameterError, match="body_poses"):
        m.observe(1.0, start, np.zeros((8, 2, 4)), body_poses=np.tile(start, (2, 1)))
    with pytest.raises(cpgwalk.InvalidParameterError, match="sensor_points"):
        m.observe(1.0, start, np.zeros((8, 2, 4)), sensor_points=np.zeros((2, 3)))
    with pytest.raises(cpgwalk.InvalidParameterError, match="ik_reach_clamps"):
        m.observe(1.0, start, np.zeros((8, 2, 4)), ik_reach_clamps=-1)
    with pytest.raises(cpgwalk.ParameterTypeError, match="time"):
        m.observe("soon", start, np.zeros((8, 2, 4)))  # type: ignore[arg-type]
    with pytest.raises(cpgwalk.InvalidParameterError, match="start_pose"):
        EpisodeJudge("walk", start_pose=[0, 0, 0.3])
    with pytest.raises(cpgwalk.InvalidParameterError, match="params"):
        EpisodeJudge("no-such-gait")
    with pytest.raises(cpgwalk.ParameterTypeError, match="options"):
        EpisodeJudge("walk", options=[("steps", 3)])
    with pytest.raises(cpgwalk.InvalidParameterError, match="fall_tilt"):
        EpisodeJudge("walk", cpgwalk.EpisodeOptions(fall_tilt=-1.0))
    # An EpisodeOptions and the dict of its fields are the same options.
    j1, j2 = EpisodeJudge("walk", cpgwalk.EpisodeOptions(steps=3)), EpisodeJudge("walk", {"steps": 3})
    for j in (j1, j2):
        j.observe(0.008, start, np.full((8, 2, 4), 4.72))
    np.testing.assert_array_equal(j1.sole_forces, j2.sole_forces)
    np.testing.assert_equal(j1.metrics.to_dict(), j2.metrics.to_dict())  # NaN where an input was not given
    assert np.isnan(j1.metrics["foot_clearance_min"]) and j1.metrics["duration"] == 0.008
    assert m.ticks == 50  # the refused ticks judged nothing


def test_judge_fed_the_rapier_episode_gives_its_steps_end_and_metrics() -> None:
    # One physics step per control tick and the ideal sensor: the rollout's sole readings are the contact
    # forces the judge reads, so its steps, end and metrics must be the episode's bit for bit (the counters
    # and the foot clearance, which need inputs it is not given here, are missing: NaN).
    opts = {"dt": 0.002, "control_period": 0.002, "fsr_time_constant": 0.0, "fsr_saturation": 0.0}
    r = cpgwalk.walk("walk", seed=2, record_links=False, **opts)  # type: ignore[arg-type]
    judge = _judge(**opts)
    for t, pose, f in zip(r.time, r.torso_pose, r.sole_forces, strict=True):
        np.testing.assert_array_equal(judge.observe(t, pose, f[None]), f)
    assert judge.end_reason == r.end_reason == "steps"
    np.testing.assert_array_equal(judge.step_times, r.step_times)
    np.testing.assert_array_equal(judge.step_feet, r.step_feet)
    missing = {"ik_reach_clamps", "ik_limit_clamps", "torque_limited_steps", "foot_clearance_min"}
    missing |= {"positive_work", "absolute_work"}
    for k in r.metrics.keys():
        if k in missing:
            assert np.isnan(judge.metrics[k]), k
        else:
            assert judge.metrics[k] == r.metrics[k], k


def test_the_servos_work_as_much_in_mujoco_as_in_rapier() -> None:
    # The same gait, controller and seed: the actuators' work (force x speed at every MuJoCo step) and
    # rapier's servo-model work integrate to about the same energy over 6.5 s of walking (measured: 38.6 J
    # against 39.3 J, 1.7 %).
    e = mujoco_episode("walk", seed=1000, steps=1000, max_time=8.0)
    r = cpgwalk.walk("walk", seed=1000, steps=1000, max_time=8.0)
    assert e.end_reason == r.end_reason == "time_limit"
    m = e.metrics
    assert 0.0 < m["positive_work"] <= m["absolute_work"]
    assert m["positive_work"] == pytest.approx(r.metrics.positive_work, rel=0.05)
    assert m["walking_distance"] == pytest.approx(r.metrics.walking_distance, rel=0.05)


def test_same_seed_same_episode_and_the_rapier_episodes_start() -> None:
    a = mujoco_episode("walk", seed=4, options=TRIALS, max_time=1.2)
    b = mujoco_episode("walk", seed=4, options=TRIALS, max_time=1.2)
    c = mujoco_episode("walk", seed=5, options=TRIALS, max_time=1.2)
    for k in ("time", "torso_pose", "sole_forces", "joint_targets", "perr"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k), err_msg=k)
    assert a.metrics == b.metrics and a.friction == b.friction
    assert {"fell", "perr_mean_m", "force_rms_left_n", "force_rms_right_n"} <= a.metrics.keys()
    assert not np.array_equal(a.torso_pose, c.torso_pose)
    # The oscillator starts where the rapier episode of the seed starts; the friction is the one passed.
    r = cpgwalk.walk("walk", seed=4, options=TRIALS, max_time=0.1, record_links=False)
    ctl = cpgwalk.Controller("walk", init_perturbation=0.05)
    ctl.reset(4)
    np.testing.assert_array_equal(ctl.u, r.conditions["initial_u"])
    mu = float(r.conditions["friction"])
    assert mujoco_episode("walk", seed=4, options=TRIALS, max_time=0.1, friction=mu).friction == mu


def _touchdowns(load: np.ndarray, time: np.ndarray) -> list[float]:
    """cpgwalk's step rule written apart, as the oracle of the judge's: a foot is unloaded below 0.10 m g and
    loaded above 0.25 m g (both start loaded); a step is unloaded -> loaded after at least 50 ms unloaded."""
    loaded, since, steps = [True, True], [0.0, 0.0], []
    for k, t in enumerate(time):
        for f in range(2):
            if loaded[f] and load[k, f] < 0.10:
                loaded[f], since[f] = False, t
            elif not loaded[f] and load[k, f] > 0.25:
                loaded[f] = True
                if t - since[f] >= 0.05:
                    steps.append(t)
    return steps


def test_steps_follow_the_rapier_rule() -> None:
    # `walk` takes its first two steps within 2.2 s, by the rule on the sole readings the controller got.
    e = mujoco_episode("walk", seed=1, options=TRIALS, max_time=2.2)
    assert e.metrics["steps"] == len(e.step_times) >= 2
    assert e.step_times.tolist() == _touchdowns(e.sole_forces.sum(axis=2) / e.weight, e.time)
    assert e.step_times.min() > 0.5  # none while standing
    assert e.metrics["T1"] == pytest.approx(e.time[-1] - 0.5)


def test_settings_resolve_like_the_core_and_refuse_what_mujoco_cannot_do() -> None:
    sim = cpgwalk.Simulation()
    s = Settings()
    assert (s.dt, s.control_period) == (sim.dt, sim.control_period)
    t = settings_of(TRIALS)
    assert (t.init_perturbation, t.sensor_noise, t.friction_jitter) == (0.05, 0.5, 0.2)
    assert settings_of(dataclasses.replace(TRIALS, sensor_noise=0.0)).sensor_noise == 0.0
    assert settings_of(cpgwalk.EpisodeOptions(physics="fast")).dt == cpgwalk.PHYSICS_PROFILES["fast"]["dt"]
    assert settings_of(None, steps=3, max_time=2.0).steps == 3
    # The judge reads the sensors, so their dropout and delay are MuJoCo's too; a slope tilts its gravity.
    s2 = settings_of(cpgwalk.EpisodeOptions(sensor_dropout=0.01, sensor_delay=0.008, slope_pitch=0.05))
    assert (s2.sensor_dropout, s2.sensor_delay, s2.slope_pitch) == (0.01, 0.008, 0.05)
    bad = [
        (cpgwalk.EpisodeOptions(perturbations="field"), r"roughness.*perturbations='field'"),
        (cpgwalk.EpisodeOptions(roughness=0.005), "roughness"),
        (cpgwalk.EpisodeOptions(push_count=1), "push_count"),
        (cpgwalk.EpisodeOptions(payload=0.2), "payload"),
        (cpgwalk.EpisodeOptions(pushes=((1.0, 0.1, (1.0, 0.0, 0.0)),)), "pushes"),
        (cpgwalk.EpisodeOptions(early_stop=True), "early_stop"),
    ]
    for options, match in bad:
        with pytest.raises(cpgwalk.InvalidParameterError, match=match):
            settings_of(options)
    # Values out of range never reach the MuJoCo loop: the core refuses them when the options are made.
    invalid = [
        ({"perturbations": "windy"}, "perturbations"),
        ({"physics": "exact"}, "physics"),
        ({"dt": 0.003}, "control_period"),
        ({"fall_height": 1.5}, "fall_height"),
        ({"touchdown_on": 0.05}, "touchdown_off"),
        ({"sensor_noise": -1.0}, "sensor_noise"),
    ]
    for fields, match in invalid:
        with pytest.raises(cpgwalk.InvalidParameterError, match=match):
            cpgwalk.EpisodeOptions(**fields)
    with pytest.raises(cpgwalk.InvalidParameterError, match="steps"):
        settings_of(None, steps=0)
    with pytest.raises(cpgwalk.InvalidParameterError, match="max_time"):
        mujoco_episode("walk", max_time=-1.0)
    with pytest.raises(cpgwalk.InvalidParameterError, match="params"):
        mujoco_episode("no-such-gait")


def _tilts(poses: np.ndarray, up: np.ndarray) -> np.ndarray:
    """Angle of each pose's z axis from ``up``, rad."""
    x, y, z, w = poses[:, 3], poses[:, 4], poses[:, 5], poses[:, 6]
    axis = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x**2 + y**2)], axis=1)
    return np.arccos(np.clip(axis @ up, -1.0, 1.0))


def test_on_a_slope_tilt_is_judged_from_the_true_vertical() -> None:
    # Standing 1 s on a 0.05 rad slope (uphill along +x): gravity tilts, the ground stays z = 0, and the robot
    # stands perpendicular to it, so its torso leans about 0.05 rad from the true vertical while it is nearly
    # upright in the ground's z (the old rule's frame). The judge measures the first.
    slope = cpgwalk.EpisodeOptions(slope_pitch=0.05)
    e = mujoco_episode("walk", seed=0, max_time=1.0, options=slope)
    assert e.end_reason == "time_limit"  # standing on the slope is no fall
    # The soles carry m g cos(slope), as in rapier.
    assert e.sole_forces[-1].sum() == pytest.approx(e.weight * np.cos(0.05), rel=2e-3)
    ground = _tilts(e.torso_pose, np.array([0.0, 0.0, 1.0]))
    true = _tilts(e.torso_pose, true_vertical(0.05, 0.0))
    assert true[-1] > ground.max() + 0.02, (true[-1], ground.max())
    # With fall_tilt between the two, the judge calls it a fall, which the ground-z rule never would.
    between = 0.5 * (true[-1] + ground.max())
    f = mujoco_episode("walk", seed=0, max_time=1.0, options=dataclasses.replace(slope, fall_tilt=float(between)))
    assert f.end_reason == "fall"
    k = len(f.time) - 1
    assert _tilts(f.torso_pose, true_vertical(0.05, 0.0))[k] > between >= ground.max()
    # The rapier episode on the same slope stands too (the same judge).
    assert cpgwalk.walk("walk", seed=0, max_time=1.0, options=slope, record_links=False).end_reason == "time_limit"


def test_missing_mujoco_is_named_with_the_install_hint(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "mujoco", None)  # what `import mujoco` meets without the package
    with pytest.raises(MujocoMissingError, match=r"pip install"):
        import_mujoco()
    with pytest.raises(MujocoMissingError):
        mujoco_episode("walk", max_time=0.1)
    assert main(["sim2sim", "--trials", "1", "--max-time", "0.1", "--out", "/nonexistent/never"]) == 2


def test_cli_runs_both_engines_and_writes_its_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "s2s"
    assert main(["sim2sim", "--trials", "2", "--max-time", "2", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "walk / as is (2 trials per engine" in text and "MuJoCo − rapier" in text
    for name in ("trials.csv", "figure.png", "summary.md", "sim2sim.json", "provenance.json"):
        assert (out / name).stat().st_size > 0, name
    record = json.loads((out / "provenance.json").read_text())
    assert record["command"].startswith("cpgwalk sim2sim --trials 2") and record["settings"]["args"]["trials"] == 2
    rows = (out / "trials.csv").read_text().splitlines()
    assert len(rows) == 1 + 4 and rows[1].startswith("rapier,walk,as is,0,1000,")  # seeds from TRIAL_SEED
    assert sum(r.startswith("mujoco,") for r in rows) == 2
    # `walk` takes its first steps within 2 s in both engines.
    result = json.loads((out / "sim2sim.json").read_text())
    steps = next(m for m in result["comparison"]["walk / as is"] if m["metric"] == "total_steps")
    assert steps["rapier"]["mean"] >= 1 and steps["mujoco"]["mean"] >= 1
    # A second run into the same folder is refused unless forced.
    assert main(["sim2sim", "--trials", "2", "--max-time", "0.1", "--out", str(out)]) == 2
    assert "already holds a run" in capsys.readouterr().err


def test_cli_experiment_judges_the_claims_in_each_engine(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "fig4"
    assert (
        main(["sim2sim", "--experiment", "fig4", "--trials", "2", "--max-time", "0.6", "--json", "--out", str(out)])
        == 0
    )
    result = json.loads(capsys.readouterr().out)
    assert len(result["claims"]) == 6  # 2 gaits x (steps, lateral error per tick, summed)
    for c in result["claims"]:
        assert {c["rapier"]["outcome"], c["mujoco"]["outcome"]} <= {
            "holds",
            "reversed",
            "not resolved",
            "no difference",
            "not measurable",
        }
    assert "## The paper's claims in each engine" in (out / "summary.md").read_text()


def test_cli_several_presets_are_several_conditions(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "presets"
    assert main(["sim2sim", "--preset", "walk", "sec3.2", "--trials", "1", "--max-time", "0.3", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "walk / as is (1 trials per engine" in text and "sec3.2 / as is (1 trials per engine" in text
    rows = [line.split(",")[:3] for line in (out / "trials.csv").read_text().splitlines()[1:]]
    assert rows == [[e, g, "as is"] for e in ("rapier", "mujoco") for g in ("walk", "sec3.2")]
    assert "# sim2sim: walk, sec3.2" in (out / "summary.md").read_text()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--trials", "0"], "--trials 0: must be >= 1"),
        (["--params", "missing.json"], "missing.json: cannot read"),
        (["--preset", "walk", "no-such-gait"], "no-such-gait"),
        (["--perturbations", "field"], "roughness"),
        (["--roughness", "5"], "roughness"),
        (["--experiment", "fig3", "--no-lateral"], "--experiment sets its own switches"),
    ],
)
def test_cli_bad_input_is_one_line_and_status_2(
    argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["sim2sim", *argv, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("cpgwalk sim2sim: error:") and message in err and "\n" not in err
    assert not (tmp_path / "x" / "trials.csv").exists()


def test_the_stability_table_reads_the_engine_column_from_a_comparison_on_its_seeds(tmp_path: Path) -> None:
    from cpgwalk.experiments import stability

    assert (
        main(
            [
                "sim2sim",
                "--experiment",
                "fig3",
                "--trials",
                "2",
                "--max-time",
                "0.6",
                "--out",
                str(tmp_path / "e" / "fig3"),
            ]
        )
        == 0
    )
    c = stability.Config(
        trials=2, variations=(), experiments=("fig3",), max_time=0.6, out=tmp_path / "s", engines=tmp_path / "e"
    )
    text = stability.run(c).read_text()
    assert "fig3: MuJoCo verdicts from" in text
    rows = [line for line in text.splitlines() if line.startswith("| fig3 |")]
    assert len(rows) == 6 and all(line.split("|")[-3].strip() for line in rows)  # every claim has a MuJoCo mark
    # a comparison on other seeds is not this grid's: left out, and said so
    other = dataclasses.replace(c, seed=c.seed + 1, out=tmp_path / "s2")
    assert "ran other seeds, left out" in stability.run(other).read_text()


def test_the_fig5_engine_column_simulates_the_baseline_gaits_in_both_engines(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from cpgwalk.experiments import common, stability

    tiny = {"kys": (100.0, 200.0), "generations": 1, "population": 4, "optimizer": "cmaes", "max_time": 1.0}
    tiny |= {"steps": 2, "episodes_per_candidate": 1, "rescore_top": 1}
    monkeypatch.setattr(stability, "FIG5_SEARCH", tiny)
    monkeypatch.setattr(stability, "FIG5_RUNS", 2)
    monkeypatch.setattr(stability, "FIG5_TRIALS", 2)
    c = stability.Config(trials=2, variations=(), experiments=("fig5",), out=tmp_path / "s")
    text = stability.run(c).read_text()
    folder = tmp_path / "s" / "cells" / stability.FIG5_ENGINE_CELL
    rows = common.read_csv(folder / "trials.csv")
    # every baseline gait on its re-evaluation seeds, in both engines
    assert sorted({(r["engine"], r["group"], r["run"]) for r in rows}) == sorted(
        (e, g, str(k)) for e in ("mujoco", "rapier") for g in ("A: kx 500, ky 100", "B: kx 500, ky 200") for k in (0, 1)
    )
    # rapier's episodes are the baseline cell's trials, bit for bit
    base = common.read_csv(tmp_path / "s" / "cells" / "fig5-baseline-as_assumed" / "trials.csv")
    rapier = [r for r in rows if r["engine"] == "rapier"]
    key = lambda r: (r["group"], r["condition"], r["seed"])  # noqa: E731
    assert {key(r): r["mean_speed"] for r in rapier} == {key(r): r["mean_speed"] for r in base}
    assert "fig5: MuJoCo verdicts from" in text
    marks = [line.split("|")[-3].strip() for line in text.splitlines() if line.startswith("| fig5 |")]
    assert len(marks) == 3 and all(marks)  # each of Fig. 5's three claims has a MuJoCo mark
    # finished, it is read again and not rerun
    before = (folder / "trials.csv").stat().st_mtime_ns
    stability.run(c)
    assert (folder / "trials.csv").stat().st_mtime_ns == before


def test_rapier_contact_softness_is_refused_by_name() -> None:
    with pytest.raises(cpgwalk.InvalidParameterError, match="contact_frequency"):
        mujoco_episode("walk", seed=0, max_time=0.1, options=cpgwalk.EpisodeOptions(contact_frequency=30.0))
    mujoco_episode("walk", seed=0, max_time=0.1, options=cpgwalk.EpisodeOptions(contact_frequency=60.0))
