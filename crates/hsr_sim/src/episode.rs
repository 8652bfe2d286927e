//! One walking episode: the CPG controller driving the simulation until 15 steps, a fall, the time
//! limit or a numerical failure.
//!
//! # Definitions (all thresholds in [`EpisodeOptions`])
//! - **Step**: a touchdown of the swing foot. A foot is *unloaded* when its four sensors carry less than
//!   `touchdown.off` of the body weight and *loaded* again above `touchdown.on` (hysteresis, fractions
//!   of m g); a step is an unloaded -> loaded transition after at least `touchdown.min_swing` s unloaded.
//! - **Fall**: the torso (pelvis origin) below `fall_height` times its starting height, or its z axis
//!   tilted more than `fall_tilt` rad from vertical.
//! - **Numerical failure**: a non-finite state, a generalized speed above `max_speed` (m/s or rad/s), or
//!   a non-finite oscillator state.
//! - **Walking line**: the line through the hip centre's start position along the initial heading.
//!   Perr = the hip centre's (pelvis origin's) signed lateral offset from it (+ left), each tick.
//! - **T1**: from the end of the standing phase to the end of the episode; **d**: the hip centre's
//!   displacement along the initial heading from the start to the end.
//! - **Early ends** (only with [`EarlyStop`], which the optimizer uses): *stalled*, no step for
//!   `no_step_time` s (counted from the end of the start-up ramp and from every step); *falling*, the
//!   torso tilted beyond `falling_tilt` rad and tilting further. `cpg_core::fitness` scores each as the
//!   full-length episode it stands for.

use std::sync::Arc;

use nalgebra::Vector3;

use crate::clearance::ClearanceTracker;
use cpg_core::generator::GaitCommand;

use crate::controller::{CpgController, StartUp, Tick, initial_u};
use crate::error::{Error, Result, ensure_non_negative, ensure_positive};
use crate::model::RobotModel;
use crate::params::WalkParams;
use crate::push::{Push, RandomPushes};
use crate::rollout::{EndReason, Metrics, Rollout, StepEvent, pose7};
use crate::sim::{SimParams, Simulation};

/// Touchdown detection thresholds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touchdown {
    /// A foot is loaded above this fraction of m g.
    pub on: f64,
    /// A foot is unloaded below this fraction of m g.
    pub off: f64,
    /// Shortest unloaded time before a touchdown counts, s.
    pub min_swing: f64,
}

impl Default for Touchdown {
    fn default() -> Self {
        Touchdown {
            on: 0.25,
            off: 0.10,
            min_swing: 0.05,
        }
    }
}

/// Early termination of episodes that cannot end well (see the module docs). The optimizer's
/// objective uses [`EarlyStop::default`]; a plain episode runs to its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarlyStop {
    /// End as *stalled* after this long without a step, s (counted from the end of the start-up ramp
    /// and from every step). Default 3 s: more than three steps of the slowest gait of the default
    /// search space (A_tau 3, a step every 0.8 s).
    pub no_step_time: f64,
    /// End as *falling* when the torso tilts more than this and its tilt grew over the last tick, rad.
    /// Default 0.5 rad: well past the tilt of any gait that recovers (under 0.2 rad in the presets),
    /// and before the fall threshold of 0.8 rad.
    pub falling_tilt: f64,
}

impl Default for EarlyStop {
    fn default() -> Self {
        EarlyStop {
            no_step_time: 3.0,
            falling_tilt: 0.5,
        }
    }
}

impl EarlyStop {
    /// Checks both thresholds are positive and finite.
    pub fn validate(&self) -> Result<()> {
        ensure_positive("no_step_time", self.no_step_time)?;
        ensure_positive("falling_tilt", self.falling_tilt)?;
        Ok(())
    }
}

