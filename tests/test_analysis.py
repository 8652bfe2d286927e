"""Period and phase lag (cpgwalk.analysis, implemented in Rust) on signals with known answers, and their
refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cpgwalk import InvalidParameterError, PatternGenerator
from cpgwalk.analysis import gait_phases, period, phase_lag, upward_crossings

DT = 1e-3
T = np.arange(8000) * DT


@settings(max_examples=40, deadline=None)
@given(p=st.floats(0.2, 1.5), offset=st.floats(-5, 5), amp=st.floats(0.01, 10), phase=st.floats(0, 2 * math.pi))
def test_period_of_sines(p: float, offset: float, amp: float, phase: float) -> None:
    x = offset + amp * np.sin(2 * np.pi * T / p + phase)
    assert period(x, DT) == pytest.approx(p, rel=1e-5)


@settings(max_examples=40, deadline=None)
@given(lag=st.floats(-math.pi + 1e-3, math.pi), p=st.floats(0.3, 1.2))
def test_phase_lag_recovers_the_shift(lag: float, p: float) -> None:
    a = np.cos(2 * np.pi * T / p)
    b = 0.3 + 2.0 * np.cos(2 * np.pi * T / p - lag)  # b lags a by `lag`
    got = phase_lag(a, b, DT)
    assert -math.pi < got <= math.pi
    assert math.remainder(got - lag, 2 * math.pi) == pytest.approx(0.0, abs=1e-4)  # pi and -pi + eps are one lag


def test_lag_sign_convention_and_wrap() -> None:
    a = np.sin(2 * np.pi * T)
    assert phase_lag(a, np.sin(2 * np.pi * T - 0.5), DT) == pytest.approx(0.5, abs=1e-5)
    assert phase_lag(a, np.sin(2 * np.pi * T + 0.5), DT) == pytest.approx(-0.5, abs=1e-5)
    assert phase_lag(a, -a, DT) == pytest.approx(math.pi, abs=1e-6)  # (-pi, pi]: never -pi


def test_non_sinusoidal_signal_uses_the_fundamental() -> None:
    a = np.sign(np.sin(2 * np.pi * T / 0.8))  # square wave
    b = np.roll(a, 200)  # delayed by 0.2 s = a quarter period
    assert period(a, DT) == pytest.approx(0.8, abs=1e-3)
    assert phase_lag(a, b, DT) == pytest.approx(math.pi / 2, abs=1e-2)


def test_crossings_ignore_noise_near_the_mean() -> None:
    x = np.sin(2 * np.pi * T) + 0.01 * (-1) ** np.arange(T.size)
    c = upward_crossings(x, DT)
    np.testing.assert_allclose(c, [1, 2, 3, 4, 5, 6, 7], atol=2e-3)


def test_gait_phases_of_the_paper_network() -> None:
    t = PatternGenerator().run(16.0, DT)
    ph = gait_phases(t.oscillator[4000:], DT)
    print(f"printed weights: period {ph.period:.4f} s, X-Z {ph.xz_lag_deg:.2f} deg, Z-COHY {ph.z_cohy_lag_deg:.3f} deg")
    assert ph.period == pytest.approx(0.8142, abs=1e-3)
    with pytest.raises(InvalidParameterError, match="`oscillator`"):
        gait_phases(t.oscillator[:, :5], DT)


def test_refusals_name_the_argument() -> None:
    x = np.sin(2 * np.pi * T)
    with pytest.raises(ValueError, match="`x`"):
        period(np.ones(1000), DT)  # flat
    with pytest.raises(ValueError, match="`x`"):
        period(x[:300], DT)  # less than two periods
    with pytest.raises(ValueError, match="`x`"):
        period([1.0, 2.0], DT)
    with pytest.raises(ValueError, match="`dt`"):
        period(x, 0.0)
    bad = x.copy()
    bad[10] = math.nan
    with pytest.raises(ValueError, match=r"`x\[10\]`"):
        period(bad, DT)
    with pytest.raises(ValueError, match="`b`"):
        phase_lag(x, x[:100], DT)
    with pytest.raises(ValueError, match="`b`"):
        phase_lag(x, np.full_like(x, 3.0), DT)
    with pytest.raises(ValueError, match="`a`"):
        phase_lag(np.zeros_like(x), x, DT)
    with pytest.raises(ValueError, match=r"`b\[10\]`"):
        phase_lag(x, bad, DT)
    with pytest.raises(ValueError, match="`x`"):
        period(np.zeros((10, 2)), DT)
