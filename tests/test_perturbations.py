"""Named perturbation sets: one definition (Rust) used by episodes, the optimizer and the experiments."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import cpgwalk
from cpgwalk.experiments.common import Perturbations


def test_the_named_sets_are_the_documented_values() -> None:
    assert set(cpgwalk.PERTURBATIONS) == {"nominal", "trials", "field"}
    trials = cpgwalk.PERTURBATIONS["trials"]
    assert (trials["init_perturbation"], trials["sensor_noise"], trials["friction_jitter"]) == (0.05, 0.5, 0.2)
    assert trials["roughness"] == 0.0 and trials["push_count"] == 0
    assert cpgwalk.PERTURBATIONS["nominal"]["sensor_noise"] == 0.0
    field = cpgwalk.PERTURBATIONS["field"]
    assert (field["roughness"], field["push_count"], field["sensor_delay"]) == (0.005, 1, 0.008)
    # The experiments' trials are the named set, every field of it.
    p = dataclasses.asdict(Perturbations())
    assert p | {"push_window": list(p["push_window"])} == trials
    assert Perturbations.named("field").roughness == 0.005


def test_a_named_set_is_its_fields_and_a_field_overrides_it() -> None:
    short = {"steps": 3, "max_time": 3.0, "seed": 4}
    named = cpgwalk.walk("walk", perturbations="trials", **short)
    explicit = cpgwalk.walk("walk", **cpgwalk.PERTURBATIONS["trials"], **short)
    assert named.metrics == explicit.metrics
    noiseless = cpgwalk.walk("walk", perturbations="trials", sensor_noise=0.0, **short)
    quiet = cpgwalk.walk("walk", init_perturbation=0.05, friction_jitter=0.2, **short)
    assert noiseless.metrics == quiet.metrics
    # The nominal set is an episode's default.
    assert cpgwalk.walk("walk", perturbations="nominal", **short).metrics == cpgwalk.walk("walk", **short).metrics


def test_a_run_records_its_set_and_the_record_rebuilds_it() -> None:
    r = cpgwalk.optimize(
        population=2,
        generations=1,
        steps=2,
        max_time=2.0,
        rescore_top=0,
        options=cpgwalk.EpisodeOptions(perturbations="trials"),
    )
    recorded = r.settings["episode_options"]
    assert recorded["perturbations"] == "trials" and recorded["sensor_noise"] == 0.5
    again = cpgwalk.walk(r.params, seed=r.settings["episode_seeds"][0], options=cpgwalk.EpisodeOptions(**recorded))
    assert again.metrics == r.episodes[0].metrics


def test_an_unknown_set_is_named() -> None:
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"`perturbations`.*nominal"):
        cpgwalk.walk("walk", perturbations="storm", steps=1)


def test_each_perturbation_is_drawn_from_the_seed_and_recorded_in_the_rollout() -> None:
    kw = {
        "steps": 4,
        "max_time": 3.0,
        "perturbations": "field",
        "push_count": 2,
        "push_impulse": 0.3,
        "push_window": (1.0, 2.5),
        "payload": 0.2,
        "slope_pitch": -0.02,
    }
    a, b, c = (cpgwalk.walk("walk", seed=s, **kw) for s in (3, 3, 4))
    assert a.metrics == b.metrics and np.array_equal(a.pushes, b.pushes)
    assert a.pushes.shape == (2, 5) and not np.array_equal(a.pushes, c.pushes)
    assert np.all((a.pushes[:, 0] >= 1.0) & (a.pushes[:, 0] < 2.5))
    impulse = np.hypot(a.pushes[:, 2], a.pushes[:, 3]) * a.pushes[:, 1]
    np.testing.assert_allclose(impulse, 0.3)
    assert a.conditions["slope"] == [-0.02, 0.0] and a.conditions["payload"] == 0.2
    assert a.conditions["kp_scale"] != c.conditions["kp_scale"]
    assert all(0.9 <= k <= 1.1 for k in a.conditions["kp_scale"])
    t = a.terrain
    assert t is not None and t["heights"].shape == (61, 81) and t["cell"] == 0.05
    assert np.abs(t["heights"]).max() <= 0.0025 + 1e-12
    assert not np.array_equal(t["heights"], c.terrain["heights"])
    assert cpgwalk.walk("walk", steps=2, max_time=1.0).terrain is None


def test_a_rollout_with_its_perturbations_pickles() -> None:
    import pickle

    r = cpgwalk.walk("walk", seed=1, steps=2, max_time=1.0, roughness=0.01, push_count=1, push_window=(0.2, 0.5))
    s = pickle.loads(pickle.dumps(r))
    assert np.array_equal(s.pushes, r.pushes) and s.conditions == r.conditions
    assert np.array_equal(s.terrain["heights"], r.terrain["heights"])


@pytest.mark.parametrize(
    ("option", "value", "name"),
    [
        ("roughness", 0.2, "roughness"),
        ("slope_pitch", 1.0, "slope_pitch"),
        ("payload", -1.0, "payload"),
        ("sensor_delay", 0.005, "sensor_delay"),
        ("sensor_dropout", 1.5, "sensor_dropout"),
        ("kp_spread", 1.0, "kp_spread"),
        ("push_impulse", float("nan"), "push_impulse"),
        ("push_count", -1, "push_count"),
        ("push_window", (3.0, 1.0), "push_window"),
        ("fsr_time_constant", -0.1, "fsr_time_constant"),
        ("fsr_saturation", float("inf"), "fsr_saturation"),
    ],
)
def test_a_bad_perturbation_is_refused_by_name(option: str, value: object, name: str) -> None:
    with pytest.raises(cpgwalk.InvalidParameterError, match=name):
        cpgwalk.walk("walk", steps=1, max_time=0.5, **{option: value})


def test_the_fsr_model_caps_and_smooths_the_readings() -> None:
    ideal = cpgwalk.walk("walk", seed=1, fsr_time_constant=0.0, fsr_saturation=0.0, max_time=4.0)
    real = cpgwalk.walk("walk", seed=1, max_time=4.0)
    assert ideal.sole_forces.max() > 40.0, "the rigid contact's touchdown spike"
    assert real.sole_forces.max() <= 30.0
    # Standing still, a first-order response passes the constant load through unchanged.
    loads = []
    for options in ({"fsr_time_constant": 0.0, "fsr_saturation": 0.0}, {}):
        sim = cpgwalk.Simulation(**options)
        q = sim.stand_posture()
        loads.append([sim.step(q).sole_forces.sum() for _ in range(125)][-1])
    assert loads[1] == pytest.approx(loads[0], rel=1e-6)
    assert loads[0] == pytest.approx(cpgwalk.Model().total_mass * 9.81, rel=1e-4)


def test_contact_steps_count_what_the_robot_did_whatever_the_sole_sensors_read() -> None:
    # sec3.1 runs without feedback: the sensor model changes what the sensors read, not a single motion.
    trials = cpgwalk.PERTURBATIONS["trials"]
    runs = [cpgwalk.walk("sec3.1", seed=1000, fsr_time_constant=tc, **trials) for tc in (0.0, 0.01, 0.02)]
    assert {r.metrics.distance for r in runs} == {runs[0].metrics.distance}  # the same motion, bit for bit
    assert [r.metrics.contact_steps for r in runs] == [4.0, 4.0, 4.0]
    assert [r.metrics.steps for r in runs] == [5.0, 0.0, 0.0]  # noisy, filtered readings: the count moves
    # where the sensors count every step, both counts agree
    walk = cpgwalk.walk("walk", seed=1000, **trials)
    assert walk.metrics.steps == walk.metrics.contact_steps == 15.0


#: The sole sensors' sphere centres in each foot's frame, m (the built-in URDF: radius 4 mm).
_SENSORS = {
    "l_foot": [(0.0835, 0.056), (0.0835, -0.016), (-0.0355, 0.056), (-0.0355, -0.016)],
    "r_foot": [(0.0835, 0.016), (0.0835, -0.056), (-0.0355, 0.016), (-0.0355, -0.056)],
}


def _lowest_sensor_rise_mm(r: cpgwalk.Rollout, foot: str) -> float:
    """How far the foot's lowest sole sensor rises above its ground level (5th percentile) while walking, mm."""
    pose = r.link_poses[:, r.link_names.index(foot)]
    x, y, z, w = pose[:, 3], pose[:, 4], pose[:, 5], pose[:, 6]
    # the z row of each tick's rotation matrix
    rz = np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=1)
    lowest = np.min([pose[:, 2] + rz @ np.array([px, py, -0.0265]) - 0.004 for px, py in _SENSORS[foot]], axis=0)
    walking = lowest[r.time > 1.5]
    return float((walking - np.percentile(walking, 5)).max() * 1000)


def test_a_lift_threshold_cannot_tell_steps_from_bounces() -> None:
    # Why steps are counted from the unloading of a sole and not from its lift (docs/results/README.md, Fig. 4):
    # walk with feedback takes 15 steps with its swing foot tilted on an edge, its lowest sensor under 1 mm
    # above the ground; sec3.2 lifts it, by 6 mm with feedback and 1.5 mm in the gait that stalls without.
    trials = cpgwalk.PERTURBATIONS["trials"]
    rise = {}
    for name, feedback in (("walk", True), ("sec3.2", True), ("sec3.2", False)):
        params = cpgwalk.WalkParams.preset(name).replace(feedback=feedback)
        r = cpgwalk.walk(params, seed=1000, max_time=20.0, **trials)
        rise[name, feedback] = max(_lowest_sensor_rise_mm(r, f) for f in _SENSORS), r.metrics.contact_steps
    assert rise["walk", True][1] == 15.0 and rise["walk", True][0] < 1.0
    assert rise["sec3.2", True][0] > 5.0
    assert rise["sec3.2", False][0] > rise["walk", True][0]  # the stalled gait lifts more than the walking one
