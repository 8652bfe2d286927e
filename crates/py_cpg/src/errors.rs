//! Mapping of the core crates' errors to the exceptions of `cpgwalk.exceptions`.
//!
//! Every exception the extension raises is a `cpgwalk.CpgwalkError`; each also subclasses the built-in a
//! Python user expects (`InvalidParameterError` is a `ValueError`, `ParameterTypeError` a `TypeError`, ...).
//! The classes are defined once, in Python (`python/cpgwalk/exceptions.py`), and imported here on first use.
//! Guide: add a variant to the core `Error`, map it in [`core_err`] or [`sim_err`], then use `?`.

use pyo3::import_exception;
use pyo3::prelude::*;

import_exception!(cpgwalk.exceptions, CpgwalkError);
import_exception!(cpgwalk.exceptions, InvalidParameterError);
import_exception!(cpgwalk.exceptions, ParameterTypeError);
import_exception!(cpgwalk.exceptions, UnreachableError);
import_exception!(cpgwalk.exceptions, ModelError);
import_exception!(cpgwalk.exceptions, MissingFileError);
import_exception!(cpgwalk.exceptions, FileError);
import_exception!(cpgwalk.exceptions, SimulationError);

/// An `InvalidParameterError` (a `ValueError`) with `message`.
pub fn invalid(message: impl Into<String>) -> PyErr {
    InvalidParameterError::new_err(message.into())
}

/// A `ParameterTypeError` (a `TypeError`) with `message`.
pub fn wrong_type(message: impl Into<String>) -> PyErr {
    ParameterTypeError::new_err(message.into())
}

/// Converts a `cpg_core` error into the matching Python exception.
pub fn core_err(e: cpg_core::Error) -> PyErr {
    use cpg_core::Error as E;
    match e {
        E::InvalidParameter { .. } | E::Shape { .. } => invalid(e.to_string()),
        E::Unreachable { .. } => UnreachableError::new_err(e.to_string()),
        E::Numerical(_) => SimulationError::new_err(e.to_string()),
    }
}

/// Converts an `hsr_sim` error into the matching Python exception.
pub fn sim_err(e: hsr_sim::Error) -> PyErr {
    use hsr_sim::Error as E;
    match e {
        E::File { not_found: true, .. } => MissingFileError::new_err(e.to_string()),
        E::File { .. } => FileError::new_err(e.to_string()),
        E::Read { .. } | E::MissingJoint(_) | E::MissingSensor(_) | E::InvalidModel { .. } => {
            ModelError::new_err(e.to_string())
        }
        E::Evaluation(_) => SimulationError::new_err(e.to_string()),
        E::Core(c) => core_err(c),
    }
}
