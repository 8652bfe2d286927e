"""``cpgwalk experiment`` end to end: each experiment writes CSV, PNG and summary; bad arguments are one line."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

from cpgwalk.cli import main
from cpgwalk.experiments.common import read_csv

HSR9 = Path(__file__).resolve().parents[2] / "assets" / "hsr9" / "hsr9.urdf"

#: Short episodes and tiny optimizations: the command is under test, not the gaits.
SHORT = ["--trials", "2", "--max-time", "1.0"]
TINY_OPT = ["--runs", "2", "--generations", "1", "--population", "2"]


def _outputs(out: Path) -> set[str]:
    return {p.name for p in out.iterdir()}


def test_list(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["experiment", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    names = ["fig3", "fig4", "fig5", "sec34", "robustness", "survival", "pushes", "phases", "transport"]
    assert [line.split()[0] for line in lines] == names


@pytest.mark.parametrize("name", ["fig3", "fig4"])
def test_on_off_experiments_write_csv_png_summary(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / name
    assert main(["experiment", name, *SHORT, "--seed", "3", "--threads", "2", "--out", str(out)]) == 0
    assert {"trials.csv", "figure.png", "summary.md", "config.json"} <= _outputs(out)
    printed = capsys.readouterr()
    assert f"summary: {out / 'summary.md'}" in printed.out
    assert "holds" in printed.out or "reversed" in printed.out or "not resolved" in printed.out
    assert f"cpgwalk experiment {name} --trials 2 --seed 3 --max-time 1" in (out / "summary.md").read_text()


def test_simulation_set_up_reaches_the_trials_and_the_reproduce_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    setup = ["--model", str(HSR9), "--physics", "fast", "--dt", "0.002"]
    assert main(["experiment", "fig4", *SHORT, "--threads", "0", *setup]) == 0
    out = tmp_path / "runs" / "experiment-fig4"
    row = read_csv(out / "trials.csv")[0]
    assert (row["model"], row["physics"], row["dt"]) == (str(HSR9), "fast", "0.002")
    assert f"--max-time 1 --model {HSR9} --physics fast --dt 0.002" in (out / "summary.md").read_text()


def test_perturbation_flags_reach_the_trials_and_the_reproduce_line(tmp_path: Path) -> None:
    out = tmp_path / "fig3"
    flags = ["--push-impulse", "0.4", "--roughness", "5", "--slope", "-2"]
    assert main(["experiment", "fig3", *SHORT, "--out", str(out), *flags]) == 0
    row = read_csv(out / "trials.csv")[0]
    assert float(row["push_impulse"]) == 0.4 and row["push_count"] == "1"
    assert float(row["roughness"]) == 0.005 and float(row["slope_pitch"]) == pytest.approx(-2 * math.pi / 180)
    assert float(row["sensor_noise"]) == 0.5, "the trials set stays underneath"
    text = (out / "summary.md").read_text()
    assert "--push-impulse 0.4 --slope -2 --roughness 5" in text
    assert "random pushes of 0.4 N s" in text and "rough ground of 5 mm" in text


def test_robustness_writes_curves_and_the_half_survival_levels(tmp_path: Path) -> None:
    out = tmp_path / "rob"
    argv = ["experiment", "robustness", "--trials", "2", "--max-time", "3", "--out", str(out), "--gaits", "walk"]
    argv += ["--push-levels", "0", "4", "--slope-levels", "0", "-2", "--roughness-levels", "40"]
    argv += ["--push-window", "2", "2.5"]  # the push lands within the 3 s episodes whatever the seed
    assert main(argv) == 0
    assert {"trials.csv", "curves.csv", "figure.png", "summary.md", "config.json"} <= _outputs(out)
    curves = read_csv(out / "curves.csv")
    conds = {(r["condition"], r["axis"], float(r["level"])) for r in curves}
    assert ("feedback off", "push", 4.0) in conds and ("lateral off", "slope", -2.0) in conds
    assert len(curves) == 3 * 5
    rows = read_csv(out / "trials.csv")
    # A 4 N s push (40 N for 0.1 s, the robot weighs 37.8 N) knocks the gait over.
    pushed = [r for r in rows if r["axis"] == "push" and float(r["level"]) == 4.0]
    unpushed = [r for r in rows if r["axis"] == "push" and float(r["level"]) == 0.0]
    assert sum(int(r["fell"]) for r in pushed) > sum(int(r["fell"]) for r in unpushed)
    for r in curves:
        lo, p, hi = float(r["fall_ci_lo"]), float(r["fall_probability"]), float(r["fall_ci_hi"])
        assert 0.0 <= lo <= p <= hi <= 1.0
        # the capped step count's bootstrap interval stays in [0, 15]
        steps = [float(r[k]) for k in ("steps_ci_lo", "steps_mean", "steps_ci_hi")]
        assert 0.0 <= steps[0] <= steps[1] <= steps[2] <= 15.0
    text = (out / "summary.md").read_text()
    assert "half the trials fall" in text and "--push-levels 0 4" in text


def test_fig5_command(tmp_path: Path) -> None:
    out = tmp_path / "fig5"
    args = ["experiment", "fig5", *SHORT, *TINY_OPT, "--ky", "100", "300", "--search-box", "0.1", "--out", str(out)]
    assert main(args) == 0
    assert {"trials.csv", "runs.csv", "history.csv", "figure.png", "convergence.png", "summary.md"} <= _outputs(out)
    summary = (out / "summary.md").read_text()
    assert "B: kx 500, ky 300" in summary
    assert "--ky 100 300 --search-box 0.1" in summary


def test_sec34_command(tmp_path: Path) -> None:
    out = tmp_path / "sec34"
    assert (
        main(
            ["experiment", "sec34", *SHORT, "--runs", "1", "--generations", "1", "--population", "2", "--out", str(out)]
        )
        == 0
    )
    assert {"trials.csv", "runs.csv", "figure.png", "summary.md"} <= _outputs(out)


@pytest.mark.parametrize("argv", [["experiment", "--help"], ["experiment", "fig5", "--help"]])
def test_help(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 0
    text = capsys.readouterr().out
    assert "--trials" in text or "--list" in text
    if "fig5" in argv:
        assert "--generations" in text and "--ky" in text


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["experiment", "fig3", "--trials", "1"], "trials must be an integer >= 2, got 1"),
        (["experiment", "fig3", "--physics", "slow", "--trials", "2"], "`physics`"),
        (["experiment", "fig5", "--search-box", "-0.5"], "search_box must be in (0, 1)"),
        (["experiment", "fig5", "--runs", "1"], "runs must be an integer >= 2, got 1"),
        (["experiment", "fig5", "--ky", "200", "100"], "kys must be at least two distinct values"),
        (["experiment", "fig3", "--max-time", "-1", "--trials", "2"], "max_time"),
        (["experiment"], "name an experiment"),
        (["experiment", "fig3", "--roughness", "500", "--trials", "2"], "roughness"),
        (["experiment", "fig3", "--perturbations", "storm", "--trials", "2"], "storm"),
        (["experiment", "robustness", "--gaits", "nowhere.json", "--trials", "2"], "nowhere.json"),
    ],
)
def test_bad_arguments_exit_1_with_one_line(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0] and err[0].startswith("cpgwalk experiment: error:")


def test_unknown_experiment_is_an_argparse_error_without_traceback() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "cpgwalk", "experiment", "fig6"], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 2
    assert "invalid choice: 'fig6'" in out.stderr and "Traceback" not in out.stderr
