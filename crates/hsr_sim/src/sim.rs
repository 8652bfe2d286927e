//! The simulation at control rate: one [`Simulation::step`] applies 12 servo targets for one control
//! period (several physics steps) and returns what the robot's sensors read. This is the low-level
//! interface for users who bring their own controller; the CPG episode ([`crate::episode`]) drives it.
//!
//! # Defaults and why
//! Physics dt 1 ms, control period 8 ms (the OP2/OP3 servo bus period), 1 rapier solver iteration: the
//! `accurate` profile of [`crate::profile`], which also names a reference and a faster setting
//! (`examples/dt_study.rs` and `examples/profile_study.rs` measure them; docs/model/physics.md):
//! standing, the eight sensors sum to
//! m g within 0.001 % at every dt from 0.5 to 4 ms; walking, the `walk` preset's speed at 1 ms / 1
//! iteration is within 3 % of the 0.5 ms / 4 iterations reference (2 ms: 5 %, 4 ms: 8 % slower), and
//! every extra iteration costs about as much as the whole step. 1 ms is the lead of the rapier notes
//! (per-sensor forces jumped at dt >= 2 ms in their test).
//!
//! # Sole forces: the FSR model
//! Each sole sensor is a force sensing resistor read once per control period: the contact forces of the
//! period's physics steps pass the FSR model of [`crate::sole`] (first-order response, saturation, mean,
//! noise, dropout, delay; each stage a field of [`SimParams`]). With [`Fsr::IDEAL`] and no noise, dropout
//! or delay a reading is the mean contact force over the period, exactly. [`Fsr::default`] is the
//! physical choice; its docs give the numbers.

use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::{Error, Result, ensure_non_negative, ensure_positive};
use crate::model::{LEG_JOINT_NAMES, RobotModel};
use cpg_core::error::fmt_num;

use crate::imu::{Imu, ImuParams, ImuReading};
use crate::random::Random;
pub use crate::sole::Fsr;
use crate::sole::{SoleForces, SolePressure};
use crate::terrain::Terrain;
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
    /// The sole sensors' response (module docs).
    pub fsr: Fsr,
    /// Probability that a sensor's reading is lost in a tick (reads 0 N), from the seed.
    pub sensor_dropout: f64,
    /// Delay of the sensor readings, s: a whole number of control periods.
    pub sensor_delay: f64,
    /// Uneven ground: the roughness of a [`Terrain`] drawn from the seed at each reset, m (0 = flat).
    pub roughness: f64,
    /// Spread of the servo gains: servo k's kp is scaled by a uniform draw in [1 - s, 1 + s] at each reset.
    pub kp_spread: f64,
    /// Spread of the servo strengths: servo k's torque limit is scaled by a uniform draw in [1 - s, 1 + s].
    pub strength_spread: f64,
    /// The torso IMU's rate, noise and bias ([`crate::imu`]).
    pub imu: ImuParams,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            world: WorldParams::default(),
            control_period: CONTROL_PERIOD,
            stand_height: 0.20,
            fixed_base_lift: 0.10,
            sensor_noise: 0.0,
            friction_jitter: 0.0,
            fsr: Fsr::default(),
            sensor_dropout: 0.0,
            sensor_delay: 0.0,
            roughness: 0.0,
            kp_spread: 0.0,
            strength_spread: 0.0,
            imu: ImuParams::default(),
        }
    }
}

/// The control period of the paper's controller, s (8 ms): the default of [`SimParams`] and of every API
/// that takes a control period.
pub const CONTROL_PERIOD: f64 = 0.008;

/// The longest sensor delay, s.
pub const MAX_SENSOR_DELAY: f64 = 1.0;

/// The longest control period, s (the paper's is 8 ms): with [`crate::world::MIN_DT`] it bounds the physics
/// steps of one tick.
pub const MAX_CONTROL_PERIOD: f64 = 1.0;

/// A control period must be finite, > 0 and at most [`MAX_CONTROL_PERIOD`]; the error names
/// `control_period`. (A simulation also needs it to be a whole number of physics steps.)
pub fn check_control_period(control_period: f64) -> Result<f64> {
    ensure_positive("control_period", control_period)?;
    if control_period > MAX_CONTROL_PERIOD {
        return Err(Error::invalid(
            "control_period",
            control_period,
            format!("must be at most {MAX_CONTROL_PERIOD} s"),
        ));
    }
    Ok(control_period)
}

