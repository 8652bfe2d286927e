//! A simulation forced to blow up ends its episode with the numerical-failure reason and finite metrics,
//! and bad inputs are refused with errors naming them.

use std::sync::Arc;

use hsr_sim::episode::{EpisodeOptions, run_episode};
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::push::Push;
use hsr_sim::rollout::{EndReason, Rollout};
use hsr_sim::sim::{SimParams, Simulation};

fn finite_metrics(r: &Rollout) -> bool {
    let m = &r.metrics;
    [
        m.t1,
        m.distance,
        m.t1_over_d,
        m.mean_speed,
        m.perr_sum,
        m.perr_max,
        m.heading_drift,
        m.speed_ratio,
        m.duration,
        m.foot_clearance_min,
    ]
    .iter()
    .all(|x| x.is_finite())
}

#[test]
fn absurd_gains_end_in_numerical_failure_with_finite_metrics() {
    let m = Arc::new(RobotModel::hsr9());
    let o = EpisodeOptions {
        record_links: false,
        max_time: 3.0,
        ..Default::default()
    };
    // Feedback gains that overflow the oscillator state.
    let mut p = WalkParams::preset("walk").unwrap();
    p.gains.k1 = 1e308;
    p.gains.k2 = 1e308;
    p.gains.k3 = 1e308;
    let r = run_episode(&m, &p, &o, 0).unwrap();
    assert_eq!(r.end_reason, Some(EndReason::NumericalFailure));
    assert!(finite_metrics(&r), "{:?}", r.metrics);
    // A time constant far too short for the control period (unstable integration).
    let mut p = WalkParams::preset("walk").unwrap();
    p.a_tau = 1e-3;
    let r = run_episode(&m, &p, &o, 0).unwrap();
    assert_eq!(r.end_reason, Some(EndReason::NumericalFailure));
    assert!(finite_metrics(&r));
    // An absurd push: the body speeds past the limit.
    let o = EpisodeOptions {
        pushes: vec![Push {
            time: 0.2,
            duration: 0.05,
            force: [1e7, 0.0, 0.0],
        }],
        ..o
    };
    let r = run_episode(&m, &WalkParams::preset("walk").unwrap(), &o, 0).unwrap();
    assert_eq!(r.end_reason, Some(EndReason::NumericalFailure));
    assert!(finite_metrics(&r));
}

#[test]
fn bad_inputs_are_refused_naming_them() {
    let m = Arc::new(RobotModel::hsr9());
    let mut sp = SimParams::default();
    sp.world.dt = 0.0;
    let e = Simulation::new(m.clone(), sp).err().unwrap().to_string();
    assert!(e.contains("`dt`"), "{e}");
    sp.world.dt = -1e-3;
    assert!(Simulation::new(m.clone(), sp).is_err());
    let sp = SimParams {
        control_period: 0.0075,
        ..Default::default()
    };
    let e = Simulation::new(m.clone(), sp).err().unwrap().to_string();
    assert!(e.contains("control_period") && e.contains("multiple"), "{e}");
    let mut p = WalkParams::preset("walk").unwrap();
    p.pattern.ay_cm = f64::NAN;
    let e = run_episode(&m, &p, &EpisodeOptions::default(), 0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`ay`") && e.contains("NaN"), "{e}");
    let mut s = Simulation::new(m, SimParams::default()).unwrap();
    let mut q = s.stand_posture();
    q[3] = f64::INFINITY;
    let e = s.step(&q).unwrap_err().to_string();
    assert!(e.contains("joint_targets[3]"), "{e}");
}

#[test]
fn a_physics_blow_up_names_the_state_and_writes_numbers_compactly() {
    let mut sim = Simulation::new(Arc::new(RobotModel::hsr9()), SimParams::default()).unwrap();
    let q = sim.stand_posture();
    let e = (0..50)
        .find_map(|_| {
            sim.world_mut()
                .add_root_force(&nalgebra::Vector3::new(f64::MAX, 0.0, f64::MAX));
            sim.step(&q).err()
        })
        .expect("the push blows the state up")
        .to_string();
    assert!(
        e.starts_with("numerical failure: the physics state is not finite at t = "),
        "{e}"
    );
    assert!(e.contains("joint `") || e.contains("torso "), "{e}");
    assert!(e.contains("dt = ") && !e.contains("000000"), "{e}");
}
