//! The simulation at control rate: one [`Simulation::step`] applies 12 servo targets for one control
//! period (several physics steps) and returns what the robot's sensors read. This is the low-level
//! interface for users who bring their own controller; the CPG episode ([`crate::episode`]) drives it.
//!
//! # Defaults and why
//! Physics dt 1 ms, control period 8 ms (the OP2/OP3 servo bus period), 1 rapier solver iteration: the
//! `accurate` profile of [`crate::profile`], which also names a reference and a faster setting
//! (`examples/dt_study.rs` and `examples/profile_study.rs` measure them; README "Physics profiles"):
//! standing, the eight sensors sum to
//! m g within 0.001 % at every dt from 0.5 to 4 ms; walking, the `walk` preset's speed at 1 ms / 1
//! iteration is within 3 % of the 0.5 ms / 4 iterations reference (2 ms: 5 %, 4 ms: 8 % slower), and
//! every extra iteration costs about as much as the whole step. 1 ms is the lead of the rapier notes
//! (per-sensor forces jumped at dt >= 2 ms in their test).
//!
//! # Sole forces
//! A reading is the mean normal force of each sensor over the control period just simulated (the
//! contact impulses of every physics step of the period summed and divided by the period), plus
//! optional Gaussian noise (clipped at 0 N). Averaging over the period is what a sampled, low-pass
//! filtered FSR reports, and it removes the step-to-step redistribution between sensors of a rigid
//! four-point foot.

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::{Error, Result, ensure_non_negative, ensure_positive};
use crate::model::RobotModel;
use crate::random::Random;
use crate::world::{World, WorldParams};

/// Settings of a [`Simulation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimParams {
    /// Physics settings (dt, solver iterations, ground friction, gravity, fixed base).
    pub world: WorldParams,
    /// Control period, s: an integer multiple of `world.dt`.
    pub control_period: f64,
    /// Hip-centre-to-ankle height of the nominal standing posture the robot starts in, m.
    pub stand_height: f64,
    /// Height of the torso above its standing height when `world.fixed_base` is on, m.
    pub fixed_base_lift: f64,
    /// Standard deviation of the Gaussian noise added to each sole-force reading, N (0 = none).
    pub sensor_noise: f64,
    /// Relative ground-friction perturbation: the friction is scaled by a uniform factor in
    /// [1 - jitter, 1 + jitter] drawn from the seed at each reset (0 = none).
    pub friction_jitter: f64,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            world: WorldParams::default(),
            control_period: 0.008,
            stand_height: 0.20,
            fixed_base_lift: 0.10,
            sensor_noise: 0.0,
            friction_jitter: 0.0,
        }
    }
}

/// The longest control period, s (the paper's is 8 ms): with [`crate::world::MIN_DT`] it bounds the physics
/// steps of one tick.
pub const MAX_CONTROL_PERIOD: f64 = 1.0;

impl SimParams {
    /// Checks every field; returns the number of physics steps per control period.
    pub fn validate(&self) -> Result<usize> {
        self.world.validate()?;
        ensure_positive("control_period", self.control_period)?;
        if self.control_period > MAX_CONTROL_PERIOD {
            return Err(Error::invalid(
                "control_period",
                self.control_period,
                format!("must be at most {MAX_CONTROL_PERIOD} s"),
            ));
        }
        let n = (self.control_period / self.world.dt).round();
        if n < 1.0 || (n * self.world.dt - self.control_period).abs() > 1e-9 * self.control_period.max(1.0) {
            return Err(Error::invalid(
                "control_period",
                self.control_period,
                format!("must be a whole multiple of dt = {} s", self.world.dt),
            ));
        }
        ensure_positive("stand_height", self.stand_height)?;
        ensure_non_negative("fixed_base_lift", self.fixed_base_lift)?;
        ensure_non_negative("sensor_noise", self.sensor_noise)?;
        if !(0.0..1.0).contains(&self.friction_jitter) {
            return Err(Error::invalid(
                "friction_jitter",
                self.friction_jitter,
                "must be in [0, 1)",
            ));
        }
        Ok(n as usize)
    }
}

/// What the robot senses after a control period.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Simulated time, s.
    pub time: f64,
    /// Joint angles, rad ([`crate::model::LEG_JOINT_NAMES`] order).
    pub joint_angles: [f64; 12],
    /// Joint speeds, rad/s.
    pub joint_velocities: [f64; 12],
    /// Mean normal force of each sole sensor over the period (with noise if configured), N,
    /// `[foot][corner]`.
    pub sole_forces: [[f64; 4]; 2],
    /// Torso (pelvis) pose in the world frame.
    pub torso_pose: Isometry3<f64>,
    /// Torso linear velocity, world frame, m/s.
    pub torso_velocity: Vector3<f64>,
}

/// A robot in a world, stepped at control rate.
pub struct Simulation {
    model: Arc<RobotModel>,
    params: SimParams,
    substeps: usize,
    world: World,
    noise: Random,
    forces: [[f64; 4]; 2],
    ticks: u64,
}

