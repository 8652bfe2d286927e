//! The control-rate `Simulation` class.

use cpg_core::ik::Vector3;
use hsr_sim::model::{LEG_JOINT_NAMES, TorqueModel};
use hsr_sim::rollout::pose7;
use hsr_sim::sim::Simulation;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::{self, arg};
use crate::errors::{OPTION_NAMES, sim_err, sim_renamed};
use crate::model::{PyModel, model_arg};
use crate::options::{Opts, sim_params_from};
use crate::records::frozen;

/// The robot on flat ground, stepped one control period at a time (the low-level interface).
///
/// Starts standing on the nominal posture (ankles below the hips at `stand_height`). Keyword options, each
/// defaulting to the core's value: `physics` (a profile name, default "accurate"), `dt` s,
/// `control_period` s (a multiple of `dt`), `solver_iterations`, `stabilization_iterations`,
/// `servo_solver`, `collisions`, `friction`, `gravity` m/s^2, `sensor_noise` N, `friction_jitter`,
/// `stand_height` m (hip-centre-to-ankle height of the starting posture, 0.20), `fixed_base` (hold the
/// torso in the air: a test mode), `fixed_base_lift` m. Unknown options raise `ParameterTypeError`,
/// values out of range `InvalidParameterError`.
#[pyclass(name = "Simulation", module = "cpgwalk._core", unsendable)]
pub struct PySimulation {
    inner: Simulation,
}

/// What the robot senses after a control period: `time` s, `joint_angles` (12,) rad, `joint_velocities`
/// (12,) rad/s, `sole_forces` (2, 4) mean normal force of each sole sensor over the period, N (feet x
/// corners), `torso_pose` (7,) `[x, y, z, qx, qy, qz, qw]` in the world frame, `torso_velocity` (3,) m/s,
/// `imu_gyro` (3,) rad/s and `imu_accel` (3,) m/s^2 the torso IMU's last sample, torso frame.
#[pyclass(name = "Observation", module = "cpgwalk._core", frozen, get_all)]
pub struct PyObservation {
    time: f64,
    joint_angles: Py<PyAny>,
    joint_velocities: Py<PyAny>,
    sole_forces: Py<PyAny>,
    torso_pose: Py<PyAny>,
    torso_velocity: Py<PyAny>,
    imu_gyro: Py<PyAny>,
    imu_accel: Py<PyAny>,
}

fn observation(py: Python<'_>, o: &hsr_sim::sim::Observation) -> PyResult<PyObservation> {
    let v = o.torso_velocity;
    Ok(PyObservation {
        time: o.time,
        joint_angles: frozen(conv::pyarray1(py, o.joint_angles.to_vec()))?,
        joint_velocities: frozen(conv::pyarray1(py, o.joint_velocities.to_vec()))?,
        sole_forces: frozen(conv::pyarray2(
            py,
            o.sole_forces.iter().flatten().copied().collect(),
            2,
            4,
        )?)?,
        torso_pose: frozen(conv::pyarray1(py, pose7(&o.torso_pose).to_vec()))?,
        torso_velocity: frozen(conv::pyarray1(py, vec![v.x, v.y, v.z]))?,
        imu_gyro: frozen(conv::pyarray1(py, o.imu.gyro.to_vec()))?,
        imu_accel: frozen(conv::pyarray1(py, o.imu.accel.to_vec()))?,
    })
}

/// What `Simulation.replay` simulated, one row per control tick: `time` (T,) s, `sole_forces` (T, 2, 4) N,
/// `torso_pose` (T, 7), `joint_angles` (T, 12) rad; `end_reason` "completed" or "numerical_failure" (a
/// non-finite state, whose row is left out, or a generalized speed above `max_speed`, whose row is kept),
/// and `message` (why it stopped early, else "").
#[pyclass(name = "Replay", module = "cpgwalk._core", frozen, get_all)]
pub struct PyReplay {
    time: Py<PyAny>,
    sole_forces: Py<PyAny>,
    torso_pose: Py<PyAny>,
    joint_angles: Py<PyAny>,
    end_reason: &'static str,
    message: String,
}

/// What [`PySimulation::replay`] recorded: one row per control tick actually simulated.
struct Replay {
    time: Vec<f64>,
    sole_forces: Vec<f64>,
    torso_pose: Vec<f64>,
    joint_angles: Vec<f64>,
    /// `None`: every row simulated; else why the replay stopped early.
    failure: Option<String>,
}

