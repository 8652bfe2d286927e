"""``cpgwalk gait``: writes gait.csv and gait.png, prints the measured period and phase lags."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from cpgwalk.cli import main
from cpgwalk.experiments.gait import CSV_COLUMNS, run_gait


def test_gait_writes_csv_and_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "gait"
    assert main(["gait", "--preset", "sec3.1", "--duration", "6", "--dt", "0.002", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    print(printed)
    assert "period" in printed and "X-Z lag" in printed and "Z-COHY lag" in printed
    assert "0.814" in printed  # period of the printed weights at A_tau 1.5, s
    assert "75.2" in printed  # X-Z lag, degrees
    with (out / "gait.csv").open() as f:
        rows = list(csv.reader(f))
    assert tuple(rows[0]) == CSV_COLUMNS
    assert len(rows) == 1 + 3000
    table = np.array(rows[1:], dtype=float)
    assert table[0, 0] == pytest.approx(0.002) and table[-1, 0] == pytest.approx(6.0)
    np.testing.assert_allclose(table[:, 7], -table[:, 8], atol=1e-12)  # PLX = -PRX
    assert (out / "gait.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_gait_w15_without_lateral(tmp_path: Path) -> None:
    report = run_gait(preset="sec3.4", variant="w15", duration=20.0, dt=0.005, out_dir=tmp_path, lateral=False)
    assert report.phases is not None
    assert report.phases.xz_lag_deg == pytest.approx(90.0, abs=0.5)
    assert report.phases.period == pytest.approx(4 * 0.5133, rel=1e-3)
    assert report.lifted_forward is not None and report.lifted_forward > 0.5
    table = np.loadtxt(tmp_path / "gait.csv", delimiter=",", skiprows=1)
    assert not table[:, 11].any()  # PCOHY = 0


def test_too_short_to_measure_still_writes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["gait", "--duration", "0.5", "--out", str(tmp_path)]) == 0
    assert "not measured" in capsys.readouterr().out
    assert (tmp_path / "gait.csv").exists() and (tmp_path / "gait.png").exists()


def test_default_output_directory_is_runs_gait(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["gait", "--duration", "0.5"]) == 0
    assert {p.name for p in (tmp_path / "runs" / "gait").iterdir()} == {"gait.csv", "gait.png"}


def test_bad_arguments(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["gait", "--dt", "-1", "--out", str(tmp_path)]) == 2
    assert "`dt`" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["gait", "--preset", "sec9"])
    assert exc.value.code == 2
