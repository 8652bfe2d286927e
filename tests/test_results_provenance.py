"""Results record what made them, and a committed results folder is current or archived with a reason."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import cpgwalk
from cpgwalk import provenance

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results"
DATA_SUFFIXES = {".csv", ".json", ".npy", ".png"}


def results_folders() -> list[Path]:
    """Every folder under docs/results that holds results itself (a study's per-run records in ``runs/`` and
    per-cell runs in ``cells/`` belong to the study)."""
    out = []
    for d in sorted(p for p in RESULTS.rglob("*") if p.is_dir()):
        if {"runs", "cells"} & set(d.relative_to(RESULTS).parts):
            continue
        if any(f.suffix in DATA_SUFFIXES for f in d.iterdir() if f.is_file()):
            out.append(d)
    return out


def test_the_results_folders_are_found() -> None:
    names = {str(d.relative_to(RESULTS)) for d in results_folders()}
    assert {"fig3", "fig5", "optimizers", "sim2sim/presets", "transfer"} <= names


@pytest.mark.parametrize("folder", results_folders(), ids=lambda d: str(d.relative_to(RESULTS)))
def test_a_committed_results_folder_is_current_or_archived_with_a_reason(folder: Path) -> None:
    why = provenance.staleness(folder)
    reason = provenance.archived_reason(folder)
    if why:
        assert reason, (
            f"{folder.relative_to(RESULTS)} is stale ({'; '.join(why[:5])}): regenerate it, or say in "
            f"{provenance.ARCHIVED_MD} why it is kept"
        )
    else:
        assert reason is None, f"{folder.relative_to(RESULTS)} is current but marked archived: remove its ARCHIVED.md"


def test_a_record_holds_the_code_model_defaults_command_and_machine(tmp_path: Path) -> None:
    provenance.set_command(["experiment", "fig3", "--trials", "2"])
    try:
        path = provenance.write(tmp_path, {"trials": 2, "kys": (100.0, 200.0)}, started=0.0)
    finally:
        provenance._command = None
    rec = json.loads(path.read_text(encoding="utf-8"))
    assert rec["format"] == provenance.FORMAT
    assert rec["code"]["version"] == cpgwalk.__version__
    assert rec["code"]["commit"] is None or len(rec["code"]["commit"]) == 40
    assert rec["command"] == "cpgwalk experiment fig3 --trials 2"
    assert rec["model"] == {"source": "builtin:hsr9", "fingerprint": cpgwalk.Model().fingerprint}
    assert rec["defaults"]["episode_defaults"]["fsr_time_constant"] == pytest.approx(0.01)
    assert set(rec["defaults"]["physics_profiles"]) == {"reference", "accurate", "fast"}
    assert rec["settings"] == {"trials": 2, "kys": [100.0, 200.0]}
    assert rec["machine"]["cores"] >= 1 and rec["wall_s"] > 0
    assert provenance.staleness(tmp_path) == []


def test_staleness_names_each_changed_default(tmp_path: Path) -> None:
    assert provenance.staleness(tmp_path) == ["no provenance.json: the results do not record what made them"]
    path = provenance.write(tmp_path, {}, started=0.0)
    rec = json.loads(path.read_text(encoding="utf-8"))
    rec["defaults"]["episode_defaults"]["fsr_time_constant"] = 0.02
    rec["defaults"]["model_fingerprint"] = "0" * 64
    assert rec["defaults"]["results_revision"] == provenance.RESULTS_REVISION
    path.write_text(json.dumps(rec), encoding="utf-8")
    why = provenance.staleness(tmp_path)
    assert len(why) == 2
    assert why[0].startswith("episode_defaults.fsr_time_constant: 0.02 at the run, 0.01 now")
    assert why[1].startswith("model_fingerprint: '0000")
    # results of another URDF do not go stale when the built-in model changes
    rec["model"]["source"] = "/elsewhere/robot.urdf"
    path.write_text(json.dumps(rec), encoding="utf-8")
    assert [w.split(":")[0] for w in provenance.staleness(tmp_path)] == ["episode_defaults.fsr_time_constant"]


def test_an_option_added_later_at_the_old_behaviour_does_not_make_a_record_stale(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = provenance.write(tmp_path, {}, started=0.0)
    rec = json.loads(path.read_text(encoding="utf-8"))
    del rec["defaults"]["episode_defaults"]["contact_frequency"]  # a record of before the option
    path.write_text(json.dumps(rec), encoding="utf-8")
    assert provenance.staleness(tmp_path) == []
    # were the current default another value, the old record would be stale for it
    monkeypatch.setitem(provenance.ADDED_DEFAULTS, "episode_defaults.contact_frequency", 30.0)
    assert provenance.staleness(tmp_path) == ["episode_defaults.contact_frequency: new since the run (60.0)"]


def test_a_table_of_steps_counted_from_the_sole_sensors_is_stale(tmp_path: Path) -> None:
    provenance.write(tmp_path, {}, started=0.0)
    (tmp_path / "trials.csv").write_text("group,total_steps,fell\nwalk,15,0\n", encoding="utf-8")
    assert provenance.staleness(tmp_path) == ["trials.csv: total_steps counted from the sole sensors, not from contact"]
    (tmp_path / "trials.csv").write_text("group,total_steps,sensor_steps,fell\nwalk,15,15,0\n", encoding="utf-8")
    assert provenance.staleness(tmp_path) == []


def test_the_cli_records_its_command_line(tmp_path: Path) -> None:
    from cpgwalk.cli import main

    out = tmp_path / "fig3"
    args = ["experiment", "fig3", "--trials", "2", "--max-time", "1.5", "--out", str(out)]
    assert main(args) == 0
    rec = provenance.read(out)
    assert rec is not None and rec["command"] == "cpgwalk " + " ".join(args)
    assert rec["settings"]["trials"] == 2 and provenance.staleness(out) == []
