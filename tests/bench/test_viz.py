"""The logging benchmark runs and reports consistent numbers (a correctness check; the timing is not asserted)."""

from __future__ import annotations

import json

import pytest

from cpgwalk.cli import main

pytest.importorskip("rerun")


def test_bench_viz_reports_the_logging_to_simulation_ratio(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "viz", "--steps", "1", "--max-time", "1", "--repeats", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ticks"] > 0 and out["links"] >= 14 and out["file_bytes"] > 0
    assert out["simulate_s"] > 0 and out["log_s"] > 0 and out["close_s"] >= 0
    assert out["ratio"] == pytest.approx((out["log_s"] + out["close_s"]) / out["simulate_s"])
    assert out["sim_time_s"] <= 1.0 + 1e-9


def test_bench_viz_text_report(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "viz", "--steps", "1", "--max-time", "0.5", "--repeats", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("episode: preset ") and lines[-1].startswith("logging / simulation: ")
