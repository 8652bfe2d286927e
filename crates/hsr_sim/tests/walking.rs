//! Walking: the `walk` preset walks 15 steps forward without falling, at least a quarter as fast as its
//! pattern commands; of the paper's presets, sec3.2 walks 15 steps forward, sec3.1 steps in place occasionally
//! and sec3.4 stands without a step, neither falling (recorded in docs/model/robot.md, "Presets").

use std::sync::Arc;

use hsr_sim::batch::{EpisodeSpec, run_episodes};
use hsr_sim::episode::EpisodeOptions;
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::rollout::{EndReason, Rollout};

fn options() -> EpisodeOptions {
    EpisodeOptions {
        record_links: false,
        max_time: 12.0,
        ..Default::default()
    }
}

/// The preset's episodes on seeds 0..seeds, each printed.
fn run_preset(name: &str, seeds: u64) -> Vec<Rollout> {
    run_preset_with(name, seeds, options())
}

/// [`run_preset`] with other options.
fn run_preset_with(name: &str, seeds: u64, options: EpisodeOptions) -> Vec<Rollout> {
    let m = Arc::new(RobotModel::hsr9());
    let p = WalkParams::preset(name).unwrap();
    let specs: Vec<EpisodeSpec> = (0..seeds)
        .map(|seed| EpisodeSpec {
            params: p,
            options: options.clone(),
            seed,
        })
        .collect();
    let rollouts: Vec<Rollout> = run_episodes(&m, &specs, 0)
        .unwrap()
        .into_iter()
        .map(|r| r.unwrap())
        .collect();
    for (seed, r) in rollouts.iter().enumerate() {
        let mm = &r.metrics;
        println!(
            "{name} seed {seed}: {:?}, {} steps in {:.2} s, d {:.3} m, {:.4} m/s vs commanded {:.4} m/s, sum|Perr| {:.2} m, heading drift {:.3} rad",
            r.end_reason,
            mm.steps,
            mm.t1,
            mm.distance,
            mm.mean_speed,
            mm.commanded_speed,
            mm.perr_sum,
            mm.heading_drift
        );
    }
    rollouts
}

/// Reached the 15-step target: alternating feet, touchdowns advancing by more than `min_advance` m,
/// forward at least `min_speed_ratio` of the commanded speed, no IK clamp.
fn assert_walks_fifteen_steps(r: &Rollout, min_advance: f64, min_speed_ratio: f64) {
    let mm = &r.metrics;
    assert_eq!(r.end_reason, Some(EndReason::Steps));
    assert_eq!(mm.steps, 15);
    // The count is capped at the target: the recorded touchdowns show it was really reached.
    assert_eq!(r.steps.len(), 15);
    assert!(mm.t1 < options().max_time);
    assert!(mm.distance > 0.0 && mm.mean_speed >= min_speed_ratio * mm.commanded_speed);
    assert!(r.steps.windows(2).all(|w| w[0].foot != w[1].foot), "feet alternate");
    let x0 = r.steps.first().unwrap().position[0];
    let x1 = r.steps.last().unwrap().position[0];
    assert!(x1 > x0 + min_advance, "touchdowns advance: {x0} -> {x1}");
    assert_eq!(mm.ik_reach_clamps + mm.ik_limit_clamps, 0);
}

/// Ran to the time limit without falling and without progress: speed within `max_speed` m/s of zero.
fn assert_stays_in_place(r: &Rollout, max_speed: f64) {
    let mm = &r.metrics;
    assert_eq!(r.end_reason, Some(EndReason::TimeLimit));
    assert!(mm.steps < 15);
    assert!(mm.mean_speed.abs() < max_speed, "speed {} m/s", mm.mean_speed);
    assert!(
        mm.distance.abs() < max_speed * options().max_time,
        "distance {} m",
        mm.distance
    );
}

#[test]
fn walk_preset_walks_fifteen_steps_forward() {
    for r in run_preset("walk", 4) {
        assert_walks_fifteen_steps(&r, 0.2, 0.25);
    }
}

#[test]
fn sec3_2_walks_fifteen_steps_forward() {
    // Feedback makes the paper's 3.2 set walk: about 3.3 cm/s of 5.9 commanded.
    for r in run_preset("sec3.2", 2) {
        assert_walks_fifteen_steps(&r, 0.1, 0.25);
    }
}

#[test]
fn sec3_1_steps_in_place_without_falling() {
    // No feedback: a few irregular touchdowns (not always alternating feet), no progress, no fall. Its
    // lift-offs are brief (AZ 1 cm): the default sensor's 10 ms response smooths them above the unloading
    // threshold, so the step count reads them only with the ideal sensor (the contact force itself). Without
    // feedback the sensor does not change the motion: both runs are the same physics.
    let rollouts = run_preset("sec3.1", 2);
    let ideal = run_preset_with(
        "sec3.1",
        2,
        EpisodeOptions {
            sim: hsr_sim::sim::SimParams {
                fsr: hsr_sim::sim::Fsr::IDEAL,
                ..Default::default()
            },
            ..options()
        },
    );
    for (r, i) in rollouts.iter().zip(&ideal) {
        assert_stays_in_place(r, 0.005);
        assert_eq!(r.torso_pose, i.torso_pose, "open loop: the same motion");
    }
    assert!(ideal.iter().any(|r| r.metrics.steps >= 1), "sec3.1 lifts its feet");
}

#[test]
fn sec3_4_stands_without_a_step() {
    // 0.5 cm of commanded foot clearance is eaten by servo sag: the feet never unload.
    for r in run_preset("sec3.4", 2) {
        assert_stays_in_place(&r, 0.003);
        assert_eq!(r.metrics.steps, 0);
        assert!(r.steps.is_empty());
    }
}
