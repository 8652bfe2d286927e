"""Every error cpgwalk raises is a cpgwalk.CpgwalkError that also keeps the built-in class a user expects, and
the CLI prints it as one line."""

from __future__ import annotations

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
