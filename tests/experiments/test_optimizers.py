"""The optimizer study (``cpgwalk.experiments.optimizers``) at a tiny size: it writes every run and the report, the
report's numbers are those of the run records, a study stopped mid-run resumes to the uninterrupted result,
finished runs are skipped, another configuration is refused; and the statistics it reports, on known values."""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from cpgwalk import walking_objective
from cpgwalk.cli import main
from cpgwalk.exceptions import InvalidParameterError, MissingExtraError
from cpgwalk.experiments import optimizers as study
from cpgwalk.experiments.common import read_csv
from cpgwalk.experiments.stats import holm, wilcoxon_paired, wilson_interval
from cpgwalk.sim import EpisodeOptions

pytest.importorskip("scipy")

#: Two optimizers, budgets of one and two generations of 4 candidates (K = 1), 2-step episodes.
TINY = study.Config(
    optimizers=("random", "cmaes"),
    budgets=(4, 8),
    seeds=(2, 1),
    episodes_per_candidate=1,
    steps=2,
    max_time=2.0,
    rescore_top=1,
    reevaluate=1,
    population=4,
)


def tiny(out: Path, **changes: Any) -> study.Config:
    """The tiny study into ``out``, with ``changes``."""
    return dataclasses.replace(TINY, out=out, **changes)


KEYS = ["random-4-s0", "cmaes-4-s0", "random-4-s1", "cmaes-4-s1", "random-8-s0", "cmaes-8-s0"]


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> study.StudyResult:
    out = tmp_path_factory.mktemp("study")
    return study.run(tiny(out))


def _json(path: Path) -> dict[str, Any]:
    return json.loads(path.read_text(encoding="utf-8"))  # type: ignore[no-any-return]


def _best(out: Path, key: str) -> dict[str, Any]:
    return _json(out / study.RUNS_DIR / key / study.BEST_JSON)


def test_the_study_writes_every_run_and_the_report(finished: study.StudyResult) -> None:
    out = finished.out
    assert finished.finished == KEYS and finished.skipped == [] and not finished.stopped
    for name in (study.RUNS_CSV, study.README_MD, study.TIME_TO_TARGET_PNG, study.CONVERGENCE_PNG, "config.json"):
        assert (out / name).exists(), name
    assert (out / study.TIME_TO_TARGET_PNG).read_bytes()[:4] == b"\x89PNG"
    for key in KEYS:
        for name in (study.BEST_JSON, study.RECORD_JSON, study.CHECKPOINT_JSON):
            assert (out / study.RUNS_DIR / key / name).exists(), (key, name)
    assert _json(out / "config.json")["budgets"] == [4, 8]


def test_runs_csv_and_readme_hold_the_numbers_of_the_run_records(finished: study.StudyResult) -> None:
    out = finished.out
    rows = {f"{r['optimizer']}-{r['budget']}-s{r['seed']}": r for r in read_csv(out / study.RUNS_CSV)}
    assert sorted(rows) == sorted(KEYS)
    for key, row in rows.items():
        best = _best(out, key)
        rec = _json(out / study.RUNS_DIR / key / study.RECORD_JSON)
        ree = best["reevaluation"]
        assert float(row["search_fun"]) == best["fun"]
        assert float(row["reevaluation_fun"]) == ree["fun"]
        assert float(row["fall_rate"]) == ree["fall_rate"]
        assert float(row["mean_speed_m_s"]) == ree["metrics"]["mean_speed"]
        assert float(row["perr_sum_m"]) == ree["metrics"]["perr_sum"]
        assert int(row["nfev"]) == best["nfev"] <= int(row["budget"])
        assert int(row["search_episodes"]) == best["nfev"] * 1
        reached = [n for n, b in zip(rec["history"]["nfev"], rec["history"]["best"], strict=True) if b <= rec["target"]]
        assert row["episodes_to_target"] == (str(reached[0]) if reached else "")
    text = (out / study.README_MD).read_text(encoding="utf-8")
    assert "Finished runs: 6 of 6." in text
    for opt in ("random", "cmaes"):
        funs = [_best(out, f"{opt}-4-s{s}")["reevaluation"]["fun"] for s in (0, 1)]
        q1, q2, q3 = np.percentile(funs, [25, 50, 75])
        assert f"| {opt} | 2 | {q2:.0f} [{q1:.0f}, {q3:.0f}] |" in text
    from scipy.stats import wilcoxon  # type: ignore[import-untyped]

    d = [
        _best(out, f"random-4-s{s}")["reevaluation"]["fun"] - _best(out, f"cmaes-4-s{s}")["reevaluation"]["fun"]
        for s in (0, 1)
    ]
    p = float(wilcoxon(d).pvalue)
    assert f"| random | cmaes | 2 | {np.median(d):.0f} | {p:.3g} | {p:.3g} |" in text
    total = sum(float(r["wall_s"]) for r in rows.values())
    assert f"Wall time of the runs: {total:.0f} s" in text
    assert "cpgwalk experiment optimizers --ray --out docs/results/optimizers" in text


