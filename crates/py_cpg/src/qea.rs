//! Han & Kim's Quantum-inspired Evolutionary Algorithm (`cpg_core::qea`) for Python: the `QEA` ask/tell
//! optimizer, its checkpoints, and `qea_minimize` for Python objectives (evaluated sequentially with the
//! GIL held; the parallel driver is for Rust objectives). Defaults are `QeaOptions::default()`.

use cpg_core::qea::{Qea, QeaOptions, StopReason, Termination};
use numpy::{PyArray1, PyArray2, PyArrayMethods};

use pyo3::prelude::*;

use crate::conv::{self, arg};
use crate::errors::{core_err, renamed};
use crate::records::{PyHistory, PyQeaResult};

/// `value` as an unsigned integer, or a `ValueError` naming `name`.
fn unsigned(name: &str, value: i128, max: u64) -> PyResult<u64> {
    u64::try_from(value)
        .ok()
        .filter(|v| *v <= max)
        .ok_or_else(|| crate::errors::invalid(format!("invalid parameter `{name}` = {value}: must be in [0, {max}]")))
}

/// Bounds from an array-like of shape (D, 2).
fn bounds_from(bounds: &Bound<'_, PyAny>) -> PyResult<Vec<(f64, f64)>> {
    let a = conv::array(bounds, "bounds")?;
    if a.shape.len() != 2 || a.shape[1] != 2 {
        return Err(conv::shape_err("bounds", "(D, 2)", &a.shape));
    }
    Ok(a.data.chunks_exact(2).map(|r| (r[0], r[1])).collect())
}

/// The QEA with an ask/tell interface: minimises a function of real parameters within box bounds.
///
/// Each parameter is encoded with `bits` observed bits, decoded as `x = lo + (hi - lo) k / (2**bits - 1)`,
/// so no result is finer than `resolution`. Every random draw is a pure function of (seed, generation,
/// individual): runs are reproducible, and `state_json()` resumes a run exactly. Lower fitness is better;
/// NaN is scored +inf and counted in `nan_evaluations`. Defaults follow Han & Kim (IEEE TEC 2002; the
/// H-epsilon gate from TEC 2004): population 10, rotation angle 0.01 pi, local migration in groups of 2
/// every generation, global migration every 100 generations, plain rotation gate and binary code, 16 bits.
///
/// Args:
///     bounds: (D, 2) array-like of `(lo, hi)`, finite, `lo < hi`.
///     bits: bits per parameter, 1..=52.
///     population: number of individuals P, 1..=100000.
///     seed: 0 <= seed < 2**64.
///     delta: rotation angle, rad, in (0, pi/2].
///     local_group: local-migration group size, >= 1.
///     local_period: local migration period in generations (>= 1); `None` disables it.
///     global_period: global migration period in generations (>= 1); `None` disables it.
///     h_epsilon: epsilon of the H-epsilon gate, in (0, 0.5); `None` for the plain rotation gate.
///     gray: read the bits as a reflected Gray code.
///
/// Raises:
///     InvalidParameterError: an invalid argument, named in the message.
#[pyclass(name = "QEA", module = "cpgwalk._core")]
pub struct PyQea {
    inner: Qea,
}

