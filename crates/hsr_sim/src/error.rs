//! The one error type of `hsr_sim`.
//!
//! A model is refused when it cannot be simulated as the controller assumes (a missing joint or sensor,
//! a number that is not physical, a chain that the leg IK does not describe); parameters are refused
//! when they are out of range. Every message names what is wrong and, where there is one, the value.

/// Every way `hsr_sim` can refuse its input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A model or config file could not be opened or read.
    #[error("cannot open `{path}`: {reason}")]
    File {
        /// The file.
        path: String,
        /// The operating system's message.
        reason: String,
        /// True if the file does not exist.
        not_found: bool,
    },
    /// The URDF (or the servo config) could not be parsed.
    #[error("cannot read model `{path}`: {reason}")]
    Read {
        /// The file (or `<string>` for in-memory text).
        path: String,
        /// The parser's or the file system's message.
        reason: String,
    },
    /// A joint the controller drives is missing from the model.
    #[error(
        "model has no joint `{0}` (the 12 leg joints are l_/r_ + hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll)"
    )]
    MissingJoint(String),
    /// A sole force sensor is missing from the model.
    #[error("model has no sole sensor `{0}` (a collision element of that name on the foot link)")]
    MissingSensor(String),
    /// The model holds a value that cannot be simulated (negative mass, NaN, a non-positive-definite
    /// inertia, a broken kinematic tree, an axis the leg IK does not assume, ...).
    #[error("invalid model: {what}: {reason}")]
    InvalidModel {
        /// The element, e.g. "link `l_shank` mass".
        what: String,
        /// What is wrong with it.
        reason: String,
    },
    /// Episodes simulated elsewhere (an [`crate::optimize::EpisodeEvaluator`]: processes, Ray actors)
    /// could not be scored: a worker failed, or answered something that is not a score.
    #[error("episode evaluation failed: {0}")]
    Evaluation(String),
    /// The run was interrupted (Ctrl-C) while the optimizer was asking or being told: the driver ends the
    /// run with the best so far, as for its stop flag.
    #[error("interrupted")]
    Interrupted,
    /// A parameter is out of its valid range or not finite (from this crate or from `cpg_core`).
    #[error(transparent)]
    Core(#[from] cpg_core::Error),
}

/// `Result` with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An [`Error::InvalidModel`].
    pub fn model(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidModel {
            what: what.into(),
            reason: reason.into(),
        }
    }

    /// An invalid-parameter error (a [`cpg_core::Error::InvalidParameter`]) for `name` = `value`.
    pub fn invalid(name: impl Into<String>, value: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        Error::Core(cpg_core::Error::invalid(name, value, reason))
    }
}

impl Error {
    /// An [`Error::File`] from an I/O error on `path`.
    pub fn file(path: &std::path::Path, e: &std::io::Error) -> Self {
        Error::File {
            path: path.display().to_string(),
            reason: e.to_string(),
            not_found: e.kind() == std::io::ErrorKind::NotFound,
        }
    }
}

/// `value` must be finite and > 0.
pub fn ensure_positive(name: &str, value: f64) -> Result<f64> {
    Ok(cpg_core::error::ensure_positive(name, value)?)
}

/// `value` must be finite and >= 0.
pub fn ensure_non_negative(name: &str, value: f64) -> Result<f64> {
    Ok(cpg_core::error::ensure_non_negative(name, value)?)
}

/// `value` must be finite.
pub fn ensure_finite(name: &str, value: f64) -> Result<f64> {
    Ok(cpg_core::error::ensure_finite(name, value)?)
}
