"""The Matsuoka network (eqs. 1-3) from Python: API, physics (limit cycle, convergence, the paper's
periods and phase lags) and refusal of bad input. Measured values are printed (``pytest -s``)."""

from __future__ import annotations

import math
import threading

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import cpgwalk
from cpgwalk import MatsuokaNetwork, paper_weights
from cpgwalk.analysis import gait_phases, period

DT = 1e-3


def test_printed_weights_are_section_2_2() -> None:
    w = paper_weights()
    expected = {
        (1, 2): 2.0, (2, 1): 2.0,
        (3, 4): 1.5, (4, 3): 1.5, (5, 6): 1.5, (6, 5): 1.5,
        (1, 3): 0.25, (1, 4): 0.25, (2, 4): 0.25, (2, 6): 0.25,
        (3, 2): 0.5, (5, 2): 0.5, (4, 1): 0.5, (6, 1): 0.5,
        (3, 6): 0.5, (6, 3): 0.5, (4, 5): 0.5, (5, 4): 0.5,
    }  # fmt: skip
    got = {(i + 1, j + 1): w[i, j] for i, j in zip(*np.nonzero(w), strict=True)}
    assert got == expected
    w15 = paper_weights("w15")
    assert (w15[0, 3], w15[0, 4]) == (0.0, 0.25)
    diff = np.argwhere(w15 != w)
    assert diff.tolist() == [[0, 3], [0, 4]]


def test_defaults_are_a_tau_1_5_and_match_from_a_tau() -> None:
    a, b = MatsuokaNetwork(), MatsuokaNetwork.from_a_tau(1.5)
    assert (a.tau, a.tau_prime, a.beta, a.u0, a.integrator) == pytest.approx((0.1575, 0.198, 2.5, 1.0, "rk4"))
    assert (b.tau, b.tau_prime) == pytest.approx((0.105 * 1.5, 0.132 * 1.5))
    assert np.array_equal(a.run(100, DT), b.run(100, DT))
    assert len(a) == a.n == 6 and a.weights.shape == (6, 6)
    assert np.array_equal(MatsuokaNetwork(variant="w15").weights, paper_weights("w15"))
    assert (a.variant, MatsuokaNetwork(weights=paper_weights()).variant) == ("printed", None)


def test_default_state_and_explicit_state() -> None:
    net = MatsuokaNetwork()
    assert net.u.tolist() == [0.1, 0.0, 0.1, 0.0, 0.1, 0.0] and net.v.tolist() == [0.0] * 6
    net = MatsuokaNetwork(u=[0.3, -0.1, 0, 0, 0, 0], v=np.ones(6))
    assert net.outputs.tolist() == [0.3, 0.0, 0.0, 0.0, 0.0, 0.0]
    net.set_state(np.zeros(6), np.zeros(6))
    assert not net.outputs.any()
    net.reset()
    assert net.u[0] == 0.1


def test_run_equals_repeated_steps_with_constant_and_per_step_feed() -> None:
    rng = np.random.default_rng(0)
    feed = rng.normal(scale=0.05, size=(200, 6))
    a, b = MatsuokaNetwork(), MatsuokaNetwork()
    out = a.run(200, DT, feed)
    rows = np.array([b.step(DT, f) for f in feed])
    assert out.shape == (200, 6) and np.array_equal(out, rows)
    assert np.array_equal(a.u, b.u) and np.array_equal(a.v, b.v)
    c, d = MatsuokaNetwork(), MatsuokaNetwork()
    assert np.array_equal(c.run(50, DT, feed[0]), np.array([d.step(DT, feed[0]) for _ in range(50)]))
    assert MatsuokaNetwork().run(0, DT).shape == (0, 6)


def test_copy_is_independent() -> None:
    a = MatsuokaNetwork()
    a.run(10, DT)
    b = a.copy()
    a.run(10, DT)
    assert not np.array_equal(a.u, b.u)
    b.run(10, DT)
    assert np.array_equal(a.u, b.u)


def test_run_releases_the_gil() -> None:
    net = MatsuokaNetwork()
    worker = threading.Thread(target=net.run, args=(1_000_000, DT))
    ticks = 0
    worker.start()
    while worker.is_alive():
        ticks += 1
    worker.join()
    # With the GIL held for the whole run the loop could not spin while the worker runs.
    assert ticks > 1000, ticks


