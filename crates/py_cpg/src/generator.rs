//! Bindings of `cpg_core::generator`: the walking pattern generator of eqs. (4)-(8), its trajectory record
//! and the paper's parameter sets. AX, AY, AZ and Zc are the paper's centimetres of `cpg_core::generator`;
//! trajectories are metres.

use cpg_core::generator::{GaitPreset, GaitRun, PRESETS, PatternGenerator, PatternParams, preset};
use cpg_core::oscillator::{DEFAULT_BETA, DEFAULT_U0, MatsuokaParams, WeightVariant};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::conv::{self, arg};
use crate::errors::{core_err, renamed};
use crate::oscillator::build_network;
use crate::records::frozen;

/// Runs at least this long (steps) release the GIL.
const DETACH_STEPS: usize = 256;

/// Step of `run` when none is given, s: fine enough that the RK4 error on the limit cycle is about 1e-6.
const DEFAULT_DT: f64 = 1e-3;

/// The generator's defaults: section 3.1.
const DEFAULT_GAIT: GaitPreset = PRESETS[0];

/// Column names of `GaitTrajectory.commanded` and `Rollout.commanded`: the order of `GaitCommand::to_array`.
pub const COMMANDED_COLUMNS: [&str; 5] = ["PLX", "PRX", "PLZ", "PRZ", "PCOHY"];

/// A parameter set of the paper (sections 3.1, 3.2, 3.4); lengths in cm.
///
/// Attributes:
///     name: e.g. `"sec3.1"`. description: where the numbers come from and what was assumed.
///     ax, ay, az: AX, AY, AZ, cm. zc: Zc, cm. a_tau: A_tau (tau = 0.105 A_tau s). lateral: eq. (8) on.
#[pyclass(name = "GaitPreset", module = "cpgwalk._core", frozen, eq)]
#[derive(PartialEq)]
pub struct PyGaitPreset(GaitPreset);

#[pymethods]
impl PyGaitPreset {
    /// e.g. `"sec3.1"`.
    #[getter]
    fn name(&self) -> &'static str {
        self.0.name
    }

    /// Where the numbers come from and what was assumed.
    #[getter]
    fn description(&self) -> &'static str {
        self.0.description
    }

    /// AX, cm.
    #[getter]
    fn ax(&self) -> f64 {
        self.0.pattern.ax_cm
    }

    /// AY, cm.
    #[getter]
    fn ay(&self) -> f64 {
        self.0.pattern.ay_cm
    }

    /// AZ, cm.
    #[getter]
    fn az(&self) -> f64 {
        self.0.pattern.az_cm
    }

    /// Zc, cm.
    #[getter]
    fn zc(&self) -> f64 {
        self.0.pattern.zc_cm
    }

    /// A_tau.
    #[getter]
    fn a_tau(&self) -> f64 {
        self.0.a_tau
    }

    /// Whether eq. (8) is on.
    #[getter]
    fn lateral(&self) -> bool {
        self.0.pattern.lateral
    }

    fn __repr__(&self) -> String {
        let (p, q) = (&self.0, &self.0.pattern);
        format!(
            "GaitPreset(name={:?}, ax={:?}, ay={:?}, az={:?}, zc={:?}, a_tau={:?}, lateral={})",
            p.name,
            q.ax_cm,
            q.ay_cm,
            q.az_cm,
            q.zc_cm,
            p.a_tau,
            if q.lateral { "True" } else { "False" }
        )
    }
}

/// Output of `PatternGenerator.run`: T rows, the state after each step, as read-only arrays.
///
/// Attributes:
///     time: (T,) s.
///     dt: the step, s.
///     oscillator: (T, 6) oscillator outputs o1..o6.
///     plx: (T,) eq. (4), sagittal distance hip centre to left ankle, m.
///     prx: (T,) eq. (5), sagittal distance hip centre to right ankle, m.
///     plz: (T,) eq. (6), vertical distance hip centre down to left ankle, m.
///     prz: (T,) eq. (7), vertical distance hip centre down to right ankle, m.
///     pcohy: (T,) eq. (8), lateral distance hip centre to the centre between the ankles, m.
///     commanded: (T, 5) the five as columns (`COMMANDED_COLUMNS`), as in `Rollout.commanded`.
#[pyclass(name = "GaitTrajectory", module = "cpgwalk._core", frozen)]
pub struct PyGaitTrajectory {
    /// (T,) time after each step, s.
    #[pyo3(get)]
    time: Py<PyAny>,
    /// The step, s.
    #[pyo3(get)]
    dt: f64,
    /// (T, 6) oscillator outputs o1..o6.
    #[pyo3(get)]
    oscillator: Py<PyAny>,
    /// (T,) PLX, m.
    #[pyo3(get)]
    plx: Py<PyAny>,
    /// (T,) PRX, m.
    #[pyo3(get)]
    prx: Py<PyAny>,
    /// (T,) PLZ, m.
    #[pyo3(get)]
    plz: Py<PyAny>,
    /// (T,) PRZ, m.
    #[pyo3(get)]
    prz: Py<PyAny>,
    /// (T,) PCOHY, m.
    #[pyo3(get)]
    pcohy: Py<PyAny>,
    /// (T, 5) PLX, PRX, PLZ, PRZ, PCOHY, m (`COMMANDED_COLUMNS`).
    #[pyo3(get)]
    commanded: Py<PyAny>,
    rows: usize,
}