/// The differences between an episode and the nominal robot on flat ground, each drawn from the episode's
/// seed where it is random: a named set, so that experiments, robust fitness and re-evaluation speak of the
/// same thing. Every field is also an option of its own ([`EpisodeOptions`], the Python `EpisodeOptions`
/// and the CLI), which overrides the set's value: sets compose with single perturbations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbations {
    /// Amplitude of the uniform change of each oscillator inner state u_i at the start.
    pub init_perturbation: f64,
    /// Standard deviation of the Gaussian noise on every sole-sensor reading, N.
    pub sensor_noise: f64,
    /// The ground friction is multiplied by a uniform draw in [1 - j, 1 + j].
    pub friction_jitter: f64,
    /// Probability that a sensor reading is lost in a tick.
    pub sensor_dropout: f64,
    /// Sensor delay, s.
    pub sensor_delay: f64,
    /// Roughness of the uneven ground, m (0: flat).
    pub roughness: f64,
    /// Ground slope `[pitch, roll]`, rad.
    pub slope: [f64; 2],
    /// Payload on the torso, kg.
    pub payload: f64,
    /// Relative spread of the servo gains kp.
    pub kp_spread: f64,
    /// Relative spread of the servo torque limits.
    pub strength_spread: f64,
    /// Random pushes on the torso.
    pub random_pushes: Option<RandomPushes>,
}

impl Perturbations {
    /// The named sets: `nominal` (the defaults of an episode: only the oscillator's start varies, by 0.01),
    /// `trials` (the trials of Figs. 3-5: u_i + U(-0.05, 0.05), 0.5 N sensor noise against the robot's
    /// 37.8 N, friction x U(0.8, 1.2)) and `field` (`trials` outside the lab: 5 mm rough ground, servos
    /// spread by 10 % in gain and strength, one sensor reading in a hundred lost, readings one control
    /// period late, and one random push of 0.2 N s between 2 and 6 s).
    pub const NAMES: [&'static str; 3] = ["nominal", "trials", "field"];
    /// `nominal`: the defaults of [`EpisodeOptions`].
    pub const NOMINAL: Perturbations = Perturbations {
        init_perturbation: 0.01,
        sensor_noise: 0.0,
        friction_jitter: 0.0,
        sensor_dropout: 0.0,
        sensor_delay: 0.0,
        roughness: 0.0,
        slope: [0.0, 0.0],
        payload: 0.0,
        kp_spread: 0.0,
        strength_spread: 0.0,
        random_pushes: None,
    };
    /// `trials`: the trials of the experiments.
    pub const TRIALS: Perturbations = Perturbations {
        init_perturbation: 0.05,
        sensor_noise: 0.5,
        friction_jitter: 0.2,
        ..Self::NOMINAL
    };
    /// `field`: the trials outside the lab.
    pub const FIELD: Perturbations = Perturbations {
        sensor_dropout: 0.01,
        sensor_delay: 0.008,
        roughness: 0.005,
        kp_spread: 0.1,
        strength_spread: 0.1,
        random_pushes: Some(RandomPushes {
            count: 1,
            impulse: 0.2,
            impulse_spread: 0.0,
            duration: 0.1,
            window: [2.0, 6.0],
        }),
        ..Self::TRIALS
    };

    /// The set called `name`; the error lists the names.
    pub fn named(name: &str) -> Result<Self> {
        match name {
            "nominal" => Ok(Self::NOMINAL),
            "trials" => Ok(Self::TRIALS),
            "field" => Ok(Self::FIELD),
            _ => Err(Error::invalid(
                "perturbations",
                format!("{name:?}"),
                format!("must be one of {:?}", Self::NAMES),
            )),
        }
    }

    /// The perturbations of `options`.
    pub fn of(options: &EpisodeOptions) -> Self {
        let s = &options.sim;
        Perturbations {
            init_perturbation: options.init_perturbation,
            sensor_noise: s.sensor_noise,
            friction_jitter: s.friction_jitter,
            sensor_dropout: s.sensor_dropout,
            sensor_delay: s.sensor_delay,
            roughness: s.roughness,
            slope: s.world.slope,
            payload: s.world.payload,
            kp_spread: s.kp_spread,
            strength_spread: s.strength_spread,
            random_pushes: options.random_pushes,
        }
    }

    /// `options` with these perturbations.
    pub fn apply(&self, options: &mut EpisodeOptions) {
        options.init_perturbation = self.init_perturbation;
        let s = &mut options.sim;
        s.sensor_noise = self.sensor_noise;
        s.friction_jitter = self.friction_jitter;
        s.sensor_dropout = self.sensor_dropout;
        s.sensor_delay = self.sensor_delay;
        s.roughness = self.roughness;
        s.world.slope = self.slope;
        s.world.payload = self.payload;
        s.kp_spread = self.kp_spread;
        s.strength_spread = self.strength_spread;
        options.random_pushes = self.random_pushes;
    }

    /// The name of the set these perturbations are, if any.
    pub fn name(&self) -> Option<&'static str> {
        Self::NAMES
            .into_iter()
            .find(|n| Self::named(n).is_ok_and(|p| p == *self))
    }
}

