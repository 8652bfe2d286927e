"""``cpgwalk walk`` end to end: an episode recorded to a readable file, JSON output, and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import cpgwalk
from cpgwalk.cli import main

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402

#: Small episodes: the command's behaviour, not the gait, is under test.
SMALL = ["--steps", "2", "--max-time", "3"]
TINY = ["--steps", "1", "--max-time", "0.5"]


def _entity_rows(path: Path) -> dict[str, int]:
    rows: dict[str, int] = {}
    for chunk in RrdReader(path).store().stream().filter(is_static=False).to_chunks():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    return rows


def test_walk_end_to_end_writes_a_readable_recording_and_json(tmp_path: Path) -> None:
    path = tmp_path / "walk.rrd"
    cmd = [sys.executable, "-m", "cpgwalk", "walk", *SMALL, "--save", str(path), "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    # The `walk` preset takes its second step at about 2 s, well inside the 3 s limit.
    assert result["end_reason"] == "steps"
    assert result["steps_requested"] == 2 and result["recording"] == str(path)
    assert result["metrics"]["steps"] == 2 and len(result["step_times_s"]) == 2
    assert result["sim_time_s"] == result["step_times_s"][-1] < result["max_time_s"] == 3.0
    assert f"saving the recording to {path}" in out.stderr
    rows = _entity_rows(path)
    ticks = result["ticks"]
    assert ticks > 0
    for entity in ("/world/robot/torso", "/world/robot/l_foot", "/world/sole_forces/left", "/plots/cpg"):
        assert rows[entity] == ticks, entity


def test_walk_defaults_to_saving_into_runs_walk_and_prints_a_table(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["walk", *TINY]) == 0
    captured = capsys.readouterr()
    assert "runs/walk/walk.rrd (no sink given: default)" in captured.err
    assert "rerun runs/walk/walk.rrd" in captured.err
    assert (tmp_path / "runs" / "walk" / "walk.rrd").stat().st_size > 0
    lines = captured.out.splitlines()
    assert lines[0].split() == ["end", "reason", lines[0].split()[-1]]
    assert any(line.startswith("simulated ") for line in lines)
    assert main(["walk", *TINY, "--out", "elsewhere"]) == 0
    assert (tmp_path / "elsewhere" / "walk.rrd").stat().st_size > 0


def test_params_takes_a_preset_or_a_file_with_fields_directly_or_under_params(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    name = "sec3.1"
    fields = cpgwalk.WalkParams.preset(name).to_dict()
    direct, nested = tmp_path / "direct.json", tmp_path / "best.json"
    direct.write_text(json.dumps(fields))
    nested.write_text(json.dumps({"params": fields, "fitness": 1.0}))
    results, warnings = [], []
    sources = (["--params", name], ["--params", str(direct)], ["--params", str(nested)], ["--preset", name])
    for source in sources:
        assert main(["walk", *TINY, *source, "--json", "--save", str(tmp_path / "w.rrd")]) == 0
        captured = capsys.readouterr()
        results.append(json.loads(captured.out))
        warnings.append(captured.err)
    assert results[0]["params"] == fields
    assert results[0] == results[1] == results[2] == results[3]
    assert "--preset is deprecated; use --params sec3.1" in warnings[3]
    assert "deprecated" not in warnings[0]


def test_switches_reach_the_simulation(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["walk", *TINY, "--no-feedback", "--no-lateral", "--json", "--save", str(tmp_path / "w.rrd")]
    assert main(argv) == 0
    params = json.loads(capsys.readouterr().out)["params"]
    assert params["feedback"] is False and params["lateral"] is False


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--params", "no_such_gait"], "--params no_such_gait: no such file"),
        (["--params", "{missing}"], "cannot read"),
        (["--params", "{bad_json}"], "not valid JSON"),
        (["--params", "{list_json}"], "expected a JSON object"),
        (["--params", "{unknown_field}"], "unknown walking parameter `wings`"),
        (["--params", "{bad_value}"], "a_tau"),
        (["--steps", "0"], "`steps` = 0"),
        (["--physics", "slow"], "`physics`"),
        (["--dt", "-1"], "`dt`"),
        (["--model", "{missing}"], "No such file"),
        ([*TINY, "--save", "{missing_dir}/w.rrd"], "does not exist"),
    ],
)
def test_bad_arguments_exit_non_zero_with_one_line(
    argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    files = {
        "missing": tmp_path / "missing.json",
        "bad_json": tmp_path / "bad.json",
        "list_json": tmp_path / "list.json",
        "unknown_field": tmp_path / "unknown.json",
        "bad_value": tmp_path / "value.json",
        "missing_dir": tmp_path / "no" / "dir",
    }
    files["bad_json"].write_text("{not json")
    files["list_json"].write_text("[1, 2]")
    fields = cpgwalk.WalkParams.preset("walk").to_dict()
    files["unknown_field"].write_text(json.dumps({**fields, "wings": 2}))
    files["bad_value"].write_text(json.dumps({**fields, "a_tau": -1.0}))
    argv = [a.format(**files) for a in argv]
    assert main(["walk", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("cpgwalk walk: error: "), err
    assert message in err


@pytest.mark.parametrize("argv", [["--steps", "many"], ["--preset", "a", "--params", "b.json"], ["--spawn", "--serve"]])
def test_malformed_command_lines_are_usage_errors(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["walk", *argv])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert err.splitlines()[-1].startswith("cpgwalk walk: error: ")


@pytest.mark.slow
def test_unreachable_viewer_is_a_one_line_error(capsys: pytest.CaptureFixture[str]) -> None:
    # Rerun gives up on a gRPC connection after about 6 s, then waits 5 s more on shutdown.
    assert main(["walk", *TINY, "--connect", "rerun+http://127.0.0.1:9/proxy"]) == 2
    err = capsys.readouterr().err
    assert "cpgwalk walk: error: the recording did not reach the viewer" in err
    assert "Traceback" not in err


def test_perturbation_flags_are_simulated_recorded_and_drawn(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "pushed.rrd"
    argv = ["walk", "--steps", "3", "--max-time", "2.5", "--save", str(path), "--json"]
    argv += [
        "--push-impulse",
        "0.5",
        "--push-window",
        "1.0",
        "1.5",
        "--roughness",
        "8",
        "--slope",
        "1",
        "--payload",
        "0.3",
    ]
    assert main(argv) == 0
    result = json.loads(capsys.readouterr().out)
    (push,) = result["pushes"]
    assert 1.0 <= push["time_s"] < 1.5 and push["duration_s"] == 0.1
    assert abs(push["fx_n"] ** 2 + push["fy_n"] ** 2 - 25.0) < 1e-9, "0.5 N s over 0.1 s: 5 N"
    c = result["conditions"]
    assert c["roughness"] == 0.008 and c["payload"] == 0.3 and abs(c["slope"][0] - 0.0174533) < 1e-6
    static = {chunk.entity_path for chunk in RrdReader(path).store().stream().filter(is_static=True).to_chunks()}
    assert "/world/terrain" in static
    assert _entity_rows(path).get("/world/torso_position/pushes", 0) >= 1
