//! The perturbations and the sole-sensor model, tested as physics: a slope tilts gravity (the soles carry
//! m g cos of it), a payload adds its weight, the height field the contacts see is the one recorded, the
//! FSR response keeps the impulse and caps the reading, a delay shifts readings by whole ticks, pushes and
//! servo spreads are drawn from the seed alone.

use std::sync::Arc;

use hsr_sim::episode::{EpisodeOptions, Perturbations, run_episode};
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::push::RandomPushes;
use hsr_sim::sim::{Fsr, SimParams, Simulation};
use hsr_sim::terrain::Terrain;

fn model() -> Arc<RobotModel> {
    Arc::new(RobotModel::hsr9())
}

/// Mean total sole force over the second second of standing on the nominal posture, N.
fn standing_load(params: SimParams) -> f64 {
    let mut s = Simulation::new(model(), params).unwrap();
    let q = s.stand_posture();
    let (mut sum, mut n) = (0.0, 0.0);
    for _ in 0..250 {
        let o = s.step(&q).unwrap();
        if o.time > 1.0 {
            sum += o.sole_forces.iter().flatten().sum::<f64>();
            n += 1.0;
        }
    }
    sum / n
}

#[test]
fn on_a_slope_the_soles_carry_m_g_cos_slope() {
    let m = model().total_mass();
    for slope in [[0.05, 0.0], [-0.08, 0.0], [0.0, 0.04]] {
        let mut p = SimParams::default();
        p.world.slope = slope;
        let load = standing_load(p);
        let expected = m * 9.81 * slope[0].cos() * slope[1].cos();
        assert!(
            (load / expected - 1.0).abs() < 2e-3,
            "slope {slope:?}: {load} N vs m g cos = {expected} N"
        );
    }
}

#[test]
fn a_payload_adds_its_weight_to_the_soles() {
    let m = model().total_mass();
    let mut p = SimParams::default();
    p.world.payload = 0.5;
    let load = standing_load(p);
    let expected = (m + 0.5) * 9.81;
    assert!((load / expected - 1.0).abs() < 2e-3, "{load} N vs {expected} N");
}

#[test]
fn the_ground_the_contacts_see_is_the_recorded_height_field() {
    let t = Terrain::rough(0.02, 3).unwrap();
    assert!(t.heights.iter().all(|h| h.abs() <= 0.01 + 1e-12));
    assert_eq!(t.height_at(0.0, 0.0), 0.0, "the start is flat");
    let mut p = SimParams {
        roughness: 0.02,
        ..Default::default()
    };
    p.stand_height = 0.20;
    let mut s = Simulation::new(model(), p).unwrap();
    s.reset(3).unwrap();
    let drawn = s.drawn().terrain.clone().expect("a rough ground");
    assert_eq!(drawn, t, "the simulation's terrain is the seed's");
    let mut worst: f64 = 0.0;
    for i in 0..400 {
        // A spiral over the walking area, vertices and cell interiors alike.
        let a = i as f64 * 0.37;
        let (x, y) = (-0.5 + 2.5 * (i as f64 / 400.0), 0.8 * a.sin());
        let seen = s.world().ground_height(x, y).expect("inside the field");
        worst = worst.max((seen - t.height_at(x, y)).abs());
    }
    assert!(worst < 1e-9, "height_at differs from the collider by {worst} m");
    // Standing on the flat start patch the soles carry the weight, as on the flat ground.
    let load = standing_load(p);
    let mg = model().total_mass() * 9.81;
    assert!((load / mg - 1.0).abs() < 2e-3, "{load} vs {mg}");
}

/// An open-loop episode (no feedback: the readings do not change the motion) with these sensor settings.
fn open_loop(sim: SimParams) -> hsr_sim::rollout::Rollout {
    let mut params = WalkParams::preset("walk").unwrap();
    params.feedback = false;
    let options = EpisodeOptions {
        sim,
        max_time: 4.0,
        record_links: false,
        ..Default::default()
    };
    run_episode(&model(), &params, &options, 5).unwrap()
}

fn ideal() -> SimParams {
    SimParams {
        fsr: Fsr::IDEAL,
        ..Default::default()
    }
}