/// Largest step target of an episode.
pub const MAX_STEPS: u32 = 100_000;

/// The most control ticks an episode may last (22 h at the paper's 8 ms): every loop of an episode is
/// bounded before it starts.
pub const MAX_TICKS: usize = 10_000_000;

/// How an episode runs and ends.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeOptions {
    /// Simulation settings (physics dt, control period, noise, friction perturbation); its
    /// `stand_height` is replaced by the gait's Zc.
    pub sim: SimParams,
    /// Standing and ramp times.
    pub startup: StartUp,
    /// The episode ends after this many steps (the paper's 15).
    pub max_steps: u32,
    /// Time limit, s.
    pub max_time: f64,
    /// Fall when the torso is below this fraction of its starting height.
    pub fall_height: f64,
    /// Fall when the torso tilts more than this, rad.
    pub fall_tilt: f64,
    /// Numerical failure above this generalized speed, m/s or rad/s.
    pub max_speed: f64,
    /// Touchdown thresholds.
    pub touchdown: Touchdown,
    /// Amplitude of the uniform perturbation of the oscillator's initial inner state (from the seed).
    pub init_perturbation: f64,
    /// Scheduled pushes.
    pub pushes: Vec<Push>,
    /// Random pushes from the seed, on top of the scheduled ones.
    pub random_pushes: Option<RandomPushes>,
    /// Record every link's pose at every tick (large); the other arrays are always recorded.
    pub record_links: bool,
    /// End hopeless episodes early (`None`: run every episode to its end).
    pub early_stop: Option<EarlyStop>,
}

