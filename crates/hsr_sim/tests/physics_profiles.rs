//! The physics levers and profiles keep the physics: joint limits still stop a joint driven past them
//! (the limit row is generated only beyond the limit), the implicit servo solver applies the torque
//! limit where it binds, every profile carries the body weight standing, and the `walk` gait walks 15
//! steps on every profile.

use std::sync::Arc;

use hsr_sim::episode::{EpisodeOptions, run_episode};
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::profile::PhysicsProfile;
use hsr_sim::rollout::EndReason;
use hsr_sim::sim::{SimParams, Simulation};
use hsr_sim::world::{ServoSolver, World, WorldParams};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// The robot held in the air at its standing posture, its servos solved by `solver`.
fn held_in_air(model: &RobotModel, solver: ServoSolver) -> (World, [f64; 12]) {
    let q0 = model.legs.crouch(0.20, "stand_height").unwrap();
    let root = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.45), UnitQuaternion::identity());
    let params = WorldParams {
        fixed_base: true,
        servo_solver: solver,
        ..Default::default()
    };
    (World::new(model, &params, &root, &q0).unwrap(), q0)
}

/// Index of the left knee in the model's joint order.
fn knee(model: &RobotModel) -> usize {
    model.joints.iter().position(|j| j.name.contains("knee")).unwrap()
}

#[test]
fn a_joint_driven_past_its_limit_stops_at_the_limit() {
    let model = RobotModel::hsr9();
    let k = knee(&model);
    let lower = model.joints[k].lower;
    for solver in [ServoSolver::Motor, ServoSolver::Implicit] {
        let (mut w, q0) = held_in_air(&model, solver);
        // The servo pulls the knee 0.6 rad beyond its lower limit (World does not clamp targets).
        let mut q = q0;
        q[k] = lower - 0.6;
        w.set_targets(&q);
        let mut lowest = f64::INFINITY;
        for _ in 0..1000 {
            w.step();
            lowest = lowest.min(w.joint_angles()[k]);
        }
        let end = w.joint_angles()[k];
        assert!(
            lowest > lower - 0.02 && (end - lower).abs() < 0.01,
            "{solver:?}: knee went to {lowest} (ends at {end}), limit {lower}"
        );
    }
}

#[test]
fn implicit_servos_apply_the_torque_limit_where_it_binds() {
    let model = RobotModel::hsr9();
    let k = knee(&model);
    let mut traj = Vec::new();
    let mut limited = Vec::new();
    for solver in [ServoSolver::Motor, ServoSolver::Implicit] {
        let (mut w, q0) = held_in_air(&model, solver);
        // A 1 rad step asks kp x 1 = 21 N m of a 4.1 N m servo: the limit binds until the knee catches up.
        let mut q = q0;
        q[k] += 1.0;
        w.set_targets(&q);
        let mut t = Vec::new();
        for _ in 0..300 {
            w.step();
            t.push(w.joint_angles()[k]);
        }
        traj.push(t);
        limited.push(w.torque_limited_steps());
    }
    assert!(
        limited[0] > 20 && limited[1] > 20,
        "torque-limited joint-steps {limited:?}"
    );
    let worst = traj[0]
        .iter()
        .zip(&traj[1])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // Without the limit the knee would close the 1 rad gap several times faster.
    assert!(
        worst < 0.02,
        "implicit vs motor knee trajectories differ by {worst} rad"
    );
}

#[test]
fn every_profile_carries_the_body_weight_standing() {
    let model = Arc::new(RobotModel::hsr9());
    let mg = model.total_mass() * 9.81;
    for p in PhysicsProfile::ALL {
        let sp = SimParams {
            world: p.world(WorldParams::default()),
            ..Default::default()
        };
        let mut s = Simulation::new(model.clone(), sp).unwrap();
        let q = s.stand_posture();
        let mut worst: f64 = 0.0;
        for _ in 0..250 {
            let o = s.step(&q).unwrap();
            if o.time > 1.0 {
                let sum: f64 = o.sole_forces.iter().flatten().sum();
                worst = worst.max((sum - mg).abs() / mg);
            }
        }
        assert!(worst < 1e-3, "{p}: sole sum off m g by {:.4} %", 100.0 * worst);
        assert_eq!(
            s.world().torque_limited_steps(),
            0,
            "{p}: standing needs no torque limit"
        );
    }
}

#[test]
fn the_walk_gait_walks_on_every_profile() {
    let model = Arc::new(RobotModel::hsr9());
    let walk = WalkParams::preset("walk").unwrap();
    for p in [PhysicsProfile::Accurate, PhysicsProfile::Fast] {
        let mut o = EpisodeOptions {
            record_links: false,
            ..Default::default()
        };
        o.sim.world = p.world(o.sim.world);
        for seed in 0..2 {
            let r = run_episode(&model, &walk, &o, seed).unwrap();
            assert_eq!(r.end_reason, Some(EndReason::Steps), "{p} seed {seed}");
            assert!(
                r.metrics.mean_speed > 0.05,
                "{p} seed {seed}: {} m/s",
                r.metrics.mean_speed
            );
        }
    }
}