#[test]
fn the_fsr_response_keeps_the_impulse_and_its_saturation_caps_the_reading() {
    let a = open_loop(ideal());
    let b = open_loop(SimParams {
        fsr: Fsr {
            time_constant: 0.01,
            saturation: 0.0,
        },
        ..Default::default()
    });
    assert_eq!(
        a.torso_pose, b.torso_pose,
        "open loop: the sensor does not change the motion"
    );
    let sum = |r: &hsr_sim::rollout::Rollout| r.sole_forces.iter().flatten().flatten().sum::<f64>();
    let peak = |r: &hsr_sim::rollout::Rollout| r.sole_forces.iter().flatten().flatten().fold(0.0_f64, |m, x| m.max(*x));
    // A first-order response delays force, it does not create or lose it: over 4 s the impulses agree to
    // what is still inside the filter at the end.
    assert!((sum(&b) / sum(&a) - 1.0).abs() < 2e-3, "{} vs {}", sum(&b), sum(&a));
    assert!(
        peak(&b) < 0.8 * peak(&a),
        "the response smooths the touchdown peaks: {} vs {}",
        peak(&b),
        peak(&a)
    );
    let c = open_loop(SimParams {
        fsr: Fsr {
            time_constant: 0.0,
            saturation: 6.0,
        },
        ..Default::default()
    });
    assert!(peak(&c) <= 6.0 + 1e-12);
    for (x, y) in a
        .sole_forces
        .iter()
        .flatten()
        .flatten()
        .zip(c.sole_forces.iter().flatten().flatten())
    {
        assert!(*y <= x + 1e-9, "saturation only lowers readings");
    }
}

#[test]
fn a_sensor_delay_shifts_the_readings_by_whole_ticks_and_dropout_loses_its_share() {
    let a = open_loop(ideal());
    let d = open_loop(SimParams {
        sensor_delay: 0.024,
        ..ideal()
    });
    assert_eq!(d.sole_forces[..3], [a.sole_forces[0]; 3]);
    assert_eq!(d.sole_forces[3..], a.sole_forces[..a.len() - 3]);
    let p = 0.2;
    let e = open_loop(SimParams {
        sensor_dropout: p,
        ..ideal()
    });
    let (mut lost, mut n) = (0.0, 0.0);
    for (x, y) in a
        .sole_forces
        .iter()
        .flatten()
        .flatten()
        .zip(e.sole_forces.iter().flatten().flatten())
    {
        if *x > 0.0 {
            n += 1.0;
            if *y == 0.0 {
                lost += 1.0;
            } else {
                assert_eq!(x, y, "a reading is lost or kept whole");
            }
        }
    }
    let share = lost / n;
    let sd = (p * (1.0 - p) / n).sqrt();
    assert!((share - p).abs() < 4.0 * sd, "lost {share} of {n} readings, p = {p}");
}

#[test]
fn random_pushes_and_servo_spreads_come_from_the_seed_alone() {
    let rp = RandomPushes {
        count: 3,
        impulse: 1.2,
        impulse_spread: 0.25,
        duration: 0.1,
        window: [2.0, 5.0],
    };
    assert_eq!(rp.draw(7), rp.draw(7));
    assert_ne!(rp.draw(7), rp.draw(8));
    for p in rp.draw(7) {
        let j = p.duration * (p.force[0].hypot(p.force[1]));
        assert!(
            (0.9..=1.5 + 1e-12).contains(&j),
            "impulse {j} N s outside 1.2 x [0.75, 1.25]"
        );
        assert!((2.0..5.0).contains(&p.time));
        assert_eq!(p.force[2], 0.0, "horizontal");
    }
    let mut options = EpisodeOptions {
        max_time: 2.5,
        record_links: false,
        random_pushes: Some(rp),
        ..Default::default()
    };
    options.sim.kp_spread = 0.2;
    options.sim.strength_spread = 0.1;
    let params = WalkParams::preset("walk").unwrap();
    let r1 = run_episode(&model(), &params, &options, 11).unwrap();
    let r2 = run_episode(&model(), &params, &options, 11).unwrap();
    assert_eq!(r1, r2, "same seed, same episode");
    assert_eq!(r1.pushes, rp.draw(11));
    let drawn = r1.conditions.drawn.as_ref().unwrap();
    assert!(drawn.kp_scale.iter().all(|k| (0.8..=1.2).contains(k)));
    assert!(drawn.strength_scale.iter().all(|k| (0.9..=1.1).contains(k)));
    assert!(
        drawn.kp_scale.iter().any(|k| (k - 1.0).abs() > 0.01),
        "the gains differ from nominal"
    );
    let r3 = run_episode(&model(), &params, &options, 12).unwrap();
    assert_ne!(r3.conditions.drawn.as_ref().unwrap().kp_scale, drawn.kp_scale);
}

#[test]
fn a_named_set_is_recorded_by_name_and_a_changed_one_is_not() {
    let mut e = EpisodeOptions::default();
    Perturbations::named("field").unwrap().apply(&mut e);
    assert_eq!(e.settings()["perturbations"], "field");
    e.validate().unwrap();
    e.sim.roughness = 0.01;
    assert!(e.settings()["perturbations"].is_null());
    assert!(Perturbations::named("storm").is_err());
}
