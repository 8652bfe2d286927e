"""The argument checks the built-in optimizers share: the box the driver hands to ``setup``, the run seed, the
populations given back to ``tell``, and option values (each error names the option and its value)."""

from __future__ import annotations

import math
import numbers

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError, ParameterTypeError, _describe


def option_name(key: str) -> str:
    """How an error names option ``key``: ``optimizer_options["sigma0"]``."""
    return f'optimizer_options["{key}"]'


def positive_int(name: str, value: object) -> int:
    """``value`` as an int >= 1 (a population or batch size); ``name`` is how the error names it."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ParameterTypeError(f"{name}: expected an int, got {_describe(value)}")
    if value < 1:
        raise InvalidParameterError(f"invalid parameter `{name}` = {_describe(value)}: must be >= 1")
    return int(value)


def count(name: str, value: object) -> int:
    """``value`` as an int >= 0 (a number of restarts)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ParameterTypeError(f"{name}: expected an int, got {_describe(value)}")
    if value < 0:
        raise InvalidParameterError(f"invalid parameter `{name}` = {_describe(value)}: must be >= 0")
    return int(value)


def positive_float(name: str, value: object) -> float:
    """``value`` as a finite float > 0."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterTypeError(f"{name}: expected a float, got {_describe(value)}")
    v = float(value)
    if not (math.isfinite(v) and v > 0.0):
        raise InvalidParameterError(f"invalid parameter `{name}` = {_describe(value)}: must be finite and > 0")
    return v


def boolean(name: str, value: object) -> bool:
    """``value`` as a bool (``True``/``False`` or a numpy bool, not 0/1)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterTypeError(f"{name}: expected a bool, got {_describe(value)}")
    return bool(value)


def point(name: str, value: object) -> tuple[float, ...]:
    """``value`` as a non-empty sequence of finite floats (a start point; its length is checked by ``setup``)."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ParameterTypeError(f"{name}: expected a sequence of floats, got {_describe(value)}") from None
    if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a)):
        raise InvalidParameterError(
            f"invalid parameter `{name}` = {_describe(value)}: must be a non-empty 1-D sequence of finite floats"
        )
    return tuple(float(v) for v in a)


def bounds(value: object) -> NDArray[np.float64]:
    """The box ``(D, 2)`` of ``setup`` as a float64 array: finite, ``lo < hi`` per row."""
    try:
        b = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ParameterTypeError(f"bounds: expected a float array of shape (D, 2), got {_describe(value)}") from None
    if b.ndim != 2 or b.shape[0] < 1 or b.shape[1] != 2:
        raise InvalidParameterError(f"invalid parameter `bounds` = {_describe(value)}: must have shape (D, 2), D >= 1")
    if not (np.all(np.isfinite(b)) and np.all(b[:, 0] < b[:, 1])):
        raise InvalidParameterError(f"invalid parameter `bounds` = {_describe(value)}: need finite lo < hi per row")
    return b


def seed(value: object) -> int:
    """The run seed of ``setup``: an int >= 0."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ParameterTypeError(f"seed: expected an int, got {_describe(value)}")
    if value < 0:
        raise InvalidParameterError(f"invalid parameter `seed` = {_describe(value)}: must be >= 0")
    return int(value)


def told(x: object, fitness: object, asked: NDArray[np.float64] | None) -> NDArray[np.float64]:
    """``fitness`` of ``tell`` as a float64 ``(n,)`` array, after checking that ``x`` is the population ``asked``
    (the built-ins learn from the rows they sampled, so other rows would be a driver bug)."""
    if asked is None:
        raise InvalidParameterError("tell: called without a pending ask (call setup, then ask, then tell)")
    xa = np.asarray(x, dtype=np.float64)
    if not np.array_equal(xa, asked):
        raise InvalidParameterError(
            f"invalid parameter `x` = {_describe(x)}: tell needs the population the last ask returned, shape "
            f"{asked.shape}"
        )
    f = np.asarray(fitness, dtype=np.float64)
    if f.shape != (asked.shape[0],) or not np.all(np.isfinite(f)):
        raise InvalidParameterError(
            f"invalid parameter `fitness` = {_describe(fitness)}: need {asked.shape[0]} finite values, shape (n,)"
        )
    return f


def seed_for(run_seed: int, *stream: int) -> int:
    """A seed in [0, 2**32) derived from the run seed and a stream index (a restart, a generation), so each
    stream is reproducible on its own: a resumed run draws exactly what the uninterrupted one drew."""
    return int(np.random.SeedSequence([run_seed, *stream]).generate_state(1)[0])


def in_box(u: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64]) -> NDArray[np.float64]:
    """``x = lo + u (hi - lo)`` for unit-box rows ``u``, clipped so rounding never leaves ``[lo, hi]``."""
    return np.asarray(np.clip(lo + u * (hi - lo), lo, hi), dtype=np.float64)
