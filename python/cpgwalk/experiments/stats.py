"""Confidence intervals and tests of the experiments: Student t intervals of means and Welch intervals of
differences, Wilson intervals of proportions, percentile-bootstrap intervals of bounded or capped quantities,
permutation tests (sign flips of paired differences; label permutations otherwise) and effect sizes.

Paired samples (e.g. optimization runs or trials that share a seed) get the interval of the paired differences.
The resampling is seeded, so a report computed twice from the same CSV is the same. The
optimizer study adds rank-based statistics: Wilcoxon's signed-rank test of paired samples (SciPy, from the
``optimizers`` extra), Holm's correction of several p values, and quartiles.
Exact Student t quantiles for integer degrees of freedom from the closed-form CDF (Abramowitz & Stegun
26.7.3-4), so no SciPy is needed; Welch's non-integer degrees of freedom are floored (a slightly wider,
conservative interval).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: Confidence level of every interval the experiments report.
LEVEL = 0.95


def _t_central_mass(t: float, df: int) -> float:
    """P(|T| <= t) for Student's t with integer ``df`` >= 1 (A&S 26.7.3 odd df, 26.7.4 even df)."""
    theta = math.atan(t / math.sqrt(df))
    s, c2 = math.sin(theta), math.cos(theta) ** 2
    if df % 2 == 1:
        total, term = 0.0, math.cos(theta)
        if df > 1:
            total = term
            for k in range(3, df - 1, 2):  # cos^3 2/3, cos^5 (2 4)/(3 5), ... up to cos^(df-2)
                term *= c2 * (k - 1) / k
                total += term
        return 2.0 / math.pi * (theta + s * total)
    total = term = 1.0
    for k in range(2, df - 1, 2):  # cos^2 1/2, cos^4 (1 3)/(2 4), ... up to cos^(df-2)
        term *= c2 * (k - 1) / k
        total += term
    return s * total


def t_quantile(level: float, df: int) -> float:
    """The two-sided Student t critical value: t with P(|T| <= t) = ``level``, ``df`` >= 1 degrees of freedom.

    Raises:
        ValueError: ``level`` not in (0, 1) or ``df`` < 1.
    """
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), got {level}")
    if df < 1:
        raise ValueError(f"df must be >= 1, got {df}")
    lo, hi = 0.0, 1.0
    while _t_central_mass(hi, df) < level:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _t_central_mass(mid, df) < level:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12 * hi:
            break
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class MeanCI:
    """A sample mean with its confidence interval (``lo``, ``hi`` NaN when n < 2): Student t unless ``method``
    says ``"wilson"`` (a proportion) or ``"bootstrap"`` (a bounded or capped quantity)."""

    n: int
    mean: float
    sd: float
    lo: float
    hi: float
    method: str = "t"

    @property
    def half_width(self) -> float:
        """Half the interval's width (NaN when n < 2)."""
        return 0.5 * (self.hi - self.lo)


def mean_ci(values: Sequence[float] | np.ndarray, level: float = LEVEL) -> MeanCI:
    """Mean and ``level`` Student t interval, mean +- t(level, n-1) sd / sqrt(n), of finite ``values``."""
    x = np.asarray(values, dtype=float)
    n = int(x.size)
    if n == 0:
        return MeanCI(0, math.nan, math.nan, math.nan, math.nan)
    mean = float(np.mean(x))
    if n < 2:
        return MeanCI(n, mean, math.nan, math.nan, math.nan)
    sd = float(np.std(x, ddof=1))
    half = t_quantile(level, n - 1) * sd / math.sqrt(n)
    return MeanCI(n, mean, sd, mean - half, mean + half)


@dataclass(frozen=True)
class Difference:
    """mean(a) - mean(b) with its interval (Welch's t, or the t interval of the paired differences when
    ``paired``; ``method`` ``"bootstrap"`` for a percentile bootstrap); ``df`` 0 when there is no spread at
    all."""

    a: MeanCI
    b: MeanCI
    diff: float
    lo: float
    hi: float
    df: int
    paired: bool = False
    method: str = "t"


