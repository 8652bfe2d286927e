"""The walking optimization from Python: thread independence, Ctrl-C and resume, improvement, the objective's
code path shared with other optimizers, the saved result, and bad input. Episodes are short (3-6 steps) to
keep the file in CI time; the full-size runs are benchmarks (``cpgwalk bench qea --paper``)."""

from __future__ import annotations

import json
import math
import os
import signal
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import cpgwalk
from cpgwalk import DEFAULT_BOUNDS, DEFAULT_NAMES, EpisodeOptions, optimize, walking_objective

#: A short walking optimization: 3-step episodes of at most 3 s.
SHORT: dict[str, Any] = {"population": 4, "generations": 3, "steps": 3, "max_time": 3.0, "seed": 5}
#: Around the paper's Sec. 3.2 gait (walks, slowly): AX, AY, A_tau only.
SEC32: dict[str, Any] = {
    "params": "sec3.2",
    "names": ("AX", "AY", "A_tau"),
    "bounds": {"ax": (2.0, 5.0), "ay": (2.0, 7.0), "a_tau": (1.2, 2.0)},
    "steps": 6,
    "max_time": 6.0,
}


def reproducible(r: cpgwalk.OptimizeResult) -> dict[str, Any]:
    """Everything that must match between equivalent runs (the history without wall time)."""
    h = {k: v.tolist() for k, v in r.history.to_dict().items() if k != "wall_time_s"}
    episodes = [(e.seed, e.fitness, e.end_reason, e.metrics.to_dict(), e.error) for e in r.episodes]
    return {"history": h, "x": r.x.tolist(), "fun": r.fun, "metrics": r.metrics.to_dict(), "episodes": episodes}


def test_defaults_are_the_papers_eight_with_documented_bounds() -> None:
    assert DEFAULT_NAMES == ("ax", "ay", "az", "zc", "a_tau", "k1", "k2", "k3")
    assert DEFAULT_BOUNDS["ax"] == (1.0, 6.0)  # cm
    assert DEFAULT_BOUNDS["zc"] == (19.0, 21.0)  # cm
    assert DEFAULT_BOUNDS["k1"][0] < 0 < DEFAULT_BOUNDS["k1"][1]  # both signs
    walk = cpgwalk.WalkParams.preset("walk").to_dict()
    for name in DEFAULT_NAMES:
        lo, hi = DEFAULT_BOUNDS[name]
        assert lo < walk[name] < hi, name


def test_one_and_two_threads_give_identical_results() -> None:
    one = optimize(threads=1, episodes_per_candidate=2, **SHORT)
    two = optimize(threads=2, episodes_per_candidate=2, **SHORT)
    assert reproducible(one) == reproducible(two)
    assert one.nfev == 12 and one.nit == 3 and len(one.history) == 3
    assert [e.seed for e in one.episodes] == [5, 6]
    assert one.stop_reason == "generations"
    # The result's metrics are the mean over its episodes.
    for k in cpgwalk.Metrics.keys(one.metrics):
        assert one.metrics[k] == pytest.approx(np.mean([e.metrics[k] for e in one.episodes]), rel=1e-12)