#[pymethods]
impl PyQea {
    #[new]
    #[pyo3(signature = (bounds, *, bits = QeaOptions::default().bits.into(), population = QeaOptions::default().population as i128,
        seed = 0, delta = QeaOptions::default().delta, local_group = QeaOptions::default().local_group as i128,
        local_period = QeaOptions::default().local_period.map(i128::from),
        global_period = QeaOptions::default().global_period.map(i128::from), h_epsilon = None, gray = false),
        text_signature = "(bounds, *, bits=16, population=10, seed=0, delta=0.031415926535897934, local_group=2, \
        local_period=1, global_period=100, h_epsilon=None, gray=False)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        bounds: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = arg)] bits: i128,
        #[pyo3(from_py_with = arg)] population: i128,
        #[pyo3(from_py_with = arg)] seed: i128,
        #[pyo3(from_py_with = arg)] delta: f64,
        #[pyo3(from_py_with = arg)] local_group: i128,
        #[pyo3(from_py_with = arg)] local_period: Option<i128>,
        #[pyo3(from_py_with = arg)] global_period: Option<i128>,
        #[pyo3(from_py_with = arg)] h_epsilon: Option<f64>,
        #[pyo3(from_py_with = arg)] gray: bool,
    ) -> PyResult<Self> {
        let period = |name, p: Option<i128>| p.map(|v| unsigned(name, v, u64::MAX)).transpose();
        let options = QeaOptions {
            population: unsigned("population", population, u32::MAX.into())? as usize,
            bits: unsigned("bits", bits, u32::MAX.into())? as u32,
            delta,
            local_group: unsigned("local_group", local_group, u32::MAX.into())? as usize,
            local_period: period("local_period", local_period)?,
            global_period: period("global_period", global_period)?,
            h_epsilon,
            gray,
            seed: unsigned("seed", seed, u64::MAX)?,
        };
        let inner = Qea::new(&bounds_from(bounds)?, options).map_err(core_err)?;
        Ok(PyQea { inner })
    }

    /// The population P(t) to evaluate, shape (P, D); pure (the same until `tell`).
    fn ask<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        PyArray2::from_vec2(py, &self.inner.ask()).map_err(|e| crate::errors::invalid(e.to_string()))
    }

    /// Scores the population `ask()` returned (shape (P,)) and advances one generation.
    fn tell(&mut self, fitness: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = self.inner.population();
        let a = conv::array(fitness, "fitness")?;
        if a.shape.len() != 1 {
            return Err(conv::shape_err("fitness", &format!("({p},)"), &a.shape));
        }
        self.inner.tell(&a.data).map_err(core_err)
    }

    /// `(x, fun)` of the best solution so far, or `None` before the first `tell`.
    #[getter]
    fn best<'py>(&self, py: Python<'py>) -> Option<(Bound<'py, PyArray1<f64>>, f64)> {
        self.inner.best().map(|b| (PyArray1::from_vec(py, b.x), b.fitness))
    }

    /// The per-generation history.
    #[getter]
    fn history(&self, py: Python<'_>) -> PyResult<PyHistory> {
        PyHistory::of(py, self.inner.history())
    }

    /// The best solution and history so far; `stop_reason` names why the run ended.
    ///
    /// Raises `InvalidParameterError` before the first `tell` (there is no result yet).
    #[pyo3(signature = (stop_reason = "stopped".to_string()), text_signature = "($self, stop_reason=\"stopped\")")]
    fn result(&self, py: Python<'_>, #[pyo3(from_py_with = arg)] stop_reason: String) -> PyResult<PyQeaResult> {
        let reason = match stop_reason.as_str() {
            "target" => StopReason::Target,
            "generations" => StopReason::Generations,
            "evaluations" => StopReason::Evaluations,
            "stopped" => StopReason::Stopped,
            _ => {
                return Err(crate::errors::invalid(format!(
                    "invalid parameter `stop_reason` = {stop_reason:?}: must be \"target\", \"generations\", \"evaluations\" or \"stopped\""
                )));
            }
        };
        qea_result(py, &self.inner, reason)
    }

    /// Runs generations, calling `f` on each (D,) row (GIL held), until a criterion holds; returns the stop
    /// reason ("target", "generations" or "evaluations").
    #[pyo3(signature = (f, *, generations=None, max_evaluations=None, target=None))]
    fn run(
        &mut self,
        py: Python<'_>,
        f: Bound<'_, PyAny>,
        #[pyo3(from_py_with = arg)] generations: Option<i128>,
        #[pyo3(from_py_with = arg)] max_evaluations: Option<i128>,
        #[pyo3(from_py_with = arg)] target: Option<f64>,
    ) -> PyResult<&'static str> {
        self.run_until(py, f, generations, max_evaluations, target)
            .map(StopReason::as_str)
    }

    /// Generations told so far (the index of the population `ask()` returns).
    #[getter]
    fn generation(&self) -> u64 {
        self.inner.generation()
    }

    /// Objective evaluations told so far.
    #[getter]
    fn nfev(&self) -> u64 {
        self.inner.evaluations()
    }

    /// Evaluations that were NaN (scored +inf).
    #[getter]
    fn nan_evaluations(&self) -> u64 {
        self.inner.nan_evaluations()
    }

    /// Population size P.
    #[getter]
    fn population(&self) -> usize {
        self.inner.population()
    }

    /// Number of parameters D.
    #[getter]
    fn dimension(&self) -> usize {
        self.inner.dimension()
    }

    /// Resolution floor per parameter, (hi - lo) / (2**bits - 1).
    #[getter]
    fn resolution<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.resolution())
    }

    /// Bounds, shape (D, 2).
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = self
            .inner
            .encoding()
            .bounds()
            .iter()
            .map(|&(lo, hi)| vec![lo, hi])
            .collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| crate::errors::invalid(e.to_string()))
    }

    /// Q-bit angles theta, rad, shape (P, D * bits); P(bit = 1) = sin(theta)**2.
    #[getter]
    fn theta<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = self.inner.encoding().qbits();
        PyArray1::from_slice(py, self.inner.theta()).reshape([self.inner.population(), m])
    }

    /// The complete state as JSON: a checkpoint that resumes the run exactly.
    fn state_json(&self) -> PyResult<String> {
        self.inner.to_json().map_err(core_err)
    }

    /// Restores an optimizer from `state_json()` output.
    #[staticmethod]
    fn from_state_json(#[pyo3(from_py_with = arg)] state: String) -> PyResult<Self> {
        Ok(PyQea {
            // The core calls the text `state_json`, this argument is `state`.
            inner: Qea::from_json(&state).map_err(|e| core_err(renamed(e, "state_json", "state")))?,
        })
    }

    fn __repr__(&self) -> String {
        let o = self.inner.options();
        format!(
            "QEA(dimension={}, population={}, bits={}, generation={}, nfev={})",
            self.inner.dimension(),
            o.population,
            o.bits,
            self.inner.generation(),
            self.inner.evaluations()
        )
    }
}