def welch_difference(
    a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray, level: float = LEVEL
) -> Difference:
    """Welch's ``level`` interval of mean(a) - mean(b) (unequal variances; df floored, at least 1).

    Both samples need n >= 2; with no spread in either the interval is the difference itself.
    """
    ca, cb = mean_ci(a, level), mean_ci(b, level)
    diff = ca.mean - cb.mean
    if ca.n < 2 or cb.n < 2:
        return Difference(ca, cb, diff, math.nan, math.nan, 0)
    va, vb = ca.sd**2 / ca.n, cb.sd**2 / cb.n
    se2 = va + vb
    if se2 == 0.0:
        return Difference(ca, cb, diff, diff, diff, 0)
    df_real = se2**2 / (va**2 / (ca.n - 1) + vb**2 / (cb.n - 1))
    df = max(1, math.floor(df_real))
    half = t_quantile(level, df) * math.sqrt(se2)
    return Difference(ca, cb, diff, diff - half, diff + half, df)


def paired_difference(
    a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray, level: float = LEVEL
) -> Difference:
    """The ``level`` t interval of the mean of the paired differences a[i] - b[i] (n >= 2 pairs).

    Raises:
        ValueError: ``a`` and ``b`` differ in length.
    """
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.shape != y.shape:
        raise ValueError(f"paired samples need equal lengths, got {x.size} and {y.size}")
    d = mean_ci(x - y, level)
    if d.n < 2:
        return Difference(mean_ci(x, level), mean_ci(y, level), d.mean, math.nan, math.nan, 0, True)
    df = 0 if d.sd == 0.0 else d.n - 1
    lo, hi = (d.mean, d.mean) if df == 0 else (d.lo, d.hi)
    return Difference(mean_ci(x, level), mean_ci(y, level), d.mean, lo, hi, df, True)


def wilson_interval(successes: int, n: int, level: float = LEVEL) -> tuple[float, float]:
    """The Wilson score interval of a proportion ``successes / n`` at ``level`` (the normal quantile: 1.96 at
    95 %); unlike the Wald interval it stays within [0, 1] and is not empty at 0 or n successes."""
    if n <= 0:
        return (math.nan, math.nan)
    z = _normal_quantile(0.5 + level / 2)
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return (lo, hi)


def _normal_quantile(q: float) -> float:
    """The standard normal quantile, by bisection of ``math.erf`` (exact to 1e-12)."""
    lo, hi = -10.0, 10.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if 0.5 * (1 + math.erf(mid / math.sqrt(2))) < q:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class PairedTest:
    """Wilcoxon's signed-rank test of paired samples ``a[i]``, ``b[i]``: ``n`` pairs, the median of the paired
    differences a - b and the two-sided p value (NaN without a pair; 1 when every difference is zero)."""

    n: int
    median_difference: float
    p: float


def wilcoxon_paired(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray) -> PairedTest:
    """The two-sided Wilcoxon signed-rank test of the differences ``a - b`` (``scipy.stats.wilcoxon``: exact for
    small samples without ties or zeros, else the normal approximation). Rank-based, so one fall (fitness
    ~1e5 against ~1e4) weighs as one rank, not as its size. With n pairs the smallest two-sided p is
    2 / 2**n: 0.0625 at 5 pairs, so 5 pairs can never reach p < 0.05.

    Raises:
        ValueError: ``a`` and ``b`` differ in length.
        MissingExtraError: SciPy is not installed (the message has the pip command).
    """
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.shape != y.shape:
        raise ValueError(f"paired samples need equal lengths, got {x.size} and {y.size}")
    d = x - y
    if d.size == 0:
        return PairedTest(0, math.nan, math.nan)
    median = float(np.median(d))
    if np.all(d == 0.0):
        return PairedTest(int(d.size), median, 1.0)
    try:
        from scipy.stats import wilcoxon  # type: ignore[import-untyped]
    except ImportError:
        from ..exceptions import MissingExtraError

        raise MissingExtraError(
            'the signed-rank tests need SciPy, from the `optimizers` extra: pip install "cpgwalk[optimizers]" '
            "(or pip install scipy)"
        ) from None
    return PairedTest(int(d.size), median, float(wilcoxon(d).pvalue))


