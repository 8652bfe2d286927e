//! The `Controller` class: the paper's closed loop as an object, for any simulator or robot.

use hsr_sim::controller::{CpgController, StartUp, Tick, initial_u};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::conv::{self, arg};
use crate::errors::{invalid, sim_err, wrong_type};
use crate::model::{PyModel, model_arg};
use crate::params::PyWalkParams;

/// The walking parameters of argument `name`: a `WalkParams` or a preset's name.
pub(crate) fn params_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<PyWalkParams> {
    if let Ok(p) = obj.cast::<PyWalkParams>() {
        return Ok(p.get().clone());
    }
    if let Ok(s) = obj.extract::<String>() {
        return hsr_sim::params::WalkParams::preset(&s)
            .map(PyWalkParams::from)
            .map_err(|e| invalid(format!("invalid parameter `{name}` = {s:?}: {e}")));
    }
    Err(wrong_type(format!(
        "{name}: expected a WalkParams or a preset name, got {}",
        conv::describe(obj)
    )))
}

/// The CPG controller of the paper: sole forces -> feedback (eqs. 9-14) -> Matsuoka network (eqs. 1-3) ->
/// pattern generator (eqs. 4-8) -> leg IK -> servo targets, one control period per `step`. cpgwalk's own
/// episode runs this same Rust controller, so driving a `Simulation` with it reproduces `cpgwalk.walk`
/// bit for bit.
///
/// Args:
///     params: a `WalkParams` or a preset name; `None` = the `walk` preset.
///     model: the robot whose legs and joint limits the IK uses; `None` = the built-in robot.
///     control_period: s (default 8 ms, the paper's: `CONTROL_PERIOD`).
///     stand_time, ramp_time: s, the start-up: standing, then amplitudes ramped from 0 to 1.
///     init_perturbation: a, each oscillator inner state u_i starts moved by U(-a, a) drawn from the
///         `reset` seed, as in an episode.
///     gyro_balance: the gyro balance pathway's gains times ROBOTIS OP3's (hip roll 0.35, knee 0.3, ankle
///         pitch 0.9, ankle roll 0.7; each joint target moves by 0.05 x gain x the torso's rate about its
///         axis, against the rotation); 0 (the default) is the paper's controller. `step`'s `gyro` feeds it.
///
/// Raises:
///     InvalidParameterError: a parameter out of range or an unknown preset name.
///     ParameterTypeError: `params` of the wrong type.
#[pyclass(name = "Controller", module = "cpgwalk._core")]
pub struct PyController {
    inner: CpgController,
    control_period: f64,
    init_perturbation: f64,
    last: Option<Tick>,
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (params = None, model = None, *, control_period = hsr_sim::sim::CONTROL_PERIOD, stand_time = 0.5, ramp_time = 1.0, init_perturbation = 0.01, gyro_balance = 0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        params: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = arg)] model: Option<Bound<'_, PyModel>>,
        #[pyo3(from_py_with = arg)] control_period: f64,
        #[pyo3(from_py_with = arg)] stand_time: f64,
        #[pyo3(from_py_with = arg)] ramp_time: f64,
        #[pyo3(from_py_with = arg)] init_perturbation: f64,
        #[pyo3(from_py_with = arg)] gyro_balance: f64,
    ) -> PyResult<Self> {
        let p = match params {
            Some(p) if !p.is_none() => params_arg(p, "params")?,
            _ => PyWalkParams::from(hsr_sim::params::WalkParams::default()),
        };
        // The core's checks (the binding converts only).
        hsr_sim::sim::check_control_period(control_period).map_err(sim_err)?;
        hsr_sim::controller::check_init_perturbation(init_perturbation).map_err(sim_err)?;
        let startup = StartUp { stand_time, ramp_time };
        let m = model_arg(model.as_ref());
        let mut inner = CpgController::new(&m, &p.inner, startup, initial_u(0, init_perturbation)).map_err(sim_err)?;
        inner.set_gyro_balance(gyro_balance).map_err(sim_err)?;
        Ok(PyController {
            inner,
            control_period,
            init_perturbation,
            last: None,
        })
    }

    /// Back to the start (time 0, standing); `seed` draws the oscillator's initial state as an episode of
    /// that seed does.
    #[pyo3(signature = (seed = 0))]
    fn reset(&mut self, #[pyo3(from_py_with = arg)] seed: u64) -> PyResult<()> {
        self.inner
            .reset(initial_u(seed, self.init_perturbation))
            .map_err(sim_err)?;
        self.last = None;
        Ok(())
    }

    /// One control period: reads the (2, 4) sole forces, N (feet left, right x the four corners, as
    /// `Simulation.sole_forces`), and returns the (12,) servo targets, rad, to hold until the next step.
    /// `time` (s since `reset`), if given, is when the forces were read: it must be the controller's own
    /// clock (`time`) within half a control period, a check that the caller steps once per period.
    ///
    /// `gyro` (3,) rad/s, the torso's rate in its own frame (`Observation.imu_gyro`), feeds the gyro balance
    /// when it is on.
    ///
    /// Raises:
    ///     InvalidParameterError: wrong shape, non-finite forces or rate, or `time` off the controller's clock.
    #[pyo3(signature = (sole_forces, time = None, gyro = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        sole_forces: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = arg)] time: Option<f64>,
        gyro: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (f, _) = conv::shaped(sole_forces, "sole_forces", &[Some(2), Some(4)])?;
        conv::finite("sole_forces", &f)?;
        let forces = [[f[0], f[1], f[2], f[3]], [f[4], f[5], f[6], f[7]]];
        if let Some(t) = time {
            let clock = self.inner.time();
            if !t.is_finite() || (t - clock).abs() > 0.5 * self.control_period {
                return Err(invalid(format!(
                    "invalid parameter `time` = {t}: the controller's clock is {clock} s and it steps once per control period ({} s)",
                    self.control_period
                )));
            }
        }
        let rate = match gyro {
            Some(g) if !g.is_none() => Some(conv::fixed::<3>(g, "gyro")?),
            _ => None,
        };
        let tick = self
            .inner
            .tick_with_gyro(self.control_period, &forces, rate.as_ref())
            .map_err(sim_err)?;
        self.last = Some(tick);
        Ok(conv::pyarray1(py, tick.targets.to_vec()))
    }

    /// Replaces the walking parameters from the next step on, keeping the oscillator's state.
    fn set_params(&mut self, params: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = params_arg(params, "params")?;
        self.inner.set_params(&p.inner).map_err(sim_err)
    }

    /// The walking parameters in use.
    #[getter]
    fn params(&self) -> PyWalkParams {
        PyWalkParams::from(*self.inner.params())
    }

    /// The controller's clock, s since `reset` (one control period per step).
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// Control period, s.
    #[getter]
    fn control_period(&self) -> f64 {
        self.control_period
    }

    /// Body weight m g of the model, N: the feedback divides the sole forces by it.
    #[getter]
    fn weight(&self) -> f64 {
        self.inner.weight()
    }

    /// (6,) oscillator inner states u_i now.
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.network().u().to_vec())
    }

    /// (6,) oscillator adaptation states v_i now.
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.network().v().to_vec())
    }

    /// (6,) oscillator outputs o_i = max(u_i, 0) now.
    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.network().outputs().to_vec())
    }

    /// (5,) the last step's commanded trajectories `[PLX, PRX, PLZ, PRZ, PCOHY]`, m (ramped); `None`
    /// before the first step.
    #[getter]
    fn command<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.last.map(|t| conv::pyarray1(py, t.command.to_array().to_vec()))
    }

    /// (6,) the last step's feedback terms fed to the neurons (eqs. 9-14, ramped; zero without feedback);
    /// `None` before the first step.
    #[getter]
    fn feed<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.last.map(|t| conv::pyarray1(py, t.feed.to_vec()))
    }

    /// (12,) the last step's servo targets, rad; `None` before the first step.
    #[getter]
    fn targets<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.last.map(|t| conv::pyarray1(py, t.targets.to_vec()))
    }

    /// (12,) servo targets of the gait's standing posture (ankles below the hips at Zc), rad.
    fn stand_targets<'py>(&mut self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.stand_targets().to_vec())
    }

    /// Ankle targets moved onto the leg's reachable shell since `reset`.
    #[getter]
    fn reach_clamps(&self) -> u64 {
        self.inner.reach_clamps
    }

    /// Joint targets clamped into the joint limits since `reset`.
    #[getter]
    fn limit_clamps(&self) -> u64 {
        self.inner.limit_clamps
    }

    fn __repr__(&self) -> String {
        format!(
            "Controller(time={:.4}, control_period={}, feedback={})",
            self.inner.time(),
            self.control_period,
            self.inner.params().feedback
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyController>()?;
    Ok(())
}
