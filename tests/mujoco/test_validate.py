"""MuJoCo as the second engine of an optimization (``cpgwalk.optimize(validate=...)``): the validation episodes are
MuJoCo's closed loop scored by the same eq. (15), the result is the re-scored candidate whose worse engine is best,
``"mujoco-search"`` scores every search episode by the worse engine, bad input is refused before any episode, and
``cpgwalk experiment transfer`` at a tiny size."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

import cpgwalk
from cpgwalk import EpisodeOptions, optimize
from cpgwalk.exceptions import InvalidParameterError
from cpgwalk.mujoco.episode import mujoco_episode

pytest.importorskip("mujoco", reason='MuJoCo is the optional extra `pip install ".[mujoco]"`')

TRIALS = EpisodeOptions(perturbations="trials")
#: A tiny search: 3-step episodes, K = 2, the best 3 re-scored and validated.
SMALL = {
    "generations": 2,
    "population": 4,
    "steps": 3,
    "max_time": 3.0,
    "episodes_per_candidate": 2,
    "options": TRIALS,
    "rescore_top": 3,
    "seed": 2,
}


def test_validation_episodes_are_mujocos_and_the_pick_is_the_best_worse_engine(tmp_path: Path) -> None:
    r = optimize(validate="mujoco", **SMALL)
    plain = optimize(**SMALL)
    # The same search; only the choice among the re-scored candidates may differ.
    assert np.array_equal(r.history.best, plain.history.best)
    assert [c.fun for c in r.rescored] == [c.fun for c in plain.rescored]
    for c in r.rescored:
        assert c.validation_fun is not None and len(c.validation_episodes) == 2
        assert c.validation_fun == pytest.approx(np.mean([e.fitness for e in c.validation_episodes]), rel=1e-12)
    worse = [max(c.fun, c.validation_fun) for c in r.rescored]
    pick = r.rescored[int(np.argmin(worse))]
    assert np.array_equal(r.x, pick.x) and r.rescore_fun == pick.fun
    # A validation episode is the MuJoCo closed loop of that candidate on its seed, judged and scored as rapier's.
    e = pick.validation_episodes[0]
    again = mujoco_episode(r.params, seed=e.seed, options=rescore_options(r))  # r.params: the pick's
    assert again.end_reason == e.end_reason
    assert again.judge_metrics["steps"] == e.metrics["steps"]
    assert again.judge_metrics["distance"] == e.metrics["distance"]
    # best.json records the engine and the chosen gait's MuJoCo episodes.
    saved = json.loads(Path(r.save(tmp_path / "best.json")).read_text())
    assert saved["settings"]["validator"] == "mujoco"
    assert saved["validation"]["fun"] == pick.validation_fun and len(saved["validation"]["episodes"]) == 2
    assert [c["validation_fun"] for c in saved["rescore"]["candidates"]] == [c.validation_fun for c in r.rescored]
    assert plain.to_dict().get("validation") is None and plain.settings["validator"] is None


def rescore_options(r: cpgwalk.OptimizeResult) -> EpisodeOptions:
    o = dict(r.settings["rescore_options"])
    return EpisodeOptions(**{k: v for k, v in o.items() if v is not None})


def test_mujoco_search_scores_every_episode_by_the_worse_engine() -> None:
    small = SMALL | {"generations": 1, "population": 3, "rescore_top": 1}
    r = optimize(validate="mujoco-search", **small)
    rapier = optimize(**small)
    # Each search episode's fitness is at least rapier's own, and so is every generation's best and mean.
    assert np.all(r.history.mean >= rapier.history.mean)
    assert r.history.best[0] >= rapier.history.best[0]
    assert r.settings["validator"] == "mujoco-search"


def test_bad_validation_arguments_are_refused_by_name() -> None:
    short = {"generations": 1, "population": 2, "steps": 2, "max_time": 2.0}
    with pytest.raises(InvalidParameterError, match=r"`validate` = 'bullet' \(str\): one of mujoco, mujoco-search"):
        optimize(validate="bullet", **short)
    with pytest.raises(InvalidParameterError, match=r"`validate` = 'mujoco'.*rescore_top must be >= 1"):
        optimize(validate="mujoco", rescore_top=0, **short)
    with pytest.raises(InvalidParameterError, match=r"`executor` = 'ray'.*mujoco-search"):
        optimize(validate="mujoco-search", executor="ray", **short)


def test_the_transfer_experiment_at_a_tiny_size(tmp_path: Path) -> None:
    from cpgwalk.experiments import fig5, transfer

    search = dataclasses.replace(fig5.Config(), generations=1, population=3, steps=3, max_time=3.0)
    c = transfer.Config(seeds=(2,), modes=("rapier", "mujoco"), rescore_top=3, trials=2, search=search, out=tmp_path)
    record = transfer.run(c)
    gaits = record["gaits"]
    assert [g["mode"] for g in gaits] == ["rapier", "mujoco"]
    for g in gaits:
        assert g["mujoco_trials"] == g["rapier_trials"] == 2
        assert g["speed_ratio"] == pytest.approx(g["mujoco_speed"] / g["rapier_speed"])
    files = ("README.md", "gaits.csv", "trials.csv", "transfer.json", "provenance.json", "s2-rapier.json")
    for f in (*files, "s2-mujoco.json"):
        assert (tmp_path / f).is_file(), f
    text = (tmp_path / "README.md").read_text()
    assert "| 2 | rapier |" in text and "| 2 | mujoco |" in text
