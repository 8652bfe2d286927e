//! Conversions between NumPy arrays (or any array-like) and plain Rust vectors, with shape checks.
//!
//! Every input helper accepts what `numpy.asarray(x, dtype=numpy.float64)` accepts (arrays of any float or
//! int dtype, nested lists, tuples) and copies it into a row-major `Vec<f64>`, so the core crates only ever
//! see contiguous `f64` slices. Errors name the argument:
//! - a value that cannot become a float array: `TypeError` "`name` must be an array of real numbers ...";
//! - wrong number of dimensions or wrong length: `ValueError` with the core's shape message
//!   "wrong shape for `name`: expected (6,), got (5,)";
//! - complex values: `TypeError` naming the dtype;
//! - non-finite values, when the caller asks ([`finite`]): `ValueError` naming the first bad element.
//!
//! Outputs: [`pyarray1`], [`pyarray2`], [`pyarray3`] move a `Vec<f64>` into a new NumPy array without copying.
#![allow(dead_code)] // Shared by every binding file: not each helper is used by each build stage.

use cpg_core::Error;
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArray3, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::core_err;

/// A float array copied out of Python: row-major data and its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Array {
    /// The elements in C (row-major) order.
    pub data: Vec<f64>,
    /// The NumPy shape.
    pub shape: Vec<usize>,
}

/// Formats a shape the way NumPy prints it: `()`, `(6,)`, `(3, 4)`.
pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [] => "()".to_string(),
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// Shape string with `None` dimensions shown as `n`, for "expected" messages: `(n, 3)`.
fn expected_str(dims: &[Option<usize>]) -> String {
    let parts: Vec<String> = dims
        .iter()
        .map(|d| d.map_or_else(|| "n".to_string(), |d| d.to_string()))
        .collect();
    match parts.as_slice() {
        [one] => format!("({one},)"),
        _ => format!("({})", parts.join(", ")),
    }
}

/// A `ValueError` "wrong shape for `name`: expected ..., got ...".
pub fn shape_err(name: &str, expected: &str, actual: &[usize]) -> PyErr {
    core_err(Error::shape(name, expected, shape_str(actual)))
}

/// Copies any array-like of real numbers into an [`Array`] of `f64` (any number of dimensions).
///
/// Refused, naming `name`: anything NumPy does not read as numbers, and complex values (NumPy's cast would
/// drop the imaginary part with only a warning). Finiteness is each caller's check ([`finite`]), where the
/// message can name the element in the caller's terms (`x[1, a_tau]`, `joint_targets` row 3).
pub fn array(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Array> {
    let not_real =
        |detail: String| crate::errors::wrong_type(format!("`{name}` must be an array of real numbers ({detail})"));
    let np = obj.py().import("numpy")?;
    let a = np
        .call_method1("asarray", (obj,))
        .map_err(|e| not_real(e.to_string()))?;
    let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u" | "b") {
        let dtype = a.getattr("dtype")?.str()?.to_string();
        return Err(not_real(format!("got dtype {dtype}")));
    }
    let arr: PyArrayLikeDyn<'_, f64, AllowTypeChange> = a.extract().map_err(|e: PyErr| not_real(e.to_string()))?;
    let shape = arr.shape().to_vec();
    let data: Vec<f64> = arr.as_array().iter().copied().collect();
    Ok(Array { data, shape })
}

/// Copies an array-like whose shape must match `dims` (`None` = any length) into a row-major `Vec<f64>`;
/// returns the data and the actual shape.
pub fn shaped(obj: &Bound<'_, PyAny>, name: &str, dims: &[Option<usize>]) -> PyResult<(Vec<f64>, Vec<usize>)> {
    let a = array(obj, name)?;
    let ok = a.shape.len() == dims.len() && a.shape.iter().zip(dims).all(|(&s, d)| d.is_none_or(|d| d == s));
    if !ok {
        return Err(shape_err(name, &expected_str(dims), &a.shape));
    }
    Ok((a.data, a.shape))
}

/// A 1-D array-like of length `len` (any length if `None`).
pub fn vector(obj: &Bound<'_, PyAny>, name: &str, len: Option<usize>) -> PyResult<Vec<f64>> {
    Ok(shaped(obj, name, &[len])?.0)
}

/// A 1-D array-like of exactly `N` elements, as a fixed-size array.
pub fn fixed<const N: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; N]> {
    let v = vector(obj, name, Some(N))?;
    let mut out = [0.0; N];
    out.copy_from_slice(&v);
    Ok(out)
}