def test_result_replays_and_the_objective_is_the_same_code_path(tmp_path: Path) -> None:
    r = optimize(**SHORT)
    # walking_objective (what CMA-ES uses) gives the optimizer's fitness bit for bit.
    common = {k: SHORT[k] for k in ("steps", "max_time", "seed")}
    f = walking_objective(r.x[None, :], threads=2, **common)
    assert f.shape == (1,) and f[0] == r.fun
    # The best's first episode, replayed by cpgwalk.walk on its seed: on the search's physics with early ends
    # it has the search metrics; on the default (accurate) physics, the re-scored metrics.
    seed = r.settings["episode_seeds"][0]
    searched = cpgwalk.walk(r.params, steps=3, max_time=3.0, seed=seed, physics="fast", early_stop=True)
    assert searched.metrics == r.metrics == r.episodes[0].metrics
    assert searched.end_reason == r.episodes[0].end_reason
    assert r.settings["episode_options"]["physics"] == "fast"
    assert r.settings["rescore_options"]["physics"] == "accurate"
    assert r.rescore_metrics is not None and r.rescore_fun is not None
    replayed = cpgwalk.walk(r.params, steps=3, max_time=3.0, seed=seed)
    assert replayed.metrics == r.rescore_metrics
    f_exact = walking_objective(r.x[None, :], physics="accurate", early_stop=False, **common)
    assert f_exact[0] == r.rescore_fun
    # The recorded episode options rebuild the same episodes.
    again = cpgwalk.walk(r.params, seed=seed, options=cpgwalk.EpisodeOptions(**r.settings["rescore_options"]))
    assert again.metrics == r.rescore_metrics
    # best.json: the record's names, and WalkParams that load back.
    saved = json.loads(Path(r.save(tmp_path / "best.json")).read_text())
    assert saved == r.to_dict()
    for key in ("params", "x", "fun", "nit", "nfev", "stop_reason", "metrics", "names", "seed", "settings"):
        assert key in saved, key
    assert cpgwalk.WalkParams.from_dict(saved["params"]) == r.params
    assert saved["fun"] == r.fun and saved["settings"]["kx"] == 500.0 and saved["settings"]["ky"] == 100.0
    assert saved["settings"]["fall_penalty"] == 1e5 and saved["nit"] == r.nit and saved["nfev"] == r.nfev
    assert saved["rescore"]["fun"] == r.rescore_fun
    assert saved["metrics"] == r.metrics.to_dict()
    assert saved["names"] == list(DEFAULT_NAMES)


def test_the_result_is_the_best_re_scored_of_the_top_candidates() -> None:
    r = optimize(**SHORT | {"rescore_top": 3})
    assert 1 <= len(r.rescored) <= 3
    search = [c.search_fun for c in r.rescored]
    assert search == sorted(search) and search[0] == r.history.best[-1]
    assert len({tuple(c.x) for c in r.rescored}) == len(r.rescored)
    assert r.rescore_fun == min(c.fun for c in r.rescored)
    # Each re-scored fitness is the exact objective of its candidate.
    xs = np.array([c.x for c in r.rescored])
    common = {k: SHORT[k] for k in ("steps", "max_time", "seed")}
    exact = walking_objective(xs, physics="accurate", early_stop=False, **common)
    assert exact.tolist() == [c.fun for c in r.rescored]
    # Without re-scoring the result is the search's best.
    plain = optimize(**SHORT | {"rescore_top": 0})
    assert plain.rescored == [] and plain.rescore_fun is None and plain.fun == plain.history.best[-1]
    st = plain.search_stats
    assert st["episodes"] == plain.nfev and sum(st["ends"].values()) == st["episodes"]
    assert 0 <= st["simulated_s"] <= st["full_length_s"] and 0.0 <= st["saved_share"] <= 1.0


class Halt(Exception):
    pass


def test_stop_after_k_generations_and_resume_gives_the_uninterrupted_result(tmp_path: Path) -> None:
    full = optimize(**SHORT | {"generations": 4})
    ck = tmp_path / "checkpoint.json"
    seen: list[int] = []

    def stop_after_two(record: cpgwalk.GenerationRecord) -> None:
        seen.append(record.generation)
        if record.generation == 1:
            raise Halt  # an exception from progress stops the run after the checkpoint is written

    with pytest.raises(Halt):
        optimize(**SHORT | {"generations": 4}, checkpoint=ck, progress=stop_after_two)
    assert seen == [0, 1]
    assert json.loads(ck.read_text())["run"]["generation"] == 2
    resumed = optimize(**SHORT | {"generations": 4}, checkpoint=ck, resume=ck)
    assert reproducible(resumed) == reproducible(full)
    # A resumed run with another set-up is refused, naming what differs.
    with pytest.raises(ValueError, match=r"`resume`.*ky"):
        optimize(**SHORT | {"generations": 4}, ky=200.0, resume=ck)
    with pytest.raises(FileNotFoundError):
        optimize(**SHORT, resume=tmp_path / "missing.json")
    # An unwritable checkpoint fails before the first generation.
    with pytest.raises(FileNotFoundError, match="no_such_dir"):
        optimize(**SHORT, checkpoint=tmp_path / "no_such_dir" / "checkpoint.json", progress=pytest.fail)


