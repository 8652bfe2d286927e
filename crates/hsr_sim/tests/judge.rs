//! The episode judge on a trajectory: fed the rapier episode's own ticks (time, torso pose, the raw contact
//! forces of every physics step, speed, sensor points, body poses, counters), a fresh [`EpisodeJudge`]
//! gives that episode's sole readings, Perr, steps, end reason and metrics bit for bit, also under the
//! `field` perturbations (noise, dropout, delay); without the optional inputs it leaves their metrics
//! missing; bad input is refused by name; on a slope, tilt is judged from the true vertical.

use std::sync::Arc;

use hsr_sim::episode::{Drive, Episode, EpisodeOptions, Perturbations};
use hsr_sim::judge::{Counts, EpisodeJudge, Observed};
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::rollout::{EndReason, Metrics};
use hsr_sim::sole::SoleForces;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

/// One tick as an engine reports it.
struct Tick {
    time: f64,
    pose: Isometry3<f64>,
    contacts: Vec<SoleForces>,
    speed: f64,
    points: [[Vector3<f64>; 4]; 2],
    bodies: Vec<Isometry3<f64>>,
    counts: Counts,
}

/// Runs an episode to its end, recording every tick's engine report.
fn record(options: &EpisodeOptions, seed: u64) -> (Episode, Vec<Tick>, Isometry3<f64>, Vec<Isometry3<f64>>) {
    let model = Arc::new(RobotModel::hsr9());
    let params = WalkParams::preset("walk").unwrap();
    let mut e = Episode::new(&model, &params, options, seed).unwrap();
    let start = e.simulation().world().root_pose();
    let start_bodies = e.simulation().world().body_poses();
    let mut ticks = Vec::new();
    loop {
        let end = e.step(Drive::Cpg);
        let w = e.simulation().world();
        let bodies = w.body_poses();
        ticks.push(Tick {
            time: e.simulation().time(),
            pose: w.root_pose(),
            contacts: e.contact_forces().to_vec(),
            speed: w.health().0,
            points: std::array::from_fn(|f| std::array::from_fn(|k| model.sensor_point(&bodies, f, k))),
            bodies,
            counts: Counts {
                ik_reach_clamps: Some(e.controller().reach_clamps),
                ik_limit_clamps: Some(e.controller().limit_clamps),
                torque_limited_steps: Some(w.torque_limited_steps()),
                servo_work: Some(w.servo_work()),
            },
        });
        if end.is_some() {
            break;
        }
    }
    (e, ticks, start, start_bodies)
}

fn judged_options(options: &EpisodeOptions) -> EpisodeOptions {
    let mut o = options.clone();
    o.sim.stand_height = WalkParams::preset("walk").unwrap().pattern.zc_m();
    o
}

fn replay_matches(options: &EpisodeOptions, seed: u64) {
    let (e, ticks, start, start_bodies) = record(options, seed);
    let model = Arc::new(RobotModel::hsr9());
    let params = WalkParams::preset("walk").unwrap();
    let mut j = EpisodeJudge::new(
        &model,
        &params,
        &judged_options(options),
        seed,
        &start,
        Some(&start_bodies),
    )
    .unwrap();
    let r = e.record();
    let mut forces = Vec::new();
    let mut perr = Vec::new();
    for t in &ticks {
        let o = Observed {
            time: t.time,
            torso_pose: t.pose,
            contact_forces: &t.contacts,
            speed: Some(t.speed),
            sensor_points: Some(t.points),
            body_poses: Some(&t.bodies),
            counts: t.counts,
        };
        let judged = j.observe(&o).unwrap().expect("every tick of the episode is judged");
        forces.push(judged.sole_forces);
        perr.push(judged.perr);
    }
    assert_eq!(forces, r.sole_forces, "the sole readings");
    assert_eq!(perr, r.perr, "Perr");
    assert_eq!(j.step_events(), &r.steps[..], "the steps");
    assert_eq!(j.end_reason(), r.end_reason);
    assert_eq!(j.metrics(), r.metrics, "the metrics");
    assert_eq!(
        j.metric_values().map(f64::to_bits),
        r.metrics.values().map(f64::to_bits)
    );
    assert!(r.metrics.steps >= 10, "the walk preset walks: {:?}", r.metrics);
}

