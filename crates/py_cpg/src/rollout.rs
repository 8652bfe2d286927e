//! `Rollout`: one simulated episode as read-only NumPy arrays over control ticks (row k = the state after
//! tick k), built once from `hsr_sim::rollout::Rollout`.
//!
//! Frames: world x forward (the walking direction at the start), y left, z up; poses are
//! `[x, y, z, qx, qy, qz, qw]` (m, unit quaternion). Pelvis frame: the torso/pelvis link's frame.

use hsr_sim::model::LEG_JOINT_NAMES;
use hsr_sim::rollout::{Conditions, Rollout};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::conv::{self, arg};
use crate::errors::wrong_type;
use crate::params::PyWalkParams;
use crate::records::{PyMetrics, frozen};

/// Corner order of the four sole sensors of each foot in `Rollout.sole_forces`.
pub const SENSOR_CORNERS: [&str; 4] = ["front_left", "front_right", "back_left", "back_right"];
/// Foot order in `Rollout.sole_forces` and `Rollout.ankle_positions`.
pub const FEET: [&str; 2] = ["left", "right"];

fn flat<const N: usize>(rows: &[[f64; N]]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

/// One walking episode, T control ticks.
///
/// Arrays: `time` (T,) s; `oscillator` (T, 6) Matsuoka outputs o1..o6; `commanded` (T, 5) PLX, PRX, PLZ,
/// PRZ, PCOHY of eqs. 4-8, m (`COMMANDED_COLUMNS`); `joint_targets`, `joint_angles` (T, 12) rad in the
/// order of `joint_names`; `sole_forces` (T, 2, 4) N (`FEET` x `SENSOR_CORNERS`); `ankle_positions`
/// (T, 2, 3) measured ankle positions in the pelvis frame, m; `torso_pose` (T, 7); `imu_gyro` (T, 3) rad/s and
/// `imu_accel` (T, 3) m/s^2 the torso IMU's last sample at each tick, torso frame; `link_poses` (T, L, 7)
/// in the order of `link_names` (empty unless recorded); `perr` (T,) lateral error of the hip centre
/// from the walking line, m, + left; `step_times` (S,) s, `step_feet` (S,) 0 left / 1 right,
/// `step_positions` (S, 3) m of the detected touchdowns. `end_reason`: "steps", "fall", "time_limit",
/// "numerical_failure", or with early ends "stalled" / "falling". `pushes` (P, 5) every push planned on
/// the torso, `[time s, duration s, fx, fy, fz N]` (ground frame; those after the end did not act).
/// `conditions`: what the episode's perturbations set or drew (`friction`, `slope` [pitch, roll] rad,
/// `payload` kg, `kp_scale` and `strength_scale` per servo, `initial_u`, `roughness` m); `terrain`: `None`
/// on flat ground, else `origin` (x, y) m of vertex (0, 0), `cell` m and `heights` (ny, nx) m.
#[pyclass(name = "Rollout", module = "cpgwalk._core", frozen, get_all)]
pub struct PyRollout {
    time: Py<PyAny>,
    oscillator: Py<PyAny>,
    commanded: Py<PyAny>,
    joint_names: Py<PyAny>,
    joint_targets: Py<PyAny>,
    joint_angles: Py<PyAny>,
    sole_forces: Py<PyAny>,
    ankle_positions: Py<PyAny>,
    torso_pose: Py<PyAny>,
    imu_gyro: Py<PyAny>,
    imu_accel: Py<PyAny>,
    link_names: Py<PyAny>,
    link_poses: Py<PyAny>,
    step_times: Py<PyAny>,
    step_feet: Py<PyAny>,
    step_positions: Py<PyAny>,
    perr: Py<PyAny>,
    pushes: Py<PyAny>,
    conditions: Py<PyAny>,
    terrain: Py<PyAny>,
    /// Why the episode ended.
    end_reason: String,
    /// Scalar metrics.
    metrics: Py<PyMetrics>,
    /// The URDF the episode used (`builtin:hsr9` for the built-in robot).
    model_path: String,
    /// The walking parameters of the episode.
    params: Py<PyWalkParams>,
}

impl PyRollout {
    /// The array (and name list) fields by name.
    fn arrays(&self) -> [(&'static str, &Py<PyAny>); 20] {
        [
            ("time", &self.time),
            ("oscillator", &self.oscillator),
            ("commanded", &self.commanded),
            ("joint_names", &self.joint_names),
            ("joint_targets", &self.joint_targets),
            ("joint_angles", &self.joint_angles),
            ("sole_forces", &self.sole_forces),
            ("ankle_positions", &self.ankle_positions),
            ("torso_pose", &self.torso_pose),
            ("imu_gyro", &self.imu_gyro),
            ("imu_accel", &self.imu_accel),
            ("link_names", &self.link_names),
            ("link_poses", &self.link_poses),
            ("step_times", &self.step_times),
            ("step_feet", &self.step_feet),
            ("step_positions", &self.step_positions),
            ("perr", &self.perr),
            ("pushes", &self.pushes),
            ("conditions", &self.conditions),
            ("terrain", &self.terrain),
        ]
    }

    fn copy(&self, py: Python<'_>) -> Self {
        PyRollout {
            time: self.time.clone_ref(py),
            oscillator: self.oscillator.clone_ref(py),
            commanded: self.commanded.clone_ref(py),
            joint_names: self.joint_names.clone_ref(py),
            joint_targets: self.joint_targets.clone_ref(py),
            joint_angles: self.joint_angles.clone_ref(py),
            sole_forces: self.sole_forces.clone_ref(py),
            ankle_positions: self.ankle_positions.clone_ref(py),
            torso_pose: self.torso_pose.clone_ref(py),
            imu_gyro: self.imu_gyro.clone_ref(py),
            imu_accel: self.imu_accel.clone_ref(py),
            link_names: self.link_names.clone_ref(py),
            link_poses: self.link_poses.clone_ref(py),
            step_times: self.step_times.clone_ref(py),
            step_feet: self.step_feet.clone_ref(py),
            step_positions: self.step_positions.clone_ref(py),
            perr: self.perr.clone_ref(py),
            pushes: self.pushes.clone_ref(py),
            conditions: self.conditions.clone_ref(py),
            terrain: self.terrain.clone_ref(py),
            end_reason: self.end_reason.clone(),
            metrics: self.metrics.clone_ref(py),
            model_path: self.model_path.clone(),
            params: self.params.clone_ref(py),
        }
    }

    pub fn new(py: Python<'_>, r: Rollout, params: Py<PyWalkParams>) -> PyResult<Self> {
        let t = r.len();
        let forces: Vec<f64> = r.sole_forces.iter().flatten().flatten().copied().collect();
        let ankles: Vec<f64> = r.ankle_positions.iter().flatten().flatten().copied().collect();
        let nl = if r.link_poses.is_empty() { 0 } else { r.link_names.len() };
        let links: Vec<f64> = r.link_poses.iter().flatten().flatten().copied().collect();
        let s = r.steps.len();
        let positions: Vec<f64> = r.steps.iter().flat_map(|e| e.position).collect();
        Ok(PyRollout {
            time: frozen(conv::pyarray1(py, r.time))?,
            oscillator: frozen(conv::pyarray2(py, flat(&r.oscillator), t, 6)?)?,
            commanded: frozen(conv::pyarray2(py, flat(&r.commanded), t, 5)?)?,
            joint_names: PyList::new(py, LEG_JOINT_NAMES)?.into_any().unbind(),
            joint_targets: frozen(conv::pyarray2(py, flat(&r.joint_targets), t, 12)?)?,
            joint_angles: frozen(conv::pyarray2(py, flat(&r.joint_angles), t, 12)?)?,
            sole_forces: frozen(conv::pyarray3(py, forces, [t, 2, 4])?)?,
            ankle_positions: frozen(conv::pyarray3(py, ankles, [t, 2, 3])?)?,
            torso_pose: frozen(conv::pyarray2(py, flat(&r.torso_pose), t, 7)?)?,
            imu_gyro: frozen(conv::pyarray2(py, flat(&r.imu_gyro), t, 3)?)?,
            imu_accel: frozen(conv::pyarray2(py, flat(&r.imu_accel), t, 3)?)?,
            link_names: PyList::new(py, &r.link_names)?.into_any().unbind(),
            link_poses: frozen(conv::pyarray3(py, links, [if nl == 0 { 0 } else { t }, nl, 7])?)?,
            step_times: frozen(conv::pyarray1(py, r.steps.iter().map(|e| e.time).collect()))?,
            step_feet: frozen(PyArray1::from_vec(py, r.steps.iter().map(|e| e.foot as i64).collect()))?,
            step_positions: frozen(conv::pyarray2(py, positions, s, 3)?)?,
            perr: frozen(conv::pyarray1(py, r.perr))?,
            pushes: frozen(conv::pyarray2(
                py,
                r.pushes
                    .iter()
                    .flat_map(|p| [p.time, p.duration, p.force[0], p.force[1], p.force[2]])
                    .collect(),
                r.pushes.len(),
                5,
            )?)?,
            conditions: conditions_dict(py, &r.conditions)?,
            terrain: terrain_dict(py, &r.conditions)?,
            end_reason: r.end_reason.map_or("time_limit", |e| e.as_str()).to_string(),
            metrics: Py::new(py, PyMetrics::of(&r.metrics))?,
            model_path: r.model_path,
            params,
        })
    }
}

#[pymethods]
impl PyRollout {
    /// Number of control ticks T.
    #[getter]
    fn n_ticks(&self, py: Python<'_>) -> PyResult<usize> {
        self.time.bind(py).len()
    }

    /// A copy with some fields replaced by the given objects, unchecked (for tests of code that reads
    /// rollouts, e.g. the viewer's checks of inconsistent input).
    #[pyo3(signature = (**changes))]
    fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut r = self.copy(py);
        for (k, v) in changes.into_iter().flat_map(|d| d.iter()) {
            let key: String = k.extract()?;
            let slot = match key.as_str() {
                "time" => &mut r.time,
                "oscillator" => &mut r.oscillator,
                "commanded" => &mut r.commanded,
                "joint_names" => &mut r.joint_names,
                "joint_targets" => &mut r.joint_targets,
                "joint_angles" => &mut r.joint_angles,
                "sole_forces" => &mut r.sole_forces,
                "ankle_positions" => &mut r.ankle_positions,
                "torso_pose" => &mut r.torso_pose,
                "imu_gyro" => &mut r.imu_gyro,
                "imu_accel" => &mut r.imu_accel,
                "link_names" => &mut r.link_names,
                "link_poses" => &mut r.link_poses,
                "step_times" => &mut r.step_times,
                "step_feet" => &mut r.step_feet,
                "step_positions" => &mut r.step_positions,
                "perr" => &mut r.perr,
                "pushes" => &mut r.pushes,
                "conditions" => &mut r.conditions,
                "terrain" => &mut r.terrain,
                "end_reason" => {
                    r.end_reason = conv::named(&v, "end_reason")?;
                    continue;
                }
                "model_path" => {
                    r.model_path = conv::named(&v, "model_path")?;
                    continue;
                }
                _ => return Err(wrong_type(format!("Rollout has no replaceable field `{key}`"))),
            };
            *slot = v.unbind();
        }
        Ok(r)
    }

    /// Pickles as its fields (rollouts simulated in worker processes travel back to the driver).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyDict>,))> {
        let d = PyDict::new(py);
        for (name, v) in self.arrays() {
            d.set_item(name, v.bind(py))?;
        }
        d.set_item("end_reason", &self.end_reason)?;
        d.set_item("model_path", &self.model_path)?;
        d.set_item("metrics", self.metrics.bind(py))?;
        d.set_item("params", self.params.bind(py))?;
        Ok((py.import("cpgwalk._core")?.getattr("_rollout_from_fields")?, (d,)))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Rollout(n_ticks={}, end_reason={:?}, steps={}, model_path={:?})",
            self.n_ticks(py)?,
            self.end_reason,
            self.metrics.get().value("steps").unwrap_or(f64::NAN),
            self.model_path
        ))
    }
}

