//! One walking episode: the CPG controller driving the simulation until 15 steps, a fall, the time
//! limit or a numerical failure.
//!
//! The rules below are implemented once, in [`crate::judge::EpisodeJudge`]: [`Episode`] feeds it the rapier
//! world each tick, the MuJoCo twin (`cpgwalk.mujoco.episode`) feeds it MuJoCo's.
//!
//! # Definitions (all thresholds in [`EpisodeOptions`])
//! - **Step**: a touchdown of the swing foot. A foot is *unloaded* when its four sensors carry less than
//!   `touchdown.off` of the body weight and *loaded* again above `touchdown.on` (hysteresis, fractions
//!   of m g); a step is an unloaded -> loaded transition after at least `touchdown.min_swing` s unloaded.
//!   The sensors' reading (the FSR model of [`crate::sole`]) counts `steps`, which end the episode and
//!   which the controller could know; the same rule on the true contact forces (the tick's mean, no
//!   sensor model) counts `contact_steps`: what the robot did.
//! - **Fall**: the torso (pelvis origin) below `fall_height` times its starting height, or its z axis
//!   tilted more than `fall_tilt` rad from the true vertical
//!   (against gravity: on a slope not the ground's z).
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

use cpg_core::generator::GaitCommand;

use crate::controller::{CpgController, Tick, initial_u};
use crate::error::Result;
use crate::judge::{Counts, EpisodeJudge, Observed};
use crate::model::RobotModel;
use crate::params::WalkParams;
use crate::push::Push;
use crate::rollout::{EndReason, Metrics, Rollout, pose7};
use crate::sim::Simulation;
use crate::sole::SoleForces;