def _cycle_states(net: MatsuokaNetwork, dt: float, duration: float) -> np.ndarray:
    """(u, v) at each upward zero crossing of u1 (linear interpolation)."""
    states, prev = [], np.concatenate([net.u, net.v])
    for _ in range(int(duration / dt)):
        net.step(dt)
        now = np.concatenate([net.u, net.v])
        if prev[0] < 0.0 <= now[0]:
            f = -prev[0] / (now[0] - prev[0])
            states.append(prev + f * (now - prev))
        prev = now
    return np.array(states)


def test_settles_on_a_limit_cycle() -> None:
    s = _cycle_states(MatsuokaNetwork(), 2e-4, 10.0)
    moves = np.abs(np.diff(s, axis=0)).max(axis=1)
    print("state change between successive returns:", " ".join(f"{m:.1e}" for m in moves))
    assert len(s) >= 10
    assert moves[5:].max() < 1e-6


@pytest.mark.parametrize("variant", ["printed", "w15"])
def test_period_is_proportional_to_a_tau(variant: str) -> None:
    ratios = []
    for a_tau in (0.5, 1.0, 1.5, 2.0, 4.0):
        n = int(25 * 0.55 * a_tau / DT)
        o = MatsuokaNetwork.from_a_tau(a_tau, variant=variant).run(n, DT)[n // 5 :]
        p = period(o[:, 0] - o[:, 1], DT)
        ratios.append(p / a_tau)
        print(f"{variant}: A_tau {a_tau}: period {p:.5f} s, period/A_tau {p / a_tau:.5f} s")
    assert max(ratios) - min(ratios) < 1e-4 * min(ratios)
    assert ratios[2] == pytest.approx({"printed": 0.5428, "w15": 0.5133}[variant], abs=5e-4)


@pytest.mark.parametrize(("variant", "xz_deg"), [("printed", 75.23), ("w15", 90.0)])
def test_paper_phase_differences(variant: str, xz_deg: float) -> None:
    o = MatsuokaNetwork.from_a_tau(1.5, variant=variant).run(20_000, DT)[4000:]
    ph = gait_phases(o, DT)
    print(f"{variant}: X-Z lag {ph.xz_lag_deg:.3f} deg (paper 90), Z-COHY lag {ph.z_cohy_lag_deg:.4f} deg (paper 0)")
    assert ph.xz_lag_deg == pytest.approx(xz_deg, abs=0.3)
    assert abs(ph.z_cohy_lag) < 1e-3
    assert np.abs((o[:, 2] - o[:, 3]) - (o[:, 4] - o[:, 5])).max() < 1e-6


def _state_after(dt: float, horizon: float, integrator: str, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    net = MatsuokaNetwork(u=u, v=v, integrator=integrator)  # type: ignore[arg-type]
    net.run(round(horizon / dt), dt)
    return np.concatenate([net.u, net.v])


def test_rk4_is_fourth_order_where_smooth() -> None:
    # Near the all-active fixed point u = 1/6 every neuron stays active for 0.2 s: a smooth, linear regime.
    u, v = np.array([0.20, 0.14, 0.18, 0.15, 0.17, 0.16]), np.full(6, 1 / 6)
    ref = _state_after(1e-5, 0.2, "rk4", u, v)
    errs = [np.abs(_state_after(dt, 0.2, "rk4", u, v) - ref).max() for dt in (0.02, 0.01, 0.005, 0.0025)]
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    print("RK4 smooth regime error ratios per halving:", np.round(ratios, 2))
    assert np.all((ratios > 14) & (ratios < 18))


def test_rk4_on_the_limit_cycle_is_second_order_and_agrees_with_euler() -> None:
    # The max(0, u) kinks limit RK4 to about second order on the cycle (see the Rust convergence test).
    u, v = MatsuokaNetwork().u, MatsuokaNetwork().v
    ref = _state_after(1e-5, 2.0, "rk4", u, v)
    dts = (0.008, 0.004, 0.002, 0.001, 0.0005)
    errs = np.array([np.abs(_state_after(dt, 2.0, "rk4", u, v) - ref).max() for dt in dts])
    mean_ratio = (errs[0] / errs[-1]) ** (1 / (len(errs) - 1))
    print("RK4 limit-cycle errors:", " ".join(f"{e:.2e}" for e in errs), f"mean ratio {mean_ratio:.2f}")
    assert errs[-1] < errs[0] / 30 and 2.5 < mean_ratio < 8
    euler = _state_after(1e-5, 2.0, "euler", u, v)
    assert np.abs(euler - ref).max() < 2e-4


# --- bad input -------------------------------------------------------------------------------------------

bad_positive = st.sampled_from([0.0, -1.0, -1e-9, math.nan, math.inf, -math.inf])
non_finite = st.sampled_from([math.nan, math.inf, -math.inf])


@settings(max_examples=30, deadline=None)
@given(bad=bad_positive, name=st.sampled_from(["tau", "tau_prime"]))
def test_bad_time_constants_are_named(bad: float, name: str) -> None:
    with pytest.raises(ValueError, match=f"`{name}`"):
        MatsuokaNetwork(**{name: bad})  # type: ignore[arg-type]


@settings(max_examples=20, deadline=None)
@given(bad=bad_positive)
def test_bad_a_tau_and_dt_are_named(bad: float) -> None:
    with pytest.raises(ValueError, match="`a_tau`"):
        MatsuokaNetwork.from_a_tau(bad)
    net = MatsuokaNetwork()
    with pytest.raises(ValueError, match="`dt`"):
        net.step(bad)
    with pytest.raises(ValueError, match="`dt`"):
        net.run(10, bad)


@settings(max_examples=30, deadline=None)
@given(bad=non_finite, index=st.integers(0, 5), which=st.sampled_from(["u", "v", "feed", "weights"]))
def test_non_finite_values_anywhere_are_named(bad: float, index: int, which: str) -> None:
    x = np.zeros(6)
    x[index] = bad
    if which in ("u", "v"):
        with pytest.raises(ValueError, match=rf"`{which}\[{index}\]`"):
            MatsuokaNetwork(**{which: x})  # type: ignore[arg-type]
    elif which == "feed":
        with pytest.raises(ValueError, match=rf"`feed\[{index}\]`"):
            MatsuokaNetwork().step(DT, x)
        with pytest.raises(ValueError, match="`feed"):
            MatsuokaNetwork().run(3, DT, np.tile(x, (3, 1)))
    else:
        w = paper_weights()
        w[index, 0] = bad
        with pytest.raises(ValueError, match=rf"`weights\[{index * 6}\]`"):
            MatsuokaNetwork(weights=w)


def test_wrong_shapes_are_value_errors() -> None:
    with pytest.raises(ValueError, match="`weights`"):
        MatsuokaNetwork(weights=np.zeros((3, 4)))
    with pytest.raises(ValueError, match="`weights`"):
        MatsuokaNetwork(weights=np.zeros(36))
    with pytest.raises(ValueError, match="`u`"):
        MatsuokaNetwork(u=np.zeros(5))
    with pytest.raises(ValueError, match="`v`"):
        MatsuokaNetwork(v=np.zeros((6, 1)))
    net = MatsuokaNetwork()
    with pytest.raises(ValueError, match="`feed`"):
        net.step(DT, np.zeros(7))
    with pytest.raises(ValueError, match="`feed`"):
        net.run(5, DT, np.zeros((4, 6)))
    with pytest.raises(ValueError, match="`u`"):
        net.set_state(np.zeros(3), np.zeros(6))
    with pytest.raises(ValueError, match="`n_steps`"):
        net.run(-1, DT)


def test_unknown_names_and_wrong_types() -> None:
    with pytest.raises(ValueError, match="`variant`"):
        paper_weights("w14")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="`variant`"):
        MatsuokaNetwork(variant="w14")
    with pytest.raises(TypeError, match="`weights` must be an \\(N, N\\) array, got the str 'w15'"):
        MatsuokaNetwork(weights="w15")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="not both"):
        MatsuokaNetwork(variant="w15", weights=paper_weights("w15"))
    with pytest.raises(ValueError, match="`integrator`"):
        MatsuokaNetwork(integrator="rk2")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="`variant`"):
        paper_weights(3)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="`integrator`"):
        MatsuokaNetwork(integrator=4)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="tau"):
        MatsuokaNetwork(tau="fast")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="`feed`"):
        MatsuokaNetwork().step(DT, ["a"] * 6)
    with pytest.raises(ValueError, match="`beta`"):
        MatsuokaNetwork(beta=-0.5)
    with pytest.raises(ValueError, match="`u0`"):
        MatsuokaNetwork(u0=math.nan)


def test_public_names() -> None:
    assert cpgwalk.WEIGHT_VARIANTS == ("printed", "w15")
    assert cpgwalk.MatsuokaNetwork is MatsuokaNetwork is cpgwalk._core.MatsuokaNetwork
    assert "tau_prime" in (MatsuokaNetwork.__doc__ or "") and (MatsuokaNetwork.run.__doc__ or "").strip()