@pytest.mark.skipif(os.name != "posix", reason="SIGINT delivery")
def test_ctrl_c_stops_cleanly_with_the_best_so_far(python_ctrl_c: None) -> None:
    # The interrupt comes from the run's own progress (after generation 1), not a wall-clock timer, so a
    # loaded machine cannot let the whole run finish first.
    def interrupt_after_generation_1(p: cpgwalk.GenerationRecord) -> None:
        if p.generation == 1:
            os.kill(os.getpid(), signal.SIGINT)

    r = optimize(**SHORT | {"generations": 30}, progress=interrupt_after_generation_1)
    assert r.stop_reason == "stopped"
    assert r.nit == 2
    assert r.fun in [c.search_fun for c in r.rescored]
    assert r.rescored[0].search_fun == r.history.best[-1]
    assert math.isfinite(r.fun)


def test_a_short_walking_optimization_improves_over_its_first_generation() -> None:
    """Recorded (seed 0, population 6, 5 generations, 6-step episodes around sec3.2): best per generation
    12960, 6777, 6777, 6777, 6777; sec3.2 itself scores 23967 (the Rust test optimize_improves agrees)."""
    r = optimize(population=6, generations=5, seed=0, **SEC32)
    print("best per generation:", np.round(r.history.best).tolist(), "x:", np.round(r.x, 3).tolist())
    assert r.fun < r.history.best[0]
    assert np.all(np.diff(r.history.best) <= 0)


def test_an_objective_failure_gets_the_documented_penalty() -> None:
    # Feedback gains that overflow the oscillator: every episode ends in a numerical failure.
    bounds = {k: (1e307, 1e308) for k in ("k1", "k2", "k3")}
    # (On the accurate profile and with the ideal sensor, whose readings reach the gains at once: on the fast
    # profile, or with the FSR's 10 ms response, some of these thrash and fall before the state overflows.)
    ideal = EpisodeOptions(fsr_time_constant=0.0, fsr_saturation=0.0)
    r = optimize(
        names=("k1", "k2", "k3"),
        bounds=bounds,
        population=3,
        generations=2,
        steps=3,
        max_time=3.0,
        physics="accurate",
        rescore_top=0,
        options=ideal,
    )
    assert [e.end_reason for e in r.episodes] == ["numerical_failure"]
    # kx / 0.01 m/s + ky sum|Perr| + 2 BP (cpg_core::fitness)
    expected = 500.0 / 0.01 + 100.0 * r.metrics["perr_sum"] + 2 * 1e5
    assert r.fun == pytest.approx(expected, rel=1e-12)
    f = walking_objective(
        np.full((2, 3), 5e307),
        names=("k1", "k2", "k3"),
        bounds=bounds,
        steps=3,
        max_time=3.0,
        physics="accurate",
        options=ideal,
    )
    assert np.all(f >= 500.0 / 0.01 + 2e5)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"names": ("ax", "speed")}, ValueError, r"`names`.*speed"),
        ({"names": ("ax", "ax")}, ValueError, r"twice"),
        ({"bounds": {"ax": (3.0, 3.0)}}, ValueError, r"bounds\[ax\].*lo < hi"),
        ({"bounds": {"ax": (5.0, 2.0)}}, ValueError, r"bounds\[ax\].*lo < hi"),
        ({"bounds": {"k1": (math.nan, 0.1)}}, ValueError, r"bounds\[k1\].*finite"),
        ({"bounds": {"zc": (19.0, 30.0)}}, ValueError, r"bounds\[zc\].*reach"),
        ({"bounds": {"speed": (0.0, 1.0)}}, ValueError, r"`bounds`.*speed"),
        ({"names": ("ax",), "bounds": {"ay": (2.0, 3.0)}}, ValueError, r"bounds\[ay\].*not among"),
        ({"bounds": {"ax": 3.0}}, ValueError, r"bounds\[ax\].*pair"),
        ({"population": 0}, ValueError, r"`population`"),
        ({"generations": 0}, ValueError, r"`generations`"),
        ({"population": -1}, ValueError, r"`population`"),
        ({"episodes_per_candidate": 0}, ValueError, r"`episodes_per_candidate`"),
        ({"bits": 0}, ValueError, r"`bits`"),
        ({"kx": math.nan}, ValueError, r"`kx`"),
        ({"steps": 0}, ValueError, r"`steps`"),
        ({"params": "run"}, ValueError, r"preset"),
        ({"qea_options": {"delta": -1.0}}, ValueError, r"`delta`"),
        ({"qea_options": {"speed": 1}}, TypeError, r"unknown QEA option `speed`"),
    ],
)
def test_bad_input_is_refused_naming_it(kwargs: dict[str, Any], error: type[Exception], match: str) -> None:
    with pytest.raises(error, match=match) as excinfo:
        optimize(**SHORT | kwargs)
    assert isinstance(excinfo.value, cpgwalk.CpgwalkError)


