//! Reinforcement-learning environments on the walking episode: the core of the Gymnasium environments
//! `cpgwalk/CPGWalk-v0` and `cpgwalk/JointWalk-v0` (Python `cpgwalk.envs`), and of their vector form,
//! which steps many of them in threads.
//!
//! An environment is an [`Episode`] stepped from outside, one control period (8 ms) per action, so its
//! physics, sensors, perturbations, step counting and falls are those of `cpgwalk walk`.
//!
//! # Actions (each component in [-1, 1]; values outside are clipped)
//! - [`ActionKind::Cpg`]: the paper's eight parameters of eq. (15), AX, AY, AZ, Zc, A_tau, k1, k2, k3, set
//!   before every tick; the CPG, feedback and IK run underneath. [`CpgMode::Residual`]: parameter i =
//!   base_i + a_i * scale * h_i, with h_i the half-width of the optimizer's default bounds
//!   (`optimize::space`, e.g. AX 1-6 cm: h = 2.5 cm) and the result clipped into those bounds; a zero
//!   action walks the base gait. [`CpgMode::Absolute`]: a_i maps linearly onto the bounds (-1 lower,
//!   +1 upper).
//! - [`ActionKind::Joints`]: the 12 servo targets, rad: q = q_stand + a * `joint_scale`, with q_stand the
//!   standing posture of the base gait; the servos clamp into the joint limits.
//!
//! # Observations (float64, in this order)
//! joint angles (12, rad), joint speeds (12, rad/s), torso orientation (4, quaternion `[qx, qy, qz, qw]`
//! of the torso in the world frame), torso angular velocity (3, rad/s, torso frame: what a gyro reads), the
//! eight sole forces (8, N, left then right, each `[FL, FR, BL, BR]`); for [`ActionKind::Cpg`] also the
//! oscillator state u (6) and v (6). 39 values, or 51 with the oscillator. Each lies in the bounds of
//! [`Env::observation_bounds`], into which it is clipped: angles +-pi; joint speeds and angular velocity
//! +-`max_speed` (a faster state ends the episode as a numerical failure); the quaternion +-1; forces 0 to
//! the FSR's saturation (or 100 m g for an unsaturated sensor); u and v +-100. A non-finite value (after a
//! numerical failure) reads 0.
//!
//! # Reward (per tick, the terms of eq. 15)
//! `forward * delta_d - lateral * |Perr| * dt - fall` on the tick the episode ends by a fall or a
//! numerical failure, plus `alive * dt` on every tick: delta_d the tick's progress of the hip centre along
//! the initial heading, m (eq. 15's d, whose rate T1/d inverts), |Perr| its lateral offset from the
//! walking line, m (eq. 15's sum of |Perr|, here weighted by the tick's duration), fall eq. 15's BP.
//!
//! # Ends
//! *terminated*: a fall, a numerical failure, or the target number of steps if one is set; *truncated*:
//! the time limit.

use std::sync::Arc;

use nalgebra::Vector3;
use rayon::prelude::*;

use crate::episode::{Drive, Episode, EpisodeOptions, MAX_STEPS};
use crate::error::{Error, Result, ensure_finite, ensure_non_negative, ensure_positive};
use crate::model::RobotModel;
use crate::optimize::space::{DEFAULT_PARAMS, ParamName};
use crate::params::WalkParams;
use crate::random::Random;
use crate::rollout::{EndReason, Rollout};

/// How [`ActionKind::Cpg`] maps an action onto the eight parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CpgMode {
    /// Residuals around the base gait (a zero action walks it).
    Residual,
    /// The bounds themselves (-1 lower, +1 upper).
    Absolute,
}

impl CpgMode {
    /// `"residual"` or `"absolute"`.
    pub fn as_str(self) -> &'static str {
        match self {
            CpgMode::Residual => "residual",
            CpgMode::Absolute => "absolute",
        }
    }

    /// The mode named `name` ([`Self::as_str`]); the error names `action_mode`.
    pub fn parse(name: &str) -> Result<Self> {
        [CpgMode::Residual, CpgMode::Absolute]
            .into_iter()
            .find(|m| m.as_str() == name)
            .ok_or_else(|| {
                Error::invalid(
                    "action_mode",
                    format!("{name:?}"),
                    "must be \"residual\" or \"absolute\"",
                )
            })
    }
}

