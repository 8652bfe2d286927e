//! The episode's rules in one place, for any engine: [`EpisodeJudge`] reads the sole sensors (the FSR
//! model of [`crate::sole`]), counts steps, ends the episode (fall, steps, time limit, early ends) and
//! computes its metrics from what an engine reports once per control tick. The rapier [`Episode`] feeds
//! it its world; the MuJoCo twin (`cpgwalk.mujoco.episode`) feeds it MuJoCo's through the Python binding, so the
//! two engines are judged by the same code. The rules themselves are in the [`crate::episode`] module
//! docs.
//!
//! What an engine must give every tick ([`Observed`]): the time, the torso pose and the raw contact force
//! of each sole sensor at each physics step. What it may give, and what is missing without it:
//! - `speed` (the largest generalized speed): without it no numerical failure is judged from speed;
//! - `sensor_points` (the sole sensor points, world frame): without them step positions are NaN;
//! - `body_poses` (the model's bodies, world frame; with the starting ones at construction): without them
//!   `foot_clearance_min` is missing;
//! - [`Counts`] (IK clamps, torque-limited joint-steps): without them those metrics are missing.
//!
//! A missing metric is NaN in [`EpisodeJudge::metric_values`] (and the Python `Metrics`) and 0 in
//! [`EpisodeJudge::metrics`].
//!
//! [`Episode`]: crate::episode::Episode

use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};

use crate::clearance::ClearanceTracker;
use crate::error::{Error, Result};
use crate::model::RobotModel;
use crate::options::{EarlyStop, EpisodeOptions, Touchdown};
use crate::params::WalkParams;
use crate::rollout::{EndReason, Metrics, StepEvent};
use crate::sole::{SoleForces, SolePressure};

/// Cumulative counters of the engine and the controller (each `None` if the engine has none).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Counts {
    /// Ankle targets moved onto the reachable shell by the IK fallback.
    pub ik_reach_clamps: Option<u64>,
    /// Joint targets clamped into the joint limits.
    pub ik_limit_clamps: Option<u64>,
    /// Joint-steps in which a servo's torque limit may have bound.
    pub torque_limited_steps: Option<u64>,
    /// The servos' positive and absolute mechanical work so far, J (`[positive, absolute]`, see
    /// [`crate::world::World::servo_work`]).
    pub servo_work: Option<[f64; 2]>,
}

/// What an engine reports after one control tick (module docs for the optional fields).
#[derive(Debug, Clone, Copy)]
pub struct Observed<'a> {
    /// Simulated time at the end of the tick, s.
    pub time: f64,
    /// Torso (pelvis) pose, world frame.
    pub torso_pose: Isometry3<f64>,
    /// The contact normal force of each sole sensor at each physics step of the tick, N, `[foot][corner]`
    /// (as many steps as a control period has).
    pub contact_forces: &'a [SoleForces],
    /// The largest generalized speed, m/s or rad/s.
    pub speed: Option<f64>,
    /// Each sole sensor's contact point, world frame, m, `[foot][corner]`.
    pub sensor_points: Option<[[Vector3<f64>; 4]; 2]>,
    /// Every model body's pose ([`RobotModel::bodies`] order), world frame.
    pub body_poses: Option<&'a [Isometry3<f64>]>,
    /// The counters so far.
    pub counts: Counts,
}

/// What the judge made of a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judged {
    /// What the controller reads next: the sole sensors' reading, N, `[foot][corner]`.
    pub sole_forces: SoleForces,
    /// The hip centre's signed lateral offset from the walking line (Perr, + left), m.
    pub perr: f64,
}

/// Per-foot load state for touchdown detection.
#[derive(Debug, Clone, Copy)]
struct FootState {
    loaded: bool,
    unloaded_since: f64,
}

impl FootState {
    /// Updates the state with the foot's `load` (a fraction of the weight) at `time`; whether this is a
    /// step: loaded again after at least `min_swing` unloaded (the hysteresis of [`Touchdown`]).
    fn touchdown(&mut self, t: &Touchdown, time: f64, load: f64) -> bool {
        if self.loaded && load < t.off {
            self.loaded = false;
            self.unloaded_since = time;
        } else if !self.loaded && load > t.on {
            self.loaded = true;
            return time - self.unloaded_since >= t.min_swing;
        }
        false
    }
}

