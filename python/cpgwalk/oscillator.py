"""The Matsuoka neural oscillator network of eqs. (1)-(3) (Matsuoka 1985), with the paper's 6-neuron weights.

Model, for neurons i = 1..N (``W[i, j]`` = weight of neuron j's output on neuron i; positive inhibits)::

    tau  du_i/dt = -u_i - sum_j W[i, j] o_j - beta v_i + u0 + feed_i
    tau' dv_i/dt = -v_i + o_i
    o_i = max(0, u_i)

Time constants from the paper's A_tau: ``tau = 0.105 A_tau`` s, ``tau' = 0.132 A_tau`` s (section 3), so the
period is proportional to A_tau. beta and u0 are not in the paper; the defaults beta = 2.5, u0 = 1 put the
paper's X-pair weight 2.0 inside Matsuoka's oscillation range ``1 + tau/tau' < w < 1 + beta`` and make the
outputs swing by about +-0.4. Fixed-step RK4 (default) or Euler; every step runs in Rust.

Weight readings (``variant=``, ``WEIGHT_VARIANTS``): ``"printed"`` (default) is section 2.2 exactly as
printed; ``"w15"`` moves w1,4 to w1,5 (a plausible typo that gives the 90 deg X-Z lag the paper asks for;
"printed" gives about 75 deg). Any other network takes an explicit ``weights=`` (N, N) array.
"""

from __future__ import annotations

from ._core import WEIGHT_VARIANTS, MatsuokaNetwork, paper_weights

__all__ = ["WEIGHT_VARIANTS", "MatsuokaNetwork", "paper_weights"]