impl PyGaitTrajectory {
    fn new(py: Python<'_>, r: GaitRun, dt: f64) -> PyResult<Self> {
        let t = r.len();
        let commanded = (0..t)
            .flat_map(|k| [r.plx[k], r.prx[k], r.plz[k], r.prz[k], r.pcohy[k]])
            .collect();
        Ok(PyGaitTrajectory {
            time: frozen(conv::pyarray1(py, r.time))?,
            dt,
            oscillator: frozen(conv::pyarray2(py, r.outputs, t, 6)?)?,
            plx: frozen(conv::pyarray1(py, r.plx))?,
            prx: frozen(conv::pyarray1(py, r.prx))?,
            plz: frozen(conv::pyarray1(py, r.plz))?,
            prz: frozen(conv::pyarray1(py, r.prz))?,
            pcohy: frozen(conv::pyarray1(py, r.pcohy))?,
            commanded: frozen(conv::pyarray2(py, commanded, t, COMMANDED_COLUMNS.len())?)?,
            rows: t,
        })
    }
}

#[pymethods]
impl PyGaitTrajectory {
    fn __len__(&self) -> usize {
        self.rows
    }

    fn __repr__(&self) -> String {
        format!("GaitTrajectory(rows={}, dt={:?})", self.rows, self.dt)
    }
}

/// The paper's 6-neuron Matsuoka network driving eqs. (4)-(8). Defaults: the section-3.1 preset (AX 2,
/// AY 3, AZ 1, Zc 20 cm, A_tau 1.5, lateral on).
///
/// Args:
///     ax: AX, cm per unit of o1 - o2. ay: AY, cm per unit of o5 - o6. az: AZ, cm per unit of o3 - o4
///         (finite, |.| <= 50). zc: Zc, nominal hip-to-ankle height, cm (> 0).
///     a_tau: A_tau (> 0): tau = 0.105 a_tau s, tau' = 0.132 a_tau s.
///     lateral: eq. (8) on; False gives PCOHY = 0.
///     variant: weight reading, `"printed"` [default] or `"w15"`. weights: an explicit (6, 6) array instead.
///     beta: self-inhibition weight [2.5]. u0: tonic input [1.0].
///     u, v: initial oscillator state (6,) each [the network's default state].
///     integrator: `"rk4"` [default] or `"euler"`.
///
/// Raises:
///     InvalidParameterError: invalid values or shapes (the message names the argument).
///     ParameterTypeError: wrong types.
#[pyclass(name = "PatternGenerator", module = "cpgwalk._core")]
pub struct PyPatternGenerator {
    inner: PatternGenerator,
    a_tau: f64,
    variant: Option<WeightVariant>,
}

/// The network arguments shared by the constructor and `preset`.
struct NetworkArgs<'a, 'py> {
    variant: Option<&'a Bound<'py, PyAny>>,
    weights: Option<&'a Bound<'py, PyAny>>,
    beta: f64,
    u0: f64,
    u: Option<&'a Bound<'py, PyAny>>,
    v: Option<&'a Bound<'py, PyAny>>,
    integrator: Option<&'a Bound<'py, PyAny>>,
}

/// [`core_err`], a numerical failure naming A_tau too: the generator's argument the network's tau come from.
fn numerical_err(e: cpg_core::Error, a_tau: f64) -> PyErr {
    match e {
        cpg_core::Error::Numerical(m) => core_err(cpg_core::Error::Numerical(format!(
            "{m}; a_tau = {} (tau = 0.105 a_tau s)",
            cpg_core::error::fmt_num(a_tau)
        ))),
        other => core_err(other),
    }
}

