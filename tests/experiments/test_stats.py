"""The statistics of the summaries: permutation tests, bootstrap and Wilson intervals, effect sizes, Holm."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cpgwalk.experiments import common
from cpgwalk.experiments.stats import (
    bootstrap_ci,
    bootstrap_difference,
    effect_size,
    holm,
    permutation_p,
    wilson_ci,
)


def test_the_exact_sign_flip_test_counts_every_sign_pattern() -> None:
    # five positive differences: only all-plus and all-minus are as extreme, 2 of 32 patterns
    assert permutation_p([2, 3, 4, 5, 6], [1, 1, 1, 1, 1], paired=True) == pytest.approx(2 / 32)
    assert permutation_p([1, 2, 3], [1, 2, 3], paired=True) == 1.0
    assert math.isnan(permutation_p([1.0], [2.0], paired=True))


def test_the_label_permutation_test_matches_the_exact_count() -> None:
    # 5 against 5, completely separated: 2 of the C(10, 5) = 252 labellings are as extreme
    p = permutation_p([10, 11, 12, 13, 14], [0, 1, 2, 3, 4], paired=False)
    assert p == pytest.approx(2 / 252, abs=0.004)
    assert p == permutation_p([10, 11, 12, 13, 14], [0, 1, 2, 3, 4], paired=False)  # seeded: the same twice


def test_bootstrap_intervals_stay_in_the_range_of_a_capped_count() -> None:
    steps = np.array([15.0] * 18 + [3.0, 7.0])
    ci = bootstrap_ci(steps)
    assert ci.method == "bootstrap" and ci.lo < ci.mean < ci.hi <= 15.0
    d = bootstrap_difference(steps, np.full(20, 15.0), paired=True)
    assert d.hi <= 0.0 and d.lo >= -12.0 and d.method == "bootstrap"
    assert common.fmt_ci(ci).startswith("14.")  # mean [lo, hi]
    assert "[" in common.fmt_ci(ci) and "±" not in common.fmt_ci(ci)


def test_a_fall_rate_has_its_wilson_interval() -> None:
    ci = wilson_ci([1.0] + [0.0] * 19)
    assert (ci.mean, round(ci.lo, 4), round(ci.hi, 4)) == (0.05, 0.0089, 0.2361)
    assert common.interval_of([0.0] * 20, "fell").lo == 0.0  # never below 0, unlike 0.05 +- 0.105


def test_effect_sizes() -> None:
    d = np.array([1.0, 2.0, 3.0])
    assert effect_size(d + 1.0, np.ones(3), paired=True) == pytest.approx(d.mean() / d.std(ddof=1))
    g = effect_size([2.0, 3.0, 4.0], [1.0, 2.0, 3.0], paired=False)
    assert g == pytest.approx(1.0 * (1 - 3 / (4 * 6 - 9)))


def test_holm_over_a_summary_changes_the_verdicts_a_single_test_would_give() -> None:
    # six positive paired differences: exact sign-flip p = 2 / 64 = 0.031 for each claim
    rows = [{"c": c, "seed": str(s), "m": str(v)} for s in range(6) for c, v in (("a", s + 2.0), ("b", 1.0))]
    rows += [{"c": c, "seed": str(s), "n": str(v)} for s in range(6) for c, v in (("a", s + 3.0), ("b", 2.0))]
    claims = [
        common.Claim("a beats b on m", "m", "m", {"c": "a"}, {"c": "b"}, "seed", True),
        common.Claim("a beats b on n", "n", "n", {"c": "a"}, {"c": "b"}, "seed", True),
    ]
    rows_m = [r for r in rows if "m" in r]
    rows_n = [r for r in rows if "n" in r]
    alone = common.judge(rows_m, claims[0])
    assert alone.p == pytest.approx(2 / 64) and alone.outcome == "holds"
    both = [common.judge(rows_m, claims[0]), common.judge(rows_n, claims[1])]
    adjusted = holm([v.p for v in both])
    assert adjusted == pytest.approx([4 / 64, 4 / 64])
    family = common.judge_all(rows_m, claims[:1])
    assert family[0].outcome == "holds" and family[0].family == 1
    # judged together (same rows holding both metrics), each is adjusted to 0.0625 > 0.05: not resolved
    merged = [{**a, **b} for a, b in zip(rows_m, rows_n, strict=True)]
    together = common.judge_all(merged, claims)
    assert [v.p_adjusted for v in together] == pytest.approx([4 / 64, 4 / 64])
    assert [v.outcome for v in together] == ["not resolved", "not resolved"]
    assert "Holm-adjusted p = 0.062 over the 2 claims" in together[0].sentence()


def test_the_froude_number_of_a_walk() -> None:
    # 0.07 m/s at a 0.198 m hip height: v^2 / (g L) = 0.0049 / 1.942
    assert common.froude(0.07, 0.198) == pytest.approx(0.07**2 / (9.81 * 0.198))
    assert common.froude(-0.01, 0.2) < 0.0


def test_clearance_notes_count_trials_closer_than_the_contact_distance() -> None:
    from cpgwalk.experiments import render

    rows = [{"foot_clearance_min": str(c), "dt": "", "physics": ""} for c in (0.017, 0.0019, -0.0001, 0.006)]
    (note,) = render.clearance_notes(rows)
    assert note.startswith("In 2 of 4 trials the feet came closer than the contact distance")
    assert "1 of them overlapping; closest -0.10 mm" in note
    (apart,) = render.clearance_notes(rows[:1])
    assert apart.startswith("The feet stayed apart") and "17.0 mm" in apart


def test_kaplan_meier_against_the_hand_computed_curve() -> None:
    from cpgwalk.experiments.stats import kaplan_meier

    # falls at 1, 2 and 3 s, one episode censored at 2 s: S = 3/4, then 3/4 x 2/3, then 0
    km = kaplan_meier([1.0, 2.0, 2.0, 3.0], [True, False, True, True])
    assert km.times.tolist() == [1.0, 2.0, 3.0]
    assert km.survival == pytest.approx([0.75, 0.5, 0.0])
    assert km.median() == 2.0 and (km.n, km.events) == (4, 3)
    s, lo, hi = km.at(1.5)
    assert s == 0.75 and 0.0 <= lo < s < hi <= 1.0
    assert km.at(0.5) == (1.0, 1.0, 1.0)
    assert math.isnan(kaplan_meier([20.0, 20.0], [False, False]).median())  # nobody fell


def test_the_log_rank_test_against_the_hand_computed_statistic() -> None:
    from cpgwalk.experiments.stats import logrank_p

    # A falls at 1 and 2 s, B survives to 10 s: O - E = 0.5 + 2/3, V = 0.25 + 2/9, chi2 = (7/6)^2 / (17/36)
    chi2 = (7 / 6) ** 2 / (17 / 36)
    assert logrank_p([1.0, 2.0], [True, True], [10.0, 10.0], [False, False]) == pytest.approx(
        math.erfc(math.sqrt(chi2 / 2))
    )
    assert logrank_p([1.0, 2.0], [True, True], [1.0, 2.0], [True, True]) == pytest.approx(1.0)
    assert logrank_p([5.0], [False], [5.0], [False]) == 1.0
