//! How an episode runs and ends: its options ([`EpisodeOptions`]: steps, time limit, physics, start-up,
//! touchdown and fall thresholds, early ends, perturbations), read by the rapier [`Episode`] and by the
//! [`EpisodeJudge`] that any engine feeds. What the thresholds mean is defined in the [`crate::episode`] module
//! docs.
//!
//! [`Episode`]: crate::episode::Episode
//! [`EpisodeJudge`]: crate::judge::EpisodeJudge

use crate::controller::StartUp;
use crate::error::{Error, Result, ensure_non_negative, ensure_positive};
use crate::push::{Push, RandomPushes};
use crate::sim::SimParams;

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
        sensor_delay: crate::sim::CONTROL_PERIOD,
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
    /// The gyro balance pathway's gains, times OP3's ([`cpg_core::balance`]): 0 off (the paper's controller).
    pub gyro_balance: f64,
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
            "contact_frequency": w.ground_contact_frequency,
            "kp_spread": self.sim.kp_spread,
            "strength_spread": self.sim.strength_spread,
            "imu_rate": self.sim.imu.rate,
            "gyro_noise": self.sim.imu.gyro_noise,
            "gyro_bias": self.sim.imu.gyro_bias,
            "accel_noise": self.sim.imu.accel_noise,
            "accel_bias": self.sim.imu.accel_bias,
            "gyro_balance": self.gyro_balance,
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
            gyro_balance: 0.0,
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
        cpg_core::balance::check_gyro_scale(self.gyro_balance)?;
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
