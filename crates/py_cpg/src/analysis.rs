//! Bindings of `cpg_core::analysis`: period and phase lag of sampled periodic signals.
//! Long signals are analysed with the GIL released.

use cpg_core::analysis;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::conv::{self, arg};
use crate::errors::{core_err, renamed};

/// Signals at least this long release the GIL.
const DETACH_SAMPLES: usize = 100_000;

fn maybe_detach<T: Send>(py: Python<'_>, n: usize, f: impl FnOnce() -> T + Send) -> T {
    if n >= DETACH_SAMPLES { py.detach(f) } else { f() }
}

/// Period of `x` (1-D, sampled every `dt` s), s: the mean spacing of its upward mean-crossings.
///
/// Raises:
///     InvalidParameterError: dt <= 0, non-finite samples, fewer than 3 samples, or fewer than two whole
///         periods.
#[pyfunction]
fn period(py: Python<'_>, x: &Bound<'_, PyAny>, #[pyo3(from_py_with = arg)] dt: f64) -> PyResult<f64> {
    let x = conv::vector(x, "x", None)?;
    maybe_detach(py, x.len(), || analysis::period(&x, dt)).map_err(|e| core_err(renamed(e, "signal", "x")))
}

/// Lag of `b` behind `a` (same length, sampled every `dt` s), rad in (-pi, pi]: the phase of the
/// fundamental over the whole periods of `a`.
///
/// Raises:
///     InvalidParameterError: as `period` for `a`; `b` of another length, non-finite, or without a
///         component at `a`'s period.
#[pyfunction]
fn phase_lag(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = arg)] dt: f64,
) -> PyResult<f64> {
    let a = conv::vector(a, "a", None)?;
    let b = conv::vector(b, "b", None)?;
    maybe_detach(py, a.len(), || analysis::phase_lag(&a, &b, dt)).map_err(core_err)
}

/// Times (s from the first sample) of the upward mean-crossings of `x` sampled every `dt` s; a crossing
/// counts only after the signal dipped 5% of its peak-to-peak range below the mean.
#[pyfunction]
fn upward_crossings<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = arg)] dt: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = conv::vector(x, "x", None)?;
    let c = maybe_detach(py, x.len(), || analysis::upward_crossings(&x, dt))
        .map_err(|e| core_err(renamed(e, "signal", "x")))?;
    Ok(conv::pyarray1(py, c))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(period, m)?)?;
    m.add_function(wrap_pyfunction!(phase_lag, m)?)?;
    m.add_function(wrap_pyfunction!(upward_crossings, m)?)?;
    Ok(())
}