impl PyPatternGenerator {
    fn build(pattern: PatternParams, a_tau: f64, n: NetworkArgs<'_, '_>) -> PyResult<Self> {
        pattern.validate().map_err(core_err)?;
        let params = MatsuokaParams {
            beta: n.beta,
            u0: n.u0,
            ..MatsuokaParams::from_a_tau(a_tau).map_err(core_err)?
        };
        let (network, variant) = build_network(n.variant, n.weights, params, n.u, n.v, n.integrator)?;
        if network.len() != 6 {
            return Err(conv::shape_err("weights", "(6, 6)", &[network.len(), network.len()]));
        }
        let inner = PatternGenerator::new(network, pattern).map_err(core_err)?;
        Ok(PyPatternGenerator { inner, a_tau, variant })
    }
}

#[pymethods]
impl PyPatternGenerator {
    #[new]
    #[pyo3(signature = (ax = DEFAULT_GAIT.pattern.ax_cm, ay = DEFAULT_GAIT.pattern.ay_cm,
        az = DEFAULT_GAIT.pattern.az_cm, zc = DEFAULT_GAIT.pattern.zc_cm, a_tau = DEFAULT_GAIT.a_tau, *,
        lateral = DEFAULT_GAIT.pattern.lateral, variant = None, weights = None, beta = DEFAULT_BETA,
        u0 = DEFAULT_U0, u = None, v = None, integrator = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = arg)] ax: f64,
        #[pyo3(from_py_with = arg)] ay: f64,
        #[pyo3(from_py_with = arg)] az: f64,
        #[pyo3(from_py_with = arg)] zc: f64,
        #[pyo3(from_py_with = arg)] a_tau: f64,
        #[pyo3(from_py_with = arg)] lateral: bool,
        variant: Option<&Bound<'_, PyAny>>,
        weights: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = arg)] beta: f64,
        #[pyo3(from_py_with = arg)] u0: f64,
        u: Option<&Bound<'_, PyAny>>,
        v: Option<&Bound<'_, PyAny>>,
        integrator: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let pattern = PatternParams {
            ax_cm: ax,
            ay_cm: ay,
            az_cm: az,
            zc_cm: zc,
            lateral,
        };
        let network = NetworkArgs {
            variant,
            weights,
            beta,
            u0,
            u,
            v,
            integrator,
        };
        Self::build(pattern, a_tau, network)
    }

    /// A generator with the values of `GAIT_PRESETS[name]`; any keyword argument replaces the preset's
    /// value or the constructor's default.
    ///
    /// Raises:
    ///     InvalidParameterError: unknown preset name (or as the constructor).
    #[staticmethod]
    #[pyo3(signature = (name, *, ax = None, ay = None, az = None, zc = None, a_tau = None, lateral = None,
        variant = None, weights = None, beta = DEFAULT_BETA, u0 = DEFAULT_U0, u = None, v = None, integrator = None))]
    #[allow(clippy::too_many_arguments)]
    fn preset(
        #[pyo3(from_py_with = arg)] name: String,
        #[pyo3(from_py_with = arg)] ax: Option<f64>,
        #[pyo3(from_py_with = arg)] ay: Option<f64>,
        #[pyo3(from_py_with = arg)] az: Option<f64>,
        #[pyo3(from_py_with = arg)] zc: Option<f64>,
        #[pyo3(from_py_with = arg)] a_tau: Option<f64>,
        #[pyo3(from_py_with = arg)] lateral: Option<bool>,
        variant: Option<&Bound<'_, PyAny>>,
        weights: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = arg)] beta: f64,
        #[pyo3(from_py_with = arg)] u0: f64,
        u: Option<&Bound<'_, PyAny>>,
        v: Option<&Bound<'_, PyAny>>,
        integrator: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let p = preset(&name).map_err(|e| core_err(renamed(e, "preset", "name")))?;
        let pattern = PatternParams {
            ax_cm: ax.unwrap_or(p.pattern.ax_cm),
            ay_cm: ay.unwrap_or(p.pattern.ay_cm),
            az_cm: az.unwrap_or(p.pattern.az_cm),
            zc_cm: zc.unwrap_or(p.pattern.zc_cm),
            lateral: lateral.unwrap_or(p.pattern.lateral),
        };
        let network = NetworkArgs {
            variant,
            weights,
            beta,
            u0,
            u,
            v,
            integrator,
        };
        Self::build(pattern, a_tau.unwrap_or(p.a_tau), network)
    }

    /// Runs without feedback for `floor(duration / dt)` steps (GIL released); time continues from the
    /// generator's current time.
    ///
    /// Args:
    ///     duration: s (> 0, at least one step). dt: step, s (> 0) [0.001].
    ///
    /// Returns:
    ///     A `GaitTrajectory`.
    #[pyo3(signature = (duration, dt = None))]
    fn run(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg)] duration: f64,
        #[pyo3(from_py_with = arg)] dt: Option<f64>,
    ) -> PyResult<PyGaitTrajectory> {
        let dt = dt.unwrap_or(DEFAULT_DT);
        let a_tau = self.a_tau;
        let inner = &mut self.inner;
        let long = duration.is_finite() && dt.is_finite() && dt > 0.0 && duration / dt >= DETACH_STEPS as f64;
        let run = if long {
            py.detach(|| inner.run(duration, dt))
        } else {
            inner.run(duration, dt)
        }
        .map_err(|e| numerical_err(e, a_tau))?;
        PyGaitTrajectory::new(py, run, dt)
    }

    /// One step of `dt` s with an optional feed (6,) (eqs. 9-14); returns (5,) PLX, PRX, PLZ, PRZ, PCOHY, m.
    #[pyo3(signature = (dt, feed = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg)] dt: f64,
        feed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let feed = feed.map(|f| conv::vector(f, "feed", Some(6))).transpose()?;
        let c = self
            .inner
            .step(dt, feed.as_deref())
            .map_err(|e| numerical_err(e, self.a_tau))?;
        Ok(conv::pyarray1(py, c.to_array().to_vec()))
    }

    /// Replaces the oscillator state, (6,) each.
    fn set_state(&mut self, u: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let (u, v) = (conv::vector(u, "u", Some(6))?, conv::vector(v, "v", Some(6))?);
        self.inner.network_mut().set_state(&u, &v).map_err(core_err)
    }

    /// (5,) PLX, PRX, PLZ, PRZ, PCOHY of the current state, m.
    #[getter]
    fn command<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.command().to_array().to_vec())
    }

    /// (6,) oscillator outputs of the current state.
    #[getter]
    fn oscillator<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.network().outputs().to_vec())
    }

    /// (6,) inner states.
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.network().u().to_vec())
    }

    /// (6,) self-inhibition states.
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.network().v().to_vec())
    }

    /// (6, 6) weights.
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        conv::pyarray2(py, self.inner.network().weights().to_vec(), 6, 6)
    }

    /// The weight reading, `"printed"` or `"w15"`; `None` for explicit `weights`.
    #[getter]
    fn variant(&self) -> Option<&'static str> {
        self.variant.map(WeightVariant::name)
    }

    /// Simulated time since construction, s.
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// AX, cm.
    #[getter]
    fn ax(&self) -> f64 {
        self.inner.params().ax_cm
    }

    /// AY, cm.
    #[getter]
    fn ay(&self) -> f64 {
        self.inner.params().ay_cm
    }

    /// AZ, cm.
    #[getter]
    fn az(&self) -> f64 {
        self.inner.params().az_cm
    }

    /// Zc, cm.
    #[getter]
    fn zc(&self) -> f64 {
        self.inner.params().zc_cm
    }

    /// Whether eq. (8) is on.
    #[getter]
    fn lateral(&self) -> bool {
        self.inner.params().lateral
    }

    /// A_tau.
    #[getter]
    fn a_tau(&self) -> f64 {
        self.a_tau
    }

    /// tau, s.
    #[getter]
    fn tau(&self) -> f64 {
        self.inner.network().params().tau
    }

    /// tau', s.
    #[getter]
    fn tau_prime(&self) -> f64 {
        self.inner.network().params().tau_prime
    }

    /// Self-inhibition weight.
    #[getter]
    fn beta(&self) -> f64 {
        self.inner.network().params().beta
    }

    /// Tonic input.
    #[getter]
    fn u0(&self) -> f64 {
        self.inner.network().params().u0
    }

    /// `"rk4"` or `"euler"`.
    #[getter]
    fn integrator(&self) -> &'static str {
        self.inner.network().integrator().name()
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        format!(
            "PatternGenerator(ax={:?}, ay={:?}, az={:?}, zc={:?}, a_tau={:?}, lateral={}, variant={})",
            p.ax_cm,
            p.ay_cm,
            p.az_cm,
            p.zc_cm,
            self.a_tau,
            if p.lateral { "True" } else { "False" },
            self.variant
                .map_or_else(|| "None".to_string(), |v| format!("{:?}", v.name()))
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyGaitPreset>()?;
    m.add_class::<PyGaitTrajectory>()?;
    m.add_class::<PyPatternGenerator>()?;
    let presets = PyDict::new(m.py());
    for p in PRESETS {
        presets.set_item(p.name, PyGaitPreset(p))?;
    }
    m.add("GAIT_PRESETS", presets)?;
    m.add("COMMANDED_COLUMNS", PyTuple::new(m.py(), COMMANDED_COLUMNS)?)?;
    Ok(())
}