def test_the_target_is_the_walk_presets_fitness_on_generation_0s_seeds(finished: study.StudyResult) -> None:
    walk = study.walk_vector()
    assert walk.tolist() == [4.0, 5.0, 0.9, 19.8, 1.4, -0.1, -0.05, -0.4]  # cm for ax, ay, az, zc
    for seed in (0, 1):
        f = walking_objective(
            walk[None, :],
            seed=seed * study.SEED_STRIDE,
            steps=2,
            max_time=2.0,
            options=EpisodeOptions(perturbations="trials"),
        )[0]
        rec = _json(finished.out / study.RUNS_DIR / f"cmaes-4-s{seed}" / study.RECORD_JSON)
        assert rec["target"] == f and rec["run_seed"] == seed * study.SEED_STRIDE


def test_the_smaller_budgets_run_is_the_start_of_the_larger_one(finished: study.StudyResult) -> None:
    for opt in ("random", "cmaes"):
        small = _json(finished.out / study.RUNS_DIR / f"{opt}-4-s0" / study.RECORD_JSON)["history"]
        large = _json(finished.out / study.RUNS_DIR / f"{opt}-8-s0" / study.RECORD_JSON)["history"]
        assert large["best"][: len(small["best"])] == small["best"]


def _same_result(a: Path, b: Path, key: str) -> None:
    """The run ``key`` of two studies gave the same result bit for bit (``search_stats`` counts only the last
    session's episodes, the wall time is the clock's)."""
    ba, bb = _best(a, key), _best(b, key)
    ba.pop("search_stats"), bb.pop("search_stats")
    assert ba == bb, key
    ra, rb = (_json(p / study.RUNS_DIR / key / study.RECORD_JSON) for p in (a, b))
    ra.pop("wall_s"), rb.pop("wall_s")
    assert ra == rb, key


class _Stop(Exception):
    pass