/// A 2-D array-like of shape `(rows, cols)` (`None` = any); returns row-major data and `[rows, cols]`.
pub fn matrix(
    obj: &Bound<'_, PyAny>,
    name: &str,
    rows: Option<usize>,
    cols: Option<usize>,
) -> PyResult<(Vec<f64>, [usize; 2])> {
    let (data, shape) = shaped(obj, name, &[rows, cols])?;
    Ok((data, [shape[0], shape[1]]))
}

/// One point `(width,)` or a batch `(n, width)`: returns row-major data, `n` (1 for a single point) and
/// whether the input was a single point (so the caller can return the same rank it received).
pub fn rows(obj: &Bound<'_, PyAny>, name: &str, width: usize) -> PyResult<(Vec<f64>, usize, bool)> {
    let a = array(obj, name)?;
    match a.shape.as_slice() {
        [w] if *w == width => Ok((a.data, 1, true)),
        [n, w] if *w == width => Ok((a.data, *n, false)),
        _ => Err(shape_err(name, &format!("({width},) or (n, {width})"), &a.shape)),
    }
}

/// A non-negative integer argument, or an `InvalidParameterError` naming it.
pub fn count(name: &str, value: i128) -> PyResult<u64> {
    u64::try_from(value)
        .map_err(|_| crate::errors::invalid(format!("invalid parameter `{name}` = {value}: must be >= 0")))
}

/// Every value must be finite: `ValueError` naming `name[i]`, the first bad element (flat index).
pub fn finite(name: &str, values: &[f64]) -> PyResult<()> {
    cpg_core::error::ensure_all_finite(name, values).map_err(core_err)
}

/// Moves `data` into a new 1-D NumPy array.
pub fn pyarray1<'py>(py: Python<'py>, data: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, data)
}

/// Moves row-major `data` into a new `(rows, cols)` NumPy array.
pub fn pyarray2<'py>(py: Python<'py>, data: Vec<f64>, rows: usize, cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_vec(py, data).reshape([rows, cols])
}

/// Moves row-major `data` into a new `(d0, d1, d2)` NumPy array.
pub fn pyarray3<'py>(py: Python<'py>, data: Vec<f64>, dims: [usize; 3]) -> PyResult<Bound<'py, PyArray3<f64>>> {
    PyArray1::from_vec(py, data).reshape(dims)
}

// --- arguments ---------------------------------------------------------------------------------------------
//
// Every typed argument of a `#[pyfunction]` / `#[pymethods]` / `#[new]` is read by [`arg`]:
// `#[pyo3(from_py_with = arg)] seed: u64`. A value of the wrong type raises `ParameterTypeError` "expected an
// int in [0, 2**64), got 'a' (str)" (a value the type cannot hold, such as -1 for a u64: `InvalidParameterError`),
// and PyO3 adds the note "while processing 'seed'", which `cpgwalk.CpgwalkError.add_note` folds into the message:
// "seed: expected an int in [0, 2**64), got 'a' (str)". The argument's name thus comes from the one place that
// knows it, the signature, and the Rust type stays the argument's own (defaults, `text_signature` unchanged).
// `&Bound<PyAny>` arguments (array-likes, names parsed later) need no `arg`: they accept every object.

/// What a value must be to convert to `Self`, for the message of one that does not: "a str", "a dict".
pub trait Expected {
    fn expected(py: Python<'_>) -> String;
}

macro_rules! expected {
    ($($t:ty => $what:expr),* $(,)?) => {
        $(impl Expected for $t {
            fn expected(_: Python<'_>) -> String {
                $what.to_string()
            }
        })*
    };
}

expected! {
    f64 => "a real number",
    bool => "a bool",
    String => "a str",
    i64 => "an int",
    i128 => "an int",
    u64 => "an int in [0, 2**64)",
    usize => "an int in [0, 2**64)",
    std::path::PathBuf => "a path (str or os.PathLike)",
    Vec<f64> => "a sequence of real numbers",
    Vec<u64> => "a sequence of ints in [0, 2**64)",
    Vec<Option<u64>> => "a sequence of ints in [0, 2**64) or None",
    Vec<String> => "a sequence of str",
    Vec<(String, (f64, f64))> => "a sequence of (name, (lo, hi)) pairs",
    Vec<(f64, f64, [f64; 3])> => "a sequence of (time, duration, (fx, fy, fz)) pushes",
    [f64; 2] => "a pair of real numbers",
}

impl<T: Expected> Expected for Option<T> {
    fn expected(py: Python<'_>) -> String {
        format!("{} or None", T::expected(py))
    }
}

/// The class's name: "a dict", "a WalkParams".
fn class_name<T: pyo3::PyTypeInfo>(py: Python<'_>) -> String {
    T::type_object(py)
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string())
}

