//! Bindings of `cpg_core::feedback`: the FSR feedback pathways of eqs. (9)-(14).
//! Sole readings are (4,) in the corner order front_left, front_right, back_left, back_right.

use cpg_core::feedback::{DerivedForces, FeedbackGains};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::{self, arg};
use crate::errors::core_err;

fn soles(fsr_left: &Bound<'_, PyAny>, fsr_right: &Bound<'_, PyAny>) -> PyResult<([f64; 4], [f64; 4])> {
    let left: [f64; 4] = conv::fixed(fsr_left, "fsr_left")?;
    let right: [f64; 4] = conv::fixed(fsr_right, "fsr_right")?;
    conv::finite("fsr_left", &left)?;
    conv::finite("fsr_right", &right)?;
    Ok((left, right))
}

/// Feed1..Feed6 of eqs. (9)-(14), one per Matsuoka neuron, (6,).
///
/// Args:
///     fsr_left: (4,) left-sole readings, corner order front_left, front_right, back_left, back_right.
///     fsr_right: (4,) right-sole readings, same order.
///     k1: gain of the sagittal pathway (eq. 9). k2: left-right load (eq. 11). k3: lateral (eq. 13).
///
/// Raises:
///     InvalidParameterError: wrong shapes or non-finite values (named). ParameterTypeError: not numeric.
#[pyfunction]
fn feedback<'py>(
    py: Python<'py>,
    fsr_left: &Bound<'py, PyAny>,
    fsr_right: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = arg)] k1: f64,
    #[pyo3(from_py_with = arg)] k2: f64,
    #[pyo3(from_py_with = arg)] k3: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (left, right) = soles(fsr_left, fsr_right)?;
    let gains = FeedbackGains { k1, k2, k3 };
    gains.validate().map_err(core_err)?;
    Ok(conv::pyarray1(
        py,
        DerivedForces::from_soles(&left, &right).feed(&gains).to_vec(),
    ))
}

/// The forces the paper names, as a dict: FL, FR (totals), FLf, FLb, FRf, FRb (front, back), FLl, FLr,
/// FRl, FRr (left, right edge), in the unit of the (4,) readings.
#[pyfunction]
fn derived_forces<'py>(
    py: Python<'py>,
    fsr_left: &Bound<'py, PyAny>,
    fsr_right: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let (left, right) = soles(fsr_left, fsr_right)?;
    let f = DerivedForces::from_soles(&left, &right);
    let d = PyDict::new(py);
    for (name, value) in [
        ("FL", f.f_l),
        ("FR", f.f_r),
        ("FLf", f.f_lf),
        ("FLb", f.f_lb),
        ("FRf", f.f_rf),
        ("FRb", f.f_rb),
        ("FLl", f.f_ll),
        ("FLr", f.f_lr),
        ("FRl", f.f_rl),
        ("FRr", f.f_rr),
    ] {
        d.set_item(name, value)?;
    }
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(feedback, m)?)?;
    m.add_function(wrap_pyfunction!(derived_forces, m)?)?;
    Ok(())
}
