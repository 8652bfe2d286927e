//! Bad input to the walking optimization is refused with errors naming it; an episode the simulation
//! cannot survive scores the documented numerical-failure penalty of eq. (15) instead of failing the run.

mod optimize_support;

use std::sync::Arc;

use cpg_core::fitness::{EpisodeOutcome, FitnessWeights, walking_fitness};
use hsr_sim::episode::EpisodeOptions;
use hsr_sim::model::RobotModel;
use hsr_sim::optimize::{ParamName, SearchSpace, WalkingObjective};
use hsr_sim::params::WalkParams;
use hsr_sim::rollout::EndReason;
use optimize_support::{objective, options};

#[test]
fn bad_options_are_named() {
    let obj = objective("walk", 3, 3.0, 1, 0);
    let e = options(0, 2, 0, None).optimize(&obj, None, None, |_| {}).unwrap_err();
    assert!(e.to_string().contains("`population`"), "{e}");
    let e = options(4, 0, 0, None).optimize(&obj, None, None, |_| {}).unwrap_err();
    assert!(e.to_string().contains("`generations`"), "{e}");
    // An unwritable checkpoint fails before any episode is simulated.
    let mut o = options(4, 2, 0, None);
    o.options.checkpoint = Some("/nonexistent/dir/checkpoint.json".into());
    let e = o
        .optimize(&obj, None, None, |_| panic!("no generation should run"))
        .unwrap_err();
    assert!(e.to_string().contains("/nonexistent/dir"), "{e}");

    let model = Arc::new(RobotModel::hsr9());
    let space = SearchSpace::paper(WalkParams::default(), &model).unwrap();
    let new = |w: FitnessWeights, o: EpisodeOptions, k: usize| {
        WalkingObjective::new(model.clone(), space.clone(), w, o, k, 0)
            .unwrap_err()
            .to_string()
    };
    let e = new(FitnessWeights::default(), EpisodeOptions::default(), 0);
    assert!(e.contains("`episodes_per_candidate`"), "{e}");
    let w = FitnessWeights {
        kx: f64::NAN,
        ..Default::default()
    };
    assert!(new(w, EpisodeOptions::default(), 1).contains("`kx`"));
    let o = EpisodeOptions {
        max_steps: 4,
        ..Default::default()
    };
    let obj = WalkingObjective::new(model.clone(), space.clone(), FitnessWeights::default(), o, 1, 0).unwrap();
    assert_eq!(
        obj.weights().target_steps,
        4,
        "the fall penalty's scale is the episode's step target"
    );
}

#[test]
fn vectors_from_outside_are_checked() {
    let obj = objective("walk", 3, 3.0, 1, 0);
    let pool = cpg_core::qea::thread_pool(Some(1)).unwrap();
    let mut x = obj.space().base_vector();
    x[4] = f64::NAN;
    let e = obj.evaluate_checked(&[x], &pool).unwrap_err().to_string();
    assert!(e.contains("x[0, a_tau]"), "{e}");
    let e = obj.evaluate_checked(&[vec![0.03]], &pool).unwrap_err().to_string();
    assert!(e.contains("`x`"), "{e}");
}

#[test]
fn a_blown_up_simulation_scores_the_numerical_failure_penalty() {
    let model = Arc::new(RobotModel::hsr9());
    // Feedback gains that overflow the oscillator state: every candidate fails numerically.
    let space = SearchSpace::new(
        WalkParams::default(),
        vec![ParamName::K1, ParamName::K2, ParamName::K3],
        vec![(1e307, 1e308); 3],
        &model,
    )
    .unwrap();
    // The feedback acts from the end of the standing phase (0.5 s) on and the state overflows about 0.3 s
    // later, about when the robot, kicked by the first overflowing commands, may also fall: which comes
    // first depends on the sensor's response. With the ideal sensor (the readings the gains multiply jump
    // at once) the overflow comes first at every seed; the test is of how a numerical failure is scored.
    let episode = EpisodeOptions {
        max_steps: 3,
        max_time: 3.0,
        record_links: false,
        sim: hsr_sim::sim::SimParams {
            fsr: hsr_sim::sim::Fsr::IDEAL,
            ..Default::default()
        },
        ..Default::default()
    };
    let weights = FitnessWeights {
        target_steps: 3,
        ..Default::default()
    };
    let obj = WalkingObjective::new(model, space, weights, episode, 1, 0).unwrap();
    let r = options(3, 2, 0, Some(2)).optimize(&obj, None, None, |_| {}).unwrap();
    let w = obj.weights();
    let ep = &r.best.episodes[0];
    assert_eq!(ep.end_reason, EndReason::NumericalFailure);
    let expected = walking_fitness(
        &EpisodeOutcome {
            t1_s: ep.metrics.t1,
            distance_m: ep.metrics.distance,
            perr_abs_sum_m: ep.metrics.perr_sum,
            steps: ep.metrics.steps,
            fell: false,
            numerical_failure: true,
            stalled_horizon_s: None,
        },
        w,
    );
    assert_eq!(r.fitness, expected);
    // kx / min_speed + ky * sum|Perr| + 2 BP: worse than any fall.
    assert!(
        r.fitness >= w.kx / w.min_speed_m_s + 2.0 * w.fall_penalty,
        "{}",
        r.fitness
    );
    for h in &r.history {
        assert!(h.best.is_finite() && h.worst.is_finite(), "{h:?}");
    }
}
