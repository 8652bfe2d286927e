//! A Python optimizer behind the driver's seam (`hsr_sim::optimize::AskTell`): any object with `ask()` and
//! `tell(x, fitness)` (the protocol of `cpgwalk.optimizers`), called with the GIL taken for the call only.
//!
//! Its state in a checkpoint is the object pickled (base64 text in the checkpoint's JSON): the built-in
//! optimizers own their random state, so the unpickled object continues exactly. A checkpoint, like any
//! pickle, runs code when loaded: resume only checkpoints you wrote.

use hsr_sim::optimize::AskTell;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use serde_json::Value;

use crate::conv;

/// A Python ask/tell object as an `AskTell`.
pub struct PyAskTell {
    object: Py<PyAny>,
    name: String,
    dimension: usize,
    /// The exception a call raised (other than Ctrl-C), re-raised by the binding once the run has ended.
    pub error: Option<PyErr>,
}

/// The name an optimizer object goes by: its `name` attribute (a str), else its class name.
fn name_of(object: &Bound<'_, PyAny>) -> PyResult<String> {
    match object.getattr("name") {
        Ok(n) => n.extract::<String>().map_err(|_| {
            crate::errors::wrong_type(format!("optimizer.name: expected a str, got {}", conv::describe(&n)))
        }),
        Err(_) => Ok(object.get_type().name()?.to_string()),
    }
}

/// `object` must have callable `ask` and `tell`: a `ParameterTypeError` naming `optimizer` otherwise.
fn check(object: &Bound<'_, PyAny>) -> PyResult<()> {
    for method in ["ask", "tell"] {
        if !object.getattr(method).is_ok_and(|m| m.is_callable()) {
            return Err(crate::errors::wrong_type(format!(
                "optimizer: expected a name or an object with ask() and tell(x, fitness), got {} (no {method}())",
                conv::describe(object)
            )));
        }
    }
    Ok(())
}

impl PyAskTell {
    /// Wraps `object` for a search space of `dimension` parameters (checked: it has `ask` and `tell`).
    pub fn new(object: &Bound<'_, PyAny>, dimension: usize) -> PyResult<Self> {
        check(object)?;
        Ok(PyAskTell {
            object: object.clone().unbind(),
            name: name_of(object)?,
            dimension,
            error: None,
        })
    }

    /// Calls the object's `setup(bounds, seed)` if it has one (a fresh run; a resumed run restores instead):
    /// `bounds` as a float64 array (D, 2) in vector units.
    pub fn setup(&self, py: Python<'_>, bounds: &[(f64, f64)], seed: u64) -> PyResult<()> {
        let object = self.object.bind(py);
        if let Ok(setup) = object.getattr("setup") {
            let flat: Vec<f64> = bounds.iter().flat_map(|&(lo, hi)| [lo, hi]).collect();
            setup.call1((conv::pyarray2(py, flat, bounds.len(), 2)?, seed))?;
        }
        Ok(())
    }

    /// `hsr_sim`'s error for a Python exception from `method`: Ctrl-C becomes `Interrupted` (the driver
    /// stops cleanly), anything else is kept to be re-raised and named in the driver's error.
    fn failed(&mut self, py: Python<'_>, method: &str, e: PyErr) -> hsr_sim::Error {
        if e.is_instance_of::<PyKeyboardInterrupt>(py) {
            return hsr_sim::Error::Interrupted;
        }
        let message = format!("{method} raised {e}");
        self.error = Some(e);
        hsr_sim::Error::invalid("optimizer", &self.name, message)
    }

    fn call<T>(
        &mut self,
        method: &str,
        f: impl FnOnce(Python<'_>, &Bound<'_, PyAny>) -> PyResult<T>,
    ) -> hsr_sim::Result<T> {
        Python::attach(|py| {
            let object = self.object.clone_ref(py);
            f(py, object.bind(py)).map_err(|e| self.failed(py, method, e))
        })
    }
}

impl AskTell for PyAskTell {
    fn name(&self) -> String {
        self.name.clone()
    }

    /// `settings()` of the object (JSON-able), or null if it has none.
    fn settings(&self) -> hsr_sim::Result<Value> {
        let text: Option<String> = Python::attach(|py| {
            let object = self.object.bind(py);
            let Ok(settings) = object.getattr("settings") else {
                return Ok(None);
            };
            let value = settings.call0()?;
            let json = py.import("json")?;
            let kwargs = pyo3::types::PyDict::new(py);
            kwargs.set_item("sort_keys", true)?;
            kwargs.set_item("allow_nan", false)?;
            json.call_method("dumps", (value,), Some(&kwargs))?.extract().map(Some)
        })
        .map_err(|e: PyErr| {
            hsr_sim::Error::invalid(
                "optimizer",
                &self.name,
                format!("settings() must return a JSON-able dict: {e}"),
            )
        })?;
        match text {
            None => Ok(Value::Null),
            Some(t) => {
                serde_json::from_str(&t).map_err(|e| hsr_sim::Error::invalid("optimizer", &self.name, e.to_string()))
            }
        }
    }

    fn ask(&mut self) -> hsr_sim::Result<Vec<Vec<f64>>> {
        let dimension = self.dimension;
        let (data, rows) = self.call("ask()", |_, object| {
            let x = object.call_method0("ask")?;
            let (data, [rows, _]) = conv::matrix(&x, "optimizer.ask()", None, Some(dimension))?;
            Ok((data, rows))
        })?;
        Ok(data.chunks(dimension.max(1)).take(rows).map(<[f64]>::to_vec).collect())
    }

    fn tell(&mut self, xs: &[Vec<f64>], fitness: &[f64]) -> hsr_sim::Result<()> {
        let dimension = self.dimension;
        self.call("tell()", |py, object| {
            let data: Vec<f64> = xs.iter().flatten().copied().collect();
            let x = conv::pyarray2(py, data, xs.len(), dimension)?;
            object.call_method1("tell", (x, conv::pyarray1(py, fitness.to_vec())))?;
            Ok(())
        })
    }

    /// The object pickled, as base64 text.
    fn state(&self) -> hsr_sim::Result<Value> {
        Python::attach(|py| -> PyResult<String> {
            let pickled = py.import("pickle")?.call_method1("dumps", (self.object.bind(py),))?;
            py.import("base64")?
                .call_method1("b64encode", (pickled,))?
                .call_method1("decode", ("ascii",))?
                .extract()
        })
        .map(Value::String)
        .map_err(|e| {
            hsr_sim::Error::invalid(
                "checkpoint",
                &self.name,
                format!("the optimizer cannot be pickled, so it cannot be checkpointed: {e}"),
            )
        })
    }

    fn restore(&mut self, state: Value) -> hsr_sim::Result<()> {
        let Value::String(text) = state else {
            return Err(hsr_sim::Error::invalid(
                "resume",
                &self.name,
                "the checkpoint's optimizer state is not a pickled Python optimizer",
            ));
        };
        let object = Python::attach(|py| -> PyResult<Py<PyAny>> {
            let pickled = py.import("base64")?.call_method1("b64decode", (text,))?;
            let object = py.import("pickle")?.call_method1("loads", (pickled,))?;
            check(&object)?;
            Ok(object.unbind())
        })
        .map_err(|e| hsr_sim::Error::invalid("resume", &self.name, format!("cannot restore the optimizer: {e}")))?;
        self.object = object;
        Ok(())
    }
}
