//! Eq. (15) of Park et al. on hand-computed episodes, and the scoring of falls, no progress and
//! numerical failures (finite, and ranking longer/further walks better).

use approx::assert_relative_eq;
use cpg_core::fitness::{EpisodeOutcome, FitnessWeights, walking_fitness, walking_fitness_terms};

fn walk(t1_s: f64, distance_m: f64, perr_abs_sum_m: f64, steps: u32) -> EpisodeOutcome {
    EpisodeOutcome {
        t1_s,
        distance_m,
        perr_abs_sum_m,
        steps,
        fell: false,
        numerical_failure: false,
        stalled_horizon_s: None,
    }
}

fn fall(t1_s: f64, distance_m: f64, perr_abs_sum_m: f64, steps: u32) -> EpisodeOutcome {
    EpisodeOutcome {
        fell: true,
        ..walk(t1_s, distance_m, perr_abs_sum_m, steps)
    }
}

#[test]
fn completed_episode_is_the_literal_formula() {
    let w = FitnessWeights::default();
    // 15 steps in 7.5 s over 0.75 m, 3 m of summed lateral error: 500 * 7.5 / 0.75 + 100 * 3.
    assert_eq!(walking_fitness(&walk(7.5, 0.75, 3.0, 15), &w), 5000.0 + 300.0);
    // The paper's second setting, ky = 200.
    let w200 = FitnessWeights { ky: 200.0, ..w };
    assert_eq!(walking_fitness(&walk(7.5, 0.75, 3.0, 15), &w200), 5000.0 + 600.0);
    let t = walking_fitness_terms(&walk(7.5, 0.75, 3.0, 15), &w);
    assert_eq!((t.speed, t.lateral, t.fall, t.total), (5000.0, 300.0, 0.0, 5300.0));
}

#[test]
fn a_fall_adds_bp_scaled_by_the_missing_steps() {
    let w = FitnessWeights::default();
    // Fell after 5 of 15 steps: 500 * 2.5 / 0.25 + 100 * 1 + 1e5 * (1 + 10/15).
    let f = walking_fitness(&fall(2.5, 0.25, 1.0, 5), &w);
    assert_relative_eq!(f, 5000.0 + 100.0 + 1e5 * (1.0 + 10.0 / 15.0), max_relative = 1e-15);
    // Falling on the last step still costs the paper's constant BP; more steps than the target, too.
    assert_relative_eq!(walking_fitness(&fall(7.5, 0.75, 3.0, 15), &w), 5300.0 + 1e5);
    assert_relative_eq!(walking_fitness(&fall(9.0, 0.9, 3.0, 18), &w), 5000.0 + 300.0 + 1e5);
}

#[test]
fn zero_negative_and_tiny_distance_score_the_capped_speed_term() {
    let w = FitnessWeights::default();
    let cap = 500.0 / 0.01;
    assert_eq!(walking_fitness(&walk(10.0, 0.0, 0.0, 0), &w), cap);
    assert_eq!(walking_fitness(&walk(10.0, -0.3, 0.0, 0), &w), cap);
    assert_eq!(walking_fitness(&walk(10.0, 1e-9, 0.0, 0), &w), cap);
    // The cap does not depend on T1: a long standstill is not ranked below a short one.
    assert_eq!(walking_fitness(&walk(1.0, 0.0, 0.0, 0), &w), cap);
    // T1 = 0 (fell or failed at once): the cap, no division by zero.
    assert_eq!(walking_fitness(&fall(0.0, 0.0, 0.0, 0), &w), cap + 2e5);
    // Just above the floor the literal formula applies: 0.02 m/s gives kx / 0.02.
    assert_relative_eq!(
        walking_fitness(&walk(10.0, 0.2, 0.0, 3), &w),
        25_000.0,
        max_relative = 1e-15
    );
}