#[test]
fn fed_the_episodes_own_trajectory_the_judge_reproduces_it_bit_for_bit() {
    let options = EpisodeOptions {
        record_links: false,
        ..Default::default()
    };
    replay_matches(&options, 1);
}

#[test]
fn under_the_field_perturbations_too() {
    let mut options = EpisodeOptions {
        record_links: false,
        ..Default::default()
    };
    Perturbations::FIELD.apply(&mut options);
    replay_matches(&options, 3);
}

#[test]
fn without_the_optional_inputs_their_metrics_are_missing_not_wrong() {
    let options = EpisodeOptions {
        record_links: false,
        max_time: 3.0,
        ..Default::default()
    };
    let (e, ticks, start, _) = record(&options, 0);
    let model = Arc::new(RobotModel::hsr9());
    let params = WalkParams::preset("walk").unwrap();
    let mut j = EpisodeJudge::new(&model, &params, &judged_options(&options), 0, &start, None).unwrap();
    for t in &ticks {
        let o = Observed {
            time: t.time,
            torso_pose: t.pose,
            contact_forces: &t.contacts,
            speed: None,
            sensor_points: None,
            body_poses: None,
            counts: Counts::default(),
        };
        j.observe(&o).unwrap();
    }
    let r = e.record();
    let v = j.metric_values();
    for (k, name) in Metrics::NAMES.iter().enumerate() {
        let missing = [
            "ik_reach_clamps",
            "ik_limit_clamps",
            "torque_limited_steps",
            "foot_clearance_min",
            "positive_work",
            "absolute_work",
        ];
        if missing.contains(name) {
            assert!(v[k].is_nan(), "{name} = {}", v[k]);
        } else {
            assert_eq!(v[k].to_bits(), r.metrics.values()[k].to_bits(), "{name}");
        }
    }
    assert!(!j.step_events().is_empty());
    for (s, rs) in j.step_events().iter().zip(&r.steps) {
        assert_eq!((s.time, s.foot), (rs.time, rs.foot));
        assert!(s.position.iter().all(|x| x.is_nan()));
    }
}

fn standing_judge(options: &EpisodeOptions) -> (EpisodeJudge, Isometry3<f64>) {
    let model = Arc::new(RobotModel::hsr9());
    let params = WalkParams::preset("walk").unwrap();
    let start = hsr_sim::sim::start_pose(&model, params.pattern.zc_m());
    (
        EpisodeJudge::new(&model, &params, options, 0, &start, None).unwrap(),
        start,
    )
}

#[test]
fn bad_input_is_refused_by_name() {
    let options = EpisodeOptions::default();
    let (mut j, start) = standing_judge(&options);
    let weight = [[9.0; 4]; 2];
    let contacts = vec![weight; 8];
    let ok = Observed {
        time: 0.008,
        torso_pose: start,
        contact_forces: &contacts,
        speed: None,
        sensor_points: None,
        body_poses: None,
        counts: Counts::default(),
    };
    let short = vec![weight; 3];
    let mut nan = contacts.clone();
    nan[2][1][3] = f64::NAN;
    let bodies = vec![start; 2];
    let cases: [(Observed<'_>, &str); 4] = [
        (
            Observed {
                contact_forces: &short,
                ..ok
            },
            "contact_forces",
        ),
        (
            Observed {
                contact_forces: &nan,
                ..ok
            },
            "contact_forces[23]",
        ),
        (
            Observed {
                time: f64::INFINITY,
                ..ok
            },
            "time",
        ),
        (
            Observed {
                body_poses: Some(&bodies),
                ..ok
            },
            "body_poses",
        ),
    ];
    for (o, name) in cases {
        let err = j.observe(&o).unwrap_err().to_string();
        assert!(err.contains(&format!("`{name}")), "{name}: {err}");
    }
    let mut skew = start;
    skew.rotation = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(2.0, 0.0, 0.0, 0.0));
    let err = j.observe(&Observed { torso_pose: skew, ..ok }).unwrap_err().to_string();
    assert!(err.contains("`torso_pose`"), "{err}");
    assert_eq!(j.ticks(), 0, "nothing judged");
    assert!(j.observe(&ok).unwrap().is_some());
}