/// Steps `sim` once per row of `targets` (row-major, 12 per row), recording the observations; stops at a
/// numerical failure (the step's own check: a non-finite state, whose row is not recorded; or a
/// generalized speed above `max_speed`, whose row is recorded).
fn replay_rows(sim: &mut Simulation, targets: &[f64], max_speed: f64) -> Replay {
    let rows = targets.len() / 12;
    let mut r = Replay {
        time: Vec::with_capacity(rows),
        sole_forces: Vec::with_capacity(rows * 8),
        torso_pose: Vec::with_capacity(rows * 7),
        joint_angles: Vec::with_capacity(rows * 12),
        failure: None,
    };
    for (i, row) in targets.chunks_exact(12).enumerate() {
        let q: [f64; 12] = row.try_into().expect("rows of 12");
        let o = match sim.step(&q) {
            Ok(o) => o,
            Err(e) => {
                r.failure = Some(format!("row {i}: {e}"));
                break;
            }
        };
        r.time.push(o.time);
        r.sole_forces.extend(o.sole_forces.iter().flatten());
        r.torso_pose.extend(pose7(&o.torso_pose));
        r.joint_angles.extend(o.joint_angles);
        let (vmax, _) = sim.world().health();
        if vmax > max_speed {
            r.failure = Some(format!(
                "row {i}: a generalized speed of {vmax:.3e} exceeds max_speed = {max_speed} (m/s or rad/s) at t = {:.4} s",
                o.time
            ));
            break;
        }
    }
    r
}