/// `Rollout.conditions`: a dict of plain floats and lists.
fn conditions_dict(py: Python<'_>, c: &Conditions) -> PyResult<Py<PyAny>> {
    let d = PyDict::new(py);
    let drawn = c.drawn.clone().unwrap_or(hsr_sim::sim::Drawn {
        friction: f64::NAN,
        kp_scale: [1.0; 12],
        strength_scale: [1.0; 12],
        terrain: None,
    });
    d.set_item("friction", drawn.friction)?;
    d.set_item("slope", c.slope.to_vec())?;
    d.set_item("payload", c.payload)?;
    d.set_item("kp_scale", drawn.kp_scale.to_vec())?;
    d.set_item("strength_scale", drawn.strength_scale.to_vec())?;
    d.set_item("initial_u", c.initial_u.to_vec())?;
    d.set_item("roughness", drawn.terrain.as_ref().map_or(0.0, |t| t.roughness))?;
    Ok(d.into_any().unbind())
}

/// `Rollout.terrain`: `None`, or the height field as a dict with a read-only (ny, nx) array.
fn terrain_dict(py: Python<'_>, c: &Conditions) -> PyResult<Py<PyAny>> {
    let Some(t) = c.drawn.as_ref().and_then(|d| d.terrain.as_ref()) else {
        return Ok(py.None());
    };
    let d = PyDict::new(py);
    d.set_item("origin", t.origin.to_vec())?;
    d.set_item("cell", t.cell)?;
    d.set_item("heights", frozen(conv::pyarray2(py, t.heights.clone(), t.ny, t.nx)?)?)?;
    Ok(d.into_any().unbind())
}

