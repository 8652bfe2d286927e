"""Inputs that used to crash or hang the process (issue 11's hostile-input findings) are refused at once
with an error naming the argument: a deeply nested model file, loop lengths from extreme time steps and
periods, absurd thread counts; and a second run into a finished run's folder does not overwrite it."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

import cpgwalk
from cpgwalk.cli import main
from cpgwalk.exceptions import InvalidParameterError, ModelError

URDF = Path(__file__).resolve().parents[1] / "assets" / "hsr9" / "hsr9.urdf"


def test_a_deeply_nested_model_is_refused_not_a_crash():
    depth = 200_000
    text = f'<robot name="r">{"<a>" * depth}{"</a>" * depth}</robot>'
    with pytest.raises(ModelError, match="nested deeper than 64"):
        cpgwalk.Model.from_string(text)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: cpgwalk.WalkParams.preset("walk").commanded_gait(control_period=1e-300), "control_period"),
        (lambda: cpgwalk.WalkParams.preset("walk").commanded_gait(control_period=5e-324), "control_period"),
        (lambda: cpgwalk.WalkParams.preset("walk").commanded_gait(control_period=1e-7), "control_period"),
        (lambda: cpgwalk.walk("walk", options=cpgwalk.EpisodeOptions(control_period=1e300)), "control_period"),
        (lambda: cpgwalk.walk("walk", options=cpgwalk.EpisodeOptions(dt=1e-300)), "dt"),
        (lambda: cpgwalk.walk("walk", max_time=1e12), "max_time"),
        (lambda: cpgwalk.Simulation(dt=1e-300), "dt"),
        (lambda: cpgwalk.Simulation(control_period=1e300), "control_period"),
        (lambda: cpgwalk.walk_many(["walk"], [0], threads=100_000), "threads"),
        (lambda: cpgwalk.walking_objective([[4, 5, 0.9, 20, 1.4, -0.1, -0.05, -0.4]], threads=100_000), "threads"),
        # These aborted the process (an allocation of 8 GB to 1 TB that failed) or allocated gigabytes first.
        (lambda: cpgwalk.QEA([(0.0, 1.0)], population=2**31), "population"),
        (lambda: cpgwalk.QEA([(0.0, 1.0)] * 100_000, population=100_000, bits=52), "population"),
        (lambda: cpgwalk.qea_minimize(lambda x: 0.0, [(0.0, 1.0)], population=10**9), "population"),
        (lambda: cpgwalk.optimize(population=10**9, generations=1, steps=1, max_time=0.1), "population"),
        (lambda: cpgwalk.optimize(episodes_per_candidate=10**9, population=2, steps=1, max_time=0.1), "episodes"),
        (lambda: cpgwalk.optimize(reevaluate=10**9, population=2, generations=1, steps=1, max_time=0.1), "reevaluate"),
        (lambda: cpgwalk.walk("walk", steps=2**40), r"`steps` = 1099511627776"),  # not the clamped 4294967295
    ],
)
def test_loop_lengths_and_thread_counts_are_bounded_first(call, name):
    t0 = time.perf_counter()
    with pytest.raises(InvalidParameterError, match=name):
        call()
    assert time.perf_counter() - t0 < 5.0  # refused before any work


def test_a_finished_run_is_not_overwritten(tmp_path, capsys):
    out = tmp_path / "run"
    args = ["optimize", "--generations", "1", "--population", "2", "--steps", "2", "--max-time", "2", "--quiet"]
    assert main([*args, "--out", str(out)]) == 0
    before = (out / "best.json").read_text()
    capsys.readouterr()
    assert main([*args, "--seed", "1", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "already holds a run" in err and "--force" in err and len(err.splitlines()) == 1
    assert (out / "best.json").read_text() == before
    assert main([*args, "--seed", "1", "--out", str(out), "--force"]) == 0
    assert (out / "best.json").read_text() != before
    assert not list(out.glob("*.tmp"))  # written through a temporary file, renamed


@pytest.mark.parametrize(
    "call",
    [
        lambda: cpgwalk.leg_ik([0.01, float("nan"), -0.2], "left"),
        lambda: cpgwalk.leg_fk([0.0, float("inf"), 0.0, 0.0, 0.0, 0.0], "left"),
        lambda: cpgwalk.walk("walk", steps=1, max_time=0.5, options=cpgwalk.EpisodeOptions(no_step_time=float("nan"))),
        lambda: cpgwalk.walk("walk", steps=1, max_time=0.5, options=cpgwalk.EpisodeOptions(falling_tilt=float("nan"))),
        lambda: cpgwalk.Simulation().step([float("nan")] * 12),
    ],
)
def test_non_finite_inputs_are_refused(call):
    with pytest.raises(InvalidParameterError, match=r"finite|nan|NaN|> 0"):
        call()


@pytest.mark.filterwarnings("error")
def test_complex_arrays_are_refused_not_cast():
    with pytest.raises(cpgwalk.ParameterTypeError, match="complex"):
        cpgwalk.leg_ik(np.array([0.01, 0.03, -0.2]) + 0j, "left")
    with pytest.raises(cpgwalk.ParameterTypeError, match="ankle_pos"):
        cpgwalk.leg_ik(["a", "b", "c"], "left")


def test_fractional_seeds_are_refused_not_truncated():
    with pytest.raises(InvalidParameterError, match=r"seeds\[1\]"):
        cpgwalk.walk_many(["walk", "walk"], [0, 1.5])
    assert len(cpgwalk.walk_many(["walk"], [np.int64(2)], steps=1, max_time=0.5)) == 1


def test_an_absurd_json_indent_is_refused() -> None:
    r = cpgwalk.optimize(generations=1, population=2, steps=1, max_time=0.05, rescore_top=0, threads=1)
    with pytest.raises(InvalidParameterError, match="indent"):
        r.to_json(indent=10**9)  # 10^9 spaces per level