/// A torso standing upright on a slope of `pitch` rad tilts `pitch` from the ground's z and 0 from the
/// true vertical when it leans with gravity.
#[test]
fn tilt_is_judged_from_the_true_vertical_on_a_slope() {
    let mut options = EpisodeOptions::default();
    options.sim.world.slope = [0.3, 0.0];
    options.fall_tilt = 0.2;
    let (mut j, start) = standing_judge(&options);
    let contacts = vec![[[9.0; 4]; 2]; 8];
    // The ground frame's z is 0.3 rad from the true vertical: upright in that frame is a fall.
    let o = Observed {
        time: 0.008,
        torso_pose: start,
        contact_forces: &contacts,
        speed: None,
        sensor_points: None,
        body_poses: None,
        counts: Counts::default(),
    };
    j.observe(&o).unwrap();
    assert_eq!(j.end_reason(), Some(EndReason::Fall));
    assert!((j.tilt() - 0.3).abs() < 1e-12, "{}", j.tilt());
    // Aligned with the true vertical (the world's up), it stands.
    let (mut j, start) = standing_judge(&options);
    let up = options.sim.world.up();
    let align = UnitQuaternion::rotation_between(&Vector3::z(), &up).unwrap();
    let o = Observed {
        torso_pose: Isometry3::from_parts(start.translation, align),
        ..o
    };
    j.observe(&o).unwrap();
    assert_eq!(j.end_reason(), None);
    assert!(j.tilt() < 1e-9, "{}", j.tilt());
}

/// Feeds `j` one control tick at `time` in which each foot's four sensors carry `load[foot]` of the weight
/// at every physics step.
fn feed(j: &mut EpisodeJudge, start: &Isometry3<f64>, substeps: usize, time: f64, load: [f64; 2]) {
    let w = j.weight();
    let tick: SoleForces = std::array::from_fn(|f| [load[f] * w / 4.0; 4]);
    let contacts = vec![tick; substeps];
    let o = Observed {
        time,
        torso_pose: *start,
        contact_forces: &contacts,
        speed: None,
        sensor_points: None,
        body_poses: None,
        counts: Counts::default(),
    };
    j.observe(&o).unwrap().expect("the episode runs");
}

#[test]
fn contact_steps_count_the_touchdowns_of_the_true_forces_whatever_the_sensors_read() {
    // A slow sensor (1 s) never sees a 0.2 s swing: it counts no step; the contact count sees every one.
    let mut options = EpisodeOptions::default();
    options.sim.fsr.time_constant = 1.0;
    options.max_time = 100.0;
    let (mut j, start) = standing_judge(&options);
    let dt = options.sim.control_period;
    let substeps = (dt / options.sim.world.dt).round() as usize;
    let mut t = 0.0;
    let mut run = |j: &mut EpisodeJudge, seconds: f64, load: [f64; 2]| {
        for _ in 0..(seconds / dt).round() as usize {
            t += dt;
            feed(j, &start, substeps, t, load);
        }
    };
    run(&mut j, 1.0, [0.5, 0.5]); // standing
    for _ in 0..3 {
        run(&mut j, 0.2, [0.0, 1.0]); // the left foot swings, longer than min_swing
        run(&mut j, 0.3, [0.5, 0.5]);
    }
    run(&mut j, 0.024, [1.0, 0.0]); // a lift shorter than min_swing (0.05 s) is no step
    run(&mut j, 0.3, [0.5, 0.5]);
    let m = j.metrics();
    assert_eq!(m.contact_steps, 3, "{m:?}");
    assert_eq!(m.steps, 0, "the slow sensor saw no swing: {m:?}");
    // With the default sensor (10 ms) both counts agree.
    let default = EpisodeOptions {
        max_time: 100.0,
        ..Default::default()
    };
    let (mut j, _) = standing_judge(&default);
    let mut t = 0.0;
    for (seconds, load) in [
        (1.0, [0.5, 0.5]),
        (0.2, [0.0, 1.0]),
        (0.3, [0.5, 0.5]),
        (0.2, [1.0, 0.0]),
        (0.3, [0.5, 0.5]),
    ] {
        for _ in 0..(seconds / dt).round() as usize {
            t += dt;
            feed(&mut j, &start, substeps, t, load);
        }
    }
    let m = j.metrics();
    assert_eq!((m.steps, m.contact_steps), (2, 2), "{m:?}");
}