impl EpisodeOptions {
    /// Every setting under the flat names of the Python `EpisodeOptions` (`dt`, `friction`, `steps`,
    /// `touchdown_on`, ...), resolved: the record of a run in its JSON files, which the Python
    /// `EpisodeOptions(**settings)` turns back into these options. `physics` names the profile whose
    /// physics settings these are, `perturbations` the [`Perturbations`] set (each `null` if none).
    pub fn settings(&self) -> serde_json::Map<String, serde_json::Value> {
        let w = &self.sim.world;
        let early = self.early_stop;
        let stop = early.unwrap_or_default();
        let rp = self.random_pushes;
        let pushes: Vec<serde_json::Value> = self
            .pushes
            .iter()
            .map(|p| serde_json::json!([p.time, p.duration, p.force]))
            .collect();
        let same = |p: &crate::world::WorldParams| {
            (
                p.dt,
                p.solver_iterations,
                p.stabilization_iterations,
                p.servo_solver,
                p.collisions,
            ) == (
                w.dt,
                w.solver_iterations,
                w.stabilization_iterations,
                w.servo_solver,
                w.collisions,
            )
        };
        let profile = crate::profile::PhysicsProfile::ALL
            .into_iter()
            .find(|p| same(&p.world(*w)))
            .map(|p| p.name());
        let v = serde_json::json!({
            "physics": profile,
            "perturbations": Perturbations::of(self).name(),
            "dt": w.dt,
            "solver_iterations": w.solver_iterations,
            "stabilization_iterations": w.stabilization_iterations,
            "servo_solver": w.servo_solver.as_str(),
            "collisions": w.collisions.as_str(),
            "control_period": self.sim.control_period,
            "friction": w.ground_friction,
            "gravity": w.gravity,
            "sensor_noise": self.sim.sensor_noise,
            "friction_jitter": self.sim.friction_jitter,
            "init_perturbation": self.init_perturbation,
            "stand_time": self.startup.stand_time,
            "ramp_time": self.startup.ramp_time,
            "steps": self.max_steps,
            "max_time": self.max_time,
            "fall_height": self.fall_height,
            "fall_tilt": self.fall_tilt,
            "max_speed": self.max_speed,
            "touchdown_on": self.touchdown.on,
            "touchdown_off": self.touchdown.off,
            "min_swing": self.touchdown.min_swing,
            "record_links": self.record_links,
            "pushes": pushes,
            "early_stop": early.is_some(),
            "no_step_time": stop.no_step_time,
            "falling_tilt": stop.falling_tilt,
        });
        // The perturbations added with the survival curves (one literal would pass serde_json's recursion
        // limit).
        let more = serde_json::json!({
            "sensor_dropout": self.sim.sensor_dropout,
            "sensor_delay": self.sim.sensor_delay,
            "fsr_time_constant": self.sim.fsr.time_constant,
            "fsr_saturation": self.sim.fsr.saturation,
            "roughness": self.sim.roughness,
            "slope_pitch": w.slope[0],
            "slope_roll": w.slope[1],
            "payload": w.payload,
            "kp_spread": self.sim.kp_spread,
            "strength_spread": self.sim.strength_spread,
            "push_count": rp.map_or(0, |p| p.count),
            "push_impulse": rp.unwrap_or_default().impulse,
            "push_impulse_spread": rp.unwrap_or_default().impulse_spread,
            "push_duration": rp.unwrap_or_default().duration,
            "push_window": rp.unwrap_or_default().window,
        });
        match (v, more) {
            (serde_json::Value::Object(mut m), serde_json::Value::Object(extra)) => {
                m.extend(extra);
                m
            }
            _ => unreachable!("JSON object literals"),
        }
    }
}

impl Default for EpisodeOptions {
    fn default() -> Self {
        EpisodeOptions {
            sim: SimParams::default(),
            startup: StartUp::default(),
            max_steps: 15,
            max_time: 20.0,
            fall_height: 0.6,
            fall_tilt: 0.8,
            max_speed: 100.0,
            touchdown: Touchdown::default(),
            init_perturbation: Perturbations::NOMINAL.init_perturbation,
            pushes: Vec::new(),
            random_pushes: None,
            record_links: true,
            early_stop: None,
        }
    }
}

impl EpisodeOptions {
    /// Control ticks of an episode that runs to its time limit.
    pub fn max_ticks(&self) -> usize {
        (self.max_time / self.sim.control_period).ceil() as usize
    }

    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<()> {
        self.sim.validate()?;
        self.startup.validate()?;
        if !(1..=MAX_STEPS).contains(&self.max_steps) {
            return Err(Error::invalid(
                "steps",
                self.max_steps,
                format!("must be in 1..={MAX_STEPS}"),
            ));
        }
        ensure_positive("max_time", self.max_time)?;
        if self.max_time / self.sim.control_period > MAX_TICKS as f64 {
            return Err(Error::invalid(
                "max_time",
                self.max_time,
                format!(
                    "is {:.3e} control ticks of {} s: at most {MAX_TICKS}",
                    self.max_time / self.sim.control_period,
                    self.sim.control_period
                ),
            ));
        }
        if !(self.fall_height > 0.0 && self.fall_height < 1.0) {
            return Err(Error::invalid("fall_height", self.fall_height, "must be in (0, 1)"));
        }
        ensure_positive("fall_tilt", self.fall_tilt)?;
        ensure_positive("max_speed", self.max_speed)?;
        let t = &self.touchdown;
        if !(t.off > 0.0 && t.off < t.on && t.on < 1.0) {
            return Err(Error::invalid(
                "touchdown",
                format!("on {} off {}", t.on, t.off),
                "needs 0 < off < on < 1 (fractions of m g)",
            ));
        }
        ensure_non_negative("touchdown.min_swing", t.min_swing)?;
        ensure_non_negative("init_perturbation", self.init_perturbation)?;
        for (i, p) in self.pushes.iter().enumerate() {
            ensure_non_negative(&format!("pushes[{i}].time"), p.time)?;
            ensure_non_negative(&format!("pushes[{i}].duration"), p.duration)?;
            cpg_core::error::ensure_all_finite(&format!("pushes[{i}].force"), &p.force)?;
        }
        if let Some(rp) = &self.random_pushes {
            rp.validate()?;
        }
        if let Some(e) = &self.early_stop {
            e.validate()?;
            if e.falling_tilt >= self.fall_tilt {
                return Err(Error::invalid(
                    "falling_tilt",
                    e.falling_tilt,
                    format!("must be below fall_tilt ({} rad)", self.fall_tilt),
                ));
            }
        }
        Ok(())
    }
}