impl Simulation {
    /// A simulation of `model` standing on its nominal posture (reset with seed 0).
    pub fn new(model: Arc<RobotModel>, params: SimParams) -> Result<Self> {
        let substeps = params.validate()?;
        let world = Self::build(&model, &params, 0)?;
        Ok(Simulation {
            model,
            params,
            substeps,
            world,
            noise: Random::new(0, 1),
            forces: [[0.0; 4]; 2],
            ticks: 0,
        })
    }

    fn build(model: &RobotModel, params: &SimParams, seed: u64) -> Result<World> {
        let q0 = model.legs.crouch(params.stand_height, "stand_height")?;
        let lift = if params.world.fixed_base {
            params.fixed_base_lift
        } else {
            0.0
        };
        let root = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, params.stand_height + model.legs.ankle_height + lift),
            UnitQuaternion::identity(),
        );
        let mut wp = params.world;
        if params.friction_jitter > 0.0 {
            wp.ground_friction *= 1.0 + params.friction_jitter * Random::new(seed, 2).symmetric();
        }
        World::new(model, &wp, &root, &q0)
    }

    /// Back to the nominal standing posture at t = 0; `seed` drives the sensor noise and the friction
    /// perturbation (if configured).
    pub fn reset(&mut self, seed: u64) -> Result<()> {
        self.world = Self::build(&self.model, &self.params, seed)?;
        self.noise = Random::new(seed, 1);
        self.forces = [[0.0; 4]; 2];
        self.ticks = 0;
        Ok(())
    }

    /// Applies `targets` (rad, clamped into the joint limits) for one control period and returns the
    /// observation at its end.
    ///
    /// Errors: a non-finite target (named by index); [`Error::Core`] with a numerical failure if the
    /// physics state stops being finite.
    pub fn step(&mut self, targets: &[f64; 12]) -> Result<Observation> {
        cpg_core::error::ensure_all_finite("joint_targets", targets)?;
        let clamped: [f64; 12] = std::array::from_fn(|k| {
            let j = &self.model.joints[k];
            targets[k].clamp(j.lower, j.upper)
        });
        self.world.set_targets(&clamped);
        let mut sum = [[0.0; 4]; 2];
        for _ in 0..self.substeps {
            self.world.step();
            let f = self.world.sensor_forces();
            for (s, fa) in sum.iter_mut().zip(f) {
                for (x, y) in s.iter_mut().zip(fa) {
                    *x += y;
                }
            }
        }
        let n = self.substeps as f64;
        let sigma = self.params.sensor_noise;
        for s in sum.iter_mut().flatten() {
            *s /= n;
            if sigma > 0.0 {
                *s = (*s + sigma * self.noise.normal()).max(0.0);
            }
        }
        self.forces = sum;
        self.ticks += 1;
        let (_, finite) = self.world.health();
        if !finite {
            return Err(Error::Core(cpg_core::Error::Numerical(format!(
                "the physics state is not finite at t = {:.4} s",
                self.time()
            ))));
        }
        Ok(self.observe())
    }

    /// The observation now (sole forces of the last control period).
    pub fn observe(&self) -> Observation {
        Observation {
            time: self.time(),
            joint_angles: self.world.joint_angles(),
            joint_velocities: self.world.joint_velocities(),
            sole_forces: self.forces,
            torso_pose: self.world.root_pose(),
            torso_velocity: self.world.root_velocity().0,
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.ticks as f64 * self.params.control_period
    }

    /// The model.
    pub fn model(&self) -> &Arc<RobotModel> {
        &self.model
    }

    /// The settings.
    pub fn params(&self) -> &SimParams {
        &self.params
    }

    /// The physics world (read access to everything the sensors do not report).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Mutable physics world (external forces).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// Sole forces of the last control period, N, `[foot][corner]`.
    pub fn sole_forces(&self) -> [[f64; 4]; 2] {
        self.forces
    }

    /// Measured joint angles, rad.
    pub fn joint_angles(&self) -> [f64; 12] {
        self.world.joint_angles()
    }

    /// Every URDF link's world pose ([`RobotModel::links`] order).
    pub fn link_poses(&self) -> Vec<Isometry3<f64>> {
        self.model.link_poses(&self.world.body_poses())
    }

    /// The nominal standing posture's joint angles, rad.
    pub fn stand_posture(&self) -> [f64; 12] {
        self.model
            .legs
            .crouch(self.params.stand_height, "stand_height")
            .expect("validated at construction")
    }

    /// Ankle-centre positions in the pelvis frame from the measured joints (exact multibody kinematics),
    /// m, left then right.
    pub fn ankle_positions(&self) -> [Vector3<f64>; 2] {
        let poses = self.world.body_poses();
        let inv = poses[0].inverse();
        std::array::from_fn(|s| {
            let j = &self.model.joints[s * 6 + 5];
            (inv * poses[j.parent] * j.origin).translation.vector
        })
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }
}
