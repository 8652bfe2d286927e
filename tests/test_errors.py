"""Every error cpgwalk raises is a cpgwalk.CpgwalkError that also keeps the built-in class a user expects, and
the CLI prints it as one line."""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import cpgwalk
from cpgwalk.cli import main

CASES: list[tuple[str, Callable[[], Any], type[Exception], type[Exception]]] = [
    ("unknown preset", lambda: cpgwalk.WalkParams.preset("run"), cpgwalk.InvalidParameterError, ValueError),
    ("NaN amplitude", lambda: cpgwalk.WalkParams.preset("walk").replace(ax=float("nan")), ValueError, ValueError),
    (
        "unknown field",
        lambda: cpgwalk.WalkParams.preset("walk").replace(wings=2),
        cpgwalk.ParameterTypeError,
        TypeError,
    ),
    ("unknown option", lambda: cpgwalk.walk("walk", warp=9), cpgwalk.ParameterTypeError, TypeError),
    ("steps out of range", lambda: cpgwalk.walk("walk", steps=0), cpgwalk.InvalidParameterError, ValueError),
    (
        "negative threads",
        lambda: cpgwalk.walk_many(["walk"], [0], threads=-1),
        cpgwalk.InvalidParameterError,
        ValueError,
    ),
    ("missing model", lambda: cpgwalk.Model("/no/such/robot.urdf"), cpgwalk.MissingFileError, FileNotFoundError),
    ("bad model", lambda: cpgwalk.Model.from_string("<robot name='x'/>"), cpgwalk.ModelError, ValueError),
    ("bad shape", lambda: cpgwalk.Simulation().step(np.zeros(11)), cpgwalk.InvalidParameterError, ValueError),
    ("out of reach", lambda: cpgwalk.leg_ik([0.0, 0.035, -0.5], "left"), cpgwalk.UnreachableError, ValueError),
    ("no QEA result", lambda: cpgwalk.QEA([(0.0, 1.0)]).result(), cpgwalk.InvalidParameterError, ValueError),
    ("bad bounds", lambda: cpgwalk.optimize(bounds={"ax": 3.0}), cpgwalk.InvalidParameterError, ValueError),
]


@pytest.mark.parametrize(("what", "call", "specific", "builtin"), CASES, ids=[c[0] for c in CASES])
def test_errors_are_cpgwalk_errors_with_their_builtin_base(
    what: str, call: Callable[[], Any], specific: type[Exception], builtin: type[Exception]
) -> None:
    with pytest.raises(specific) as excinfo:
        call()
    assert isinstance(excinfo.value, cpgwalk.CpgwalkError), what
    assert isinstance(excinfo.value, builtin), what
    assert str(excinfo.value), what


def test_the_cli_prints_a_cpgwalk_error_as_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["walk", "--params", "walk", "--model", str(tmp_path / "none.urdf"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("cpgwalk walk: error: ") and "none.urdf" in err, err


@pytest.mark.parametrize(
    ("call", "specific", "message"),
    [
        (lambda: cpgwalk.WalkParams.preset(0.0), cpgwalk.ParameterTypeError, "name: expected a str, got 0.0 (float)"),
        (
            lambda: cpgwalk.optimize(population="a"),
            cpgwalk.ParameterTypeError,
            "population: expected an int or None, got 'a' (str)",
        ),
        (
            lambda: cpgwalk.PatternGenerator(lateral=[1]),
            cpgwalk.ParameterTypeError,
            "lateral: expected a bool, got [1] (list)",
        ),
        (
            lambda: cpgwalk.Simulation().reset(seed=-1),
            cpgwalk.InvalidParameterError,
            "seed: expected an int in [0, 2**64), got -1 (int): can't convert negative int to unsigned",
        ),
    ],
)
def test_argument_conversion_errors_name_the_argument_and_the_value(
    call: Callable[[], Any], specific: type[Exception], message: str
) -> None:
    with pytest.raises(specific) as excinfo:
        call()
    assert str(excinfo.value) == message
    assert not getattr(excinfo.value, "__notes__", None)  # PyO3's "while processing" note is in the message
    assert excinfo.value.__cause__ is not None  # the conversion's own error, for debugging


def test_pyo3s_argument_note_is_folded_into_the_message_other_notes_are_kept() -> None:
    e = cpgwalk.ParameterTypeError("expected a str, got 1 (int)")
    e.add_note("while processing 'name'")
    e.add_note("see the docs")
    assert str(e) == "name: expected a str, got 1 (int)"
    assert e.__notes__ == ["see the docs"]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"ax": 0.0}, "invalid parameter `ax` = 0: the oscillator oscillates but the sagittal ankle pattern"),
        ({"beta": 1e300}, "invalid parameter `beta` = 1e300: the oscillator does not oscillate with tau = 0.147 s"),
        ({"u0": 1e300}, "invalid parameter `u0` = 1e300: the oscillator does not oscillate"),
    ],
)
def test_a_pattern_that_does_not_oscillate_names_the_parameter_not_the_step(
    change: dict[str, float], message: str
) -> None:
    params = cpgwalk.WalkParams.preset("walk").replace(**change)
    with pytest.raises(cpgwalk.InvalidParameterError) as excinfo:
        params.commanded_gait()
    assert str(excinfo.value).startswith(message), excinfo.value
    assert "control_period" not in str(excinfo.value)


