"""Named perturbation sets: one definition (Rust) used by episodes, the optimizer and the experiments."""

from __future__ import annotations

import pytest

import cpgwalk
from cpgwalk.experiments.common import Perturbations


def test_the_named_sets_are_the_documented_values() -> None:
    assert set(cpgwalk.PERTURBATIONS) == {"nominal", "trials"}
    assert cpgwalk.PERTURBATIONS["trials"] == {"init_perturbation": 0.05, "sensor_noise": 0.5, "friction_jitter": 0.2}
    assert cpgwalk.PERTURBATIONS["nominal"]["sensor_noise"] == 0.0
    # The experiments' trials are the named set.
    p = Perturbations()
    assert (p.init_perturbation, p.sensor_noise, p.friction_jitter) == tuple(cpgwalk.PERTURBATIONS["trials"].values())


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
