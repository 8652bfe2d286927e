"""``cpgwalk bench cpg`` at a small size (not timing-asserted): it runs, reports both rates and the ratio, and
the NumPy baseline computes the same outputs as Rust."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

import cpgwalk
from cpgwalk import MatsuokaNetwork
from cpgwalk.bench.cpg import CpgBenchResult, bench_cpg, format_cpg, numpy_matsuoka_rk4
from cpgwalk.cli import main


def test_numpy_baseline_is_the_same_rk4() -> None:
    net = MatsuokaNetwork()
    ref = numpy_matsuoka_rk4(net.weights, net.tau, net.tau_prime, net.beta, net.u0, net.u, net.v, 500, 1e-3)
    np.testing.assert_allclose(net.run(500, 1e-3), ref, rtol=0, atol=1e-13)


def test_bench_cpg_small() -> None:
    r = bench_cpg(steps=5000, numpy_steps=200, repeats=1)
    assert (r.steps, r.numpy_steps) == (5000, 200)
    assert r.rust_steps_per_s > 0 and r.numpy_steps_per_s > 0
    assert r.max_abs_diff < 1e-12
    with pytest.raises(cpgwalk.InvalidParameterError, match="`steps`"):
        bench_cpg(steps=0)


def test_report_of_hand_made_timings() -> None:
    # 10^6 Rust steps in 0.25 s (4e6 steps/s) against 20,000 NumPy steps in 2 s (1e4 steps/s): NumPy would
    # need 100 s for 10^6 steps, Rust is 400x faster, above the 100x target.
    r = CpgBenchResult(
        steps=1_000_000,
        numpy_steps=20_000,
        dt=1e-3,
        rust_seconds=0.25,
        numpy_seconds=2.0,
        rust_steps_per_s=4e6,
        numpy_steps_per_s=1e4,
        ratio=400.0,
        max_abs_diff=0.0,
    )
    assert r.numpy_extrapolated_seconds == pytest.approx(100.0)
    report = format_cpg(r)
    assert "extrapolated to 1000000: 100.0 s" in report
    assert "ratio Rust / NumPy: 400x (meets the 100x target)" in report
    assert "(BELOW the 100x target)" in format_cpg(replace(r, ratio=50.0))


def test_cli_bench_cpg(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "cpg", "--steps", "3000", "--numpy-steps", "100", "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    assert "Rust" in out and "NumPy" in out and "extrapolated" in out and "ratio Rust / NumPy" in out
    assert main(["bench", "cpg", "--steps", "3000", "--numpy-steps", "100", "--repeats", "1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["steps"] == 3000 and data["ratio"] > 0


def test_cli_bench_needs_a_known_benchmark() -> None:
    for argv in (["bench"], ["bench", "nothing"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2
