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
        E::Interrupted => pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string()),
        E::Core(c) => core_err(c),
    }
}

/// `e` with the parameter the core calls `from` (or an element of it, `from[3]`) called `to`, the name the
/// caller wrote: the core names its own fields (`preset`, `ground_friction`), the binding knows the Python
/// argument or option (`name`, `friction`).
pub fn renamed(e: cpg_core::Error, from: &str, to: &str) -> cpg_core::Error {
    use cpg_core::Error as E;
    let rename = |name: String| match name.strip_prefix(from) {
        Some(rest) if rest.is_empty() || rest.starts_with('[') => format!("{to}{rest}"),
        _ => name,
    };
    match e {
        E::InvalidParameter { name, value, reason } => E::InvalidParameter {
            name: rename(name),
            value,
            reason,
        },
        E::Shape { name, expected, actual } => E::Shape {
            name: rename(name),
            expected,
            actual,
        },
        other => other,
    }
}

/// [`renamed`] for an `hsr_sim` error, each `(from, to)` pair of `names` in turn.
pub fn sim_renamed(e: hsr_sim::Error, names: &[(&str, &str)]) -> hsr_sim::Error {
    match e {
        hsr_sim::Error::Core(c) => hsr_sim::Error::Core(names.iter().fold(c, |c, (from, to)| renamed(c, from, to))),
        other => other,
    }
}

/// The episode and simulation options whose core field has another name than the option.
pub const OPTION_NAMES: [(&str, &str); 3] = [
    ("ground_friction", "friction"),
    ("touchdown.min_swing", "min_swing"),
    ("touchdown", "touchdown_on/touchdown_off"),
];

/// [`sim_err`] of an error about the file or text given as the argument `name`: the message starts with
/// the argument, "urdf: cannot open `robot.urdf`: No such file ..." (other errors name their parameter).
pub fn sim_err_for(name: &str, e: hsr_sim::Error) -> PyErr {
    use hsr_sim::Error as E;
    let message = format!("{name}: {e}");
    match e {
        E::File { not_found: true, .. } => MissingFileError::new_err(message),
        E::File { .. } => FileError::new_err(message),
        E::Read { .. } | E::MissingJoint(_) | E::MissingSensor(_) | E::InvalidModel { .. } => {
            ModelError::new_err(message)
        }
        other => sim_err(other),
    }
}
