"""Period and phase lag of sampled periodic signals (one implementation, in Rust, shared with its tests).

Signals are uniformly sampled (sample k at ``k * dt``). Slice off the transient before calling: both
functions assume the whole signal is periodic, and need at least two whole periods.

- :func:`period`: mean spacing of the upward mean-crossings, located by linear interpolation; a crossing
  counts only after the signal dipped 5% of its peak-to-peak range below the mean (noise hysteresis).
- :func:`phase_lag`: phase of the fundamental Fourier component of each signal, integrated over the whole
  periods of ``a``; positive when ``b`` lags ``a``, in (-pi, pi].
- :func:`gait_phases`: the paper's two phase conditions measured on oscillator outputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ._core import period, phase_lag, upward_crossings
from .exceptions import InvalidParameterError, ParameterTypeError, _describe

__all__ = ["GaitPhases", "gait_phases", "period", "phase_lag", "upward_crossings"]


@dataclass(frozen=True)
class GaitPhases:
    """Period and phase differences of the paper's oscillator signals.

    Attributes:
        period: period of X = o1 - o2, s.
        xz_lag: lag of Z = o3 - o4 behind X, rad (the paper asks pi/2).
        z_cohy_lag: lag of COHY = o5 - o6 behind Z, rad (the paper asks 0).
    """

    period: float
    xz_lag: float
    z_cohy_lag: float

    @property
    def xz_lag_deg(self) -> float:
        """X-Z lag, degrees."""
        return math.degrees(self.xz_lag)

    @property
    def z_cohy_lag_deg(self) -> float:
        """Z-COHY lag, degrees."""
        return math.degrees(self.z_cohy_lag)


def gait_phases(oscillator: ArrayLike, dt: float) -> GaitPhases:
    """Measure :class:`GaitPhases` on (T, 6) oscillator outputs o1..o6 (transient already removed), e.g.
    ``GaitTrajectory.oscillator`` or ``Rollout.oscillator``.

    Raises:
        InvalidParameterError: not (T, 6), or the signals do not oscillate over two whole periods.
        ParameterTypeError: not an array of real numbers.
    """
    try:
        o = np.asarray(oscillator)
    except (TypeError, ValueError) as e:  # ragged lists, objects that refuse conversion
        raise ParameterTypeError(
            f"oscillator: expected a (T, 6) array of real numbers, got {_describe(oscillator)}"
        ) from e
    if o.dtype.kind not in "fiub":  # complex (NumPy would drop the imaginary part), str, object, ...
        raise ParameterTypeError(f"oscillator: expected a (T, 6) array of real numbers, got dtype {o.dtype}")
    o = o.astype(np.float64)
    if o.ndim != 2 or o.shape[1] != 6:
        raise InvalidParameterError(f"wrong shape for `oscillator`: expected (T, 6), got {o.shape}")
    x, z, y = o[:, 0] - o[:, 1], o[:, 2] - o[:, 3], o[:, 4] - o[:, 5]
    return GaitPhases(period=period(x, dt), xz_lag=phase_lag(x, z, dt), z_cohy_lag=phase_lag(z, y, dt))