/// What an action sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActionKind {
    /// The eight CPG parameters of eq. (15).
    Cpg {
        /// Residual or absolute.
        mode: CpgMode,
        /// Residual actions move a parameter by at most this fraction of its bounds' half-width.
        scale: f64,
    },
    /// The 12 servo targets around the standing posture.
    Joints {
        /// A unit action moves a target by this much, rad.
        joint_scale: f64,
    },
}

/// The default `scale` of [`ActionKind::Cpg`] (`action_scale` in Python).
pub const DEFAULT_ACTION_SCALE: f64 = 0.25;

/// The default `joint_scale` of [`ActionKind::Joints`], rad.
pub const DEFAULT_JOINT_SCALE: f64 = 0.5;

/// The default time limit of an environment's episode, s ([`EnvConfig::new`]).
pub const DEFAULT_MAX_TIME: f64 = 10.0;

/// Weights of the reward terms (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RewardWeights {
    /// Per metre of progress along the initial heading. Default 100 (1 per cm).
    pub forward: f64,
    /// Per metre of lateral offset and second. Default 100 (a 1 cm offset held 1 s costs 1).
    pub lateral: f64,
    /// On a fall or numerical failure. Default 10.
    pub fall: f64,
    /// Per second alive. Default 0.
    pub alive: f64,
}

impl Default for RewardWeights {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl RewardWeights {
    /// The defaults (see each field).
    pub const DEFAULT: RewardWeights = RewardWeights {
        forward: 100.0,
        lateral: 100.0,
        fall: 10.0,
        alive: 0.0,
    };

    /// Checks every weight is finite (negative weights are allowed: a user may reward the opposite).
    pub fn validate(&self) -> Result<()> {
        ensure_finite("forward_weight", self.forward)?;
        ensure_finite("lateral_weight", self.lateral)?;
        ensure_finite("fall_penalty", self.fall)?;
        ensure_finite("alive_bonus", self.alive)?;
        Ok(())
    }
}

/// Everything that defines an environment.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvConfig {
    /// The base gait: the residual actions' centre, the standing posture, every parameter actions do not set.
    pub params: WalkParams,
    /// Episode options (physics, perturbations, time limit; `max_steps` ends an episode as terminated).
    pub options: EpisodeOptions,
    /// What actions set.
    pub action: ActionKind,
    /// Reward weights.
    pub reward: RewardWeights,
}

impl EnvConfig {
    /// The default configuration of `action`: the `walk` preset, 10 s episodes without a step target,
    /// link poses not recorded.
    pub fn new(action: ActionKind) -> Self {
        EnvConfig {
            params: WalkParams::default(),
            options: EpisodeOptions {
                max_time: DEFAULT_MAX_TIME,
                max_steps: MAX_STEPS,
                record_links: false,
                ..Default::default()
            },
            action,
            reward: RewardWeights::default(),
        }
    }

    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<()> {
        self.params.validate()?;
        self.options.validate()?;
        self.reward.validate()?;
        match self.action {
            ActionKind::Cpg { scale, .. } => ensure_non_negative("action_scale", scale)?,
            ActionKind::Joints { joint_scale } => ensure_positive("joint_scale", joint_scale)?,
        };
        Ok(())
    }

    /// Length of an action: 8 or 12.
    pub fn action_len(&self) -> usize {
        match self.action {
            ActionKind::Cpg { .. } => DEFAULT_PARAMS.len(),
            ActionKind::Joints { .. } => 12,
        }
    }

    /// Length of an observation: 51 or 39.
    pub fn observation_len(&self) -> usize {
        match self.action {
            ActionKind::Cpg { .. } => OBS_BASE + 12,
            ActionKind::Joints { .. } => OBS_BASE,
        }
    }
}

/// Observation values shared by both kinds.
const OBS_BASE: usize = 12 + 12 + 4 + 3 + 8;

/// The sole-sensor corners as the observation names them (the order of [`crate::model::SENSOR_NAMES`]).
const OBS_CORNERS: [&str; 4] = ["FL", "FR", "BL", "BR"];