/// Per-foot load state for touchdown detection.
#[derive(Debug, Clone, Copy)]
struct FootState {
    loaded: bool,
    unloaded_since: f64,
}

/// What drives the robot in an [`Episode`] tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// The CPG controller (the paper's closed loop).
    Cpg,
    /// These servo targets, rad, in place of the controller (which then does not tick): for end-to-end
    /// policies. The rollout's oscillator, command and feed rows repeat the controller's last ones.
    Targets([f64; 12]),
}

/// One episode, a control tick at a time: the state machine of [`run_episode`], which an environment
/// (`cpgwalk.envs`) steps from outside, changing the controller's parameters or driving the servos itself
/// between ticks. The record, step detection, end conditions and metrics are the same as
/// [`run_episode`]'s, which is this loop run to its end.
pub struct Episode {
    model: Arc<RobotModel>,
    options: EpisodeOptions,
    sim: Simulation,
    ctl: CpgController,
    dt: f64,
    commanded_speed: f64,
    weight: f64,
    up_true: Vector3<f64>,
    pushes: Vec<Push>,
    p0: Vector3<f64>,
    yaw0: f64,
    fwd: Vector3<f64>,
    left: Vector3<f64>,
    z0: f64,
    n_max: usize,
    ticks: usize,
    r: Rollout,
    feet: [FootState; 2],
    steps: u32,
    forces: [[f64; 4]; 2],
    perr_sum: f64,
    perr_max: f64,
    last_pose: nalgebra::Isometry3<f64>,
    pushing: bool,
    walking_from: f64,
    last_step_time: f64,
    tilt: f64,
    last_tick: Option<Tick>,
    clearance: ClearanceTracker,
    end: Option<EndReason>,
}

/// The heading (yaw) of a pose's x axis, rad.
fn heading(p: &nalgebra::Isometry3<f64>) -> f64 {
    let x = p.rotation * Vector3::x();
    x.y.atan2(x.x)
}

