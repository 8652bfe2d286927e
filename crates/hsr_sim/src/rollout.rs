//! The record of one episode: arrays over control ticks (row k = the state after tick k), the detected
//! steps, the end reason and the metrics. The Python `Rollout` and `Metrics` records are these (`py_cpg`).

use cpg_core::fitness::EpisodeOutcome;

/// Why an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndReason {
    /// The target number of steps was reached.
    Steps,
    /// The torso fell below the height threshold or tilted beyond the tilt threshold.
    Fall,
    /// The time limit was reached.
    TimeLimit,
    /// The state stopped being finite or a speed became absurd.
    NumericalFailure,
    /// Ended early (only with [`crate::episode::EarlyStop`]): no step for the configured time; scored as
    /// if it had stood to the time limit (`cpg_core::fitness`, "Early ends").
    Stalled,
    /// Ended early (only with [`crate::episode::EarlyStop`]): the torso tilted past the point of no
    /// return and was still tipping; scored as a fall.
    Falling,
}

impl EndReason {
    /// `"steps"`, `"fall"`, `"time_limit"`, `"numerical_failure"`, `"stalled"` or `"falling"`.
    pub fn as_str(self) -> &'static str {
        match self {
            EndReason::Steps => "steps",
            EndReason::Fall => "fall",
            EndReason::TimeLimit => "time_limit",
            EndReason::NumericalFailure => "numerical_failure",
            EndReason::Stalled => "stalled",
            EndReason::Falling => "falling",
        }
    }

    /// Every end reason, in declaration order.
    pub const ALL: [EndReason; 6] = [
        EndReason::Steps,
        EndReason::Fall,
        EndReason::TimeLimit,
        EndReason::NumericalFailure,
        EndReason::Stalled,
        EndReason::Falling,
    ];

    /// The end reason named `name` ([`Self::as_str`]); `None` for any other text.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|e| e.as_str() == name)
    }
}

/// A detected step: a touchdown of the swing foot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepEvent {
    /// Time of the touchdown, s.
    pub time: f64,
    /// 0 left, 1 right.
    pub foot: usize,
    /// The foot's sole centre (mean of its four sensor points) at touchdown, world frame, m.
    pub position: [f64; 3],
}

