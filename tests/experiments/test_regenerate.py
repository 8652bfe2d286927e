"""``cpgwalk experiment all``: the plan covers every committed results folder; steps run, record their
provenance, and are skipped when current."""

from __future__ import annotations

from pathlib import Path

import pytest

from cpgwalk import provenance
from cpgwalk.cli import main
from cpgwalk.experiments import regenerate
from cpgwalk.experiments.regenerate import Step

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"


def test_the_plan_makes_every_committed_results_folder() -> None:
    from tests.test_results_provenance import results_folders

    committed = {str(d.relative_to(RESULTS)) for d in results_folders()}
    assert {s.folder for s in regenerate.PLAN} == committed


def test_every_planned_command_parses() -> None:
    from cpgwalk.cli import build_parser

    for s in regenerate.PLAN:
        if s.script is None:
            build_parser().parse_args(s.command(RESULTS)[1:] + ["--force"] * s.force + ["--ray"] * s.ray)
        else:  # the example scripts take neither option (a plan that passed --force failed its step)
            text = (regenerate._ROOT / s.script).read_text(encoding="utf-8")
            for flag, used in (("--force", s.force), ("--ray", s.ray)):
                assert not used or f'"{flag}"' in text, f"{s.script} takes no {flag}"


def test_a_recorded_command_is_compared_without_out_force_and_ray() -> None:
    strip = regenerate._strip
    want = ["cpgwalk", "experiment", "fig3", "--trials", "2"]
    assert strip("cpgwalk experiment fig3 --trials 2 --out x --force --ray") == want
    assert strip("cpgwalk experiment fig3 --ray auto --trials 2") == want


def test_steps_run_once_then_are_current_and_an_archived_folder_is_replaced(tmp_path: Path) -> None:
    step = Step("fig3", ("experiment", "fig3", "--trials", "2", "--max-time", "1.5"), None)
    old = tmp_path / "fig3"
    old.mkdir()
    (old / "trials.csv").write_text("stale\n")
    (old / provenance.ARCHIVED_MD).write_text("# Archived\n\nold code\n")
    (old / "input.json").write_text("{}\n")
    lines: list[str] = []
    done = regenerate.run(  # each step in its own `python -m cpgwalk` process
        tmp_path, plan=[Step(**{**step.__dict__, "keep": ("input.json",)})], log=lines.append
    )
    assert done == ["fig3"] and lines[0].startswith("cpgwalk experiment all: 1 of 1 steps to run")
    assert not (old / provenance.ARCHIVED_MD).exists() and (old / "input.json").exists()
    assert (old / "trials.csv").read_text() != "stale\n"
    rec = provenance.read(old)
    assert rec is not None and rec["command"].startswith("cpgwalk experiment fig3 --trials 2 --max-time 1.5")
    assert regenerate.is_current(step, tmp_path)
    assert regenerate.run(tmp_path, runner=main, plan=[step], log=lines.append) == []
    assert "current, skipped" in regenerate.plan_text([step], tmp_path)
    # another command for the same folder is not current
    other = Step("fig3", ("experiment", "fig3", "--trials", "3", "--max-time", "1.5"), None)
    assert not regenerate.is_current(other, tmp_path)


def test_the_dry_run_prints_the_plan_and_its_expected_wall_time(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["experiment", "all", "--dry-run", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert text.startswith(f"cpgwalk experiment all: {len(regenerate.PLAN)} of {len(regenerate.PLAN)} steps to run")
    assert "expected wall time ~" in text and "cpgwalk experiment fig5 --ky 0 50 100 200 300 400" in text
    assert not any(tmp_path.iterdir())  # nothing run


def test_a_resumable_step_keeps_its_records() -> None:
    resumable = {s.folder for s in regenerate.PLAN if s.resumable}
    assert resumable == {"fig5", "optimizers", "stability"}  # their runs/ and cells/ resume; the others start clean