#[pymethods]
impl PySimulation {
    #[new]
    #[pyo3(signature = (model = None, **options))]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = arg)] model: Option<Bound<'_, PyModel>>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let empty = PyDict::new(py);
        let d = options.unwrap_or(&empty);
        let mut o = Opts::new(d, "simulation");
        let mut p = sim_params_from(&mut o, hsr_sim::sim::SimParams::default())?;
        p.stand_height = o.get("stand_height", p.stand_height)?;
        p.world.fixed_base = o.get("fixed_base", p.world.fixed_base)?;
        p.fixed_base_lift = o.get("fixed_base_lift", p.fixed_base_lift)?;
        o.finish()?;
        let inner =
            Simulation::new(model_arg(model.as_ref()), p).map_err(|e| sim_err(sim_renamed(e, &OPTION_NAMES)))?;
        Ok(PySimulation { inner })
    }

    /// Back to the standing posture at t = 0; `seed` drives the sensor noise and friction jitter.
    #[pyo3(signature = (seed = 0))]
    fn reset(&mut self, #[pyo3(from_py_with = arg)] seed: u64) -> PyResult<()> {
        self.inner.reset(seed).map_err(sim_err)
    }

    /// Holds the (12,) servo targets (rad, clamped into the joint limits) for one control period; returns
    /// the `Observation`.
    ///
    /// Raises:
    ///     InvalidParameterError: wrong shape or non-finite targets.
    ///     SimulationError: the physics state stopped being finite.
    fn step(&mut self, py: Python<'_>, joint_targets: &Bound<'_, PyAny>) -> PyResult<PyObservation> {
        let q: [f64; 12] = conv::fixed(joint_targets, "joint_targets")?;
        let o = self.inner.step(&q).map_err(sim_err)?;
        observation(py, &o)
    }

    /// Steps once per row of the `(T, 12)` servo targets (rad) with the GIL released, the same as `step`
    /// in a loop (bit-identical); returns the rows simulated as a `Replay`.
    ///
    /// Raises:
    ///     InvalidParameterError: wrong shape or a non-finite target (named by row), `max_speed` <= 0.
    #[pyo3(signature = (joint_targets, max_speed = 100.0))]
    fn replay<'py>(
        &mut self,
        py: Python<'py>,
        joint_targets: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = arg)] max_speed: f64,
    ) -> PyResult<PyReplay> {
        let (data, [rows, _]) = conv::matrix(joint_targets, "joint_targets", None, Some(12))?;
        for (i, row) in data.chunks_exact(12).enumerate() {
            if let Some(k) = row.iter().position(|x| !x.is_finite()) {
                return Err(crate::errors::invalid(format!(
                    "`joint_targets` of shape ({rows}, 12) has a non-finite value in row {i}: joint_targets[{i}, {k}] = {}",
                    row[k]
                )));
            }
        }
        if max_speed.is_nan() || max_speed <= 0.0 {
            return Err(crate::errors::invalid(format!(
                "invalid parameter `max_speed` = {max_speed}: must be > 0"
            )));
        }
        // The class is `unsendable` (only ever touched from its creating thread), but `hsr_sim::Simulation`
        // itself is `Send`, and `detach` runs the closure on this thread with the GIL released.
        let sim = &mut self.inner;
        let r = py.detach(|| replay_rows(sim, &data, max_speed));
        let t = r.time.len();
        Ok(PyReplay {
            time: frozen(conv::pyarray1(py, r.time))?,
            sole_forces: frozen(conv::pyarray3(py, r.sole_forces, [t, 2, 4])?)?,
            torso_pose: frozen(conv::pyarray2(py, r.torso_pose, t, 7)?)?,
            joint_angles: frozen(conv::pyarray2(py, r.joint_angles, t, 12)?)?,
            end_reason: if r.failure.is_some() {
                "numerical_failure"
            } else {
                "completed"
            },
            message: r.failure.unwrap_or_default(),
        })
    }

    /// The observation now, without stepping.
    fn observe(&self, py: Python<'_>) -> PyResult<PyObservation> {
        observation(py, &self.inner.observe())
    }

    /// (2, 4) sole sensor forces of the last control period, N.
    fn sole_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        conv::pyarray2(py, self.inner.sole_forces().iter().flatten().copied().collect(), 2, 4)
    }

    /// (12,) measured joint angles, rad.
    fn joint_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.joint_angles().to_vec())
    }

    /// (L, 7) every link's pose `[x, y, z, qx, qy, qz, qw]` in the world frame (order: `link_names`).
    fn link_poses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let poses = self.inner.link_poses();
        let n = poses.len();
        conv::pyarray2(py, poses.iter().flat_map(pose7).collect(), n, 7)
    }

    /// (2, 3) measured ankle centres in the pelvis frame, m (left, right).
    fn ankle_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let a = self.inner.ankle_positions();
        conv::pyarray2(py, a.iter().flat_map(|v| [v.x, v.y, v.z]).collect(), 2, 3)
    }

    /// (12,) joint angles of the starting posture, rad.
    fn stand_posture<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.stand_posture().to_vec())
    }

    /// (12,) torques the servo loops ask for now, clamp(kp (q* - q) - kd qdot, +-limit), N m.
    fn servo_torques<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.world().servo_torques().to_vec())
    }

    /// Pushes the torso with a (3,) world-frame force, N, until `clear_forces`.
    fn apply_force(&mut self, force: &Bound<'_, PyAny>) -> PyResult<()> {
        let f: [f64; 3] = conv::fixed(force, "force")?;
        conv::finite("force", &f)?;
        let w = self.inner.world_mut();
        w.clear_forces();
        w.add_root_force(&Vector3::new(f[0], f[1], f[2]));
        Ok(())
    }

    /// Removes the external force.
    fn clear_forces(&mut self) {
        self.inner.world_mut().clear_forces();
    }

    /// The servo and joint constants the world uses, per leg joint (joint order): arrays (12,) of `kp`,
    /// `kd`, `armature`, `damping`, `friction`, `effort` (torque limit), `velocity`, `lower`, `upper`, and
    /// `torque_model`, a list of names ("constant" or "dc_motor").
    #[getter]
    fn servo_params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let joints = &self.inner.model().joints;
        let d = PyDict::new(py);
        let column = |f: &dyn Fn(&hsr_sim::model::JointSpec) -> f64| conv::pyarray1(py, joints.iter().map(f).collect());
        d.set_item("kp", column(&|j| j.servo.kp))?;
        d.set_item("kd", column(&|j| j.servo.kd))?;
        d.set_item("armature", column(&|j| j.servo.armature))?;
        d.set_item("damping", column(&|j| j.servo.damping))?;
        d.set_item("friction", column(&|j| j.servo.friction))?;
        d.set_item("effort", column(&|j| j.effort))?;
        d.set_item("velocity", column(&|j| j.velocity))?;
        d.set_item("lower", column(&|j| j.lower))?;
        d.set_item("upper", column(&|j| j.upper))?;
        let names: Vec<&str> = joints
            .iter()
            .map(|j| match j.servo.torque_model {
                TorqueModel::Constant => "constant",
                TorqueModel::DcMotor { .. } => "dc_motor",
            })
            .collect();
        d.set_item("torque_model", names)?;
        Ok(d)
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// Total mass of the robot, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    /// Physics time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.params().world.dt
    }

    /// Control period, s.
    #[getter]
    fn control_period(&self) -> f64 {
        self.inner.params().control_period
    }

    /// Every link (row order of `link_poses`).
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.inner.model().links.iter().map(|l| l.name.clone()).collect()
    }

    /// The 12 leg joints (column order of the joint arrays).
    #[getter]
    fn joint_names(&self) -> Vec<&'static str> {
        LEG_JOINT_NAMES.to_vec()
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySimulation>()?;
    m.add_class::<PyObservation>()?;
    m.add_class::<PyReplay>()?;
    Ok(())
}