/// The name of each observation component, in order (see the module docs): `angle_<joint>` and
/// `speed_<joint>` for the 12 joints, `torso_qx`..`torso_qw`, `gyro_x`..`gyro_z`, `force_<foot>_<corner>`
/// for the 8 sole sensors, and with `oscillator` (CPG actions) the oscillator state `u1`..`u6`, `v1`..`v6`.
pub fn observation_names(oscillator: bool) -> Vec<String> {
    use crate::model::LEG_JOINT_NAMES;
    let mut names: Vec<String> = LEG_JOINT_NAMES.iter().map(|j| format!("angle_{j}")).collect();
    names.extend(LEG_JOINT_NAMES.iter().map(|j| format!("speed_{j}")));
    names.extend(["qx", "qy", "qz", "qw"].map(|c| format!("torso_{c}")));
    names.extend(["x", "y", "z"].map(|c| format!("gyro_{c}")));
    for foot in ["left", "right"] {
        names.extend(OBS_CORNERS.map(|c| format!("force_{foot}_{c}")));
    }
    if oscillator {
        for state in ["u", "v"] {
            names.extend((1..=6).map(|i| format!("{state}{i}")));
        }
    }
    names
}

/// What one [`Env::step`] returns besides the observation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepResult {
    /// The tick's reward.
    pub reward: f64,
    /// Ended by a fall, a numerical failure or the step target.
    pub terminated: bool,
    /// Ended by the time limit.
    pub truncated: bool,
    /// Why the episode ended, if it did.
    pub end: Option<EndReason>,
}

/// One environment: an episode and the rules that turn actions into its ticks.
pub struct Env {
    model: Arc<RobotModel>,
    config: EnvConfig,
    episode: Episode,
    stand: [f64; 12],
    next_seed: u64,
    seed: u64,
    forward: f64,
    bounds: (Vec<f64>, Vec<f64>),
}

impl Env {
    /// An environment at the start of the episode of `seed`.
    pub fn new(model: &Arc<RobotModel>, config: EnvConfig, seed: u64) -> Result<Self> {
        config.validate()?;
        let mut episode = Episode::new(model, &config.params, &config.options, seed)?;
        let stand = episode.controller_mut().stand_targets();
        let mut env = Env {
            model: model.clone(),
            config,
            episode,
            stand,
            next_seed: next_seed(seed),
            seed,
            forward: 0.0,
            bounds: (Vec::new(), Vec::new()),
        };
        env.bounds = env.observation_bounds();
        Ok(env)
    }

    /// Starts a new episode: of `seed`, or of the next seed of this environment's sequence (each episode's
    /// seed determines the next, so a run of resets is reproducible from the first seed).
    pub fn reset(&mut self, seed: Option<u64>) -> Result<()> {
        let seed = seed.unwrap_or(self.next_seed);
        self.episode = Episode::new(&self.model, &self.config.params, &self.config.options, seed)?;
        self.next_seed = next_seed(seed);
        self.seed = seed;
        self.forward = 0.0;
        Ok(())
    }

    /// The seed of the current episode.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    /// The episode (its simulation, controller and record).
    pub fn episode(&self) -> &Episode {
        &self.episode
    }

    /// Applies `action` for one control period. Errors: a wrong length or a NaN (the episode is unchanged).
    /// An episode that has ended does not step (and returns reward 0 with its end flags).
    pub fn step(&mut self, action: &[f64]) -> Result<StepResult> {
        let n = self.config.action_len();
        if action.len() != n {
            return Err(Error::invalid(
                "action",
                format!("of length {}", action.len()),
                format!("must have length {n}"),
            ));
        }
        if let Some(k) = action.iter().position(|a| a.is_nan()) {
            return Err(Error::invalid(format!("action[{k}]"), action[k], "must not be NaN"));
        }
        if let Some(end) = self.episode.end_reason() {
            return Ok(self.flags(end, 0.0, false));
        }
        let a = |k: usize| action[k].clamp(-1.0, 1.0);
        let drive = match self.config.action {
            ActionKind::Cpg { mode, scale } => {
                let mut p = self.config.params;
                for (k, name) in DEFAULT_PARAMS.iter().enumerate() {
                    name.set(&mut p, cpg_value(*name, &self.config.params, mode, scale, a(k)));
                }
                self.episode.controller_mut().set_params(&p)?;
                Drive::Cpg
            }
            ActionKind::Joints { joint_scale } => {
                Drive::Targets(std::array::from_fn(|k| self.stand[k] + joint_scale * a(k)))
            }
        };
        let end = self.episode.step(drive);
        let (d, perr) = self.episode.progress();
        let w = &self.config.reward;
        let dt = self.config.options.sim.control_period;
        let mut reward = w.alive * dt;
        if d.is_finite() && perr.is_finite() {
            reward += w.forward * (d - self.forward) - w.lateral * perr.abs() * dt;
            self.forward = d;
        }
        Ok(match end {
            Some(e) => self.flags(e, reward, true),
            None => StepResult {
                reward,
                terminated: false,
                truncated: false,
                end: None,
            },
        })
    }

