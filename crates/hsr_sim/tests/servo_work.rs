//! The servos' mechanical work (`World::servo_work`, the metrics `positive_work` and `absolute_work`): a robot
//! that holds its posture does almost none, walking does, and the integral converges as the time step shrinks.

use std::sync::Arc;

use hsr_sim::episode::run_episode;
use hsr_sim::model::RobotModel;
use hsr_sim::options::EpisodeOptions;
use hsr_sim::params::WalkParams;
use hsr_sim::sim::{SimParams, Simulation};

fn walk(dt: f64) -> hsr_sim::rollout::Metrics {
    let mut o = EpisodeOptions {
        record_links: false,
        max_time: 6.0,
        max_steps: 1000,
        ..Default::default()
    };
    o.sim.world.dt = dt;
    let model = Arc::new(RobotModel::hsr9());
    run_episode(&model, &WalkParams::preset("walk").unwrap(), &o, 1000)
        .unwrap()
        .metrics
}

#[test]
fn holding_the_standing_posture_costs_almost_no_work() {
    let mut s = Simulation::new(Arc::new(RobotModel::hsr9()), SimParams::default()).unwrap();
    let q = s.stand_posture();
    let mut settled = None;
    for _ in 0..625 {
        let o = s.step(&q).unwrap();
        if o.time > 1.0 - 1e-9 && settled.is_none() {
            settled = Some(s.world().servo_work());
        }
    }
    let (w0, w1) = (settled.unwrap(), s.world().servo_work());
    let held = [w1[0] - w0[0], w1[1] - w0[1]];
    let walking = walk(0.001);
    println!(
        "standing 1-5 s: {held:?} J; walking: {} J positive",
        walking.positive_work
    );
    assert!(held[0] >= 0.0 && held[1] >= held[0], "{held:?}");
    // 4 s of standing against 4.5 s of walking: the servos of a still robot do no work to speak of.
    assert!(held[1] < 1e-3 * walking.positive_work, "standing {held:?} J");
    assert!(walking.positive_work > 10.0, "{walking:?}");
}

#[test]
fn the_work_of_a_walk_converges_as_the_time_step_halves() {
    let (coarse, fine) = (walk(0.001), walk(0.0005));
    println!("dt 1 ms: {coarse:?}\ndt 0.5 ms: {fine:?}");
    for m in [&coarse, &fine] {
        assert!(m.absolute_work >= m.positive_work && m.positive_work > 0.0, "{m:?}");
    }
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(coarse.positive_work, fine.positive_work) < 0.01,
        "{coarse:?} {fine:?}"
    );
    assert!(
        rel(coarse.absolute_work, fine.absolute_work) < 0.01,
        "{coarse:?} {fine:?}"
    );
    assert!(
        rel(coarse.walking_distance, fine.walking_distance) < 0.05,
        "{coarse:?} {fine:?}"
    );
}