/// The rules of one episode (module docs), fed one control tick at a time.
#[derive(Debug, Clone)]
pub struct EpisodeJudge {
    model: Arc<RobotModel>,
    weight: f64,
    touchdown: Touchdown,
    stand_time: f64,
    walking_from: f64,
    fall_z: f64,
    fall_tilt: f64,
    max_speed: f64,
    up_true: Vector3<f64>,
    early_stop: Option<EarlyStop>,
    max_steps: u32,
    max_ticks: usize,
    substeps: usize,
    commanded_speed: f64,
    p0: Vector3<f64>,
    yaw0: f64,
    fwd: Vector3<f64>,
    left: Vector3<f64>,
    pressure: SolePressure,
    feet: [FootState; 2],
    steps: Vec<StepEvent>,
    /// The touchdown rule on the true contact forces (`contact_steps`).
    contact_feet: [FootState; 2],
    contact_steps: u32,
    perr_sum: f64,
    perr_max: f64,
    /// The hip centre and the servo work at the first tick of the walking part (after the ramp).
    walk_start: Option<(Vector3<f64>, Option<[f64; 2]>)>,
    last_pose: Isometry3<f64>,
    time: f64,
    last_step_time: f64,
    tilt: f64,
    clearance: Option<ClearanceTracker>,
    counts: Counts,
    ticks: usize,
    end: Option<EndReason>,
}

/// The heading (yaw) of a pose's x axis, rad.
pub fn heading(p: &Isometry3<f64>) -> f64 {
    let x = p.rotation * Vector3::x();
    x.y.atan2(x.x)
}

impl EpisodeJudge {
    /// The judge of an episode of `params` on `model` with `options` (its sensors' random streams from
    /// `seed`), starting with the torso at `start` and the bodies at `start_body_poses` (needed for the
    /// foot clearance). Errors for invalid inputs, named.
    pub fn new(
        model: &Arc<RobotModel>,
        params: &WalkParams,
        options: &EpisodeOptions,
        seed: u64,
        start: &Isometry3<f64>,
        start_body_poses: Option<&[Isometry3<f64>]>,
    ) -> Result<Self> {
        params.validate()?;
        let sp = &options.sim;
        options.validate()?;
        let substeps = sp.validate()?;
        ensure_pose("start_pose", start)?;
        if let Some(b) = start_body_poses {
            ensure_bodies(model, "start_body_poses", b)?;
        }
        let dt = sp.control_period;
        // A network that does not oscillate commands no motion.
        let commanded_speed = params.commanded_gait(dt).map(|g| g.speed).unwrap_or(0.0);
        let p0 = start.translation.vector;
        let yaw0 = heading(start);
        let walking_from = options.startup.stand_time + options.startup.ramp_time;
        Ok(EpisodeJudge {
            model: model.clone(),
            // Touchdown thresholds are fractions of the weight the feet carry: the robot's and its payload's.
            weight: (model.total_mass() + sp.world.payload) * 9.81,
            touchdown: options.touchdown,
            stand_time: options.startup.stand_time,
            walking_from,
            fall_z: options.fall_height * p0.z,
            fall_tilt: options.fall_tilt,
            max_speed: options.max_speed,
            up_true: sp.world.up(),
            early_stop: options.early_stop,
            max_steps: options.max_steps,
            max_ticks: options.max_ticks(),
            substeps,
            commanded_speed,
            p0,
            yaw0,
            fwd: Vector3::new(yaw0.cos(), yaw0.sin(), 0.0),
            left: Vector3::new(-yaw0.sin(), yaw0.cos(), 0.0),
            pressure: sp.sole_pressure(sp.world.dt, seed),
            feet: [FootState {
                loaded: true,
                unloaded_since: 0.0,
            }; 2],
            steps: Vec::new(),
            contact_feet: [FootState {
                loaded: true,
                unloaded_since: 0.0,
            }; 2],
            contact_steps: 0,
            perr_sum: 0.0,
            perr_max: 0.0,
            walk_start: None,
            last_pose: *start,
            time: 0.0,
            last_step_time: walking_from,
            tilt: 0.0,
            clearance: start_body_poses.map(|b| ClearanceTracker::new(model, b, options.startup.stand_time)),
            counts: Counts::default(),
            ticks: 0,
            end: None,
        })
    }

