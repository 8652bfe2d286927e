//! Checkpoints: the complete state of a [`Qea`] between generations, serialized with serde and checked on
//! the way back in.
//!
//! The state holds the options (with the seed), the bounds, the generation counter, every Q-bit angle,
//! B(t) and the history. No random-generator state is stored: every draw is a pure function of
//! (seed, generation, individual), so a restored optimizer continues exactly where the original would
//! have. f64 values survive JSON bit for bit (serde_json's `float_roundtrip`); fitness values may be
//! infinite and are written as the strings `"inf"` / `"-inf"` (`super::serde_float`).

use std::time::Instant;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::{Error, Result};

use super::encoding::Encoding;
use super::migration::Solution;
use super::optimizer::{GenerationRecord, Qea};
use super::options::QeaOptions;
use super::qbit::p_one;

/// Format tag of the serialized state; bumped when the layout changes.
const FORMAT: &str = "cpgwalk.qea/1";

/// The serialized form of a [`Qea`]; `Qea`'s own `Serialize` and `Deserialize` go through it.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct QeaState {
    format: String,
    bounds: Vec<(f64, f64)>,
    options: QeaOptions,
    generation: u64,
    evaluations: u64,
    nan_evaluations: u64,
    theta: Vec<f64>,
    best: Vec<Solution>,
    history: Vec<GenerationRecord>,
}

impl From<Qea> for QeaState {
    fn from(q: Qea) -> Self {
        QeaState {
            format: FORMAT.to_string(),
            bounds: q.encoding.bounds().to_vec(),
            options: q.options,
            generation: q.generation,
            evaluations: q.evaluations,
            nan_evaluations: q.nan_evaluations,
            theta: q.theta,
            best: q.best,
            history: q.history,
        }
    }
}

fn bad_state(field: &str, reason: impl Into<String>) -> Error {
    Error::invalid(format!("state.{field}"), "(checkpoint)", reason)
}

impl TryFrom<QeaState> for Qea {
    type Error = Error;

    /// Rebuilds an optimizer, refusing any state the optimizer itself could not have produced.
    fn try_from(s: QeaState) -> Result<Qea> {
        if s.format != FORMAT {
            return Err(bad_state("format", format!("expected {FORMAT:?}, got {:?}", s.format)));
        }
        s.options.validate()?;
        let encoding = Encoding::new(&s.bounds, s.options.bits, s.options.gray)?;
        let p = s.options.population;
        if s.theta.len() != p * encoding.qbits() {
            return Err(bad_state(
                "theta",
                format!("expected {} angles, got {}", p * encoding.qbits(), s.theta.len()),
            ));
        }
        if let Some(t) = s
            .theta
            .iter()
            .find(|t| !(0.0..=std::f64::consts::FRAC_PI_2).contains(*t))
        {
            return Err(bad_state("theta", format!("angle {t} outside [0, pi/2]")));
        }
        let expected_best = if s.generation == 0 { 0 } else { p };
        if s.best.len() != expected_best {
            return Err(bad_state(
                "best",
                format!("expected {expected_best} solutions, got {}", s.best.len()),
            ));
        }
        let max = encoding.max_code();
        for b in &s.best {
            if b.bits.len() != encoding.dimension() || b.bits.iter().any(|&w| w > max) || b.fitness.is_nan() {
                return Err(bad_state(
                    "best",
                    "a solution has the wrong length, too many bits or NaN fitness",
                ));
            }
        }
        if s.history.len() as u64 != s.generation || s.generation.checked_mul(p as u64) != Some(s.evaluations) {
            return Err(bad_state(
                "history",
                "length or evaluation count does not match the generation",
            ));
        }
        let offset = s.history.last().map_or(0.0, |h| h.wall_time_s);
        Ok(Qea {
            options: s.options,
            encoding,
            generation: s.generation,
            evaluations: s.evaluations,
            nan_evaluations: s.nan_evaluations,
            p_one: s.theta.iter().map(|&t| p_one(t)).collect(),
            theta: s.theta,
            best: s.best,
            history: s.history,
            clock_start: Instant::now(),
            clock_offset_s: offset,
        })
    }
}

impl Serialize for Qea {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        QeaState::from(self.clone()).serialize(s)
    }
}

impl<'de> Deserialize<'de> for Qea {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        Qea::try_from(QeaState::deserialize(d)?).map_err(serde::de::Error::custom)
    }
}

impl Qea {
    /// The optimizer's state as JSON, to be restored by [`Qea::from_json`]. Take it between generations
    /// (any time outside `tell`): resuming from it reproduces the uninterrupted run exactly.
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self).map_err(|e| Error::Numerical(format!("serializing the QEA state: {e}")))
    }

    /// Restores an optimizer from [`Qea::to_json`] output; the state is validated (error names the field).
    /// Wall time continues from the last history record.
    pub fn from_json(json: &str) -> Result<Qea> {
        serde_json::from_str(json).map_err(|e| Error::invalid("state_json", "(checkpoint)", e.to_string()))
    }
}