impl Episode {
    /// The episode of `params` on `model` with `options` at its start (standing, t = 0); `seed` drives every
    /// random element. Errors only for invalid inputs.
    pub fn new(model: &Arc<RobotModel>, params: &WalkParams, options: &EpisodeOptions, seed: u64) -> Result<Self> {
        params.validate()?;
        options.validate()?;
        let mut sp = options.sim;
        // The episode stands at Zc: a Zc beyond the leg's reach is named as such, not as a standing height.
        model.legs.crouch(params.pattern.zc_m(), "zc_m")?;
        sp.stand_height = params.pattern.zc_m();
        let mut sim = Simulation::new(model.clone(), sp)?;
        sim.reset(seed)?;
        let dt = sp.control_period;
        // A network that does not oscillate commands no motion.
        let commanded_speed = params.commanded_gait(dt).map(|g| g.speed).unwrap_or(0.0);
        let initial_u = initial_u(seed, options.init_perturbation);
        let ctl = CpgController::new(model, params, options.startup, initial_u)?;
        // Touchdown thresholds are fractions of the weight the feet carry: the robot's and its payload's.
        let weight = (model.total_mass() + sp.world.payload) * 9.81;
        let mut pushes = options.pushes.clone();
        if let Some(rp) = &options.random_pushes {
            pushes.extend(rp.draw(seed));
        }
        pushes.sort_by(|a, b| a.time.total_cmp(&b.time));

        let start = sim.world().root_pose();
        let p0 = start.translation.vector;
        let yaw0 = heading(&start);
        let n_max = options.max_ticks();
        let r = Rollout {
            link_names: model.links.iter().map(|l| l.name.clone()).collect(),
            model_path: model.source.clone(),
            t1_limit: (n_max as f64 * dt - options.startup.stand_time).max(0.0),
            conditions: crate::rollout::Conditions {
                drawn: Some(sim.drawn().clone()),
                slope: sp.world.slope,
                payload: sp.world.payload,
                initial_u: initial_u.unwrap_or_else(|| {
                    let (u, _) = cpg_core::oscillator::default_initial_state(6);
                    std::array::from_fn(|i| u[i])
                }),
            },
            ..Default::default()
        };
        // Early ends: the time of the last step (or the end of the ramp).
        let walking_from = options.startup.stand_time + options.startup.ramp_time;
        let clearance = ClearanceTracker::new(model, &sim.world().body_poses(), options.startup.stand_time);
        let forces = sim.sole_forces();
        Ok(Episode {
            model: model.clone(),
            options: options.clone(),
            dt,
            commanded_speed,
            weight,
            up_true: sp.world.up(),
            pushes,
            p0,
            yaw0,
            fwd: Vector3::new(yaw0.cos(), yaw0.sin(), 0.0),
            left: Vector3::new(-yaw0.sin(), yaw0.cos(), 0.0),
            z0: p0.z,
            n_max,
            ticks: 0,
            r,
            feet: [FootState {
                loaded: true,
                unloaded_since: 0.0,
            }; 2],
            steps: 0,
            forces,
            perr_sum: 0.0,
            perr_max: 0.0,
            last_pose: start,
            pushing: false,
            walking_from,
            last_step_time: walking_from,
            tilt: 0.0,
            last_tick: None,
            clearance,
            end: None,
            sim,
            ctl,
        })
    }

    /// One control tick driven by `drive`; returns why the episode ended if it ended now or before (an
    /// ended episode does not step again).
    pub fn step(&mut self, drive: Drive) -> Option<EndReason> {
        if self.end.is_some() {
            return self.end;
        }
        if self.ticks >= self.n_max {
            self.end = Some(EndReason::TimeLimit);
            return self.end;
        }
        self.end = self.tick(drive);
        self.ticks += 1;
        if self.end.is_none() && self.ticks >= self.n_max {
            self.end = Some(EndReason::TimeLimit);
        }
        self.end
    }