def holm(pvalues: Sequence[float]) -> list[float]:
    """Holm's step-down adjustment of ``pvalues`` (family-wise error over all of them), in their order: the
    i-th smallest of m is multiplied by m - i + 1 (i from 1), kept monotone and capped at 1. NaN values stay
    NaN and do not count in m."""
    finite = sorted((p, i) for i, p in enumerate(pvalues) if not math.isnan(p))
    m = len(finite)
    out = [math.nan] * len(pvalues)
    running = 0.0
    for rank, (p, i) in enumerate(finite):
        running = max(running, min(1.0, (m - rank) * p))
        out[i] = running
    return out


def quartiles(values: Sequence[float] | np.ndarray) -> tuple[float, float, float]:
    """The 25th, 50th and 75th percentiles (numpy's linear interpolation); NaN for no values."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return (math.nan, math.nan, math.nan)
    q1, q2, q3 = np.percentile(x, [25.0, 50.0, 75.0])
    return (float(q1), float(q2), float(q3))


#: Resamples of the bootstrap intervals and of the Monte Carlo permutation tests.
RESAMPLES = 10_000
#: Paired samples up to this size get the exact sign-flip test (all 2**n sign patterns).
EXACT_SIGN_FLIPS = 16


def _rng() -> np.random.Generator:
    # A fixed seed: a report is a function of its CSV.
    return np.random.default_rng(20261222)


def wilson_ci(values: Sequence[float] | np.ndarray, level: float = LEVEL) -> MeanCI:
    """The share of ones among 0/1 ``values`` with its Wilson interval (stays inside [0, 1])."""
    x = np.asarray(values, dtype=float)
    n = int(x.size)
    if n == 0:
        return MeanCI(0, math.nan, math.nan, math.nan, math.nan, "wilson")
    k = round(float(x.sum()))
    lo, hi = wilson_interval(k, n, level)
    sd = float(np.std(x, ddof=1)) if n > 1 else math.nan
    return MeanCI(n, k / n, sd, lo, hi, "wilson")


def bootstrap_ci(values: Sequence[float] | np.ndarray, level: float = LEVEL) -> MeanCI:
    """The mean with its percentile-bootstrap interval (:data:`RESAMPLES` resamples): it stays inside the range
    of the data, so a step count capped at 15 or a rate in [0, 1] keeps an interval in its valid range."""
    x = np.asarray(values, dtype=float)
    n = int(x.size)
    if n < 2:
        return MeanCI(n, float(np.mean(x)) if n else math.nan, math.nan, math.nan, math.nan, "bootstrap")
    means = x[_rng().integers(0, n, (RESAMPLES, n))].mean(axis=1)
    q = (1.0 - level) / 2.0
    lo, hi = np.quantile(means, [q, 1.0 - q])
    return MeanCI(n, float(x.mean()), float(np.std(x, ddof=1)), float(lo), float(hi), "bootstrap")


def bootstrap_difference(
    a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray, *, paired: bool, level: float = LEVEL
) -> Difference:
    """mean(a) - mean(b) with its percentile-bootstrap interval: of the paired differences (pairs resampled)
    when ``paired``, else each sample resampled on its own."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ca, cb = bootstrap_ci(x, level), bootstrap_ci(y, level)
    if paired and x.shape != y.shape:
        raise ValueError(f"paired samples need equal lengths, got {x.size} and {y.size}")
    diff = ca.mean - cb.mean
    if x.size < 2 or y.size < 2:
        return Difference(ca, cb, diff, math.nan, math.nan, 0, paired, "bootstrap")
    rng = _rng()
    if paired:
        d = x - y
        if np.all(d == d[0]):
            return Difference(ca, cb, diff, diff, diff, 0, True, "bootstrap")
        means = d[rng.integers(0, d.size, (RESAMPLES, d.size))].mean(axis=1)
    else:
        if np.all(x == x[0]) and np.all(y == y[0]):
            return Difference(ca, cb, diff, diff, diff, 0, False, "bootstrap")
        means = x[rng.integers(0, x.size, (RESAMPLES, x.size))].mean(axis=1) - y[
            rng.integers(0, y.size, (RESAMPLES, y.size))
        ].mean(axis=1)
    q = (1.0 - level) / 2.0
    lo, hi = np.quantile(means, [q, 1.0 - q])
    df = d.size - 1 if paired else x.size + y.size - 2
    return Difference(ca, cb, diff, float(lo), float(hi), df, paired, "bootstrap")