/// Declares [`Metrics`] once: its fields, their Python names and their order. [`Metrics::NAMES`],
/// [`Metrics::values`], [`Metrics::from_values`] and [`Metric`] follow from this one list.
macro_rules! metrics {
    ($($(#[$doc:meta])* $field:ident: $ty:ty = $name:literal,)*) => {
        /// Scalar results of an episode (all finite, also after a numerical failure).
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        pub struct Metrics {
            $($(#[$doc])* pub $field: $ty,)*
        }

        /// The position of each metric in [`Metrics::NAMES`] and [`Metrics::values`] (`Metric::t1 as
        /// usize`), for records that hold the values as an array.
        #[allow(non_camel_case_types)]
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Metric {
            $($(#[$doc])* $field,)*
        }

        impl Metrics {
            /// The metric names, in the order of [`Metrics::values`]: the keys of the Python `Metrics`
            /// record and of every JSON file that holds metrics.
            pub const NAMES: [&'static str; Self::LEN] = [$($name,)*];

            /// The values in [`Metrics::NAMES`] order (counts as exact floats).
            pub fn values(&self) -> [f64; Self::LEN] {
                [$(MetricValue::to_f64(self.$field),)*]
            }

            /// The metrics of [`Self::values`] (episodes scored elsewhere and sent back). Errors name the
            /// first count that is not a non-negative integer.
            pub fn from_values(v: &[f64; Self::LEN]) -> crate::Result<Self> {
                let mut named = Self::NAMES.iter().zip(v);
                let mut next = || named.next().expect("NAMES and values have LEN entries");
                Ok(Metrics {
                    $($field: {
                        let (name, x) = next();
                        MetricValue::from_f64(name, *x)?
                    },)*
                })
            }
        }
    };
}

/// How a metric's field converts to and from the float in [`Metrics::values`].
trait MetricValue: Sized {
    fn to_f64(self) -> f64;
    fn from_f64(name: &str, x: f64) -> crate::Result<Self>;
}

impl MetricValue for f64 {
    fn to_f64(self) -> f64 {
        self
    }
    fn from_f64(_: &str, x: f64) -> crate::Result<Self> {
        Ok(x)
    }
}

/// A count: exact as a float below 2^53; from a float only a non-negative integer.
fn count<T: TryFrom<u64>>(name: &str, x: f64) -> crate::Result<T> {
    let bad = || crate::Error::invalid(name, x, "must be a non-negative integer");
    if !(x >= 0.0 && x.fract() == 0.0 && x < 2f64.powi(53)) {
        return Err(bad());
    }
    T::try_from(x as u64).map_err(|_| bad())
}

impl MetricValue for u32 {
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn from_f64(name: &str, x: f64) -> crate::Result<Self> {
        count(name, x)
    }
}

impl MetricValue for u64 {
    fn to_f64(self) -> f64 {
        self as f64
    }
    fn from_f64(name: &str, x: f64) -> crate::Result<Self> {
        count(name, x)
    }
}

metrics! {
    /// Steps counted, min(n, target): touchdowns of the swing foot.
    steps: u32 = "steps",
    /// T1: walking time, from the end of the standing phase to the end of the episode, s.
    t1: f64 = "T1",
    /// d: forward distance of the hip centre along the initial heading, from the start to the end, m.
    distance: f64 = "distance",
    /// T1 / d, s/m, with d floored at 1 cm/s times T1 (the fitness convention; d <= 0 gives 100 s/m).
    t1_over_d: f64 = "T1_over_d",
    /// d / T1, m/s (0 if T1 = 0).
    mean_speed: f64 = "mean_speed",
    /// Sum over the walking ticks of |Perr|, the hip centre's lateral offset from the walking line, m.
    perr_sum: f64 = "perr_sum",
    /// Largest |Perr| over the episode, m.
    perr_max: f64 = "perr_max",
    /// Change of the torso's heading (yaw) from the start to the end, rad, in (-pi, pi].
    heading_drift: f64 = "heading_drift",
    /// 2 stride / period of the pattern, open loop, m/s (see `WalkParams::commanded_gait`).
    commanded_speed: f64 = "commanded_speed",
    /// mean_speed / commanded_speed (0 if the pattern commands no motion).
    speed_ratio: f64 = "speed_ratio",
    /// Simulated time at the end, s.
    duration: f64 = "duration",
    /// Ankle targets moved onto the reachable shell by the IK fallback.
    ik_reach_clamps: u64 = "ik_reach_clamps",
    /// Joint targets clamped into the joint limits.
    ik_limit_clamps: u64 = "ik_limit_clamps",
    /// Joint-steps (12 joints x physics steps) in which a servo's torque limit may have bound: its
    /// position-loop torque at the start of the step above 0.9 of the limit
    /// ([`crate::world::World::torque_limited_steps`]). Where it is 0 the servos never saturated and
    /// the implicit servo solver of the `fast` profile solved every step as a spring.
    torque_limited_steps: u64 = "torque_limited_steps",
    /// The smallest signed distance between the two feet after the standing phase, m: negative when
    /// they overlap, 0 touching ([`crate::clearance`]).
    foot_clearance_min: f64 = "foot_clearance_min",
    /// Steps counted from the true contact forces instead of the sole sensors' reading: the rule of
    /// `steps` (touchdown thresholds, minimum swing) on each sole's contact force averaged over the
    /// tick's physics steps, without the sensor model. What the robot did, whatever its sensors read; not
    /// capped (the episode still ends on `steps`).
    contact_steps: u32 = "contact_steps",
    /// The hip centre's displacement along the initial heading over the walking part (from the first tick
    /// after the stand and the ramp to the end), m: the distance of the cost of transport.
    walking_distance: f64 = "walking_distance",
    /// The servos' positive mechanical work over the walking part, J: the sum over joints and physics
    /// steps of max(tau qdot, 0) dt ([`crate::world::World::servo_work`]). The mechanical cost of transport
    /// is positive_work / (m g walking_distance).
    positive_work: f64 = "positive_work",
    /// The servos' absolute mechanical work |tau qdot| dt over the walking part, J.
    absolute_work: f64 = "absolute_work",
}

impl Metrics {
    /// Number of metrics.
    pub const LEN: usize = 19;

    /// The mean of each value over `metrics` (`None` if empty): the metrics of a candidate scored on
    /// several episodes.
    pub fn mean_values(metrics: &[Metrics]) -> Option<[f64; Self::LEN]> {
        if metrics.is_empty() {
            return None;
        }
        let mut sum = [0.0; Self::LEN];
        for m in metrics {
            for (s, v) in sum.iter_mut().zip(m.values()) {
                *s += v;
            }
        }
        Some(sum.map(|s| s / metrics.len() as f64))
    }
}

/// One episode.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rollout {
    /// (T,) time of each tick, s.
    pub time: Vec<f64>,
    /// (T, 6) oscillator outputs.
    pub oscillator: Vec<[f64; 6]>,
    /// (T, 5) PLX, PRX, PLZ, PRZ, PCOHY, m.
    pub commanded: Vec<[f64; 5]>,
    /// (T, 12) servo targets, rad.
    pub joint_targets: Vec<[f64; 12]>,
    /// (T, 12) measured joint angles, rad.
    pub joint_angles: Vec<[f64; 12]>,
    /// (T, 2, 4) sole forces as the controller read them, N.
    pub sole_forces: Vec<[[f64; 4]; 2]>,
    /// (T, 2, 3) measured ankle centres in the pelvis frame, m.
    pub ankle_positions: Vec<[[f64; 3]; 2]>,
    /// (T, 7) torso pose `[x, y, z, qx, qy, qz, qw]`.
    pub torso_pose: Vec<[f64; 7]>,
    /// (T, 3) the torso IMU's gyro at the end of each tick (its last sample), torso frame, rad/s.
    pub imu_gyro: Vec<[f64; 3]>,
    /// (T, 3) the torso IMU's accelerometer (specific force) at the end of each tick, torso frame, m/s^2.
    pub imu_accel: Vec<[f64; 3]>,
    /// (T,) lateral position error Perr of each tick (hip centre from the walking line), m.
    pub perr: Vec<f64>,
    /// Names of the links of `link_poses`.
    pub link_names: Vec<String>,
    /// (T, L, 7) every link's pose (empty unless recorded).
    pub link_poses: Vec<Vec<[f64; 7]>>,
    /// Detected touchdowns.
    pub steps: Vec<StepEvent>,
    /// Why it ended.
    pub end_reason: Option<EndReason>,
    /// Scalar results.
    pub metrics: Metrics,
    /// The model's source (file path or `builtin:hsr9`).
    pub model_path: String,
    /// T1 of an episode that runs to its time limit, s: the horizon a [`EndReason::Stalled`] episode is
    /// scored at.
    pub t1_limit: f64,
    /// Every push that acted on the torso: the scheduled ones, then the random ones, by time.
    pub pushes: Vec<crate::push::Push>,
    /// The conditions the episode ran in (what its seed drew, and the ground).
    pub conditions: Conditions,
}

/// The conditions of an episode: everything its perturbations set or drew from its seed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Conditions {
    /// The draws of the simulation's reset (friction, servo factors, terrain); `None` before a run.
    pub drawn: Option<crate::sim::Drawn>,
    /// Ground slope `[pitch, roll]`, rad.
    pub slope: [f64; 2],
    /// Payload on the torso, kg.
    pub payload: f64,
    /// The oscillator's initial inner states u_i.
    pub initial_u: [f64; 6],
}

impl Rollout {
    /// The inputs of the paper's fitness, eq. (15) (`cpg_core::fitness`).
    pub fn outcome(&self) -> EpisodeOutcome {
        EpisodeOutcome {
            t1_s: self.metrics.t1,
            distance_m: self.metrics.distance,
            perr_abs_sum_m: self.metrics.perr_sum,
            steps: self.metrics.steps,
            fell: matches!(self.end_reason, Some(EndReason::Fall | EndReason::Falling)),
            numerical_failure: self.end_reason == Some(EndReason::NumericalFailure),
            stalled_horizon_s: (self.end_reason == Some(EndReason::Stalled)).then_some(self.t1_limit),
        }
    }

    /// Number of control ticks recorded.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True if no tick was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

/// `[x, y, z, qx, qy, qz, qw]` of an isometry.
pub fn pose7(p: &nalgebra::Isometry3<f64>) -> [f64; 7] {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    [t.x, t.y, t.z, q.i, q.j, q.k, q.w]
}