    fn tick(&mut self, drive: Drive) -> Option<EndReason> {
        let options = &self.options;
        let tick = match drive {
            Drive::Cpg => match self.ctl.tick(self.dt, &self.forces) {
                Ok(t) => t,
                Err(_) => return Some(EndReason::NumericalFailure),
            },
            Drive::Targets(q) => {
                if !q.iter().all(|x| x.is_finite()) {
                    return Some(EndReason::NumericalFailure);
                }
                let mut t = self.last_tick.unwrap_or(Tick {
                    outputs: [0.0; 6],
                    command: GaitCommand::default(),
                    feed: [0.0; 6],
                    targets: q,
                });
                t.targets = q;
                t
            }
        };
        self.last_tick = Some(tick);
        // Pushes active during this tick.
        let t_now = self.sim.time();
        let push: Vector3<f64> = self
            .pushes
            .iter()
            .filter(|p| t_now >= p.time && t_now < p.time + p.duration)
            .map(|p| Vector3::from(p.force))
            .sum();
        if self.pushing {
            self.sim.world_mut().clear_forces();
        }
        self.pushing = push != Vector3::zeros();
        if self.pushing {
            self.sim.world_mut().add_root_force(&push);
        }
        let obs = match self.sim.step(&tick.targets) {
            Ok(o) => o,
            Err(_) => return Some(EndReason::NumericalFailure),
        };
        let (vmax, _) = self.sim.world().health();
        if vmax > options.max_speed {
            return Some(EndReason::NumericalFailure);
        }
        self.forces = obs.sole_forces;
        let forces = self.forces;
        let pose = obs.torso_pose;
        self.last_pose = pose;
        let p = pose.translation.vector;
        let perr = (p - self.p0).dot(&self.left);
        if obs.time > options.startup.stand_time + 1e-12 {
            self.perr_sum += perr.abs();
        }
        self.perr_max = self.perr_max.max(perr.abs());
        self.clearance
            .observe(&self.model, obs.time, &self.sim.world().body_poses());

        let r = &mut self.r;
        r.time.push(obs.time);
        r.oscillator.push(tick.outputs);
        r.commanded.push(tick.command.to_array());
        r.joint_targets.push(tick.targets);
        r.joint_angles.push(obs.joint_angles);
        r.sole_forces.push(forces);
        r.ankle_positions
            .push(self.sim.ankle_positions().map(|a| [a.x, a.y, a.z]));
        r.torso_pose.push(pose7(&pose));
        r.perr.push(perr);
        if options.record_links {
            r.link_poses.push(self.sim.link_poses().iter().map(pose7).collect());
        }

        // Touchdowns.
        for (f, foot_forces) in forces.iter().enumerate() {
            let load = foot_forces.iter().sum::<f64>() / self.weight;
            let s = &mut self.feet[f];
            if s.loaded && load < options.touchdown.off {
                s.loaded = false;
                s.unloaded_since = obs.time;
            } else if !s.loaded && load > options.touchdown.on {
                s.loaded = true;
                if obs.time - s.unloaded_since >= options.touchdown.min_swing {
                    self.steps += 1;
                    self.last_step_time = obs.time;
                    let poses = self.sim.world().body_poses();
                    let c = (0..4)
                        .map(|k| self.model.sensor_point(&poses, f, k))
                        .sum::<Vector3<f64>>()
                        / 4.0;
                    r.steps.push(StepEvent {
                        time: obs.time,
                        foot: f,
                        position: [c.x, c.y, c.z],
                    });
                }
            }
        }
        // End conditions (the tilt from the true vertical, which a slope tilts away from the ground's z).
        let up = pose.rotation * Vector3::z();
        let tilt = up.dot(&self.up_true).clamp(-1.0, 1.0).acos();
        let last_tilt = std::mem::replace(&mut self.tilt, tilt);
        if p.z < options.fall_height * self.z0 || tilt > options.fall_tilt {
            return Some(EndReason::Fall);
        }
        if self.steps >= options.max_steps {
            return Some(EndReason::Steps);
        }
        if let Some(e) = &options.early_stop {
            if tilt > e.falling_tilt && tilt > last_tilt {
                return Some(EndReason::Falling);
            }
            if obs.time - self.last_step_time.max(self.walking_from) > e.no_step_time + 1e-9 {
                return Some(EndReason::Stalled);
            }
        }
        None
    }

    /// Why the episode ended (`None` while it runs).
    pub fn end_reason(&self) -> Option<EndReason> {
        self.end
    }

    /// The simulation (its world, time and sensors).
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The CPG controller.
    pub fn controller(&self) -> &CpgController {
        &self.ctl
    }

    /// The CPG controller, to change its parameters between ticks ([`CpgController::set_params`]).
    pub fn controller_mut(&mut self) -> &mut CpgController {
        &mut self.ctl
    }

    /// What the last tick computed (`None` before the first).
    pub fn last_tick(&self) -> Option<&Tick> {
        self.last_tick.as_ref()
    }

    /// The options the episode runs with.
    pub fn options(&self) -> &EpisodeOptions {
        &self.options
    }

    /// Control ticks simulated.
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    /// Steps counted so far.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The sole forces of the last tick (what the controller reads next), N, `[foot][corner]`.
    pub fn sole_forces(&self) -> &[[f64; 4]; 2] {
        &self.forces
    }

    /// The torso's tilt from the true vertical after the last tick, rad.
    pub fn tilt(&self) -> f64 {
        self.tilt
    }

