"""The ``cpg`` benchmark (``cpgwalk bench cpg``; timing, not a test): Matsuoka steps in Rust against a NumPy loop.

The ``cpg`` benchmark runs the paper's 6-neuron network with RK4 at dt = 1 ms: 10**6 steps through
``MatsuokaNetwork.run`` (one Rust call, GIL released) and the same equations as a plain NumPy loop (one
Python iteration per step, four right-hand-side evaluations of small array operations). The NumPy loop is
timed on fewer steps and extrapolated (its cost per step is constant); the output says so. Both start from
the same state, and the report includes their largest output difference, so the two really compute the same
thing.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidParameterError
from ..oscillator import MatsuokaNetwork

__all__ = ["CpgBenchResult", "bench_cpg", "format_cpg", "numpy_matsuoka_rk4"]

#: Speed-up the issue asks of the Rust oscillator over the NumPy loop.
TARGET_RATIO = 100.0


def numpy_matsuoka_rk4(
    weights: NDArray[np.float64],
    tau: float,
    tau_prime: float,
    beta: float,
    u0: float,
    u: NDArray[np.float64],
    v: NDArray[np.float64],
    n_steps: int,
    dt: float,
) -> NDArray[np.float64]:
    """Eqs. (1)-(3) with classical RK4 as a plain NumPy loop (the baseline of ``bench cpg``).

    Returns:
        (n_steps, N) outputs after each step.
    """
    w = np.asarray(weights, dtype=np.float64)
    u = np.array(u, dtype=np.float64)
    v = np.array(v, dtype=np.float64)
    out = np.empty((n_steps, u.shape[0]))

    def rhs(u: NDArray[np.float64], v: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        o = np.maximum(u, 0.0)
        return (-u - w @ o - beta * v + u0) / tau, (-v + o) / tau_prime

    h = dt / 6.0
    for k in range(n_steps):
        k1u, k1v = rhs(u, v)
        k2u, k2v = rhs(u + 0.5 * dt * k1u, v + 0.5 * dt * k1v)
        k3u, k3v = rhs(u + 0.5 * dt * k2u, v + 0.5 * dt * k2v)
        k4u, k4v = rhs(u + dt * k3u, v + dt * k3v)
        u = u + h * (k1u + 2.0 * (k2u + k3u) + k4u)
        v = v + h * (k1v + 2.0 * (k2v + k3v) + k4v)
        out[k] = np.maximum(u, 0.0)
    return out


@dataclass(frozen=True)
class CpgBenchResult:
    """Result of :func:`bench_cpg`.

    Attributes:
        steps: oscillator steps the comparison is about (Rust runs all of them).
        numpy_steps: steps the NumPy loop actually ran (its time is extrapolated to ``steps``).
        dt: step, s.
        rust_seconds: best wall time of the Rust run over the repeats, s.
        numpy_seconds: wall time of the NumPy loop for ``numpy_steps``, s.
        rust_steps_per_s: Rust steps per second.
        numpy_steps_per_s: NumPy steps per second.
        ratio: Rust speed / NumPy speed.
        max_abs_diff: largest |o_rust - o_numpy| over the NumPy steps.
    """

    steps: int
    numpy_steps: int
    dt: float
    rust_seconds: float
    numpy_seconds: float
    rust_steps_per_s: float
    numpy_steps_per_s: float
    ratio: float
    max_abs_diff: float

    @property
    def numpy_extrapolated_seconds(self) -> float:
        """NumPy time for ``steps``, extrapolated, s."""
        return self.steps / self.numpy_steps_per_s

    def to_dict(self) -> dict[str, float]:
        """The fields and :attr:`numpy_extrapolated_seconds`, for JSON."""
        return asdict(self) | {"numpy_extrapolated_seconds": self.numpy_extrapolated_seconds}


def bench_cpg(steps: int = 1_000_000, numpy_steps: int = 20_000, dt: float = 1e-3, repeats: int = 3) -> CpgBenchResult:
    """Time ``steps`` RK4 steps of the paper's network in Rust and ``numpy_steps`` in the NumPy loop.

    Raises:
        InvalidParameterError: steps, numpy_steps or repeats < 1.
    """
    for name, value in (("steps", steps), ("numpy_steps", numpy_steps), ("repeats", repeats)):
        if value < 1:
            raise InvalidParameterError(f"invalid parameter `{name}` = {value}: must be >= 1")
    numpy_steps = min(numpy_steps, steps)
    template = MatsuokaNetwork()
    rust_seconds = float("inf")
    for _ in range(repeats):
        net = template.copy()
        t0 = time.perf_counter()
        rust_out = net.run(steps, dt)
        rust_seconds = min(rust_seconds, time.perf_counter() - t0)
    t0 = time.perf_counter()
    np_out = numpy_matsuoka_rk4(
        template.weights,
        template.tau,
        template.tau_prime,
        template.beta,
        template.u0,
        template.u,
        template.v,
        numpy_steps,
        dt,
    )
    numpy_seconds = time.perf_counter() - t0
    rust_rate, numpy_rate = steps / rust_seconds, numpy_steps / numpy_seconds
    return CpgBenchResult(
        steps=steps,
        numpy_steps=numpy_steps,
        dt=dt,
        rust_seconds=rust_seconds,
        numpy_seconds=numpy_seconds,
        rust_steps_per_s=rust_rate,
        numpy_steps_per_s=numpy_rate,
        ratio=rust_rate / numpy_rate,
        max_abs_diff=float(np.max(np.abs(rust_out[:numpy_steps] - np_out))),
    )


def format_cpg(r: CpgBenchResult) -> str:
    """The human-readable report of :func:`bench_cpg`."""
    extrapolated = r.numpy_steps < r.steps
    numpy_line = f"  NumPy loop ({r.numpy_steps} steps timed in {r.numpy_seconds:.3f} s"
    numpy_line += f", extrapolated to {r.steps}: {r.numpy_extrapolated_seconds:.1f} s)" if extrapolated else ")"
    verdict = "meets" if r.ratio >= TARGET_RATIO else "BELOW"
    return "\n".join(
        [
            f"cpg: paper's 6-neuron Matsuoka network, RK4, dt = {r.dt * 1e3:g} ms",
            f"  Rust (MatsuokaNetwork.run, {r.steps} steps): {r.rust_seconds:.3f} s (best of the repeats)",
            numpy_line,
            f"  steps/s: Rust {r.rust_steps_per_s:.3e}, NumPy {r.numpy_steps_per_s:.3e}",
            f"  ratio Rust / NumPy: {r.ratio:.0f}x ({verdict} the {TARGET_RATIO:.0f}x target)",
            f"  same equations: max |o_rust - o_numpy| over the NumPy steps = {r.max_abs_diff:.1e}",
        ]
    )
