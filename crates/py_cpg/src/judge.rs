//! The `EpisodeJudge` class: the episode's rules (`hsr_sim::judge`) for an engine driven from Python (the
//! MuJoCo twin): fed once per control tick, it reads the sole sensors, counts steps, ends the episode and
//! computes its metrics with the same code as `cpgwalk.walk`.

use hsr_sim::judge::{Counts, EpisodeJudge, Observed};
use hsr_sim::sole::SoleForces;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::controller::params_arg;
use crate::conv::{self, arg};
use crate::errors::{sim_err, wrong_type};
use crate::model::{PyModel, model_arg};
use crate::options::options_from;
use crate::records::PyMetrics;

/// A pose `[x, y, z, qx, qy, qz, qw]` as an isometry (the judge checks it is finite and unit).
fn isometry(p: &[f64]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::new_unchecked(Quaternion::new(p[6], p[3], p[4], p[5])),
    )
}

/// An optional (n, 7) array of body poses.
fn poses(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Option<Vec<Isometry3<f64>>>> {
    match obj {
        Some(o) if !o.is_none() => {
            let (data, _) = conv::matrix(o, name, None, Some(7))?;
            Ok(Some(data.chunks(7).map(isometry).collect()))
        }
        _ => Ok(None),
    }
}

/// The options argument: a `dict` of `EpisodeOptions` fields, or an `EpisodeOptions` (its `to_dict()`).
fn options_dict<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(d.clone());
    }
    let as_dict = obj
        .getattr("to_dict")
        .and_then(|f| f.call0())
        .and_then(|d| d.cast_into::<PyDict>().map_err(PyErr::from));
    as_dict.map_err(|_| {
        wrong_type(format!(
            "options: expected an EpisodeOptions, a dict of its fields or None, got {}",
            conv::describe(obj)
        ))
    })
}

/// An optional count.
fn counter(name: &str, value: Option<i128>) -> PyResult<Option<u64>> {
    value.map(|v| conv::count(name, v)).transpose()
}

