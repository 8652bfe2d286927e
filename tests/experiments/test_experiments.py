"""The paper's experiments as functions: outputs written, summaries computed from the CSVs, verdicts judged.

Tiny sizes (a few trials, short episodes, 1-2 generations): what is tested is the experiment machinery and
that every number in a summary is what its CSV gives, not the gaits.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import cpgwalk
from cpgwalk import experiments
from cpgwalk.experiments import common, fig3, fig4, fig5, sec34
from cpgwalk.experiments.stats import mean_ci, paired_difference, t_quantile, welch_difference

#: Two-sided 95 % Student t critical values (printed tables).
T_TABLE = {1: 12.7062, 2: 4.3027, 3: 3.1824, 4: 2.7764, 9: 2.2622, 19: 2.0930, 29: 2.0452, 100: 1.9840}
PNG = b"\x89PNG\r\n\x1a\n"


def _read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def _table_cell(summary: str, first_cells: list[str], column: str) -> tuple[float, float]:
    """The ``mean ± half`` of ``column`` in the markdown table row starting with ``first_cells``."""
    lines = summary.splitlines()
    for i, line in enumerate(lines):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[: len(first_cells)] == first_cells:
            header = [c.strip() for c in lines[_header_of(lines, i)].strip().strip("|").split("|")]
            m = re.fullmatch(r"(-?[\d.]+) ± ([\d.]+)", cells[header.index(column)])
            assert m, cells
            return float(m[1]), float(m[2])
    raise AssertionError(f"no row {first_cells} in the summary")


def _header_of(lines: list[str], i: int) -> int:
    while not lines[i - 1].startswith("|---"):
        i -= 1
    return i - 2


@pytest.mark.parametrize("df", sorted(T_TABLE))
def test_t_quantile_matches_the_printed_table(df: int) -> None:
    assert t_quantile(0.95, df) == pytest.approx(T_TABLE[df], abs=1e-4)


def test_mean_ci_and_welch_by_hand() -> None:
    x = [1.0, 2.0, 4.0]
    ci = mean_ci(x)
    half = 4.302653 * np.std(x, ddof=1) / math.sqrt(3)
    assert (ci.mean, ci.lo, ci.hi) == pytest.approx((7 / 3, 7 / 3 - half, 7 / 3 + half))
    assert math.isnan(mean_ci([1.0]).lo) and mean_ci([]).n == 0
    # Welch with a constant sample: the interval is the other sample's t interval, shifted.
    d = welch_difference(x, [0.0, 0.0, 0.0])
    assert d.df == 2 and (d.lo, d.hi) == pytest.approx((ci.lo, ci.hi))
    assert welch_difference([15, 15], [15, 15]).df == 0


def test_paired_difference_by_hand() -> None:
    a, b = [3.0, 5.0, 4.0], [1.0, 4.0, 2.0]  # differences 2, 1, 2
    d = paired_difference(a, b)
    half = 4.302653 * np.std([2.0, 1.0, 2.0], ddof=1) / math.sqrt(3)
    assert d.paired and d.df == 2 and (d.diff, d.lo, d.hi) == pytest.approx((5 / 3, 5 / 3 - half, 5 / 3 + half))
    same = paired_difference([1.0, 2.0], [1.0, 2.0])
    assert same.df == 0 and (same.lo, same.hi) == (0.0, 0.0)
    with pytest.raises(ValueError, match="equal lengths"):
        paired_difference([1.0], [1.0, 2.0])


def test_paired_claim_identical_runs_is_no_difference() -> None:
    rows = [{"group": g, "run": str(r), "m": str(v)} for g in ("A", "B") for r, v in enumerate([1.0, 5.0, 3.0])]
    claim = common.Claim("A beats B", "m", "m", {"group": "A"}, {"group": "B"}, "run", True)
    assert common.judge(rows, claim).outcome == "no difference"
    # unpaired, the same data only shows overlapping samples
    assert common.judge(rows, dataclasses.replace(claim, paired=False)).outcome == "not resolved"


@pytest.mark.parametrize(
    ("high", "low", "outcome"),
    [
        ([5.0, 5.2, 5.1, 4.9, 5.3], [1.0, 1.1, 0.9, 1.2, 0.8], "holds"),
        ([1.0, 1.1, 0.9, 1.2, 0.8], [5.0, 5.2, 5.1, 4.9, 5.3], "reversed"),
        # 3 against 3 cannot reach p < 0.05 in a permutation test (the smallest p is 2 / C(6, 3) = 0.1)
        ([5.0, 5.2, 5.1], [1.0, 1.1, 0.9], "not resolved"),
        ([1.0, 3.0, 2.0], [2.0, 1.0, 3.0], "not resolved"),
        ([15.0, 15.0], [15.0, 15.0], "no difference"),
    ],
)
def test_judge_outcomes(high: list[float], low: list[float], outcome: str) -> None:
    rows = [{"group": "g", "condition": "a", "m": str(v)} for v in high]
    rows += [{"group": "g", "condition": "b", "m": str(v)} for v in low]
    claim = common.Claim("a beats b", "m", "m", {"condition": "a"}, {"condition": "b"})
    v = common.judge(rows, claim)
    assert v.outcome == outcome
    assert "a beats b" in v.sentence()


def test_numbers_keep_four_significant_digits() -> None:
    got = [common.fmt_num(x) for x in (15.0, 0.0712345, -0.0041234, 0.0)]
    assert got == ["15.000", "0.07123", "-0.004123", "0.000"]
    assert common.fmt_ci(mean_ci([0.004, 0.005, 0.006])) == "0.005000 ± 0.002484"


def test_registry_lists_the_papers_experiments_and_the_survival_curves() -> None:
    names = ["fig3", "fig4", "fig5", "sec34", "robustness", "survival", "pushes", "phases", "transport"]
    assert list(experiments.EXPERIMENTS) == names
    for name, e in experiments.EXPERIMENTS.items():
        assert e.name == name and e.summary and callable(e.run)
    with pytest.raises(ValueError, match="fig3, fig4, fig5, sec34, robustness, survival, pushes, phases, transport"):
        experiments.get("fig6")


def _check_outputs(result: common.Result) -> list[dict[str, str]]:
    for role, path in result.files.items():
        assert path.is_file() and path.stat().st_size > 0, role
    assert result.files["figure"].read_bytes()[:8] == PNG
    rows = _read(result.files["trials"])
    assert rows == [dict(r) for r in result.rows]
    summary = result.files["summary"].read_text()
    assert summary == result.summary
    for v in result.verdicts:
        assert v.sentence() in summary
    return rows


def test_fig3_outputs_and_the_summary_recomputed_from_the_csv(tmp_path: Path) -> None:
    config = fig3.Config(trials=3, steps=2, max_time=2.0, seed=5, out=tmp_path / "fig3")
    result = fig3.run(config)
    rows = _check_outputs(result)
    # one row per trial and condition, the paper's total steps and the seeds shared by the conditions
    assert len(rows) == 2 * 2 * 3
    assert {(r["group"], r["condition"]) for r in rows} == {
        (g, c) for g in ("sec3.1", "walk") for c in ("lateral on", "lateral off")
    }
    for r in rows:
        # the paper's total steps from contact (what the robot did), beside the sole sensors' own count
        assert int(r["total_steps"]) == min(int(float(r["contact_steps"])), 2)
        assert int(r["sensor_steps"]) == int(float(r["steps"]))
        assert r["lateral"] == ("1" if r["condition"] == "lateral on" else "0")
        assert float(r["perr_mean_m"]) >= 0.0 and "mean_speed" in r
    assert sorted({int(r["seed"]) for r in rows}) == [5, 6, 7]
    # recompute one mean and 95 % CI from the CSV by hand and find it in summary.md
    summary = (tmp_path / "fig3" / "summary.md").read_text()
    for gait, cond, col, heading in [
        ("walk", "lateral off", "perr_mean_m", "lateral error per tick (m)"),
        ("sec3.1", "lateral on", "perr_sum", "lateral error sum (m)"),
    ]:
        x = np.array([float(r[col]) for r in rows if r["group"] == gait and r["condition"] == cond])
        mean, half = x.mean(), T_TABLE[2] * x.std(ddof=1) / math.sqrt(x.size)
        got_mean, got_half = _table_cell(summary, [gait, cond, "3"], heading)
        tol = 0.6 * 10 ** -common.decimals(mean, half)  # both printed to the decimals of the larger
        assert got_mean == pytest.approx(mean, abs=tol) and got_half == pytest.approx(half, abs=tol)
    assert "cpgwalk experiment fig3 --trials 3 --seed 5" in summary
    assert len(result.verdicts) == 6


def test_report_is_a_function_of_the_csv_alone(tmp_path: Path) -> None:
    out = tmp_path / "fig4"
    first = fig4.run(fig4.Config(trials=2, steps=1, max_time=1.0, out=out))
    assert {r["condition"] for r in first.rows} == {"feedback on", "feedback off"}
    # edit the CSV: one trial's lateral error; the rewritten summary follows it
    rows = _read(out / "trials.csv")
    target = [r for r in rows if r["group"] == "sec3.2" and r["condition"] == "feedback on"]
    target[0]["perr_mean_m"] = "0.010"
    target[1]["perr_mean_m"] = "0.012"
    common.write_csv(out / "trials.csv", rows)
    again = fig4.report(out)
    assert _table_cell(again.summary, ["sec3.2", "feedback on", "2"], "lateral error per tick (m)") == pytest.approx(
        (0.011, T_TABLE[1] * np.std([0.010, 0.012], ddof=1) / math.sqrt(2)), abs=6e-6
    )
    verdict = next(v for v in again.verdicts if v.claim.metric == "perr_mean_m" and "sec3.2" in v.claim.text)
    assert verdict.difference.b.mean == pytest.approx(0.011)


def test_bad_sizes_are_refused_by_name(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="trials must be an integer >= 2, got 1"):
        fig3.run(fig3.Config(trials=1, out=tmp_path))
    with pytest.raises(ValueError, match="runs must be an integer >= 2"):
        fig5.run(fig5.Config(runs=1, out=tmp_path))
    with pytest.raises(ValueError, match="kys"):
        fig5.run(fig5.Config(kys=(200.0, 100.0), out=tmp_path))
    with pytest.raises(ValueError, match="preset"):
        fig3.run(fig3.Config(trials=2, gaits=("nope",), out=tmp_path))


def test_fig5_optimizes_each_ky_and_summarizes_over_runs(tmp_path: Path) -> None:
    out = tmp_path / "fig5"
    config = fig5.Config(runs=2, generations=2, population=2, trials=2, steps=2, max_time=2.0, out=out)
    result = fig5.run(config)
    rows = _check_outputs(result)
    runs, history = _read(out / "runs.csv"), _read(out / "history.csv")
    assert [(r["ky"], r["run"]) for r in runs] == [("100.0", "0"), ("100.0", "1"), ("200.0", "0"), ("200.0", "1")]
    assert len(history) == 4 * 2 and len(rows) == 4 * 2
    assert all(int(r["seed"]) >= 10_000 for r in rows)  # fresh seeds, none the optimizer used
    # each trial row carries its run's gait
    for r in rows:
        run = next(x for x in runs if x["group"] == r["group"] and x["run"] == r["run"])
        assert r["ax"] == run["ax"] and r["k3"] == run["k3"]
    # the per-ky speed is the mean over runs of the run means, with its t interval over the 2 runs
    a = [r for r in rows if r["ky"] == "100.0"]
    means = [np.mean([float(r["mean_speed"]) for r in a if r["run"] == k]) for k in ("0", "1")]
    got = _table_cell(result.summary, ["A: kx 500, ky 100", "2", "2"], "speed (m/s)")
    want = (np.mean(means), T_TABLE[1] * np.std(means, ddof=1) / math.sqrt(2))
    assert got == pytest.approx(want, abs=0.6 * 10 ** -common.decimals(*want))
    assert [(v.claim.unit, v.difference.paired) for v in result.verdicts] == [("run", True)] * 3
    record = json.loads((out / "provenance.json").read_text(encoding="utf-8"))
    assert record["settings"]["runs"] == 2 and record["optimization_wall_s_all_sessions"] > 0
    # the paper's two points, paired by seed, read off the sweep; the convergence over search episodes
    paper = result.summary.split("## The paper's two points")[1].split("##")[0]
    assert "| speed (m/s) | 2 |" in paper and "| slower |" in paper
    convergence = result.summary.split("## Convergence")[1].split("##")[0]
    assert convergence.count("| A: kx 500, ky 100 | 2 |") == 1 and "runs improved < 1 %" in convergence
    assert "runs improved < 1 % | - |" in convergence  # the QEA has no search distribution to measure
    assert "Wall time here:" in result.summary


def test_fig5_reads_the_cmaes_search_spread_from_its_checkpoints(tmp_path: Path) -> None:
    from cpgwalk.experiments import optruns

    c = fig5.Config(
        optimizer="cmaes", runs=2, generations=3, population=4, trials=2, steps=2, max_time=2.0, out=tmp_path
    )
    result = fig5.run(c)
    spreads = [optruns.final_spread(fig5.checkpoint_path(c, 100.0, r)) for r in (0, 1)]
    assert all(s is not None and s.shape == (8,) and 0 < s.max() < 1 for s in spreads)
    largest = sorted(float(s.max()) for s in spreads)
    row = next(line for line in result.summary.split("## Convergence")[1].splitlines() if "ky 100 |" in line)
    # the median [IQR] of two runs: their mean, between the two
    cell = row.rstrip(" |").rsplit("|", 1)[1].strip()
    assert cell.startswith(f"{np.mean(largest):.3f} [") and cell.endswith("]")
    assert optruns.final_spread(tmp_path / "nowhere.json") is None
    every = [optruns.final_spread(fig5.checkpoint_path(c, ky, r)) for ky in (100.0, 200.0) for r in (0, 1)]
    assert f"median largest spread of {np.median([s.max() for s in every]):.3f}" in result.summary
    assert "**Convergence test**: " in result.summary and " of 4 runs improved their best" in result.summary


def test_fig5_resumes_from_its_run_checkpoints_to_the_uninterrupted_result(tmp_path: Path) -> None:
    small = {"runs": 2, "population": 2, "trials": 2, "steps": 2, "max_time": 2.0}
    fig5.run(fig5.Config(generations=3, out=tmp_path / "whole", **small))
    # a sweep stopped after 2 generations of every run, then run again at the full size: it resumes each run
    fig5.run(fig5.Config(generations=2, out=tmp_path / "resumed", **small))
    assert sorted(p.name for p in (tmp_path / "resumed" / "runs").iterdir()) == [
        "ky100-r0.json",
        "ky100-r1.json",
        "ky200-r0.json",
        "ky200-r1.json",
    ]
    fig5.run(fig5.Config(generations=3, out=tmp_path / "resumed", **small))

    def strip(rows: list[dict[str, str]]) -> list[dict[str, str]]:
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]

    for name in ("runs.csv", "history.csv", "trials.csv"):
        whole, resumed = _read(tmp_path / "whole" / name), _read(tmp_path / "resumed" / name)
        assert strip(resumed) == strip(whole), name
    assert {r["generations"] for r in _read(tmp_path / "resumed" / "runs.csv")} == {"3"}


def test_sec34_optimizes_only_the_gains(tmp_path: Path) -> None:
    out = tmp_path / "sec34"
    config = sec34.Config(runs=1, generations=1, population=2, trials=2, steps=1, max_time=1.5, out=out)
    result = sec34.run(config)
    rows = _check_outputs(result)
    runs = _read(out / "runs.csv")
    assert runs[0]["optimized"] == "k1 k2 k3"
    found = {k: runs[0][k] for k in ("ax", "ay", "az", "a_tau")}
    assert {k: float(v) for k, v in found.items()} == {"ax": 2.0, "ay": 3.0, "az": 0.5, "a_tau": 4.0}
    zero = [r for r in rows if r["condition"] == "zero gains"]
    assert len(zero) == 2 and all(float(r[k]) == 0.0 for r in zero for k in ("k1", "k2", "k3"))
    assert math.isfinite(float(runs[0]["fitness_zero"])) and math.isfinite(float(runs[0]["fitness_preset"]))
    assert "stably" in result.summary


def test_sec34_varies_an_assumption_in_the_search_and_in_every_trial(tmp_path: Path) -> None:
    from cpgwalk.experiments import stability

    small = {"runs": 1, "generations": 1, "population": 2, "trials": 2, "steps": 1, "max_time": 1.5}
    changed = sec34.Config(
        **small, gait_changes=(("beta", 3.0),), option_changes=(("friction", 0.6),), out=tmp_path / "changed"
    )
    rows = _read(sec34.run(changed).files["trials"])
    assert {r["beta"] for r in rows} == {"3.0"} and {r["friction"] for r in rows} == {"0.6"}
    runs = _read(tmp_path / "changed" / "runs.csv")
    as_is = _read(sec34.run(sec34.Config(**small, out=tmp_path / "as-is")).files["runs"])
    assert runs[0]["fitness"] != as_is[0]["fitness"]  # the search ran on the changed robot too
    # in the stability grid a Sec. 3.4 cell keeps its own optimization seeds and time limit
    cell = stability.cell_config(stability.Config(trials=20), "sec34", stability.ASSUMPTIONS[0])
    assert (cell.seed, cell.max_time, cell.trials) == (sec34.Config().seed, sec34.Config().max_time, 20)
    assert cell.gait_changes == (("beta", 2.0),)


def test_fig5_varies_an_assumption_in_the_search_and_in_every_trial(tmp_path: Path) -> None:
    from cpgwalk.experiments import fig5

    small = {"kys": (100.0, 200.0), "runs": 2, "generations": 1, "population": 2, "trials": 2, "steps": 1}
    small |= {"max_time": 1.5, "episodes_per_candidate": 1, "rescore_top": 1}
    changed = fig5.Config(
        **small,
        gait_changes=(("beta", 3.0),),
        gait_scales=(("ay", 4.0 / 3.0),),
        option_changes=(("friction", 0.6),),
        out=tmp_path / "changed",
    )
    rows = _read(fig5.run(changed).files["trials"])
    assert {r["beta"] for r in rows} == {"3.0"} and {r["friction"] for r in rows} == {"0.6"}
    # the search box is centred on the changed gait, and the search's episodes run on the changed ground
    kw = fig5.search_kwargs(changed, 100.0)
    walk_ay = cpgwalk.WalkParams.preset("walk").ay
    assert kw["bounds"]["ay"] == pytest.approx((walk_ay, min(walk_ay * 4 / 3 * 1.25, 8.0)))
    assert kw["params"].beta == 3.0 and kw["options"].friction == 0.6
    # without changes the search is the committed one's: the preset by name, the optimizer's own options
    plain = fig5.search_kwargs(fig5.Config(**small), 100.0)
    assert plain["params"] == "walk" and plain["options"] == cpgwalk.EpisodeOptions(perturbations="trials")


def test_the_fig5_cells_reuse_the_committed_searches_when_they_are_the_same(tmp_path: Path) -> None:
    from cpgwalk.experiments import fig5, stability

    small = {"kys": (100.0, 200.0), "runs": 2, "generations": 2, "population": 2, "trials": 2, "steps": 1}
    small |= {"max_time": 1.5, "episodes_per_candidate": 1, "rescore_top": 1}
    committed = fig5.run(fig5.Config(**small, out=tmp_path / "fig5"))
    cell = fig5.Config(**small, out=tmp_path / "stability" / "cells" / "fig5-baseline-as_assumed")
    assert stability.reuse_fig5_searches(cell, tmp_path / "fig5") == 4
    assert sorted(p.name for p in (Path(cell.out) / "runs").iterdir()) == [
        "ky100-r0.json",
        "ky100-r1.json",
        "ky200-r0.json",
        "ky200-r1.json",
    ]
    again = fig5.run(cell)
    assert [r["fitness"] for r in _read(again.files["runs"])] == [r["fitness"] for r in _read(committed.files["runs"])]
    # other searches are not taken: another population, or a cell that already has its checkpoints
    other = dataclasses.replace(cell, population=3, out=tmp_path / "other")
    assert stability.reuse_fig5_searches(other, tmp_path / "fig5") == 0
    assert stability.reuse_fig5_searches(cell, tmp_path / "fig5") == 0
    # the grid's Fig. 5 cells: ky 100 against 200, 10 CMA-ES searches of 45 generations each
    grid = stability.Config()
    base = stability.cell_config(grid, "fig5", stability.BASELINE)
    assert (base.kys, base.runs, base.generations, base.optimizer, base.seed) == ((100.0, 200.0), 10, 45, "cmaes", 0)
    assert [v.key for v in stability.variations_of(grid, "fig5")] == list(stability.FIG5_VARIATIONS)
    with pytest.raises(cpgwalk.InvalidParameterError, match="fig5_variations"):
        stability.variations_of(dataclasses.replace(grid, fig5_variations=("beta-9",)), "fig5")


def test_wilson_intervals_are_the_textbook_values() -> None:
    from cpgwalk.experiments.stats import wilson_interval

    lo, hi = wilson_interval(5, 10)
    assert (round(lo, 4), round(hi, 4)) == (0.2366, 0.7634)
    assert wilson_interval(0, 20) == (0.0, pytest.approx(0.1611, abs=1e-4))
    assert wilson_interval(20, 20)[1] == 1.0


def test_the_half_survival_level_is_interpolated_between_levels() -> None:
    from cpgwalk.experiments.robustness import Point, half_survival
    from cpgwalk.experiments.stats import MeanCI

    def pt(level: float, falls: int) -> Point:
        return Point("g", "as is", "push", level, 10, falls, 0.0, 1.0, MeanCI(10, 10.0, 1.0, 9.0, 11.0))

    assert half_survival([pt(0, 0), pt(1, 2), pt(2, 8)]) == "1.5"
    assert half_survival([pt(0, 0), pt(1, 2)]) == "> 1"
    assert half_survival([pt(0, 6), pt(1, 9)]) == "<= 0"
    assert half_survival([pt(-2, 9), pt(0, 0), pt(1, 0)], -1) == "-1.11"
    assert half_survival([pt(0, 0), pt(1, 0)], -1) == "n/a"


def test_survival_curves_from_uncut_episodes(tmp_path: Path) -> None:
    from cpgwalk.experiments import survival

    pushed = common.Perturbations.named("trials", push_count=1, push_impulse=4.0, push_window=(1.0, 1.2))
    c = survival.Config(gaits=("walk",), trials=3, max_time=2.5, perturbations=pushed, out=tmp_path)
    result = survival.run(c)
    rows = result.rows
    assert {r["condition"] for r in rows} == {
        "as is",
        "lateral off",
        "feedback off",
        "as is + gyro x1",
        "lateral off + gyro x1",
        "feedback off + gyro x1",
    }
    assert {r["gyro_balance"] for r in rows if "gyro" in r["condition"]} == {"1.0"}
    assert {r["gyro_balance"] for r in rows if "gyro" not in r["condition"]} == {"0.0"}
    # each gyro condition against as is and against itself without the gyro: FSR only, gyro only, both, neither
    against = {(x.condition, x.against) for x in survival.comparisons(rows, survival.curves(rows))}
    assert ("feedback off + gyro x1", "feedback off") in against and ("as is + gyro x1", "as is") in against
    assert len(against) == 5 + 2
    # the 4 N s push at 1.0-1.2 s knocks every trial over before the limit: events at their end times
    fell = [r for r in rows if r["fell"] == "1"]
    assert fell and all(float(r["duration"]) < 2.5 for r in fell)
    assert all(r["end_reason"] in ("fall", "time_limit") for r in rows)  # no step limit cut them
    text = result.summary
    assert "## Time to fall" in text and "| walk | as is | 3 |" in text and "log-rank p" in text
    assert (tmp_path / "figure.png").stat().st_size > 0 and (tmp_path / "provenance.json").exists()
    assert survival.report(tmp_path).summary == text  # a function of the CSV alone


def test_pushes_by_direction_impulse_and_phase(tmp_path: Path) -> None:
    from cpgwalk.experiments import pushes

    c = pushes.Config(
        directions=("forward", "left"), impulses=(0.3, 4.0), phases=2, trials=2, push_at=2.0, max_time=3.5, out=tmp_path
    )
    result = pushes.run(c)
    rows = result.rows
    assert len(rows) == 2 * 2 * 2 * 2
    big = [r for r in rows if r["impulse"] == "4.0"]
    small = [r for r in rows if r["impulse"] == "0.3"]
    # a 4 N s push (40 N for 0.1 s on a 37.8 N robot) knocks it over every time; a 0.3 N s one never
    assert all(r["fell"] == "1" for r in big) and all(r["fell"] == "0" for r in small)
    # the velocity change is measured against the unpushed run of the same seed wherever the window fits
    assert all(math.isfinite(float(r["delta_v_along"])) for r in small)
    phases = [float(r["phase"]) for r in rows if r["phase"] not in ("", "nan")]
    assert phases and all(0.0 <= p < 1.0 for p in phases)
    assert float(rows[0]["kick_m_s"]) == pytest.approx(float(rows[0]["impulse"]) / 3.85)
    assert "## The impulse at which half the trials fall" in result.summary and "Playground" in result.summary
    assert pushes.report(tmp_path).summary == result.summary
    assert pushes.half_fall_impulse([(1.0, 0.0), (2.0, 1.0)]) == "1.50"
    assert pushes.half_fall_impulse([(1.0, 0.0), (2.0, 0.2)]) == "> 2"


def test_phase_lags_open_and_closed_loop(tmp_path: Path) -> None:
    from cpgwalk import WalkParams
    from cpgwalk.experiments import phases

    result = phases.run(phases.Config(gaits=("walk", "sec3.1"), trials=2, max_time=7.0, out=tmp_path))
    rows = result.rows
    walk_open = next(r for r in rows if r["group"] == "walk" and r["loop"] == "open")
    # the network alone: the period of the preset's commanded gait, and Z-COHY in phase by the weights
    assert float(walk_open["period"]) == pytest.approx(WalkParams.preset("walk").commanded_gait()["period"], rel=0.01)
    assert abs(float(walk_open["z_cohy_lag_deg"])) < 1.0
    closed = [r for r in rows if r["group"] == "walk" and r["loop"] == "closed"]
    assert len(closed) == 2 and all(math.isfinite(float(r["xz_lag_deg"])) for r in closed)
    # the commanded ankle follows the network: PLX-PLZ lags the oscillator's X-Z lag within a degree
    for r in closed:
        assert float(r["commanded_xz_lag_deg"]) == pytest.approx(float(r["xz_lag_deg"]), abs=1.0)
    assert "| walk | 0.760 |" in result.summary
    assert phases.report(tmp_path).summary == result.summary


def test_the_stability_grid_varies_one_assumption_per_cell_and_resumes(tmp_path: Path) -> None:
    from cpgwalk.experiments import stability

    keys = ("servo_kp-x1.3", "friction-0.6", "beta-3.0", "stance_width-20_mm")
    picked = tuple(v for v in stability.ASSUMPTIONS if v.key in keys)
    assert len(picked) == 4
    c = stability.Config(trials=2, variations=picked, experiments=("fig3",), max_time=2.0, out=tmp_path)
    path = stability.run(c)
    cells = sorted(p.name for p in (tmp_path / "cells").iterdir())
    assert cells == [
        "fig3-baseline-as_assumed",
        "fig3-beta-3.0",
        "fig3-friction-0.6",
        "fig3-servo_kp-x1.3",
        "fig3-stance_width-20_mm",
    ]
    # each cell changed what it names, and only that
    beta = common.read_csv(tmp_path / "cells" / "fig3-beta-3.0" / "trials.csv")
    assert {r["beta"] for r in beta} == {"3.0"}
    friction = common.read_csv(tmp_path / "cells" / "fig3-friction-0.6" / "trials.csv")
    assert {r["friction"] for r in friction} == {"0.6"}
    kp = stability.cell_config(c, "fig3", picked[[v.key for v in picked].index("servo_kp-x1.3")])
    assert cpgwalk.Simulation(cpgwalk.Model(kp.model)).servo_params["kp"][0] == pytest.approx(21.1 * 1.3)
    assert cpgwalk.Model(kp.model).legs["hip_offset_y"] == pytest.approx(0.035)
    # the stance width moves both legs: 5 mm less hip offset, 10 mm less between the standing soles
    narrow = stability.cell_config(c, "fig3", picked[[v.key for v in picked].index("stance_width-20_mm")])
    assert cpgwalk.Model(narrow.model).legs["hip_offset_y"] == pytest.approx(0.030)
    assert cpgwalk.Simulation(cpgwalk.Model(narrow.model)).servo_params["kp"][0] == pytest.approx(21.1)
    text = path.read_text()
    assert "Cells finished: 5 of 5" in text and text.count("| fig3 |") == 6
    assert "fig3: no engine comparison in" in text  # the engine column is empty without a sim2sim run
    moved = text.split("## Which assumptions move the verdicts")[1].split("##")[0]
    assert sorted(line.split("|")[1].strip() for line in moved.splitlines() if " of 6 |" in line) == sorted(
        f"{v.assumption} {v.label}" for v in picked
    )  # one row per cell that ran, each of its 6 claims compared with the baseline
    # finished cells are not run again: the report is rebuilt from them alone
    before = (tmp_path / "cells" / "fig3-beta-3.0" / "trials.csv").stat().st_mtime_ns
    stability.run(c)
    assert (tmp_path / "cells" / "fig3-beta-3.0" / "trials.csv").stat().st_mtime_ns == before
    assert stability.stability_of(["holds", "holds"]) == "all" and stability.stability_of(["holds", "-"]) == "some"


def test_cost_of_transport_from_the_servo_work(tmp_path: Path) -> None:
    from cpgwalk.experiments import transport

    result = transport.run(transport.Config(gaits=("walk",), trials=2, max_time=6.0, out=tmp_path))
    for r in result.rows:
        w_pos, w_abs, cot = float(r["positive_work"]), float(r["absolute_work"]), float(r["cost_of_transport"])
        assert r["fell"] == "0" and 0.0 < w_pos <= w_abs
        # W+ / (m g d) with the robot's 3.85 kg and the distance walked after the ramp
        assert cot == pytest.approx(w_pos / (3.85 * 9.81 * float(r["walking_distance"])))
        assert float(r["cot_abs"]) == pytest.approx(w_abs / (3.85 * 9.81 * float(r["walking_distance"])))
    # the distance is the torso's travel from the first tick of the walking part (1.5 s) to the end
    seed = int(result.rows[0]["seed"])
    walked = cpgwalk.walk("walk", seed=seed, max_time=6.0, steps=100_000, **cpgwalk.PERTURBATIONS["trials"])
    t, x = walked.time, walked.torso_pose[:, 0]
    start = int(np.searchsorted(t, transport.WALK_FROM_S - 1e-9))
    assert float(result.rows[0]["walking_distance"]) == pytest.approx(x[-1] - x[start], rel=1e-3)
    assert walked.metrics.positive_work == pytest.approx(float(result.rows[0]["positive_work"]))
    assert "| walk | 0/2 |" in result.summary and transport.report(tmp_path).summary == result.summary