/// The unpickler of `Rollout`: the fields of `Rollout.__reduce__`, arrays read-only again.
#[pyfunction]
fn _rollout_from_fields(py: Python<'_>, #[pyo3(from_py_with = arg)] d: Bound<'_, PyDict>) -> PyResult<PyRollout> {
    let np = py.import("numpy")?;
    let field = |key: &str| -> PyResult<Bound<'_, PyAny>> {
        d.get_item(key)?
            .ok_or_else(|| wrong_type(format!("a pickled Rollout lacks `{key}`")))
    };
    let array = |key: &str| -> PyResult<Py<PyAny>> {
        let a = np.call_method1("array", (field(key)?,))?;
        frozen(a)
    };
    let list = |key: &str| -> PyResult<Py<PyAny>> { Ok(field(key)?.unbind()) };
    Ok(PyRollout {
        time: array("time")?,
        oscillator: array("oscillator")?,
        commanded: array("commanded")?,
        joint_names: list("joint_names")?,
        joint_targets: array("joint_targets")?,
        joint_angles: array("joint_angles")?,
        sole_forces: array("sole_forces")?,
        ankle_positions: array("ankle_positions")?,
        torso_pose: array("torso_pose")?,
        imu_gyro: array("imu_gyro")?,
        imu_accel: array("imu_accel")?,
        link_names: list("link_names")?,
        link_poses: array("link_poses")?,
        step_times: array("step_times")?,
        step_feet: array("step_feet")?,
        step_positions: array("step_positions")?,
        perr: array("perr")?,
        pushes: array("pushes")?,
        conditions: list("conditions")?,
        terrain: list("terrain")?,
        end_reason: field("end_reason")?.extract()?,
        metrics: field("metrics")?.cast_into::<PyMetrics>()?.unbind(),
        model_path: field("model_path")?.extract()?,
        params: field("params")?.cast_into::<PyWalkParams>()?.unbind(),
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_rollout_from_fields, m)?)?;
    m.add_class::<PyRollout>()?;
    m.add("SENSOR_CORNERS", pyo3::types::PyTuple::new(m.py(), SENSOR_CORNERS)?)?;
    m.add("FEET", pyo3::types::PyTuple::new(m.py(), FEET)?)?;
    let ends = hsr_sim::rollout::EndReason::ALL.map(|e| e.as_str());
    m.add("END_REASONS", pyo3::types::PyTuple::new(m.py(), ends)?)?;
    Ok(())
}
