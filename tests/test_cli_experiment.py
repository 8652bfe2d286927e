"""``cpgwalk experiment`` end to end: each experiment writes CSV, PNG and summary; bad arguments are one line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from cpgwalk.cli import main
from cpgwalk.experiments.common import read_csv

HSR9 = Path(__file__).resolve().parents[1] / "assets" / "hsr9" / "hsr9.urdf"

#: Short episodes and tiny optimizations: the command is under test, not the gaits.
SHORT = ["--trials", "2", "--max-time", "1.0"]
TINY_OPT = ["--runs", "2", "--generations", "1", "--population", "2"]


def _outputs(out: Path) -> set[str]:
    return {p.name for p in out.iterdir()}


def test_list(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["experiment", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == ["fig3", "fig4", "fig5", "sec34"]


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