    /// The result of a tick that ended the episode by `end` (`penalize`: the tick itself ended it).
    fn flags(&self, end: EndReason, reward: f64, penalize: bool) -> StepResult {
        let fall = matches!(end, EndReason::Fall | EndReason::NumericalFailure | EndReason::Falling);
        StepResult {
            reward: if fall && penalize {
                reward - self.config.reward.fall
            } else {
                reward
            },
            terminated: end != EndReason::TimeLimit,
            truncated: end == EndReason::TimeLimit,
            end: Some(end),
        }
    }

    /// The lower and upper bound of each observation component (see the module docs).
    pub fn observation_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let o = &self.config.options;
        let pi = std::f64::consts::PI;
        let v = o.max_speed;
        let f = if o.sim.fsr.saturation > 0.0 {
            o.sim.fsr.saturation
        } else {
            100.0 * (self.model.total_mass() + o.sim.world.payload) * 9.81
        };
        let mut lo = Vec::with_capacity(self.config.observation_len());
        let mut hi = Vec::with_capacity(self.config.observation_len());
        let mut put = |n: usize, a: f64, b: f64| {
            lo.extend(std::iter::repeat_n(a, n));
            hi.extend(std::iter::repeat_n(b, n));
        };
        put(12, -pi, pi);
        put(12, -v, v);
        put(4, -1.0, 1.0);
        put(3, -v, v);
        put(8, 0.0, f);
        if let ActionKind::Cpg { .. } = self.config.action {
            put(12, -100.0, 100.0);
        }
        (lo, hi)
    }

    /// The observation now (see the module docs), written into `out` (length [`EnvConfig::observation_len`]).
    pub fn observe_into(&self, out: &mut [f64]) {
        let sim = self.episode.simulation();
        let w = sim.world();
        let pose = w.root_pose();
        let (_, ang) = w.root_velocity();
        let gyro: Vector3<f64> = pose.rotation.inverse() * ang;
        let q = pose.rotation.coords;
        let (lo, hi) = (&self.bounds.0, &self.bounds.1);
        let mut k = 0;
        let mut put = |x: f64| {
            out[k] = if x.is_finite() { x.clamp(lo[k], hi[k]) } else { 0.0 };
            k += 1;
        };
        w.joint_angles().into_iter().for_each(&mut put);
        w.joint_velocities().into_iter().for_each(&mut put);
        [q.x, q.y, q.z, q.w].into_iter().for_each(&mut put);
        [gyro.x, gyro.y, gyro.z].into_iter().for_each(&mut put);
        self.episode.sole_forces().iter().flatten().copied().for_each(&mut put);
        if let ActionKind::Cpg { .. } = self.config.action {
            let net = self.episode.controller().network();
            net.u().iter().chain(net.v()).copied().for_each(&mut put);
        }
    }

    /// The observation now, as a new vector.
    pub fn observation(&self) -> Vec<f64> {
        let mut out = vec![0.0; self.config.observation_len()];
        self.observe_into(&mut out);
        out
    }

    /// The record of the episode so far, with its metrics (an episode still running is recorded as
    /// ended by its time limit now).
    pub fn rollout(&self) -> Rollout {
        self.episode.record()
    }
}