    /// Displacement of the hip centre along the initial heading since the start, m; and its signed
    /// lateral offset from the walking line (Perr, + left), m. Both 0 before the first tick.
    pub fn progress(&self) -> (f64, f64) {
        let d = self.last_pose.translation.vector - self.p0;
        (d.dot(&self.fwd), d.dot(&self.left))
    }

    /// The record so far (its metrics are set by [`Episode::finish`]).
    pub fn rollout(&self) -> &Rollout {
        &self.r
    }

    /// The record so far with its end reason and metrics, as [`Episode::finish`] would give it now.
    pub fn record(&self) -> Rollout {
        let mut r = self.r.clone();
        r.metrics = self.metrics();
        r.end_reason = Some(self.end.unwrap_or(EndReason::TimeLimit));
        r.pushes = self.pushes.clone();
        r
    }

    /// The record with its end reason and metrics; an episode that has not ended is recorded as ended by
    /// its time limit at this tick.
    pub fn finish(self) -> Rollout {
        let metrics = self.metrics();
        let mut r = self.r;
        r.metrics = metrics;
        r.end_reason = Some(self.end.unwrap_or(EndReason::TimeLimit));
        r.pushes = self.pushes;
        r
    }

    /// The metrics of the episode so far.
    fn metrics(&self) -> Metrics {
        let options = &self.options;
        let t_end = self.r.time.last().copied().unwrap_or(0.0);
        let last_pose = self.last_pose;
        let finite_pose = last_pose.translation.vector.iter().all(|x| x.is_finite());
        let (distance, drift) = if finite_pose {
            let d = (last_pose.translation.vector - self.p0).dot(&self.fwd);
            let mut dy = heading(&last_pose) - self.yaw0;
            dy = (dy + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            (d, dy)
        } else {
            (0.0, 0.0)
        };
        let t1 = (t_end - options.startup.stand_time).max(0.0);
        let mean_speed = if t1 > 0.0 { distance / t1 } else { 0.0 };
        let perr_sum = if self.perr_sum.is_finite() { self.perr_sum } else { 0.0 };
        let commanded_speed = self.commanded_speed;
        Metrics {
            steps: self.steps.min(options.max_steps),
            t1,
            distance,
            t1_over_d: if t1 > 0.0 { t1 / distance.max(0.01 * t1) } else { 0.0 },
            mean_speed,
            perr_sum,
            perr_max: if self.perr_max.is_finite() { self.perr_max } else { 0.0 },
            heading_drift: drift,
            commanded_speed,
            speed_ratio: if commanded_speed > 0.0 {
                mean_speed / commanded_speed
            } else {
                0.0
            },
            duration: t_end,
            ik_reach_clamps: self.ctl.reach_clamps,
            ik_limit_clamps: self.ctl.limit_clamps,
            torque_limited_steps: self.sim.world().torque_limited_steps(),
            foot_clearance_min: self.clearance.min(),
        }
    }
}

/// Runs one episode of `params` on `model` with `options`; `seed` drives every random element.
///
/// Errors only for invalid inputs; a simulation that blows up ends with
/// [`EndReason::NumericalFailure`] and finite metrics.
///
/// ```
/// use std::sync::Arc;
/// use hsr_sim::episode::{EpisodeOptions, run_episode};
/// use hsr_sim::{model::RobotModel, params::WalkParams};
/// let model = Arc::new(RobotModel::hsr9());
/// let options = EpisodeOptions { max_time: 1.0, record_links: false, ..Default::default() };
/// let r = run_episode(&model, &WalkParams::preset("walk")?, &options, 0)?;
/// assert_eq!(r.end_reason.unwrap().as_str(), "time_limit");
/// assert_eq!(r.len(), 125); // 1 s of 8 ms control ticks
/// # Ok::<(), hsr_sim::Error>(())
/// ```
pub fn run_episode(
    model: &Arc<RobotModel>,
    params: &WalkParams,
    options: &EpisodeOptions,
    seed: u64,
) -> Result<Rollout> {
    let mut e = Episode::new(model, params, options, seed)?;
    while e.step(Drive::Cpg).is_none() {}
    Ok(e.finish())
}