pub use crate::options::{EarlyStop, EpisodeOptions, MAX_STEPS, MAX_TICKS, Perturbations, Touchdown};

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
    judge: EpisodeJudge,
    dt: f64,
    pushes: Vec<Push>,
    ticks: usize,
    r: Rollout,
    /// The contact forces of the last tick's physics steps, N.
    contacts: Vec<SoleForces>,
    pushing: bool,
    last_tick: Option<Tick>,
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
        let initial_u = initial_u(seed, options.init_perturbation);
        let mut ctl = CpgController::new(model, params, options.startup, initial_u)?;
        ctl.set_gyro_balance(options.gyro_balance)?;
        let mut pushes = options.pushes.clone();
        if let Some(rp) = &options.random_pushes {
            pushes.extend(rp.draw(seed));
        }
        pushes.sort_by(|a, b| a.time.total_cmp(&b.time));

        let start = sim.world().root_pose();
        let mut judged = options.clone();
        judged.sim = sp;
        let judge = EpisodeJudge::new(model, params, &judged, seed, &start, Some(&sim.world().body_poses()))?;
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
        Ok(Episode {
            model: model.clone(),
            options: options.clone(),
            dt,
            pushes,
            ticks: 0,
            r,
            contacts: Vec::new(),
            pushing: false,
            last_tick: None,
            judge,
            sim,
            ctl,
        })
    }

    /// One control tick driven by `drive`; returns why the episode ended if it ended now or before (an
    /// ended episode does not step again).
    pub fn step(&mut self, drive: Drive) -> Option<EndReason> {
        if self.judge.end_reason().is_none() {
            self.tick(drive);
            self.ticks += 1;
        }
        self.judge.end_reason()
    }

    /// The counters of the controller and the world so far.
    fn counts(&self) -> Counts {
        Counts {
            ik_reach_clamps: Some(self.ctl.reach_clamps),
            ik_limit_clamps: Some(self.ctl.limit_clamps),
            torque_limited_steps: Some(self.sim.world().torque_limited_steps()),
            servo_work: Some(self.sim.world().servo_work()),
        }
    }

    fn tick(&mut self, drive: Drive) {
        let tick = match drive {
            Drive::Cpg => match self
                .ctl
                .tick_with_gyro(self.dt, self.judge.sole_forces(), Some(&self.sim.imu().gyro))
            {
                Ok(t) => t,
                Err(_) => return self.judge.fail(&self.counts()),
            },
            Drive::Targets(q) => {
                if !q.iter().all(|x| x.is_finite()) {
                    return self.judge.fail(&self.counts());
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
        if self.sim.step_contacts(&tick.targets, &mut self.contacts).is_err() {
            return self.judge.fail(&self.counts());
        }
        let counts = self.counts();
        let world = self.sim.world();
        let (speed, _) = world.health();
        let pose = world.root_pose();
        let poses = world.body_poses();
        let points = std::array::from_fn(|f| std::array::from_fn(|k| self.model.sensor_point(&poses, f, k)));
        let time = self.sim.time();
        let observed = Observed {
            time,
            torso_pose: pose,
            contact_forces: &self.contacts,
            speed: Some(speed),
            sensor_points: Some(points),
            body_poses: Some(&poses),
            counts,
        };
        let judged = match self.judge.observe(&observed) {
            Ok(Some(j)) => j,
            Ok(None) => return,
            Err(_) => return self.judge.fail(&counts),
        };
        let r = &mut self.r;
        r.time.push(time);
        r.oscillator.push(tick.outputs);
        r.commanded.push(tick.command.to_array());
        r.joint_targets.push(tick.targets);
        r.joint_angles.push(world.joint_angles());
        r.sole_forces.push(judged.sole_forces);
        r.ankle_positions
            .push(self.sim.ankle_positions().map(|a| [a.x, a.y, a.z]));
        r.torso_pose.push(pose7(&pose));
        let imu = self.sim.imu();
        r.imu_gyro.push(imu.gyro);
        r.imu_accel.push(imu.accel);
        r.perr.push(judged.perr);
        if self.options.record_links {
            r.link_poses.push(self.sim.link_poses().iter().map(pose7).collect());
        }
        let steps = self.judge.step_events();
        r.steps.extend_from_slice(&steps[r.steps.len()..]);
    }

    /// Why the episode ended (`None` while it runs).
    pub fn end_reason(&self) -> Option<EndReason> {
        self.judge.end_reason()
    }

    /// The rules the episode is judged by (steps, ends, metrics, the sole sensors' reading).
    pub fn judge(&self) -> &EpisodeJudge {
        &self.judge
    }

    /// The raw contact force of each sole sensor at each physics step of the last tick, N,
    /// `[step][foot][corner]` (what [`Episode::judge`] read; empty before the first tick).
    pub fn contact_forces(&self) -> &[SoleForces] {
        &self.contacts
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
        self.judge.steps()
    }

    /// The sole forces of the last tick (what the controller reads next), N, `[foot][corner]`.
    pub fn sole_forces(&self) -> &[[f64; 4]; 2] {
        self.judge.sole_forces()
    }

    /// The torso's tilt from the true vertical after the last tick, rad.
    pub fn tilt(&self) -> f64 {
        self.judge.tilt()
    }

    /// Displacement of the hip centre along the initial heading since the start, m; and its signed
    /// lateral offset from the walking line (Perr, + left), m. Both 0 before the first tick.
    pub fn progress(&self) -> (f64, f64) {
        self.judge.progress()
    }

    /// The record so far (its metrics are set by [`Episode::finish`]).
    pub fn rollout(&self) -> &Rollout {
        &self.r
    }

    /// The record so far with its end reason and metrics, as [`Episode::finish`] would give it now.
    pub fn record(&self) -> Rollout {
        let mut r = self.r.clone();
        r.metrics = self.metrics();
        r.end_reason = Some(self.judge.end_reason().unwrap_or(EndReason::TimeLimit));
        r.pushes = self.pushes.clone();
        r
    }

    /// The record with its end reason and metrics; an episode that has not ended is recorded as ended by
    /// its time limit at this tick.
    pub fn finish(self) -> Rollout {
        let metrics = self.metrics();
        let mut r = self.r;
        r.metrics = metrics;
        r.end_reason = Some(self.judge.end_reason().unwrap_or(EndReason::TimeLimit));
        r.pushes = self.pushes;
        r
    }

    /// The metrics of the episode so far.
    fn metrics(&self) -> Metrics {
        self.judge.metrics()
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
