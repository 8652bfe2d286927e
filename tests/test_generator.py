"""The pattern generator (eqs. 4-8) from Python: trajectories equal the equations applied to the oscillator
outputs, the lateral switch, presets, units (cm in, m out), the lifted foot's swing direction, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import cpgwalk
from cpgwalk.generator import COMMANDED_COLUMNS, GAIT_PRESETS, GaitPreset, GaitTrajectory, PatternGenerator
from cpgwalk.rollout import COMMANDED_COLUMNS as ROLLOUT_COLUMNS

DT = 1e-3


def test_trajectories_are_eqs_4_to_8_of_the_outputs() -> None:
    ax, ay, az, zc = 3.0, 4.0, 1.2, 19.0  # cm
    traj = PatternGenerator(ax, ay, az, zc, 1.5).run(3.0, DT)
    o = traj.oscillator
    assert len(traj) == 3000 and o.shape == (3000, 6)
    x, z, y = o[:, 0] - o[:, 1], o[:, 2] - o[:, 3], o[:, 4] - o[:, 5]
    np.testing.assert_allclose(traj.plx, -ax / 100 * x, rtol=0, atol=1e-15)
    np.testing.assert_allclose(traj.prx, ax / 100 * x, rtol=0, atol=1e-15)
    np.testing.assert_allclose(traj.plz, zc / 100 - az / 100 * z, rtol=0, atol=1e-15)
    np.testing.assert_allclose(traj.prz, zc / 100 + az / 100 * z, rtol=0, atol=1e-15)
    np.testing.assert_allclose(traj.pcohy, ay / 100 * y, rtol=0, atol=1e-15)
    assert np.array_equal(traj.plx, -traj.prx)
    np.testing.assert_allclose(traj.time, DT * np.arange(1, 3001), rtol=1e-12)
    assert traj.dt == DT and PatternGenerator().run(0.5).dt == DT
    assert traj.commanded.shape == (3000, 5) and COMMANDED_COLUMNS == ROLLOUT_COLUMNS


def test_outputs_are_the_networks() -> None:
    g = PatternGenerator.preset("sec3.2", variant="w15")
    net = cpgwalk.MatsuokaNetwork.from_a_tau(1.5, variant="w15")
    assert np.array_equal(g.run(1.0, DT).oscillator, net.run(1000, DT))
    assert np.array_equal(g.oscillator, net.outputs) and g.variant == "w15"


def test_lateral_off_gives_zero_pcohy() -> None:
    on, off = PatternGenerator(lateral=True).run(2.0, DT), PatternGenerator(lateral=False).run(2.0, DT)
    assert not off.pcohy.any() and on.pcohy.any()
    assert np.array_equal(on.plx, off.plx) and np.array_equal(on.plz, off.plz)


def test_step_and_run_agree_and_time_continues() -> None:
    a, b = PatternGenerator(), PatternGenerator()
    traj = a.run(0.2, DT)
    rows = np.array([b.step(DT) for _ in range(200)])
    assert np.array_equal(rows, traj.commanded) and np.array_equal(b.command, rows[-1])
    later = a.run(0.1, DT)
    assert later.time[0] == pytest.approx(0.201) and a.time == pytest.approx(0.3)


def test_presets_hold_the_paper_values() -> None:
    assert set(GAIT_PRESETS) == {"sec3.1", "sec3.2", "sec3.4"}
    p = GAIT_PRESETS["sec3.1"]
    assert (p.ax, p.az, p.a_tau, p.zc) == (2.0, 1.0, 1.5, 20.0)
    d = PatternGenerator()
    assert (d.ax, d.ay, d.az, d.zc, d.a_tau, d.lateral) == (p.ax, p.ay, p.az, p.zc, p.a_tau, p.lateral)
    p = GAIT_PRESETS["sec3.2"]
    assert (p.ax, p.az, p.a_tau) == (3.0, 1.2, 1.5)
    p = GAIT_PRESETS["sec3.4"]
    assert (p.ax, p.ay, p.az, p.a_tau) == (2.0, 3.0, 0.5, 4.0)
    assert all(isinstance(q, GaitPreset) and q.name == name for name, q in GAIT_PRESETS.items())
    g = PatternGenerator.preset("sec3.4", ay=5.0)
    assert g.ay == 5.0 and g.ax == 2.0 and g.a_tau == 4.0 and g.tau == pytest.approx(0.42)
    with pytest.raises(AttributeError):
        p.ax = 1.0  # type: ignore[misc]
    with pytest.raises(ValueError, match="`name`"):
        PatternGenerator.preset("sec9")


def test_the_lifted_left_foot_swings_forward() -> None:
    for variant in ("printed", "w15"):
        g = PatternGenerator.preset("sec3.1", variant=variant)
        t = g.run(12.0, DT)
        s = slice(4000, None)
        lifted = t.plz[s][:-1] < 0.20
        forward = np.diff(t.plx[s])[lifted] > 0
        print(f"{variant}: while the left foot is lifted, PLX increases {100 * forward.mean():.1f}% of the time")
        assert forward.mean() > 0.85


def test_result_is_a_frozen_record() -> None:
    t = PatternGenerator().run(0.01, DT)
    assert isinstance(t, GaitTrajectory) and len(t) == 10
    with pytest.raises(AttributeError):
        t.plx = t.prx  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        t.plx[0] = 1.0
    assert t.plx is t.plx and t.commanded.flags.writeable is False


@settings(max_examples=30, deadline=None)
@given(bad=st.sampled_from([math.nan, math.inf, -math.inf]), name=st.sampled_from(["ax", "ay", "az", "zc", "a_tau"]))
def test_non_finite_parameters_are_named(bad: float, name: str) -> None:
    with pytest.raises(ValueError, match=f"`{name}`"):
        PatternGenerator(**{name: bad})  # type: ignore[arg-type]


def test_bad_values_are_named() -> None:
    for zc in (0.0, -5.0):
        with pytest.raises(ValueError, match="`zc`"):
            PatternGenerator(zc=zc)
    with pytest.raises(ValueError, match="`a_tau`"):
        PatternGenerator(a_tau=0.0)
    g = PatternGenerator()
    with pytest.raises(ValueError, match="`duration`"):
        g.run(0.0, DT)
    with pytest.raises(ValueError, match="`duration`"):
        g.run(1e-4, DT)
    with pytest.raises(ValueError, match="`dt`"):
        g.run(1.0, -DT)
    with pytest.raises(ValueError, match="`feed`"):
        g.step(DT, np.zeros(5))
    with pytest.raises(ValueError, match="`variant`"):
        PatternGenerator(variant="w16")
    with pytest.raises(ValueError, match="`weights`"):
        PatternGenerator(weights=np.zeros((4, 4)))
    with pytest.raises(TypeError):
        PatternGenerator(ax="two")  # type: ignore[arg-type]