/// The value of parameter `name` for action component `a` in [-1, 1].
fn cpg_value(name: ParamName, base: &WalkParams, mode: CpgMode, scale: f64, a: f64) -> f64 {
    let (lo, hi) = name.default_bounds();
    match mode {
        CpgMode::Residual => (name.get(base) + a * scale * 0.5 * (hi - lo)).clamp(lo, hi),
        CpgMode::Absolute => lo + 0.5 * (a + 1.0) * (hi - lo),
    }
}

/// The seed of the episode after the episode of `seed` (stream 8 of [`Random`]).
fn next_seed(seed: u64) -> u64 {
    Random::new(seed, 8).next_u64()
}

/// Many environments stepped together, in parallel threads, with Gymnasium's next-step autoreset: the
/// step after an episode ended resets that environment (to its next seed) instead of applying its action,
/// and reports reward 0, not terminated, not truncated.
pub struct VecEnv {
    envs: Vec<Env>,
    ended: Vec<bool>,
    pool: rayon::ThreadPool,
}

impl VecEnv {
    /// `n` environments of `config`, environment i at the episode of `seed + i`; `threads` 0 = all cores.
    pub fn new(model: &Arc<RobotModel>, config: &EnvConfig, n: usize, seed: u64, threads: usize) -> Result<Self> {
        if n == 0 {
            return Err(Error::invalid("num_envs", n, "must be >= 1"));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::invalid("threads", threads, e.to_string()))?;
        let envs = (0..n)
            .map(|i| Env::new(model, config.clone(), seed.wrapping_add(i as u64)))
            .collect::<Result<Vec<_>>>()?;
        Ok(VecEnv {
            envs,
            ended: vec![false; n],
            pool,
        })
    }

    /// Number of environments.
    pub fn len(&self) -> usize {
        self.envs.len()
    }

    /// Never: a vector environment has at least one environment.
    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    /// The environments.
    pub fn envs(&self) -> &[Env] {
        &self.envs
    }

    /// Resets every environment: environment i to `seeds[i]`, or to its next seed where `None`.
    pub fn reset(&mut self, seeds: &[Option<u64>]) -> Result<()> {
        if seeds.len() != self.envs.len() {
            return Err(Error::invalid(
                "seed",
                format!("{} seeds", seeds.len()),
                format!("needs one per environment ({})", self.envs.len()),
            ));
        }
        self.pool
            .install(|| self.envs.par_iter_mut().zip(seeds).try_for_each(|(e, s)| e.reset(*s)))?;
        self.ended.iter_mut().for_each(|x| *x = false);
        Ok(())
    }

    /// One tick of every environment: `actions` row-major (n x action length); writes the observations
    /// (n x observation length) and returns each environment's result. Errors (a wrong length, a NaN)
    /// leave every environment unchanged.
    pub fn step(&mut self, actions: &[f64], observations: &mut [f64]) -> Result<Vec<StepResult>> {
        let (n, a, o) = (
            self.envs.len(),
            self.envs[0].config.action_len(),
            self.envs[0].config.observation_len(),
        );
        if actions.len() != n * a {
            return Err(Error::invalid(
                "actions",
                format!("of {} values", actions.len()),
                format!("must be ({n}, {a})"),
            ));
        }
        if let Some(k) = actions.iter().position(|x| x.is_nan()) {
            return Err(Error::invalid(
                format!("actions[{}, {}]", k / a, k % a),
                actions[k],
                "must not be NaN",
            ));
        }
        assert_eq!(
            observations.len(),
            n * o,
            "observation buffer of n x observation length"
        );
        let results = self.pool.install(|| {
            self.envs
                .par_iter_mut()
                .zip(self.ended.par_iter_mut())
                .zip(actions.par_chunks(a))
                .zip(observations.par_chunks_mut(o))
                .map(|(((env, ended), action), out)| {
                    let r = if *ended {
                        env.reset(None)?;
                        StepResult {
                            reward: 0.0,
                            terminated: false,
                            truncated: false,
                            end: None,
                        }
                    } else {
                        env.step(action)?
                    };
                    *ended = r.terminated || r.truncated;
                    env.observe_into(out);
                    Ok(r)
                })
                .collect::<Result<Vec<_>>>()
        })?;
        Ok(results)
    }
}