def test_a_study_stopped_mid_run_resumes_it_and_skips_the_finished(
    finished: study.StudyResult, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    config = tiny(tmp_path)

    def stop_in_the_last_run(run: study.Run, record: Any) -> None:
        if run.key == "cmaes-8-s0" and record.generation == 0:
            raise _Stop

    with pytest.raises(_Stop):
        study.run(config, on_generation=stop_in_the_last_run)
    last = tmp_path / study.RUNS_DIR / "cmaes-8-s0"
    assert (last / study.CHECKPOINT_JSON).exists() and not (last / study.BEST_JSON).exists()
    assert not (tmp_path / study.README_MD).exists()
    calls: list[dict[str, Any]] = []
    real = study._optimize

    def counting(**kwargs: Any) -> Any:
        calls.append(kwargs)
        return real(**kwargs)

    monkeypatch.setattr(study, "_optimize", counting)
    resumed = study.run(config)
    assert [c["resume"] for c in calls] == [last / study.CHECKPOINT_JSON]
    assert resumed.finished == ["cmaes-8-s0"] and resumed.skipped == KEYS[:-1]
    for key in KEYS:
        _same_result(finished.out, tmp_path, key)


def test_ctrl_c_leaves_the_run_unfinished_and_stops_the_study(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    config = tiny(tmp_path, budgets=(4,), seeds=(1,))
    real = study._optimize

    class Stopped:  # what cpgwalk.optimize returns after Ctrl-C: the best so far, stop_reason "stopped"
        def __init__(self, result: Any) -> None:
            self._result = result
            self.stop_reason = "stopped"

        def __getattr__(self, name: str) -> Any:
            return getattr(self._result, name)

    monkeypatch.setattr(study, "_optimize", lambda **kw: Stopped(real(**kw)))
    stopped = study.run(config)
    assert stopped.stopped and stopped.report is None and stopped.finished == []
    assert not (tmp_path / study.RUNS_DIR / "random-4-s0" / study.BEST_JSON).exists()
    assert not (tmp_path / study.RUNS_DIR / "cmaes-4-s0").exists()  # the study stopped there
    monkeypatch.setattr(study, "_optimize", real)
    done = study.run(config)
    assert done.finished == ["random-4-s0", "cmaes-4-s0"] and done.report is not None


def test_another_configuration_is_refused_and_threads_are_free(finished: study.StudyResult) -> None:
    config = tiny(finished.out)
    with pytest.raises(InvalidParameterError, match=r"reevaluate = 1 there, 2 here"):
        study.run(dataclasses.replace(config, reevaluate=2))
    with pytest.raises(InvalidParameterError, match=r"episodes_per_candidate = 1 there, 2 here"):
        study.run(dataclasses.replace(config, episodes_per_candidate=2))
    again = study.run(dataclasses.replace(config, threads=1))  # changes no result: every run is skipped
    assert again.finished == [] and again.skipped == KEYS


def test_a_study_may_be_resumed_at_another_size_reusing_its_runs(finished: study.StudyResult, tmp_path: Path) -> None:
    out = tmp_path / "copy"
    shutil.copytree(finished.out, out)
    smaller = study.run(tiny(out, budgets=(4,), seeds=(1,)))
    assert smaller.finished == [] and smaller.skipped == ["random-4-s0", "cmaes-4-s0"]
    assert _json(out / "config.json")["budgets"] == [4]
    assert len(read_csv(out / study.RUNS_CSV)) == 2  # the report covers the runs of the size asked for
    assert "Finished runs: 2 of 2." in (out / study.README_MD).read_text(encoding="utf-8")


def test_the_command_rewrites_the_report_and_names_a_changed_field(
    finished: study.StudyResult, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "copy"
    shutil.copytree(finished.out, out)
    (out / study.README_MD).unlink()
    assert main(["experiment", "optimizers", "--report", "--out", str(out)]) == 0
    assert (out / study.README_MD).read_text(encoding="utf-8") == (finished.out / study.README_MD).read_text(
        encoding="utf-8"
    ).replace(str(finished.out), str(out))
    capsys.readouterr()
    argv = ["experiment", "optimizers", "--optimizers", "random", "cmaes", "--budgets", "4", "8", "--seeds", "2", "1"]
    argv += ["--episodes-per-candidate", "1", "--steps", "3", "--max-time", "2", "--rescore-top", "1"]
    argv += ["--reevaluate", "1", "--population", "4", "--out", str(out)]
    assert main(argv) == 2
    assert "steps = 2 there, 3 here" in capsys.readouterr().err


def test_invalid_configurations_are_named() -> None:
    with pytest.raises(InvalidParameterError, match="one count per budget"):
        study.check(study.Config(seeds=(10,)))
    with pytest.raises(InvalidParameterError, match="'pso'"):
        study.check(study.Config(optimizers=("qea", "pso")))
    with pytest.raises(InvalidParameterError, match="reevaluate"):
        study.check(study.Config(reevaluate=0))


def test_the_default_study_is_the_issues_size() -> None:
    c = study.Config()
    assert c.optimizers == ("qea", "cmaes", "ga", "random")
    assert dict(zip(c.budgets, c.seeds, strict=True)) == {1000: 10, 4000: 5}
    assert (c.episodes_per_candidate, c.seed_schedule, c.reevaluate, c.rescore_top) == (4, "generation", 20, 3)
    kw = study.optimize_kwargs(c, study.Run("qea", 1000, 3))
    assert kw["max_evaluations"] == 250 and kw["generations"] > 250 and kw["seed"] == 3 * study.SEED_STRIDE


# --- the statistics ----------------------------------------------------------------------------------------


def test_wilson_interval_matches_the_textbook_values() -> None:
    lo, hi = wilson_interval(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-4)


def test_holm_on_a_known_example() -> None:
    # sorted 0.005 x 4 = 0.02, 0.01 x 3 = 0.03, 0.03 x 2 = 0.06, 0.04 x 1 = 0.04 -> kept monotone: 0.06
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.5, 0.9]) == [1.0, 1.0]
    out = holm([math.nan, 0.02])
    assert math.isnan(out[0]) and out[1] == 0.02


def test_wilcoxon_paired_on_known_samples() -> None:
    t = wilcoxon_paired([2.0, 4.0, 6.0, 8.0, 10.0], [1.0, 2.0, 3.0, 4.0, 5.0])
    assert (t.n, t.median_difference) == (5, 3.0)
    assert t.p == pytest.approx(2 / 2**5)  # every difference positive: the smallest exact p at 5 pairs
    assert wilcoxon_paired([1.0, 2.0], [1.0, 2.0]).p == 1.0
    assert math.isnan(wilcoxon_paired([], []).p)


def test_wilcoxon_without_scipy_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "scipy.stats", None)
    with pytest.raises(MissingExtraError, match=r"cpgwalk\[optimizers\]"):
        wilcoxon_paired([1.0, 2.0, 4.0], [0.0, 0.0, 0.0])


def test_a_stopped_studys_report_shows_an_optimizer_without_runs_at_a_budget(
    finished: study.StudyResult, tmp_path: Path
) -> None:
    """A study stopped before an optimizer's first run at a budget still reports: that row reads 0 runs and
    dashes, and its pairs have no test (before, the fall rate divided by zero)."""
    out = tmp_path / "partial"
    shutil.copytree(finished.out, out)
    (out / study.RUNS_DIR / "cmaes-8-s0" / study.BEST_JSON).unlink()
    text = study.report(out).text
    assert "Finished runs: 5 of 6" in text
    assert "| cmaes | 0 | - | - | - | - | - | - | - |" in text
    assert "| random | cmaes | 0 | n/a | n/a | n/a |" in text