def test_numerical_failures_name_the_inputs_and_write_numbers_compactly() -> None:
    net = cpgwalk.MatsuokaNetwork(weights=[[-1e300]], tau=1.0, tau_prime=1.0, beta=0.0, u0=1.0, u=[1e10], v=[0.0])
    with pytest.raises(cpgwalk.SimulationError) as excinfo:
        net.step(1e10)
    m = str(excinfo.value)
    assert m.startswith("numerical failure: Matsuoka state of neuron 0 became non-finite"), m
    assert all(f"{name} = {value}," in m for name, value in [("dt", "1e10"), ("tau", "1"), ("beta", "0")]), m
    assert not re.search(r"\d{12}", m), m  # no 300-digit numbers
    with pytest.raises(cpgwalk.InvalidParameterError, match=r"^invalid parameter `a_tau` = 1e300: must be <= 100$"):
        cpgwalk.WalkParams.preset("walk").replace(a_tau=1e300)


@pytest.mark.parametrize(
    ("field", "value", "specific", "message"),
    [
        ("steps", "abc", cpgwalk.ParameterTypeError, "steps: expected an int, got 'abc' (str)"),
        ("steps", float("nan"), cpgwalk.ParameterTypeError, "steps: expected an int, got nan (float)"),
        ("steps", 0, cpgwalk.InvalidParameterError, "invalid parameter `steps` = 0: must be in 1..=100000"),
        ("max_time", -math.inf, cpgwalk.InvalidParameterError, "invalid parameter `max_time` = -inf: must be finite"),
        ("max_time", math.nan, cpgwalk.InvalidParameterError, "invalid parameter `max_time` = NaN: must be finite"),
        ("max_time", 1j, cpgwalk.ParameterTypeError, "max_time: expected a real number, got 1j (complex)"),
        ("friction", "x", cpgwalk.ParameterTypeError, "friction: expected a real number, got 'x' (str)"),
    ],
)
def test_episode_options_are_checked_when_made(field: str, value: Any, specific: type[Exception], message: str) -> None:
    with pytest.raises(specific) as excinfo:
        cpgwalk.EpisodeOptions(**{field: value})
    assert str(excinfo.value).startswith(message), excinfo.value
    # Also where walk's own arguments would override the field: the options are refused before any episode.
    with pytest.raises(specific):
        cpgwalk.walk("walk", steps=2, max_time=1.0, options=cpgwalk.EpisodeOptions(**{field: value}))
    with pytest.raises(specific):
        dataclasses.replace(cpgwalk.EpisodeOptions(), **{field: value})


@pytest.mark.parametrize(("field", "value", "text"), [("max_time", 1e300, "1e300"), ("dt", 1e-300, "1e-300")])
def test_huge_and_tiny_values_are_named_compactly(field: str, value: float, text: str) -> None:
    # Rust writes 1e300 with 301 digits; every invalid-parameter message writes it as 1e300.
    with pytest.raises(cpgwalk.InvalidParameterError) as err:
        cpgwalk.EpisodeOptions(**{field: value})
    message = str(err.value)
    assert f"`{field}` = {text}:" in message and len(message) < 200, message