/// The cumulative `[positive, absolute]` servo work, J: finite, non-negative, the absolute at least the positive.
fn work(value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<[f64; 2]>> {
    let Some(v) = value.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    let w = conv::fixed::<2>(v, "servo_work")?;
    if !(w[0] >= 0.0 && w[1] >= w[0] && w[1].is_finite()) {
        return Err(crate::errors::invalid(format!(
            "invalid parameter `servo_work` = {w:?}: must be [positive, absolute] work in J, finite, \
             0 <= positive <= absolute"
        )));
    }
    Ok(Some(w))
}

/// The rules of one episode (start-up, touchdowns and steps, fall height and tilt from the true vertical,
/// early ends, the time limit, every metric, and the sole sensors' FSR model), for an engine that reports
/// once per control tick: the same code as `cpgwalk.walk`'s episode.
///
/// Arguments: `params` (a `WalkParams` or a preset name), `options` (an `EpisodeOptions`, the `dict` of its
/// fields, or `None` for the defaults), `model` (default the built-in robot), `seed` (the sensors' noise and dropout,
/// as in `cpgwalk.walk`), `start_pose` (7,) the torso's starting pose, default the standing pose of
/// `cpgwalk.walk` at the gait's Zc; `start_body_poses` (B, 7) the model's bodies at the start (needed for
/// `foot_clearance_min`). Each tick, `observe` takes the time s, the torso pose (7,) and the raw contact
/// force of each sole sensor at each physics step of the tick (n, 2, 4) N, and optionally `speed` (the
/// largest generalized speed: else no numerical failure is judged from speed), `sensor_points` (2, 4, 3) m
/// (else step positions are NaN), `body_poses` (B, 7) (else `foot_clearance_min` is NaN) and the counters
/// `ik_reach_clamps`, `ik_limit_clamps`, `torque_limited_steps` and the servos' cumulative work `servo_work`
/// `[positive, absolute]` J (each NaN in `metrics` if never given). It returns the sole forces the controller
/// reads next (2, 4) N.
#[pyclass(name = "EpisodeJudge", module = "cpgwalk._core")]
pub struct PyEpisodeJudge {
    inner: EpisodeJudge,
}

#[pymethods]
impl PyEpisodeJudge {
    #[new]
    #[pyo3(signature = (params, options = None, model = None, seed = 0, *, start_pose = None, start_body_poses = None))]
    fn new(
        params: &Bound<'_, PyAny>,
        options: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = arg)] model: Option<Bound<'_, PyModel>>,
        #[pyo3(from_py_with = arg)] seed: u64,
        start_pose: Option<&Bound<'_, PyAny>>,
        start_body_poses: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let p = params_arg(params, "params")?.inner;
        let o = match options {
            Some(d) if !d.is_none() => options_from(&options_dict(d)?)?,
            _ => hsr_sim::episode::EpisodeOptions::default(),
        };
        let m = model_arg(model.as_ref());
        let start = match start_pose {
            Some(s) if !s.is_none() => isometry(&conv::fixed::<7>(s, "start_pose")?),
            _ => {
                let lift = if o.sim.world.fixed_base {
                    o.sim.fixed_base_lift
                } else {
                    0.0
                };
                hsr_sim::sim::start_pose(&m, p.pattern.zc_m() + lift)
            }
        };
        let bodies = poses(start_body_poses, "start_body_poses")?;
        let inner = EpisodeJudge::new(&m, &p, &o, seed, &start, bodies.as_deref()).map_err(sim_err)?;
        Ok(PyEpisodeJudge { inner })
    }

    /// Judges one control tick and returns the sole forces the controller reads next, (2, 4) N; after the
    /// end it judges nothing and returns the last reading.
    #[pyo3(signature = (time, torso_pose, contact_forces, *, speed = None, sensor_points = None, body_poses = None, ik_reach_clamps = None, ik_limit_clamps = None, torque_limited_steps = None, servo_work = None))]
    #[allow(clippy::too_many_arguments)]
    fn observe<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg)] time: f64,
        torso_pose: &Bound<'py, PyAny>,
        contact_forces: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = arg)] speed: Option<f64>,
        sensor_points: Option<&Bound<'py, PyAny>>,
        body_poses: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = arg)] ik_reach_clamps: Option<i128>,
        #[pyo3(from_py_with = arg)] ik_limit_clamps: Option<i128>,
        #[pyo3(from_py_with = arg)] torque_limited_steps: Option<i128>,
        servo_work: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let pose = isometry(&conv::fixed::<7>(torso_pose, "torso_pose")?);
        let (raw, _) = conv::shaped(contact_forces, "contact_forces", &[None, Some(2), Some(4)])?;
        let contacts: Vec<SoleForces> = raw
            .chunks(8)
            .map(|c| std::array::from_fn(|f| std::array::from_fn(|k| c[f * 4 + k])))
            .collect();
        let points = match sensor_points {
            Some(s) if !s.is_none() => {
                let (d, _) = conv::shaped(s, "sensor_points", &[Some(2), Some(4), Some(3)])?;
                Some(std::array::from_fn(|f| {
                    std::array::from_fn(|k| Vector3::from_column_slice(&d[(f * 4 + k) * 3..][..3]))
                }))
            }
            _ => None,
        };
        let bodies = poses(body_poses, "body_poses")?;
        let counts = Counts {
            ik_reach_clamps: counter("ik_reach_clamps", ik_reach_clamps)?,
            ik_limit_clamps: counter("ik_limit_clamps", ik_limit_clamps)?,
            torque_limited_steps: counter("torque_limited_steps", torque_limited_steps)?,
            servo_work: work(servo_work)?,
        };
        let observed = Observed {
            time,
            torso_pose: pose,
            contact_forces: &contacts,
            speed,
            sensor_points: points,
            body_poses: bodies.as_deref(),
            counts,
        };
        self.inner.observe(&observed).map_err(sim_err)?;
        self.sole_forces(py)
    }

    /// Ends the episode as a numerical failure the engine found (a non-finite state, a controller that
    /// failed), with the counters so far; an ended episode keeps its reason.
    #[pyo3(signature = (*, ik_reach_clamps = None, ik_limit_clamps = None, torque_limited_steps = None))]
    fn fail(
        &mut self,
        #[pyo3(from_py_with = arg)] ik_reach_clamps: Option<i128>,
        #[pyo3(from_py_with = arg)] ik_limit_clamps: Option<i128>,
        #[pyo3(from_py_with = arg)] torque_limited_steps: Option<i128>,
    ) -> PyResult<()> {
        let counts = Counts {
            ik_reach_clamps: counter("ik_reach_clamps", ik_reach_clamps)?,
            ik_limit_clamps: counter("ik_limit_clamps", ik_limit_clamps)?,
            torque_limited_steps: counter("torque_limited_steps", torque_limited_steps)?,
            servo_work: None,
        };
        self.inner.fail(&counts);
        Ok(())
    }

    /// Why the episode ended ("steps", "fall", "time_limit", "numerical_failure", "stalled", "falling");
    /// `None` while it runs.
    #[getter]
    fn end_reason(&self) -> Option<&'static str> {
        self.inner.end_reason().map(|e| e.as_str())
    }

    /// Steps counted so far.
    #[getter]
    fn steps(&self) -> u32 {
        self.inner.steps()
    }

    /// Control ticks judged.
    #[getter]
    fn ticks(&self) -> usize {
        self.inner.ticks()
    }

    /// (S,) the detected steps' touchdown times, s.
    #[getter]
    fn step_times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.step_events().iter().map(|e| e.time).collect())
    }

    /// (S,) the detected steps' feet, 0 left / 1 right.
    #[getter]
    fn step_feet<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.inner.step_events().iter().map(|e| e.foot as i64).collect())
    }

    /// (S, 3) the detected steps' sole centres at touchdown, world frame, m (NaN without `sensor_points`).
    #[getter]
    fn step_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let e = self.inner.step_events();
        conv::pyarray2(py, e.iter().flat_map(|s| s.position).collect(), e.len(), 3)
    }

    /// (2, 4) the sole forces the controller reads next, N (0 before the first tick).
    #[getter]
    fn sole_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        conv::pyarray2(py, self.inner.sole_forces().iter().flatten().copied().collect(), 2, 4)
    }

    /// The torso's tilt from the true vertical after the last tick, rad.
    #[getter]
    fn tilt(&self) -> f64 {
        self.inner.tilt()
    }

    /// m g of the robot and its payload, N: the unit of the touchdown thresholds.
    #[getter]
    fn weight(&self) -> f64 {
        self.inner.weight()
    }

    /// (d, Perr): the hip centre's displacement along the initial heading since the start and its signed
    /// lateral offset from the walking line (+ left) after the last tick, m.
    #[getter]
    fn progress(&self) -> (f64, f64) {
        self.inner.progress()
    }

    /// The metrics so far, as `Rollout.metrics` (NaN for a metric whose input was never given).
    #[getter]
    fn metrics(&self) -> PyMetrics {
        PyMetrics::new(self.inner.metric_values())
    }

    fn __repr__(&self) -> String {
        format!(
            "EpisodeJudge(ticks={}, steps={}, end_reason={:?})",
            self.inner.ticks(),
            self.inner.steps(),
            self.inner.end_reason().map(|e| e.as_str())
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyEpisodeJudge>()?;
    Ok(())
}