#[test]
fn walking_longer_before_a_fall_ranks_better() {
    // A robot walking 0.05 m per 0.5 s step with 0.2 m of lateral error per step, falling after n steps.
    let w = FitnessWeights::default();
    let score = |n: u32| {
        let n_f = f64::from(n);
        walking_fitness(&fall(0.3 + 0.5 * n_f, 0.05 * n_f, 0.2 * n_f, n), &w)
    };
    let scores: Vec<f64> = (0..=15).map(score).collect();
    assert!(scores.windows(2).all(|p| p[1] < p[0]), "{scores:?}");
    // Every fall is worse than completing the walk, and than standing still for the whole episode.
    let done = walking_fitness(&walk(7.5, 0.75, 3.0, 15), &w);
    let standstill = walking_fitness(&walk(7.5, 0.0, 0.0, 0), &w);
    assert!(scores.iter().all(|&s| s > done && s > standstill));
    // Further before falling (same steps and time) is better too.
    assert!(walking_fitness(&fall(3.0, 0.4, 1.0, 6), &w) < walking_fitness(&fall(3.0, 0.2, 1.0, 6), &w));
}

#[test]
fn numerical_failure_is_finite_and_never_beats_the_same_fall() {
    let w = FitnessWeights::default();
    let broken = EpisodeOutcome {
        numerical_failure: true,
        ..walk(4.0, 0.4, 2.0, 8)
    };
    assert_eq!(walking_fitness(&broken, &w), 5e4 + 200.0 + 2e5);
    assert!(walking_fitness(&broken, &w) >= walking_fitness(&fall(4.0, 0.4, 2.0, 8), &w));
    assert!(walking_fitness(&broken, &w) >= walking_fitness(&fall(0.0, 0.0, 2.0, 0), &w));
    // Non-finite or impossible values count as a numerical failure even without the flag.
    for o in [
        walk(f64::NAN, 0.4, 2.0, 8),
        walk(4.0, f64::INFINITY, 2.0, 8),
        walk(4.0, 0.4, f64::NAN, 8),
        walk(-1.0, 0.4, 2.0, 8),
        walk(4.0, 0.4, -2.0, 8),
    ] {
        let f = walking_fitness(&o, &w);
        assert!(f.is_finite() && f >= 5e4 + 2e5, "{o:?} -> {f}");
    }
    // Overflowing terms are clamped, the result stays finite.
    assert!(walking_fitness(&walk(4.0, 0.4, 1e308, 8), &w).is_finite());
}

#[test]
fn weights_are_validated() {
    assert!(FitnessWeights::default().validate().is_ok());
    let bad = [
        (
            FitnessWeights {
                kx: -1.0,
                ..Default::default()
            },
            "kx",
        ),
        (
            FitnessWeights {
                ky: f64::NAN,
                ..Default::default()
            },
            "ky",
        ),
        (
            FitnessWeights {
                fall_penalty: f64::INFINITY,
                ..Default::default()
            },
            "fall_penalty",
        ),
        (
            FitnessWeights {
                min_speed_m_s: 0.0,
                ..Default::default()
            },
            "min_speed_m_s",
        ),
        (
            FitnessWeights {
                target_steps: 0,
                ..Default::default()
            },
            "target_steps",
        ),
    ];
    for (w, name) in bad {
        let e = w.validate().unwrap_err().to_string();
        assert!(e.contains(&format!("`{name}`")), "{e}");
    }
}

#[test]
fn a_stalled_episode_scores_as_standing_to_its_horizon() {
    let w = FitnessWeights::default();
    // Stopped stepping at T1 = 4 s after 0.02 m and 0.5 m of summed error; the time limit is at T1 = 19.5 s.
    let stalled = EpisodeOutcome {
        stalled_horizon_s: Some(19.5),
        ..walk(4.0, 0.02, 0.5, 3)
    };
    // d is floored at 1 cm/s x 19.5 s = 0.195 m; the error is extrapolated at its rate: 0.5 x 19.5 / 4.
    let expected = 500.0 * 19.5 / 0.195 + 100.0 * 0.5 * 19.5 / 4.0;
    assert_relative_eq!(walking_fitness(&stalled, &w), expected, max_relative = 1e-12);
    // The same as the full time-limit episode that gathers error at the same rate and no more distance.
    assert_relative_eq!(
        walking_fitness(&stalled, &w),
        walking_fitness(&walk(19.5, 0.02, 0.5 * 19.5 / 4.0, 3), &w),
        max_relative = 1e-12
    );
    // A horizon that is not later than T1 changes nothing.
    let at_end = EpisodeOutcome {
        stalled_horizon_s: Some(4.0),
        ..walk(4.0, 0.02, 0.5, 3)
    };
    assert_eq!(
        walking_fitness(&at_end, &w),
        walking_fitness(&walk(4.0, 0.02, 0.5, 3), &w)
    );
}