impl<T: pyo3::PyTypeInfo> Expected for Bound<'_, T> {
    fn expected(py: Python<'_>) -> String {
        format!("a {}", class_name::<T>(py))
    }
}

impl<T: pyo3::PyTypeInfo> Expected for Py<T> {
    fn expected(py: Python<'_>) -> String {
        format!("a {}", class_name::<T>(py))
    }
}

impl<T: pyo3::PyTypeInfo> Expected for Vec<Py<T>> {
    fn expected(py: Python<'_>) -> String {
        format!("a sequence of {}", class_name::<T>(py))
    }
}

/// Reads an argument as `T` (for `#[pyo3(from_py_with = arg)]`): see the comment above [`Expected`].
pub fn arg<'py, T>(obj: &Bound<'py, PyAny>) -> PyResult<T>
where
    T: pyo3::conversion::FromPyObjectOwned<'py> + Expected,
{
    obj.extract::<T>()
        .map_err(|e| bad_arg(obj, &T::expected(obj.py()), e.into()))
}

/// The error of an argument `obj` that is not `expected` (conversion error `cause`, kept as `__cause__`):
/// `ParameterTypeError` for a type error, `InvalidParameterError` for a value the type cannot hold (an
/// overflow, a str that is not UTF-8). `BaseException`s that are not errors (a `KeyboardInterrupt` in a
/// `__float__`) pass unchanged.
pub fn bad_arg(obj: &Bound<'_, PyAny>, expected: &str, cause: PyErr) -> PyErr {
    bad_value(obj, "", expected, cause)
}

/// [`bad_arg`] with the message after `prefix`.
fn bad_value(obj: &Bound<'_, PyAny>, prefix: &str, expected: &str, cause: PyErr) -> PyErr {
    use pyo3::exceptions::{PyArithmeticError, PyException, PyValueError};
    let py = obj.py();
    if !cause.is_instance_of::<PyException>(py) {
        return cause;
    }
    let got = describe(obj);
    let err = if cause.is_instance_of::<PyValueError>(py) || cause.is_instance_of::<PyArithmeticError>(py) {
        crate::errors::invalid(format!("{prefix}expected {expected}, got {got}: {}", cause.value(py)))
    } else {
        crate::errors::wrong_type(format!("{prefix}expected {expected}, got {got}"))
    };
    err.set_cause(py, Some(cause));
    err
}

/// Longest repr a message shows; longer ones are cut with "...".
const MAX_REPR: usize = 80;

/// `obj` for a message: its repr (cut at [`MAX_REPR`] characters) and its type, "0.0 (float)".
pub fn describe(obj: &Bound<'_, PyAny>) -> String {
    let repr = obj.repr().map_or_else(|_| "<no repr>".to_string(), |r| r.to_string());
    let repr = if repr.chars().count() > MAX_REPR {
        format!("{}...", repr.chars().take(MAX_REPR - 3).collect::<String>())
    } else {
        repr
    };
    let ty = obj
        .get_type()
        .fully_qualified_name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string());
    format!("{repr} ({ty})")
}

/// `obj` must be callable: a `ParameterTypeError` "name: expected a callable, got 3 (int)" otherwise (checked
/// before any work, not when the first call fails).
pub fn callable(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<()> {
    if obj.is_callable() {
        Ok(())
    } else {
        Err(crate::errors::wrong_type(format!(
            "{name}: expected a callable, got {}",
            describe(obj)
        )))
    }
}

/// Reads `obj`, the value of an option or field called `name` (not a function argument, so PyO3 adds no
/// note): "name: expected a real number, got 'a' (str)".
pub fn named<'py, T>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<T>
where
    T: pyo3::conversion::FromPyObjectOwned<'py> + Expected,
{
    obj.extract::<T>()
        .map_err(|e| bad_value(obj, &format!("{name}: "), &T::expected(obj.py()), e.into()))
}

/// A JSON value as the Python object `json.loads` would give.
pub(crate) fn json_to_py(py: Python<'_>, v: &serde_json::Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        serde_json::Value::Null => py.None(),
        serde_json::Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any().unbind(),
        serde_json::Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
            (Some(u), _, _) => u.into_pyobject(py)?.into_any().unbind(),
            (_, Some(i), _) => i.into_pyobject(py)?.into_any().unbind(),
            (_, _, f) => f.unwrap_or(f64::NAN).into_pyobject(py)?.into_any().unbind(),
        },
        serde_json::Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        serde_json::Value::Array(a) => {
            let items = a.iter().map(|x| json_to_py(py, x)).collect::<PyResult<Vec<_>>>()?;
            pyo3::types::PyList::new(py, items)?.into_any().unbind()
        }
        serde_json::Value::Object(m) => {
            let d = pyo3::types::PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}
