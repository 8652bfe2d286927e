"""The QEA-vs-CMA-ES comparison (``cpgwalk.experiments.optimizers``) on a tiny budget: both optimizers run on the
same Rust objective, and the recorded best is the objective's value of the recorded vector; the command
``cpgwalk experiment optimizers`` writes the JSON and the figure and prints the table."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from cpgwalk import walking_objective
from cpgwalk.cli import main
from cpgwalk.experiments.optimizers import plot, run_cma, run_qea, table

pytest.importorskip("cma")


def test_both_optimizers_record_a_best_that_the_objective_reproduces(tmp_path: Path) -> None:
    qea = run_qea(budget=4, seed=1, population=4)
    cma = run_cma(budget=4, seed=1, popsize=4)
    for c in (qea, cma):
        assert c.evaluations == [4]
        assert np.isfinite(c.best[-1])
        assert walking_objective(np.array([c.x]), seed=1)[0] == c.best[-1], c.method
    text = table([qea, cma], budget=4)
    assert "QEA median" in text and "CMA-ES median" in text
    assert plot([qea, cma], tmp_path / "c.png", "t").read_bytes()[:4] == b"\x89PNG"


def test_command_writes_json_png_and_prints_the_table(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "optimizers"
    assert main(["experiment", "optimizers", "--budget", "4", "--seeds", "1", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "QEA median" in printed and "CMA-ES median" in printed and "total wall time" in printed
    record = json.loads((out / "qea_vs_cma.json").read_text())
    assert record["budget"] == 4 and record["seeds"] == [1]
    assert [run["method"] for run in record["runs"]] == ["QEA", "CMA-ES"]
    assert (out / "qea_vs_cma.png").read_bytes()[:4] == b"\x89PNG"