    /// Judges one control tick: reads the sole sensors, detects touchdowns and ends the episode (fall,
    /// steps, early ends, a numerical failure from `speed`, the time limit). Returns what the controller
    /// reads next and the tick's Perr; `None` when the tick is not judged: the episode had ended, or ends
    /// now as a numerical failure (a speed above `max_speed`).
    ///
    /// Errors (nothing judged): a wrong number of physics steps, non-finite values or a non-unit
    /// quaternion, body poses of another model; each names the field.
    pub fn observe(&mut self, o: &Observed<'_>) -> Result<Option<Judged>> {
        if self.end.is_some() {
            return Ok(None);
        }
        self.check(o)?;
        merge(&mut self.counts, &o.counts);
        if o.speed.is_some_and(|v| v > self.max_speed) {
            self.end = Some(EndReason::NumericalFailure);
            return Ok(None);
        }
        let forces = self.pressure.read(o.contact_forces);
        let pose = o.torso_pose;
        self.last_pose = pose;
        self.time = o.time;
        let p = pose.translation.vector;
        let perr = (p - self.p0).dot(&self.left);
        if o.time > self.stand_time + 1e-12 {
            self.perr_sum += perr.abs();
        }
        self.perr_max = self.perr_max.max(perr.abs());
        if self.walk_start.is_none() && o.time >= self.walking_from - 1e-9 {
            self.walk_start = Some((p, self.counts.servo_work));
        }
        if let (Some(c), Some(b)) = (&mut self.clearance, o.body_poses) {
            c.observe(&self.model, o.time, b);
        }
        // Touchdowns, on the true contact forces (the tick's mean), then on the sensors' reading.
        let n = o.contact_forces.len() as f64;
        for f in 0..2 {
            let load = o.contact_forces.iter().map(|c| c[f].iter().sum::<f64>()).sum::<f64>() / n / self.weight;
            if self.contact_feet[f].touchdown(&self.touchdown, o.time, load) {
                self.contact_steps += 1;
            }
        }
        for (f, foot_forces) in forces.iter().enumerate() {
            let load = foot_forces.iter().sum::<f64>() / self.weight;
            if self.feet[f].touchdown(&self.touchdown, o.time, load) {
                self.last_step_time = o.time;
                let c = o.sensor_points.map_or(Vector3::repeat(f64::NAN), |pts| {
                    pts[f].iter().sum::<Vector3<f64>>() / 4.0
                });
                self.steps.push(StepEvent {
                    time: o.time,
                    foot: f,
                    position: [c.x, c.y, c.z],
                });
            }
        }
        self.end = self.ends(o.time, &pose);
        self.ticks += 1;
        if self.end.is_none() && self.ticks >= self.max_ticks {
            self.end = Some(EndReason::TimeLimit);
        }
        Ok(Some(Judged {
            sole_forces: forces,
            perr,
        }))
    }

    /// The end conditions after a tick (the tilt from the true vertical, which a slope tilts away from the
    /// ground's z).
    fn ends(&mut self, time: f64, pose: &Isometry3<f64>) -> Option<EndReason> {
        let up = pose.rotation * Vector3::z();
        let tilt = up.dot(&self.up_true).clamp(-1.0, 1.0).acos();
        let last_tilt = std::mem::replace(&mut self.tilt, tilt);
        if pose.translation.vector.z < self.fall_z || tilt > self.fall_tilt {
            return Some(EndReason::Fall);
        }
        if self.steps.len() as u64 >= u64::from(self.max_steps) {
            return Some(EndReason::Steps);
        }
        if let Some(e) = &self.early_stop {
            if tilt > e.falling_tilt && tilt > last_tilt {
                return Some(EndReason::Falling);
            }
            if time - self.last_step_time.max(self.walking_from) > e.no_step_time + 1e-9 {
                return Some(EndReason::Stalled);
            }
        }
        None
    }

    /// Ends the episode as a numerical failure the engine found (a non-finite state, a controller that
    /// failed), with the counters so far; an ended episode keeps its reason.
    pub fn fail(&mut self, counts: &Counts) {
        merge(&mut self.counts, counts);
        self.end.get_or_insert(EndReason::NumericalFailure);
    }

    /// Checks a tick's inputs (module docs).
    fn check(&self, o: &Observed<'_>) -> Result<()> {
        ensure_finite("time", &[o.time])?;
        ensure_pose("torso_pose", &o.torso_pose)?;
        if o.contact_forces.len() != self.substeps {
            return Err(Error::invalid(
                "contact_forces",
                format!("{} physics steps", o.contact_forces.len()),
                format!("must be the {} physics steps of a control period", self.substeps),
            ));
        }
        let flat: Vec<f64> = o.contact_forces.iter().flatten().flatten().copied().collect();
        ensure_finite("contact_forces", &flat)?;
        if let Some(v) = o.speed {
            ensure_finite("speed", &[v])?;
        }
        if let Some(pts) = &o.sensor_points {
            let flat: Vec<f64> = pts.iter().flatten().flat_map(|p| p.iter().copied()).collect();
            ensure_finite("sensor_points", &flat)?;
        }
        if let Some(b) = o.body_poses {
            ensure_bodies(&self.model, "body_poses", b)?;
        }
        Ok(())
    }

    /// Why the episode ended (`None` while it runs).
    pub fn end_reason(&self) -> Option<EndReason> {
        self.end
    }

    /// What the controller reads next: the last sole-sensor reading (0 N before the first tick), N.
    pub fn sole_forces(&self) -> &SoleForces {
        self.pressure.reading_ref()
    }

    /// Steps counted so far.
    pub fn steps(&self) -> u32 {
        self.steps.len() as u32
    }

    /// The steps detected so far, in time order.
    pub fn step_events(&self) -> &[StepEvent] {
        &self.steps
    }

