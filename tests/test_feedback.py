"""The FSR feedback (eqs. 9-14) from Python: hand-computed examples, zero feed for balanced loads, a
NumPy transcription of the equations on random loads, and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cpgwalk import derived_forces, feedback
from cpgwalk.feedback import SENSOR_CORNERS


def test_corner_order() -> None:
    assert tuple(SENSOR_CORNERS) == ("front_left", "front_right", "back_left", "back_right")


def test_hand_computed_example() -> None:
    left, right = [1.0, 2.0, 3.0, 4.0], [0.5, 0.0, 2.5, 1.0]
    d = derived_forces(left, right)
    assert d == {
        "FL": 10.0, "FR": 4.0, "FLf": 3.0, "FLb": 7.0, "FRf": 0.5, "FRb": 3.5,
        "FLl": 4.0, "FLr": 6.0, "FRl": 3.0, "FRr": 1.0,
    }  # fmt: skip
    # Feed1 = 0.5 ((3 - 7) - (0.5 - 3.5)) = -0.5; Feed3 = 2 (10 - 4) = 12; Feed5 = -0.25 ((4 - 6) + (3 - 1)) = 0
    assert feedback(left, right, 0.5, 2.0, -0.25).tolist() == [-0.5, 0.5, 12.0, -12.0, 0.0, 0.0]
    # Both feet loaded on their left edges: Feed5 = -0.25 ((6 - 2) + (4 - 2)) = -1.5
    assert feedback([3, 1, 3, 1], [2, 1, 2, 1], 0.5, 2.0, -0.25).tolist() == [0.0, 0.0, 4.0, -4.0, -1.5, 1.5]


@settings(max_examples=50, deadline=None)
@given(load=st.floats(0, 50), gains=st.tuples(*[st.floats(-10, 10)] * 3))
def test_symmetric_loads_give_zero_feed(load: float, gains: tuple[float, float, float]) -> None:
    assert not feedback([load] * 4, [load] * 4, *gains).any()
    # The right foot the mirror image of the left (front-left <-> front-right): every pathway balances.
    left = np.array([load, 2 * load, 0.5 * load, load])
    right = left[[1, 0, 3, 2]]
    np.testing.assert_allclose(feedback(left, right, *gains), 0.0, atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(
    left=st.lists(st.floats(0, 100), min_size=4, max_size=4),
    right=st.lists(st.floats(0, 100), min_size=4, max_size=4),
    gains=st.tuples(*[st.floats(-5, 5)] * 3),
)
def test_matches_a_numpy_transcription(left: list[float], right: list[float], gains: tuple[float, ...]) -> None:
    k1, k2, k3 = gains
    (lfl, lfr, lbl, lbr), (rfl, rfr, rbl, rbr) = left, right  # corners of each sole
    f1 = k1 * (((lfl + lfr) - (lbl + lbr)) - ((rfl + rfr) - (rbl + rbr)))
    f3 = k2 * (sum(left) - sum(right))
    f5 = k3 * (((lfl + lbl) - (lfr + lbr)) + ((rfl + rbl) - (rfr + rbr)))
    np.testing.assert_allclose(feedback(left, right, k1, k2, k3), [f1, -f1, f3, -f3, f5, -f5], rtol=1e-12, atol=1e-9)


@settings(max_examples=30, deadline=None)
@given(bad=st.sampled_from([math.nan, math.inf, -math.inf]), index=st.integers(0, 3), foot=st.sampled_from([0, 1]))
def test_non_finite_readings_are_named(bad: float, index: int, foot: int) -> None:
    soles = [np.ones(4), np.ones(4)]
    soles[foot][index] = bad
    name = ("fsr_left", "fsr_right")[foot]
    with pytest.raises(ValueError, match=rf"`{name}\[{index}\]`"):
        feedback(soles[0], soles[1], 1.0, 1.0, 1.0)


def test_bad_shapes_and_gains() -> None:
    with pytest.raises(ValueError, match="`fsr_left`"):
        feedback(np.ones(3), np.ones(4), 1, 1, 1)
    with pytest.raises(ValueError, match="`fsr_right`"):
        feedback(np.ones(4), np.ones((2, 4)), 1, 1, 1)
    for i, name in enumerate(("k1", "k2", "k3")):
        gains = [1.0, 1.0, 1.0]
        gains[i] = math.nan
        with pytest.raises(ValueError, match=f"`{name}`"):
            feedback(np.ones(4), np.ones(4), *gains)
    with pytest.raises(TypeError, match="`fsr_left`"):
        feedback("heavy", np.ones(4), 1, 1, 1)