def permutation_p(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray, *, paired: bool) -> float:
    """The two-sided permutation p value of mean(a) - mean(b): for ``paired`` samples the signs of the paired
    differences are flipped (every one of the 2**n patterns up to :data:`EXACT_SIGN_FLIPS` pairs, else
    :data:`RESAMPLES` random ones), otherwise the pooled values are relabelled at random. Monte Carlo p values
    are (1 + hits) / (1 + resamples), never 0. NaN with fewer than two values per sample; 1 when nothing
    differs."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.size < 2 or y.size < 2:
        return math.nan
    if paired:
        if x.shape != y.shape:
            raise ValueError(f"paired samples need equal lengths, got {x.size} and {y.size}")
        d = x - y
        observed = abs(d.mean())
        if observed == 0.0:
            return 1.0
        tol = 1e-12 * max(1.0, observed)
        if d.size <= EXACT_SIGN_FLIPS:
            signs = 1.0 - 2.0 * ((np.arange(2**d.size)[:, None] >> np.arange(d.size)) & 1)
            return float(np.mean(np.abs(signs @ d) / d.size >= observed - tol))
        signs = _rng().choice([-1.0, 1.0], (RESAMPLES, d.size))
        hits = int(np.sum(np.abs(signs @ d) / d.size >= observed - tol))
        return (1 + hits) / (1 + RESAMPLES)
    pooled = np.concatenate([x, y])
    observed = abs(x.mean() - y.mean())
    if observed == 0.0:
        return 1.0
    tol = 1e-12 * max(1.0, observed)
    rng = _rng()
    perms = np.argsort(rng.random((RESAMPLES, pooled.size)), axis=1)
    shuffled = pooled[perms]
    stat = np.abs(shuffled[:, : x.size].mean(axis=1) - shuffled[:, x.size :].mean(axis=1))
    return (1 + int(np.sum(stat >= observed - tol))) / (1 + RESAMPLES)


def effect_size(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray, *, paired: bool) -> float:
    """The standardized effect of mean(a) - mean(b): Cohen's d_z (mean over sd of the paired differences) when
    ``paired``, else Hedges' g (over the pooled sd, small-sample corrected). NaN with no spread or fewer than
    two values."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.size < 2 or y.size < 2:
        return math.nan
    if paired:
        d = x - y
        sd = float(np.std(d, ddof=1))
        return float(d.mean()) / sd if sd > 0 else math.nan
    na, nb = x.size, y.size
    pooled = math.sqrt(((na - 1) * np.var(x, ddof=1) + (nb - 1) * np.var(y, ddof=1)) / (na + nb - 2))
    if pooled == 0:
        return math.nan
    correction = 1.0 - 3.0 / (4.0 * (na + nb) - 9.0)
    return float(x.mean() - y.mean()) / pooled * correction