    /// Control ticks judged.
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    /// The torso's tilt from the true vertical after the last tick, rad.
    pub fn tilt(&self) -> f64 {
        self.tilt
    }

    /// m g of the robot and its payload, N: the unit of the touchdown thresholds.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// Displacement of the hip centre along the initial heading since the start, m; and its signed
    /// lateral offset from the walking line (Perr, + left), m. Both 0 before the first tick.
    pub fn progress(&self) -> (f64, f64) {
        let d = self.last_pose.translation.vector - self.p0;
        (d.dot(&self.fwd), d.dot(&self.left))
    }

    /// The metrics of the episode so far; a metric whose input the engine never gave is 0 here (module
    /// docs).
    pub fn metrics(&self) -> Metrics {
        let t_end = self.time;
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
        let t1 = (t_end - self.stand_time).max(0.0);
        let mean_speed = if t1 > 0.0 { distance / t1 } else { 0.0 };
        let perr_sum = if self.perr_sum.is_finite() { self.perr_sum } else { 0.0 };
        let commanded_speed = self.commanded_speed;
        // The walking part: from the first tick after the ramp to the end.
        let (walking_distance, work) = match self.walk_start {
            Some((p, w)) if finite_pose => {
                let d = (last_pose.translation.vector - p).dot(&self.fwd);
                let work = match (w, self.counts.servo_work) {
                    (Some(a), Some(b)) => [b[0] - a[0], b[1] - a[1]],
                    _ => [0.0; 2],
                };
                (d, work)
            }
            _ => (0.0, [0.0; 2]),
        };
        let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
        Metrics {
            steps: self.steps().min(self.max_steps),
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
            ik_reach_clamps: self.counts.ik_reach_clamps.unwrap_or(0),
            ik_limit_clamps: self.counts.ik_limit_clamps.unwrap_or(0),
            torque_limited_steps: self.counts.torque_limited_steps.unwrap_or(0),
            foot_clearance_min: self.clearance.map_or(0.0, |c| c.min()),
            contact_steps: self.contact_steps,
            walking_distance,
            positive_work: finite(work[0]),
            absolute_work: finite(work[1]),
        }
    }

    /// [`EpisodeJudge::metrics`] in [`Metrics::NAMES`] order, NaN for a metric whose input the engine never
    /// gave.
    pub fn metric_values(&self) -> [f64; Metrics::LEN] {
        let mut v = self.metrics().values();
        let missing = [
            ("ik_reach_clamps", self.counts.ik_reach_clamps.is_none()),
            ("ik_limit_clamps", self.counts.ik_limit_clamps.is_none()),
            ("torque_limited_steps", self.counts.torque_limited_steps.is_none()),
            ("foot_clearance_min", self.clearance.is_none()),
            ("positive_work", self.counts.servo_work.is_none()),
            ("absolute_work", self.counts.servo_work.is_none()),
        ];
        for (name, absent) in missing {
            if absent {
                let k = Metrics::NAMES.iter().position(|n| *n == name).expect("a metric name");
                v[k] = f64::NAN;
            }
        }
        v
    }
}

/// `into` with the counters `from` gives.
fn merge(into: &mut Counts, from: &Counts) {
    into.ik_reach_clamps = from.ik_reach_clamps.or(into.ik_reach_clamps);
    into.ik_limit_clamps = from.ik_limit_clamps.or(into.ik_limit_clamps);
    into.torque_limited_steps = from.torque_limited_steps.or(into.torque_limited_steps);
    into.servo_work = from.servo_work.or(into.servo_work);
}

fn ensure_finite(name: &str, values: &[f64]) -> Result<()> {
    Ok(cpg_core::error::ensure_all_finite(name, values)?)
}

/// A finite pose with a unit quaternion (to 1e-6).
fn ensure_pose(name: &str, pose: &Isometry3<f64>) -> Result<()> {
    let t = pose.translation.vector;
    let q = pose.rotation.coords;
    ensure_finite(name, &[t.x, t.y, t.z, q.x, q.y, q.z, q.w])?;
    if (q.norm() - 1.0).abs() > 1e-6 {
        return Err(Error::invalid(
            name,
            format!("quaternion norm {}", q.norm()),
            "needs a unit quaternion [qx, qy, qz, qw]",
        ));
    }
    Ok(())
}

/// One finite pose per model body.
fn ensure_bodies(model: &RobotModel, name: &str, poses: &[Isometry3<f64>]) -> Result<()> {
    if poses.len() != model.bodies.len() {
        return Err(Error::invalid(
            name,
            format!("{} poses", poses.len()),
            format!("needs one per model body ({})", model.bodies.len()),
        ));
    }
    for (i, p) in poses.iter().enumerate() {
        ensure_pose(&format!("{name}[{i}]"), p)?;
    }
    Ok(())
}
