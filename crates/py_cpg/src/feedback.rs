//! Bindings of `cpg_core::feedback`: the FSR feedback pathways of eqs. (9)-(14).
//! Sole readings are (4,) in the corner order front_left, front_right, back_left, back_right.

use cpg_core::feedback::{DerivedForces, FeedbackGains};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::{self, arg};
use crate::errors::core_err;

/// The derived forces of the two soles' readings; readings so large that their sums overflow are refused,
/// naming the sole (`fsr_left` = [1e308] * 4 would make FL = inf, and the feed NaN).
fn soles(fsr_left: &Bound<'_, PyAny>, fsr_right: &Bound<'_, PyAny>) -> PyResult<DerivedForces> {
    let left: [f64; 4] = conv::fixed(fsr_left, "fsr_left")?;
    let right: [f64; 4] = conv::fixed(fsr_right, "fsr_right")?;
    conv::finite("fsr_left", &left)?;
    conv::finite("fsr_right", &right)?;
    let f = DerivedForces::from_soles(&left, &right);
    for (name, reading, sums) in [
        ("fsr_left", left, [f.f_l, f.f_lf, f.f_lb, f.f_ll, f.f_lr]),
        ("fsr_right", right, [f.f_r, f.f_rf, f.f_rb, f.f_rl, f.f_rr]),
    ] {
        if sums.iter().any(|s| !s.is_finite()) {
            return Err(crate::errors::invalid(format!(
                "invalid parameter `{name}` = {reading:?}: too large, the sums of its corners overflow"
            )));
        }
    }
    Ok(f)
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
    let forces = soles(fsr_left, fsr_right)?;
    let gains = FeedbackGains { k1, k2, k3 };
    gains.validate().map_err(core_err)?;
    let feed = forces.feed(&gains);
    // Finite gains times finite forces can still overflow (k1 = 1e308), or a difference of two large sums
    // (1e308 - -1e308): an error naming the pathway's gain, not an inf in the result. Feed1/2 are k1's,
    // Feed3/4 k2's, Feed5/6 k3's.
    if let Some(i) = feed.iter().position(|f| !f.is_finite()) {
        let (name, k) = [("k1", k1), ("k2", k2), ("k3", k3)][i / 2];
        return Err(crate::errors::invalid(format!(
            "invalid parameter `{name}` = {k:?}: Feed{} = {} overflows (the gain or the sole forces fsr_left, \
             fsr_right are too large)",
            i + 1,
            feed[i]
        )));
    }
    Ok(conv::pyarray1(py, feed.to_vec()))
}

/// The forces the paper names, as a dict: FL, FR (totals), FLf, FLb, FRf, FRb (front, back), FLl, FLr,
/// FRl, FRr (left, right edge), in the unit of the (4,) readings.
#[pyfunction]
fn derived_forces<'py>(
    py: Python<'py>,
    fsr_left: &Bound<'py, PyAny>,
    fsr_right: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let f = soles(fsr_left, fsr_right)?;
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
