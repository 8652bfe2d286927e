"""The QEA from Python: ask/tell, qea_minimize on Python callables, checkpoints, and bad input."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import cpgwalk
from cpgwalk import QEA, qea_minimize


def sphere(x: np.ndarray) -> float:
    return float(np.sum(x**2))


def reproducible(q: QEA) -> dict[str, Any]:
    """The state without wall times: what must match between equivalent runs."""
    state = json.loads(q.state_json())
    for h in state["history"]:
        del h["wall_time_s"]
    return state


def test_ask_decodes_within_bounds_on_the_resolution_grid() -> None:
    bounds = [(-5.0, 5.0), (0.0, 1.0), (10.0, 20.0)]
    q = QEA(bounds, bits=10, population=7, seed=3)
    xs = q.ask()
    assert xs.shape == (7, 3) and xs.dtype == np.float64
    lo, hi = np.array(bounds).T
    assert np.all(xs >= lo) and np.all(xs <= hi)
    np.testing.assert_allclose(q.resolution, (hi - lo) / 1023)
    k = (xs - lo) / q.resolution
    np.testing.assert_allclose(k, np.round(k), atol=1e-9)
    np.testing.assert_array_equal(q.ask(), xs)  # pure until tell
    np.testing.assert_array_equal(q.bounds, np.array(bounds))
    assert q.theta.shape == (7, 30)
    np.testing.assert_allclose(q.theta, math.pi / 4)


def test_tell_advances_and_records_history() -> None:
    q = QEA([(-1.0, 1.0)] * 2, seed=1)
    assert q.best is None and q.generation == 0
    for _ in range(5):
        xs = q.ask()
        q.tell(np.sum(xs**2, axis=1))
    assert (q.generation, q.nfev, q.population, q.dimension) == (5, 50, 10, 2)
    h = q.history
    np.testing.assert_array_equal(h.generation, np.arange(5))
    np.testing.assert_array_equal(h.nfev, np.arange(1, 6) * 10)
    assert np.all(np.diff(h.best) <= 0) and np.all(h.best <= h.mean) and np.all(h.mean <= h.worst)
    assert np.all(np.diff(h.wall_time_s) >= 0)
    best = q.best
    assert best is not None
    assert best[1] == h.best[-1] and best[1] == pytest.approx(sphere(best[0]))


def test_qea_minimize_equals_the_ask_tell_loop_and_reaches_the_sphere_target() -> None:
    r = qea_minimize(sphere, [(-5.0, 5.0)] * 8, generations=None, max_evaluations=10_000, target=1e-3, seed=0)
    assert r.stop_reason == "target" and r.fun <= 1e-3 and r.nfev <= 10_000
    assert r.x.shape == (8,) and r.fun == pytest.approx(sphere(r.x))
    q = QEA([(-5.0, 5.0)] * 8, seed=0)
    while q.nfev < r.nfev:
        q.tell([sphere(x) for x in q.ask()])
    assert q.best is not None
    np.testing.assert_array_equal(q.best[0], r.x)
    np.testing.assert_array_equal(q.history.best, r.history.best)
    assert (r.nit, len(r.history)) == (q.generation, q.generation)
    # One set of names: the History columns are the checkpoint's history keys.
    assert set(r.history.columns) == set(json.loads(q.state_json())["history"][0])


def test_resume_from_state_json_equals_the_uninterrupted_run() -> None:
    opts: dict[str, Any] = {"seed": 9, "gray": True, "h_epsilon": 0.01, "global_period": 20}
    bounds = [(-5.12, 5.12)] * 4

    def rastrigin(x: np.ndarray) -> float:
        return float(np.sum(x**2 - 10 * np.cos(2 * np.pi * x) + 10))

    whole = QEA(bounds, **opts)
    whole.run(rastrigin, generations=60)
    part = QEA(bounds, **opts)
    part.run(rastrigin, generations=23)
    resumed = QEA.from_state_json(part.state_json())
    assert resumed.generation == 23
    assert resumed.run(rastrigin, generations=60) == "generations"
    assert reproducible(resumed) == reproducible(whole)
    assert resumed.best is not None and whole.best is not None
    np.testing.assert_array_equal(resumed.best[0], whole.best[0])


def test_nan_fitness_is_scored_worst_and_counted() -> None:
    q = QEA([(0.0, 1.0)], population=4)
    q.tell([np.nan, 2.0, np.nan, 3.0])
    assert q.nan_evaluations == 2
    assert q.best is not None and q.best[1] == 2.0
    assert q.history.worst[0] == math.inf

    r = qea_minimize(lambda x: math.nan, [(0.0, 1.0)], generations=3)
    assert (r.fun, r.nan_evaluations, r.nfev) == (math.inf, 30, 30)

    r = qea_minimize(lambda x: math.nan if x[0] < 0 else float((x[0] - 1) ** 2), [(-5.0, 5.0)], generations=100)
    assert 0 < r.nan_evaluations < r.nfev and r.x[0] >= 0 and r.fun < 1e-3


def test_an_exception_in_the_objective_propagates_and_keeps_the_state() -> None:
    calls = 0

    def flaky(x: np.ndarray) -> float:
        nonlocal calls
        calls += 1
        if calls == 25:
            raise RuntimeError("simulator exploded")
        return sphere(x)

    q = QEA([(-1.0, 1.0)] * 2)
    with pytest.raises(RuntimeError, match="simulator exploded"):
        q.run(flaky, generations=10)
    assert q.generation == 2  # the two complete generations; the third was abandoned
    with pytest.raises(RuntimeError, match="simulator exploded"):
        qea_minimize(lambda x: (_ for _ in ()).throw(RuntimeError("simulator exploded")), [(0.0, 1.0)])
    with pytest.raises(KeyboardInterrupt):
        qea_minimize(lambda x: (_ for _ in ()).throw(KeyboardInterrupt()), [(0.0, 1.0)])


def test_a_non_numeric_objective_is_a_type_error() -> None:
    with pytest.raises(TypeError, match=r"expected `f` to return a real number, got .fast. \(str\)"):
        qea_minimize(lambda x: "fast", [(0.0, 1.0)])  # type: ignore[arg-type,return-value]
    # NumPy scalars and 0-d values are fine.
    r = qea_minimize(lambda x: np.float32(x[0]), [(0.0, 1.0)], generations=2)  # type: ignore[arg-type,return-value]
    assert r.nfev == 20


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"bounds": [(1.0, 1.0)]}, r"`bounds\[0\]` = \(1, 1\): lower bound must be < upper bound"),
        ({"bounds": [(0.0, 1.0), (2.0, -2.0)]}, r"`bounds\[1\]`"),
        ({"bounds": [(math.nan, 1.0)]}, r"`bounds\[0\]` = \(NaN, 1\): bounds must be finite"),
        ({"bounds": [(0.0, math.inf)]}, r"bounds must be finite"),
        ({"bounds": [0.0, 1.0]}, r"wrong shape for `bounds`: expected \(D, 2\), got \(2,\)"),
        ({"bounds": [(0.0, 1.0, 2.0)]}, r"expected \(D, 2\), got \(1, 3\)"),
        ({"bounds": np.zeros((0, 2))}, r"bounds"),
        ({"population": 0}, r"`population` = 0"),
        ({"population": -3}, r"`population` = -3"),
        ({"bits": 0}, r"`bits` = 0"),
        ({"bits": 53}, r"`bits` = 53"),
        ({"seed": -1}, r"`seed` = -1"),
        ({"seed": 2**64}, r"`seed`"),
        ({"delta": math.inf}, r"`delta` = inf"),
        ({"delta": math.nan}, r"`delta` = NaN"),
        ({"local_group": 0}, r"`local_group` = 0"),
        ({"local_period": 0}, r"`local_period` = 0"),
        ({"global_period": -1}, r"`global_period` = -1"),
        ({"h_epsilon": 0.5}, r"`h_epsilon` = 0.5"),
    ],
)
def test_bad_arguments_raise_value_errors_naming_them(kwargs: dict[str, Any], match: str) -> None:
    args = {"bounds": [(0.0, 1.0)], **kwargs}
    with pytest.raises(ValueError, match=match):
        QEA(**args)


def test_bad_fitness_and_termination_raise_value_errors() -> None:
    q = QEA([(0.0, 1.0)], population=4)
    with pytest.raises(ValueError, match=r"wrong shape for `fitness`: expected \(4,\), got \(3,\)"):
        q.tell([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"expected \(4,\), got \(4, 1\)"):
        q.tell(np.zeros((4, 1)))
    assert q.generation == 0
    with pytest.raises(ValueError, match="set generations or max_evaluations"):
        q.run(sphere)
    with pytest.raises(ValueError, match="`max_evaluations` = 3"):
        q.run(sphere, max_evaluations=3)
    with pytest.raises(ValueError, match="`generations` = -1"):
        q.run(sphere, generations=-1)
    with pytest.raises(ValueError, match="no generation"):
        q.result()
    for bad in ["", "{", "[]", json.dumps({"format": "cpgwalk.qea/0"})]:
        with pytest.raises(ValueError, match="`state`"):
            QEA.from_state_json(bad)


def test_corrupt_checkpoints_are_value_errors() -> None:
    q = QEA([(0.0, 1.0)] * 2, population=4)
    q.run(sphere, generations=3)
    state = json.loads(q.state_json())
    state["theta"] = state["theta"][:-1]
    with pytest.raises(ValueError, match="theta"):
        QEA.from_state_json(json.dumps(state))


@given(lo=st.floats(allow_nan=True, allow_infinity=True), hi=st.floats(allow_nan=True, allow_infinity=True))
def test_any_float_bounds_construct_or_raise_value_error(lo: float, hi: float) -> None:
    try:
        q = QEA([(lo, hi)], population=2)
    except ValueError as e:
        assert "bounds[0]" in str(e)
    else:
        assert lo < hi and np.all(np.isfinite(q.ask()))


def test_public_names() -> None:
    for name in ["QEA", "History", "QeaResult", "qea_minimize"]:
        assert name in cpgwalk.__all__
