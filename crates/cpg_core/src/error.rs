//! The one error type of `cpg_core`, and the argument checks that produce it.

use std::fmt::Display;

/// Every way a `cpg_core` computation can refuse its input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A parameter is out of its valid range or not finite.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name as the user wrote it (Python keyword or field name).
        name: String,
        /// The offending value, formatted.
        value: String,
        /// What it should be.
        reason: String,
    },
    /// An array or vector has the wrong length or shape.
    #[error("wrong shape for `{name}`: expected {expected}, got {actual}")]
    Shape {
        /// The argument's name.
        name: String,
        /// The expected shape, e.g. "(6,)".
        expected: String,
        /// The shape received.
        actual: String,
    },
    /// An IK target the leg cannot reach.
    #[error("unreachable target for the {side} leg: {reason}")]
    Unreachable {
        /// "left" or "right".
        side: String,
        /// Why (distance, joint limit, ...).
        reason: String,
    },
    /// A computation produced a non-finite value.
    #[error("numerical failure: {0}")]
    Numerical(String),
}

/// `Result` with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An [`Error::InvalidParameter`] for `name` = `value`. A number longer than any integer's 20 digits
    /// and sign (Rust's `Display` gives `1e300` 301 digits) is written as [`fmt_num`] writes it, whatever the
    /// caller passed; integers, short numbers and text stay as given.
    pub fn invalid(name: impl Into<String>, value: impl Display, reason: impl Into<String>) -> Self {
        let text = value.to_string();
        let value = match text.parse::<f64>() {
            Ok(x) if text.len() > 21 => fmt_num(x),
            _ => text,
        };
        Error::InvalidParameter {
            name: name.into(),
            value,
            reason: reason.into(),
        }
    }

    /// An [`Error::Shape`] for `name`.
    pub fn shape(name: impl Into<String>, expected: impl Display, actual: impl Display) -> Self {
        Error::Shape {
            name: name.into(),
            expected: expected.to_string(),
            actual: actual.to_string(),
        }
    }
}

/// A number for an error message: as written (the shortest decimal that reads back to the same f64) where
/// its magnitude is in [1e-4, 1e6), in exponent form otherwise (`3.384732510202376e304`, not 305 digits);
/// `0`, `NaN`, `inf`, `-inf` as such. Every message that prints a computed or user-given f64 uses it.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `value` must be finite.
pub fn ensure_finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::invalid(name, fmt_num(value), "must be finite"))
    }
}

/// `value` must be finite and > 0.
pub fn ensure_positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, fmt_num(value), "must be finite and > 0"))
    }
}

/// `value` must be finite and >= 0.
pub fn ensure_non_negative(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, fmt_num(value), "must be finite and >= 0"))
    }
}

/// Every element of `values` must be finite; the error names the first bad index.
pub fn ensure_all_finite(name: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(
            format!("{name}[{i}]"),
            fmt_num(values[i]),
            "must be finite",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_argument_and_value() {
        let e = ensure_positive("tau", -1.0).unwrap_err();
        assert_eq!(e.to_string(), "invalid parameter `tau` = -1: must be finite and > 0");
        let e = ensure_all_finite("feed", &[0.0, f64::NAN]).unwrap_err();
        assert!(e.to_string().contains("`feed[1]` = NaN"));
        assert!(ensure_non_negative("x", 0.0).is_ok());
        assert!(ensure_finite("x", f64::INFINITY).is_err());
    }

    #[test]
    fn every_invalid_parameter_writes_its_number_compactly() {
        let e = Error::invalid("kx", 1e300, "must be at most 1e6");
        assert_eq!(e.to_string(), "invalid parameter `kx` = 1e300: must be at most 1e6");
        let e = Error::invalid("dt", 1e-300_f64, "too small");
        assert_eq!(e.to_string(), "invalid parameter `dt` = 1e-300: too small");
        // Integers (a u64 seed), short numbers and text stay as given.
        assert!(
            Error::invalid("steps", 12_u32, "r")
                .to_string()
                .contains("`steps` = 12:")
        );
        assert!(
            Error::invalid("seed", u64::MAX, "r")
                .to_string()
                .contains("= 18446744073709551615:")
        );
        assert!(Error::invalid("x", 0.125, "r").to_string().contains("= 0.125:"));
        assert!(
            Error::invalid("profile", "slow", "r")
                .to_string()
                .contains("`profile` = slow:")
        );
        let path = "a/very/long/path/to/a/file.json";
        assert!(Error::invalid("model", path, "r").to_string().contains(path));
    }

    #[test]
    fn numbers_are_written_compactly_and_exactly() {
        let cases = [
            (3.384732510202376e304, "3.384732510202376e304"),
            (-1e300, "-1e300"),
            (1e6, "1e6"),
            (2.5e-7, "2.5e-7"),
            (0.008, "0.008"),
            (-1.0, "-1"),
            (999999.5, "999999.5"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (x, text) in cases {
            assert_eq!(fmt_num(x), text);
            assert!(x.is_nan() || text.parse::<f64>() == Ok(x), "{text} reads back");
        }
    }
}