def test_walking_objective_checks_its_rows() -> None:
    with pytest.raises(ValueError, match=r"x\[1, a_tau\]"):
        x = np.tile([4.0, 5.0, 0.9, 19.8, 1.4, -0.1, -0.05, -0.4], (2, 1))
        x[1, 4] = math.nan
        walking_objective(x, steps=3, max_time=3.0)
    with pytest.raises(ValueError, match=r"x\[0, ax\].*bounds"):
        walking_objective([[10.0]], names=("ax",), steps=3)
    with pytest.raises(ValueError, match=r"`x`.*\(n, 8\)"):
        walking_objective(np.zeros((2, 3)), steps=3)
    assert walking_objective(np.zeros((0, 1)), names=("ax",)).shape == (0,)


@settings(max_examples=40, deadline=None)
@given(
    lo=st.floats(allow_nan=True, allow_infinity=True),
    hi=st.floats(allow_nan=True, allow_infinity=True),
    name=st.sampled_from(cpgwalk.PARAM_NAMES),
)
def test_any_bounds_are_accepted_or_refused_cleanly(lo: float, hi: float, name: str) -> None:
    try:
        out = walking_objective(np.zeros((0, 1)), names=(name,), bounds={name: (lo, hi)})
    except ValueError as exc:
        assert f"bounds[{name}]" in str(exc)
    else:
        assert out.shape == (0,)
        assert math.isfinite(lo) and math.isfinite(hi) and lo < hi


def test_the_result_is_re_evaluated_on_fresh_seeds(tmp_path: Path) -> None:
    r = optimize(**SHORT | {"rescore_top": 1, "reevaluate": 3})
    fresh = [e.seed for e in r.reevaluation_episodes]
    assert fresh == [SHORT["seed"] + 2**32 + i for i in range(3)]
    assert not set(fresh) & set(r.settings["episode_seeds"])
    # The re-evaluated fitness is the exact objective on those seeds (accurate physics, full episodes).
    common = {k: SHORT[k] for k in ("steps", "max_time")}
    exact = walking_objective(
        r.x[None, :], seed=fresh[0], episodes_per_candidate=3, physics="accurate", early_stop=False, **common
    )
    assert exact[0] == r.reevaluation_fun
    fell = [e.end_reason in ("fall", "falling") for e in r.reevaluation_episodes]
    assert r.reevaluation_fall_rate == sum(fell) / 3
    saved = json.loads(Path(r.save(tmp_path / "best.json")).read_text())
    assert saved["reevaluation"]["fun"] == r.reevaluation_fun and saved["settings"]["reevaluate"] == 3
    assert [e["seed"] for e in saved["reevaluation"]["episodes"]] == fresh
    # Off by default.
    assert optimize(**SHORT | {"rescore_top": 0}).reevaluation_fun is None


@pytest.fixture
def python_ctrl_c():
    """Python's own Ctrl-C handler for the test: a test runner started in the background by a
    non-interactive shell inherits SIGINT ignored, and then no KeyboardInterrupt is ever raised."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


def test_the_re_scoring_may_take_more_episodes_than_the_search() -> None:
    r = optimize(**SHORT | {"rescore_top": 2, "episodes_per_candidate": 2}, rescore_episodes=4)
    assert all([e.seed for e in c.episodes] == [5, 6, 7, 8] for c in r.rescored)
    assert [e.seed for e in r.episodes] == [5, 6]  # the result's own episodes stay the search's
    assert r.settings["rescore_episodes"] == 4
    common = {k: SHORT[k] for k in ("steps", "max_time")}
    exact = walking_objective(
        np.array([c.x for c in r.rescored]),
        physics="accurate",
        early_stop=False,
        seed=5,
        episodes_per_candidate=4,
        **common,
    )
    assert exact.tolist() == [c.fun for c in r.rescored]
    with pytest.raises(ValueError, match="rescore_episodes"):
        optimize(**SHORT, rescore_episodes=0)