@dataclass(frozen=True)
class Survival:
    """A Kaplan-Meier survival curve: at each distinct event time ``times[i]`` the probability ``survival[i]`` of
    not having fallen yet, with its pointwise ``level`` interval (Greenwood's variance on the log(-log S) scale,
    which stays in [0, 1]); ``n`` episodes, ``events`` falls, the rest censored (ended otherwise)."""

    n: int
    events: int
    times: np.ndarray
    survival: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    def at(self, t: float) -> tuple[float, float, float]:
        """S(t) and its interval (1 before the first fall)."""
        i = int(np.searchsorted(self.times, t, side="right")) - 1
        if i < 0:
            return (1.0, 1.0, 1.0)
        return (float(self.survival[i]), float(self.lo[i]), float(self.hi[i]))

    def median(self) -> float:
        """The first time at which S falls to 0.5 or below (NaN if it never does: more than half survive)."""
        below = np.nonzero(self.survival <= 0.5)[0]
        return float(self.times[below[0]]) if below.size else math.nan


def kaplan_meier(
    times: Sequence[float] | np.ndarray, events: Sequence[bool] | np.ndarray, level: float = LEVEL
) -> Survival:
    """The Kaplan-Meier estimate of the time to fall from episodes ending at ``times`` (s), ``events[i]`` true
    for a fall and false for an episode that ended without one (censored at its end).

    Raises:
        ValueError: ``times`` and ``events`` differ in length.
    """
    t = np.asarray(times, dtype=float)
    e = np.asarray(events, dtype=bool)
    if t.shape != e.shape:
        raise ValueError(f"times and events need equal lengths, got {t.size} and {e.size}")
    z = _normal_quantile(0.5 + level / 2.0)
    out_t, out_s, out_lo, out_hi = [], [], [], []
    s, greenwood = 1.0, 0.0
    for u in np.unique(t[e]):
        at_risk = int(np.sum(t >= u))
        d = int(np.sum((t == u) & e))
        s *= 1.0 - d / at_risk
        if at_risk > d:
            greenwood += d / (at_risk * (at_risk - d))
        out_t.append(float(u))
        out_s.append(s)
        if 0.0 < s < 1.0 and greenwood > 0.0:
            # log(-log S) interval (Kalbfleisch & Prentice)
            se = math.sqrt(greenwood) / abs(math.log(s))
            out_lo.append(s ** math.exp(z * se))
            out_hi.append(s ** math.exp(-z * se))
        else:
            out_lo.append(0.0 if s == 0.0 else s)
            out_hi.append(1.0 if s == 1.0 else s)
    return Survival(int(t.size), int(e.sum()), np.array(out_t), np.array(out_s), np.array(out_lo), np.array(out_hi))


def logrank_p(
    times_a: Sequence[float], events_a: Sequence[bool], times_b: Sequence[float], events_b: Sequence[bool]
) -> float:
    """The two-sided log-rank test of equal time-to-fall distributions (chi-square, 1 degree of freedom); 1 when
    neither sample has a fall."""
    ta, tb = np.asarray(times_a, dtype=float), np.asarray(times_b, dtype=float)
    ea, eb = np.asarray(events_a, dtype=bool), np.asarray(events_b, dtype=bool)
    all_t = np.unique(np.concatenate([ta[ea], tb[eb]]))
    if all_t.size == 0:
        return 1.0
    observed_minus_expected, variance = 0.0, 0.0
    for u in all_t:
        na, nb = int(np.sum(ta >= u)), int(np.sum(tb >= u))
        da, db = int(np.sum((ta == u) & ea)), int(np.sum((tb == u) & eb))
        n, d = na + nb, da + db
        if n < 2:
            continue
        observed_minus_expected += da - d * na / n
        variance += d * (na / n) * (nb / n) * (n - d) / (n - 1)
    if variance <= 0.0:
        return 1.0
    chi2 = observed_minus_expected**2 / variance
    return math.erfc(math.sqrt(chi2 / 2.0))
