"""``cpgwalk optimize`` end to end: the three output files, a replay with ``cpgwalk walk``, resume after an
interrupted run, a Rerun recording, and one-line errors."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from cpgwalk.cli import main

#: Short episodes for the tests that are about the command rather than the gait.
SHORT = ["--steps", "3", "--max-time", "3", "--seed", "2"]


def test_optimize_writes_the_three_files_and_walk_replays_them(tmp_path: Path) -> None:
    out = tmp_path / "tmp"
    cmd = [sys.executable, "-m", "cpgwalk", "optimize", "--generations", "2", "--population", "4", "--out", str(out)]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    for name in ("best.json", "history.csv", "fitness.png", "checkpoint.json"):
        assert (out / name).stat().st_size > 0, name
    assert (out / "fitness.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    best = json.loads((out / "best.json").read_text())
    rows = list(csv.DictReader((out / "history.csv").read_text().splitlines()))
    assert [int(r["generation"]) for r in rows] == [0, 1]
    # The search's best is the first re-scored candidate; the result is the best of them on the accurate profile.
    candidates = best["rescore"]["candidates"]
    assert float(rows[-1]["best"]) == candidates[0]["search_fun"]
    assert best["fun"] in [c["search_fun"] for c in candidates]
    assert best["rescore"]["fun"] == min(c["fun"] for c in candidates)
    assert [int(r["nfev"]) for r in rows] == [4, 8]
    # Progress: one line per generation when stderr is not a terminal.
    progress = [line for line in run.stderr.splitlines() if line.startswith("gen ")]
    assert len(progress) == 2 and "best" in progress[0] and "eval/s" in progress[0]
    assert "best fitness" in run.stdout
    assert f"replay: cpgwalk walk --params {out / 'best.json'} --seed 0 --steps 15 --physics accurate" in run.stdout
    assert "re-scored on accurate" in run.stdout and "early ends saved" in run.stdout

    replay = [sys.executable, "-m", "cpgwalk", "walk", "--params", str(out / "best.json"), "--steps", "2"]
    replay += ["--save", str(tmp_path / "replay.rrd")]
    walked = subprocess.run(replay, capture_output=True, text=True, timeout=300)
    assert walked.returncode == 0, walked.stderr
    assert "end reason" in walked.stdout


def test_walk_replays_the_optimized_episode_exactly(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert main(["optimize", "--generations", "2", "--population", "3", *SHORT, "--out", str(out), "--quiet"]) == 0
    best = json.loads((out / "best.json").read_text())
    capsys.readouterr()
    args = ["walk", "--params", str(out / "best.json"), "--steps", "3", "--max-time", "3", "--seed", "2", "--json"]
    assert main([*args, "--save", str(tmp_path / "w.rrd")]) == 0
    walked = json.loads(capsys.readouterr().out)
    # `walk` runs the accurate profile: it replays the re-scored episode (the search ran on the fast one).
    assert walked["metrics"] == best["rescore"]["metrics"]
    assert walked["end_reason"] == best["rescore"]["episodes"][0]["end_reason"]


def test_resume_continues_to_the_same_result(tmp_path: Path) -> None:
    a, b = tmp_path / "a", tmp_path / "b"
    full = ["optimize", "--population", "3", *SHORT, "--quiet"]
    assert main([*full, "--generations", "3", "--out", str(a)]) == 0
    assert main([*full, "--generations", "2", "--out", str(b)]) == 0
    assert main([*full, "--generations", "3", "--out", str(b), "--resume", str(b / "checkpoint.json")]) == 0
    ra, rb = (json.loads((d / "best.json").read_text()) for d in (a, b))
    assert ra["fun"] == rb["fun"] and ra["x"] == rb["x"] and ra["metrics"] == rb["metrics"]
    ha, hb = ((d / "history.csv").read_text().splitlines() for d in (a, b))
    strip = [",".join(line.split(",")[:5]) for line in ha]  # without wall_time_s
    assert strip == [",".join(line.split(",")[:5]) for line in hb]


def test_save_records_the_fitness_curves_and_the_best_gait(tmp_path: Path) -> None:
    pytest.importorskip("rerun")
    from rerun.chunk import RrdReader

    rrd = tmp_path / "opt.rrd"
    args = ["optimize", "--generations", "2", "--population", "3", *SHORT, "--out", str(tmp_path), "--quiet"]
    assert main([*args, "--save", str(rrd)]) == 0
    entities = {c.entity_path for c in RrdReader(rrd).store().stream().to_chunks()}
    assert "/optimization/fitness/best" in entities
    assert any(e.startswith("/world/robot") for e in entities)


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--population", "0"], "`population`"),
        (["--names", "AX,FOO"], "FOO"),
        (["--bounds", "ax=5"], "NAME=LO:HI"),
        (["--bounds", "ax=5:2"], "bounds[ax]"),
        (["--params", "nosuchpreset"], "nosuchpreset"),
        (["--resume", "missing/checkpoint.json"], "No such file"),
        (["--rescore-top", "-1"], "`rescore_top`"),
        (["--physics", "slow"], "`physics`"),
        (["--episodes-per-candidate", "0"], "`episodes_per_candidate`"),
    ],
)
def test_bad_arguments_exit_non_zero_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], match: str
) -> None:
    code = main(["optimize", "--generations", "1", "--population", "2", *SHORT, "--out", str(tmp_path), *extra])
    err = capsys.readouterr().err.strip().splitlines()
    assert code != 0
    assert len(err) == 1 and err[0].startswith("cpgwalk optimize: error:") and match in err[0], err


def test_reevaluate_reports_the_result_on_fresh_episodes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    argv = ["optimize", "--generations", "1", "--population", "2", *SHORT, "--rescore-top", "1", "--reevaluate", "2"]
    assert main([*argv, "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    best = json.loads((out / "best.json").read_text())
    assert len(best["reevaluation"]["episodes"]) == 2
    line = next(x for x in printed.splitlines() if x.startswith("re-evaluated on 2 fresh episodes (accurate)"))
    assert f"fall rate {best['reevaluation']['fall_rate']:.2f}" in line


def _kill_after_progress_line(cmd: list[str], done: int) -> list[str]:
    """Runs ``cmd`` (a ``cpgwalk optimize`` with its progress display on a pipe: one ``gen N/G`` line per
    generation, written after that generation's checkpoint) and SIGKILLs it right after the line of
    generation ``done``, while it simulates the next one; returns the progress lines it printed."""
    import os
    import queue
    import signal
    import threading

    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    lines: queue.Queue[str | None] = queue.Queue()

    def read() -> None:
        assert proc.stderr is not None
        for line in proc.stderr:
            lines.put(line)
        lines.put(None)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    seen: list[str] = []
    try:
        while True:
            line = lines.get(timeout=300)  # only guards against a hang
            assert line is not None, f"the run ended before generation {done}: {seen}"
            if line.startswith("gen "):
                seen.append(line.strip())
                if line.startswith(f"gen {done}/"):
                    break
        os.kill(proc.pid, signal.SIGKILL)
        assert proc.wait(timeout=300) == -signal.SIGKILL  # the kill found it running
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        reader.join(timeout=300)  # the pipe ends with the process
        assert proc.stderr is not None
        proc.stderr.close()
    return seen


def test_a_run_killed_mid_generation_resumes_to_the_same_result(tmp_path: Path) -> None:
    """SIGKILL in three generations of a run (a fresh run in its third, then each resumed run in the second
    it simulates): the checkpoint left is always whole and holds at least the generations shown, the resumed
    run continues from it, and resuming ends at the uninterrupted run's best.json. Each kill follows the run's
    own progress line, not a clock, so a loaded machine can only slow the test down."""
    args = ["optimize", "--generations", "6", "--population", "4", *SHORT, "--rescore-top", "0"]
    assert main([*args, "--quiet", "--out", str(tmp_path / "a")]) == 0
    out = tmp_path / "b"
    cp = out / "checkpoint.json"
    cmd = [sys.executable, "-m", "cpgwalk", *args, "--out", str(out)]

    def checkpointed() -> int:
        return int(json.loads(cp.read_text())["run"]["generation"])  # also: the file is whole JSON

    seen = _kill_after_progress_line([*cmd, "--force"], 2)
    assert [x.split(" |")[0] for x in seen] == ["gen 1/6", "gen 2/6"]
    for _ in range(2):
        done = checkpointed()
        assert 2 <= done < 5, f"checkpoint at generation {done}"  # a generation to kill in is left
        seen = _kill_after_progress_line([*cmd, "--resume", str(cp)], done + 1)
        assert [x.split(" |")[0] for x in seen] == [f"gen {done + 1}/6"]  # continued from the checkpoint
        assert checkpointed() >= done + 1
        assert not (out / "best.json").exists()
    finished = subprocess.run([*cmd, "--quiet", "--resume", str(cp)], capture_output=True, text=True, timeout=300)
    assert finished.returncode == 0, finished.stderr
    a, b = (json.loads((tmp_path / d / "best.json").read_text()) for d in "ab")
    # What this process simulated (search_stats) counts from the last resume; everything else is the run's.
    a.pop("search_stats"), b.pop("search_stats")
    assert a == b


def test_an_edited_checkpoint_is_refused_naming_the_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = ["optimize", "--population", "2", *SHORT, "--quiet", "--out", str(tmp_path)]
    assert main([*run, "--generations", "1"]) == 0
    cp = tmp_path / "checkpoint.json"
    state = json.loads(cp.read_text())
    assert state["optimizer"]["state"]["best"], "a checkpoint after one generation holds B(t)"
    state["optimizer"]["state"]["best"][0]["fitness"] = -1e308  # a fitness no episode gives, still a valid number
    cp.write_text(json.dumps(state))
    capsys.readouterr()
    assert main([*run, "--generations", "2", "--resume", str(cp)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(cp) in err[0] and "modified or damaged" in err[0], err


def test_the_progress_line_counts_a_candidate_budget() -> None:
    """With --max-evaluations the line shows the candidates against the budget, and the ETA is the nearer limit:
    10 candidates in 10 s with 90 left is 90 s, although 49 generations remain."""
    import io
    from types import SimpleNamespace

    from cpgwalk.cli.optimize import ProgressLine

    bar = ProgressLine(50, io.StringIO(), max_evaluations=100)
    bar.start -= 10.0
    first = bar.line(SimpleNamespace(generation=0, nfev=10, best=1.0, mean=2.0))
    assert "gen 1/50 (10/100 candidates)" in first and "ETA 01:30" in first
    last = bar.line(SimpleNamespace(generation=9, nfev=100, best=1.0, mean=2.0))
    assert "(100/100 candidates)" in last and "ETA done" in last