impl PyQea {
    /// Runs generations calling `f` until a criterion holds; the stop reason.
    fn run_until(
        &mut self,
        py: Python<'_>,
        f: Bound<'_, PyAny>,
        generations: Option<i128>,
        max_evaluations: Option<i128>,
        target: Option<f64>,
    ) -> PyResult<StopReason> {
        conv::callable("f", &f)?;
        let termination = Termination {
            generations: generations.map(|g| unsigned("generations", g, u64::MAX)).transpose()?,
            max_evaluations: max_evaluations
                .map(|m| unsigned("max_evaluations", m, u64::MAX))
                .transpose()?,
            target,
        };
        let mut error: Option<PyErr> = None;
        let evaluate_all = |xs: &[Vec<f64>]| -> PyResult<Vec<f64>> {
            py.check_signals()?;
            xs.iter()
                .map(|x| {
                    let value = f.call1((PyArray1::from_slice(py, x),))?;
                    value
                        .extract::<f64>()
                        .map_err(|e| conv::bad_arg(&value, "`f` to return a real number", e))
                })
                .collect()
        };
        let reason = self
            .inner
            .run_with(
                &termination,
                None,
                |xs| evaluate_all(xs).map_err(|e| error = Some(e)).ok(),
                |_| {},
            )
            .map_err(core_err)?;
        match error {
            Some(e) => Err(e),
            None => Ok(reason),
        }
    }
}

fn qea_result(py: Python<'_>, q: &Qea, reason: StopReason) -> PyResult<PyQeaResult> {
    let r = q.result(reason).map_err(core_err)?;
    PyQeaResult::new(
        py,
        r.best.x,
        r.best.fitness,
        r.generations,
        r.evaluations,
        r.nan_evaluations,
        r.reason.as_str(),
        &r.history,
        r.resolution,
    )
}

/// Minimises `f` over `bounds` with the QEA.
///
/// `f` is called from Python, sequentially, with one (D,) float array per candidate and must return a
/// float (NaN is scored +inf and counted). The run stops at the first of `generations` (counting the
/// initial one; `generations * population` evaluations), `max_evaluations` (a generation runs only if it
/// fits) and `target` (best fitness <= target). The options are those of `QEA`. Whatever `f` raises
/// propagates unchanged (`ParameterTypeError` if it returns a non-number).
#[pyfunction]
#[pyo3(signature = (f, bounds, *, generations = Some(100), max_evaluations = None, target = None,
    bits = QeaOptions::default().bits.into(), population = QeaOptions::default().population as i128, seed = 0,
    delta = QeaOptions::default().delta, local_group = QeaOptions::default().local_group as i128,
    local_period = QeaOptions::default().local_period.map(i128::from),
    global_period = QeaOptions::default().global_period.map(i128::from), h_epsilon = None, gray = false),
    text_signature = "(f, bounds, *, generations=100, max_evaluations=None, target=None, bits=16, population=10, \
    seed=0, delta=0.031415926535897934, local_group=2, local_period=1, global_period=100, h_epsilon=None, gray=False)")]
#[allow(clippy::too_many_arguments)]
fn qea_minimize(
    py: Python<'_>,
    f: Bound<'_, PyAny>,
    bounds: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg)] generations: Option<i128>,
    #[pyo3(from_py_with = arg)] max_evaluations: Option<i128>,
    #[pyo3(from_py_with = arg)] target: Option<f64>,
    #[pyo3(from_py_with = arg)] bits: i128,
    #[pyo3(from_py_with = arg)] population: i128,
    #[pyo3(from_py_with = arg)] seed: i128,
    #[pyo3(from_py_with = arg)] delta: f64,
    #[pyo3(from_py_with = arg)] local_group: i128,
    #[pyo3(from_py_with = arg)] local_period: Option<i128>,
    #[pyo3(from_py_with = arg)] global_period: Option<i128>,
    #[pyo3(from_py_with = arg)] h_epsilon: Option<f64>,
    #[pyo3(from_py_with = arg)] gray: bool,
) -> PyResult<PyQeaResult> {
    let mut q = PyQea::new(
        bounds,
        bits,
        population,
        seed,
        delta,
        local_group,
        local_period,
        global_period,
        h_epsilon,
        gray,
    )?;
    let reason = q.run_until(py, f, generations, max_evaluations, target)?;
    qea_result(py, &q.inner, reason)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyQea>()?;
    m.add_function(wrap_pyfunction!(qea_minimize, m)?)?;
    Ok(())
}