impl SimParams {
    /// Checks every field; returns the number of physics steps per control period.
    pub fn validate(&self) -> Result<usize> {
        self.world.validate()?;
        check_control_period(self.control_period)?;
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
        self.fsr.validate()?;
        if !(0.0..=1.0).contains(&self.sensor_dropout) {
            return Err(Error::invalid(
                "sensor_dropout",
                self.sensor_dropout,
                "must be in [0, 1]",
            ));
        }
        ensure_non_negative("sensor_delay", self.sensor_delay)?;
        let ticks = (self.sensor_delay / self.control_period).round();
        if self.sensor_delay > MAX_SENSOR_DELAY
            || (ticks * self.control_period - self.sensor_delay).abs() > 1e-9 * self.control_period.max(1.0)
        {
            return Err(Error::invalid(
                "sensor_delay",
                self.sensor_delay,
                format!(
                    "must be a whole number of control periods ({} s) up to {MAX_SENSOR_DELAY} s",
                    self.control_period
                ),
            ));
        }
        if !(0.0..=crate::terrain::MAX_ROUGHNESS_M).contains(&self.roughness) {
            return Err(Error::invalid(
                "roughness",
                self.roughness,
                format!("must be in [0, {}] m", crate::terrain::MAX_ROUGHNESS_M),
            ));
        }
        for (name, v) in [("kp_spread", self.kp_spread), ("strength_spread", self.strength_spread)] {
            if !(0.0..1.0).contains(&v) {
                return Err(Error::invalid(name, v, "must be in [0, 1)"));
            }
        }
        self.imu.validate(self.world.dt, n as usize)?;
        Ok(n as usize)
    }

    /// Control periods of sensor delay.
    pub fn delay_ticks(&self) -> usize {
        (self.sensor_delay / self.control_period).round() as usize
    }

    /// The sole sensors these parameters describe (FSR, noise, dropout, delay) at physics step `dt` s, their
    /// random streams drawn from `seed`.
    pub fn sole_pressure(&self, dt: f64, seed: u64) -> SolePressure {
        SolePressure::new(
            self.fsr,
            self.sensor_noise,
            self.sensor_dropout,
            self.delay_ticks(),
            dt,
            seed,
        )
    }
}

/// The torso pose a simulation starts in: upright above the origin with its hip centre `stand_height` m
/// above the ankles (the feet flat on the ground).
pub fn start_pose(model: &RobotModel, stand_height: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.0, 0.0, stand_height + model.legs.ankle_height),
        UnitQuaternion::identity(),
    )
}

/// What one reset drew from its seed (and the ground it made): the record of an episode's conditions.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawn {
    /// The ground friction coefficient.
    pub friction: f64,
    /// Servo k's kp factor.
    pub kp_scale: [f64; 12],
    /// Servo k's torque-limit factor.
    pub strength_scale: [f64; 12],
    /// The uneven ground, if any.
    pub terrain: Option<Terrain>,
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
    /// The torso IMU's last sample ([`crate::imu`]).
    pub imu: ImuReading,
}

/// A robot in a world, stepped at control rate.
pub struct Simulation {
    model: Arc<RobotModel>,
    params: SimParams,
    substeps: usize,
    world: World,
    sensors: SolePressure,
    /// The contact forces of the last control period's physics steps, N.
    contacts: Vec<SoleForces>,
    drawn: Drawn,
    imu: Imu,
    ticks: u64,
}

impl Simulation {
    /// A simulation of `model` standing on its nominal posture (reset with seed 0).
    pub fn new(model: Arc<RobotModel>, params: SimParams) -> Result<Self> {
        let substeps = params.validate()?;
        let (world, drawn) = Self::build(&model, &params, 0)?;
        let sensors = params.sole_pressure(world.dt(), 0);
        let imu = Self::new_imu(&params, &world, substeps, 0)?;
        Ok(Simulation {
            model,
            params,
            substeps,
            world,
            sensors,
            contacts: Vec::with_capacity(substeps),
            drawn,
            imu,
            ticks: 0,
        })
    }

    /// The IMU of a world just built (`substeps` physics steps per control period), at rest, its bias drawn from
    /// `seed`.
    fn new_imu(params: &SimParams, world: &World, substeps: usize, seed: u64) -> Result<Imu> {
        let gravity = -params.world.gravity * params.world.up();
        let rotation = world.root_pose().rotation;
        Imu::new(
            params.imu,
            (world.dt(), substeps),
            gravity,
            seed,
            world.root_velocity().0,
            &rotation,
        )
    }

    fn build(model: &RobotModel, params: &SimParams, seed: u64) -> Result<(World, Drawn)> {
        let q0 = model.legs.crouch(params.stand_height, "stand_height")?;
        let lift = if params.world.fixed_base {
            params.fixed_base_lift
        } else {
            0.0
        };
        let root = start_pose(model, params.stand_height + lift);
        let mut wp = params.world;
        if params.friction_jitter > 0.0 {
            wp.ground_friction *= 1.0 + params.friction_jitter * Random::new(seed, 2).symmetric();
        }
        let terrain = if params.roughness > 0.0 {
            Some(Terrain::rough(params.roughness, seed)?)
        } else {
            None
        };
        let mut world = World::with_terrain(model, &wp, &root, &q0, terrain.as_ref())?;
        let mut servo = Random::new(seed, 5);
        let kp_scale: [f64; 12] = std::array::from_fn(|_| 1.0 + params.kp_spread * servo.symmetric());
        let strength_scale: [f64; 12] = std::array::from_fn(|_| 1.0 + params.strength_spread * servo.symmetric());
        if params.kp_spread > 0.0 || params.strength_spread > 0.0 {
            world.scale_servos(&kp_scale, &strength_scale)?;
        }
        let drawn = Drawn {
            friction: wp.ground_friction,
            kp_scale,
            strength_scale,
            terrain,
        };
        Ok((world, drawn))
    }

