//! Bindings of `cpg_core::qea`: the `Qea` ask/tell optimizer, its checkpoints, and a driver for Python
//! objectives (evaluated sequentially with the GIL held; the parallel driver is for Rust objectives).

use cpg_core::qea::{Qea, QeaOptions, Termination};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLikeDyn, PyArrayMethods};

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::core_err;

/// `value` as an unsigned integer, or a `ValueError` naming `name`.
fn unsigned(name: &str, value: i128, max: u64) -> PyResult<u64> {
    u64::try_from(value)
        .ok()
        .filter(|v| *v <= max)
        .ok_or_else(|| crate::errors::invalid(format!("invalid parameter `{name}` = {value}: must be in [0, {max}]")))
}

fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Bounds from an array-like of shape (D, 2).
fn bounds_from(bounds: &PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<Vec<(f64, f64)>> {
    let a = bounds.as_array();
    if a.ndim() != 2 || a.shape()[1] != 2 {
        return Err(core_err(cpg_core::Error::shape(
            "bounds",
            "(D, 2)",
            shape_str(a.shape()),
        )));
    }
    Ok(a.rows().into_iter().map(|r| (r[0], r[1])).collect())
}

/// The QEA optimizer (ask/tell). Wrapped by `cpgwalk.QEA`.
#[pyclass(name = "Qea", module = "cpgwalk._core")]
pub struct PyQea {
    inner: Qea,
}

#[pymethods]
impl PyQea {
    #[new]
    #[pyo3(signature = (bounds, *, bits=16, population=10, seed=0, delta=None, local_group=2, local_period=Some(1),
        global_period=Some(100), h_epsilon=None, gray=false),
        text_signature = "(bounds, *, bits=16, population=10, seed=0, delta=None, local_group=2, local_period=1, \
        global_period=100, h_epsilon=None, gray=False)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        bounds: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
        bits: i128,
        population: i128,
        seed: i128,
        delta: Option<f64>,
        local_group: i128,
        local_period: Option<i128>,
        global_period: Option<i128>,
        h_epsilon: Option<f64>,
        gray: bool,
    ) -> PyResult<Self> {
        let defaults = QeaOptions::default();
        let period = |name, p: Option<i128>| p.map(|v| unsigned(name, v, u64::MAX)).transpose();
        let options = QeaOptions {
            population: unsigned("population", population, u32::MAX.into())? as usize,
            bits: unsigned("bits", bits, u32::MAX.into())? as u32,
            delta: delta.unwrap_or(defaults.delta),
            local_group: unsigned("local_group", local_group, u32::MAX.into())? as usize,
            local_period: period("local_period", local_period)?,
            global_period: period("global_period", global_period)?,
            h_epsilon,
            gray,
            seed: unsigned("seed", seed, u64::MAX)?,
        };
        let inner = Qea::new(&bounds_from(&bounds)?, options).map_err(core_err)?;
        Ok(PyQea { inner })
    }

    /// The population P(t) to evaluate, shape (P, D).
    fn ask<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        PyArray2::from_vec2(py, &self.inner.ask()).map_err(|e| crate::errors::invalid(e.to_string()))
    }

    /// Scores the population `ask()` returned (shape (P,)) and advances one generation.
    fn tell(&mut self, fitness: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<()> {
        let a = fitness.as_array();
        let p = self.inner.population();
        if a.ndim() != 1 {
            let e = cpg_core::Error::shape("fitness", format!("({p},)"), shape_str(a.shape()));
            return Err(core_err(e));
        }
        let f: Vec<f64> = a.iter().copied().collect();
        self.inner.tell(&f).map_err(core_err)
    }

    /// `(x, f)` of the best solution so far, or `None` before the first `tell`.
    fn best<'py>(&self, py: Python<'py>) -> Option<(Bound<'py, PyArray1<f64>>, f64)> {
        self.inner.best().map(|b| (PyArray1::from_vec(py, b.x), b.fitness))
    }

    /// The history as a dict of 1-D arrays.
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let h = self.inner.history();
        let d = PyDict::new(py);
        d.set_item("generation", PyArray1::from_iter(py, h.iter().map(|r| r.generation)))?;
        d.set_item("best", PyArray1::from_iter(py, h.iter().map(|r| r.best)))?;
        d.set_item("mean", PyArray1::from_iter(py, h.iter().map(|r| r.mean)))?;
        d.set_item("worst", PyArray1::from_iter(py, h.iter().map(|r| r.worst)))?;
        d.set_item("evaluations", PyArray1::from_iter(py, h.iter().map(|r| r.evaluations)))?;
        d.set_item("wall_time_s", PyArray1::from_iter(py, h.iter().map(|r| r.wall_time_s)))?;
        Ok(d)
    }

    /// Runs generations, calling `f` on each (D,) row, until a criterion holds; returns the stop reason.
    #[pyo3(signature = (f, *, generations=None, max_evaluations=None, target=None))]
    fn run(
        &mut self,
        py: Python<'_>,
        f: Bound<'_, PyAny>,
        generations: Option<i128>,
        max_evaluations: Option<i128>,
        target: Option<f64>,
    ) -> PyResult<&'static str> {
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
                    value.extract::<f64>().map_err(|_| {
                        let kind = value
                            .get_type()
                            .name()
                            .map_or_else(|_| "?".to_string(), |n| n.to_string());
                        crate::errors::wrong_type(format!("the objective must return a float, got {kind}"))
                    })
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
            None => Ok(reason.as_str()),
        }
    }

    /// Generations told so far (the index of the population `ask()` returns).
    #[getter]
    fn generation(&self) -> u64 {
        self.inner.generation()
    }

    /// Objective evaluations told so far.
    #[getter]
    fn evaluations(&self) -> u64 {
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

    /// Resolution floor per parameter, (hi - lo) / (2^N - 1).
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

    /// Q-bit angles theta, rad, shape (P, D * N); P(bit = 1) = sin(theta)^2.
    #[getter]
    fn theta<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = self.inner.encoding().qbits();
        PyArray1::from_slice(py, self.inner.theta()).reshape([self.inner.population(), m])
    }

    /// The complete state as JSON (a checkpoint).
    fn state_json(&self) -> PyResult<String> {
        self.inner.to_json().map_err(core_err)
    }

    /// Restores an optimizer from `state_json()` output.
    #[staticmethod]
    fn from_state_json(state: &str) -> PyResult<Self> {
        Ok(PyQea {
            inner: Qea::from_json(state).map_err(core_err)?,
        })
    }

    fn __repr__(&self) -> String {
        let o = self.inner.options();
        format!(
            "Qea(dimension={}, population={}, bits={}, generation={}, evaluations={})",
            self.inner.dimension(),
            o.population,
            o.bits,
            self.inner.generation(),
            self.inner.evaluations()
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyQea>()?;
    Ok(())
}