    /// What the last reset drew from its seed.
    pub fn drawn(&self) -> &Drawn {
        &self.drawn
    }

    /// Back to the nominal standing posture at t = 0; `seed` drives the sensor noise and the friction
    /// perturbation (if configured).
    pub fn reset(&mut self, seed: u64) -> Result<()> {
        (self.world, self.drawn) = Self::build(&self.model, &self.params, seed)?;
        // The first step starts the FSR response at the contact force of its first physics step (the robot
        // has stood still before t = 0, so a filtered reading does not report the feet lifting off).
        self.sensors = self.params.sole_pressure(self.world.dt(), seed);
        self.imu = Self::new_imu(&self.params, &self.world, self.substeps, seed)?;
        self.ticks = 0;
        Ok(())
    }

    /// Applies `targets` (rad, clamped into the joint limits) for one control period and returns the
    /// observation at its end.
    ///
    /// Errors: a non-finite target (named by index); [`Error::Core`] with a numerical failure if the
    /// physics state stops being finite.
    pub fn step(&mut self, targets: &[f64; 12]) -> Result<Observation> {
        let mut contacts = std::mem::take(&mut self.contacts);
        let stepped = self.advance(targets, &mut contacts);
        if stepped.is_ok() {
            self.sensors.read(&contacts);
        }
        self.contacts = contacts;
        stepped?;
        self.ensure_finite()?;
        Ok(self.observe())
    }

    /// Applies `targets` for one control period like [`Simulation::step`], without reading the sole
    /// sensors: `contact_forces` gets the raw contact forces of the period's physics steps (N, one
    /// `[foot][corner]` entry per step), for a reader of its own ([`crate::judge::EpisodeJudge`]).
    /// [`Simulation::sole_forces`] and [`Simulation::observe`] then keep the last reading of
    /// [`Simulation::step`].
    ///
    /// Errors: as [`Simulation::step`].
    pub fn step_contacts(&mut self, targets: &[f64; 12], contact_forces: &mut Vec<SoleForces>) -> Result<()> {
        self.advance(targets, contact_forces)?;
        self.ensure_finite()
    }

    /// The physics steps of one control period; `contacts` gets their sensor contact forces.
    fn advance(&mut self, targets: &[f64; 12], contacts: &mut Vec<SoleForces>) -> Result<()> {
        cpg_core::error::ensure_all_finite("joint_targets", targets)?;
        let clamped: [f64; 12] = std::array::from_fn(|k| {
            let j = &self.model.joints[k];
            targets[k].clamp(j.lower, j.upper)
        });
        self.world.set_targets(&clamped);
        contacts.clear();
        for _ in 0..self.substeps {
            self.world.step();
            contacts.push(self.world.sensor_forces());
            if self.imu.step() {
                self.imu
                    .sample(self.world.root_velocity().0, &self.world.root_pose().rotation);
            }
        }
        self.ticks += 1;
        Ok(())
    }

    fn ensure_finite(&self) -> Result<()> {
        let (_, finite) = self.world.health();
        if !finite {
            return Err(Error::Core(cpg_core::Error::Numerical(format!(
                "the physics state is not finite at t = {:.4} s: {} (a push, servo gain or payload too large for \
                 the physics step dt = {} s)",
                self.time(),
                self.non_finite_state(),
                fmt_num(self.params.world.dt)
            ))));
        }
        Ok(())
    }

    /// The first state of the robot that is not finite, named: a joint's angle or speed, the torso's
    /// position or velocity, else a body rapier quarantined.
    fn non_finite_state(&self) -> String {
        let (q, qd) = (self.world.joint_angles(), self.world.joint_velocities());
        for (k, name) in LEG_JOINT_NAMES.iter().enumerate() {
            for (what, x) in [("angle", q[k]), ("speed", qd[k])] {
                if !x.is_finite() {
                    return format!("joint `{name}` {what} = {}", fmt_num(x));
                }
            }
        }
        let p = self.world.root_pose().translation.vector;
        let (v, w) = self.world.root_velocity();
        for (what, x) in [("position", p), ("velocity", v), ("angular velocity", w)] {
            if !x.iter().all(|c| c.is_finite()) {
                let xs: Vec<String> = x.iter().map(|&c| fmt_num(c)).collect();
                return format!("torso {what} = [{}]", xs.join(", "));
            }
        }
        "a body the physics engine quarantined".to_string()
    }

    /// The torso IMU's last sample.
    pub fn imu(&self) -> ImuReading {
        self.imu.reading()
    }

    /// The observation now (sole forces of the last control period).
    pub fn observe(&self) -> Observation {
        Observation {
            time: self.time(),
            joint_angles: self.world.joint_angles(),
            joint_velocities: self.world.joint_velocities(),
            sole_forces: self.sensors.reading(),
            torso_pose: self.world.root_pose(),
            torso_velocity: self.world.root_velocity().0,
            imu: self.imu.reading(),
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
        self.sensors.reading()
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
