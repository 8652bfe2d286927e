//! The set-up a worker needs to score episodes of a [`WalkingObjective`] exactly as the driver would: one
//! record, sent as JSON (floats round-trip exactly), so adding a field is one edit here.

use serde::{Deserialize, Serialize};

use super::WalkingObjective;
use crate::error::{Error, Result};

/// The layout of an [`ObjectiveSetup`], its `format` tag: a worker refuses a set-up of another layout.
pub const SETUP_FORMAT: &str = "cpgwalk.objective-setup/1";

/// What a worker rebuilds the driver's objective from (on its own copy of the model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectiveSetup {
    /// [`SETUP_FORMAT`].
    pub format: String,
    /// The model's source (a URDF path, absolute if it is a file, or `builtin:hsr9`): what a worker loads.
    pub model: String,
    /// The driver's model fingerprint: a worker whose model differs refuses to score.
    pub model_fingerprint: String,
    /// The base parameters, [`crate::params::WalkParams::settings`].
    pub params: serde_json::Value,
    /// The optimized parameter names, in the candidate vector's order.
    pub names: Vec<String>,
    /// Their bounds, in the vector's units.
    pub bounds: Vec<(f64, f64)>,
    /// Fitness weight kx.
    pub kx: f64,
    /// Fitness weight ky.
    pub ky: f64,
    /// Fitness fall penalty BP.
    pub fall_penalty: f64,
    /// The episode options, [`crate::options::EpisodeOptions::settings`] without the unset (null) ones.
    pub options: serde_json::Map<String, serde_json::Value>,
}

impl ObjectiveSetup {
    /// The set-up of `objective`.
    pub fn of(objective: &WalkingObjective) -> Self {
        let w = objective.weights();
        let space = objective.space();
        let source = &objective.model().source;
        let path = std::path::Path::new(source);
        // Workers in another working directory find a file by its absolute path.
        let model = if !source.starts_with('<') && path.exists() {
            std::path::absolute(path).map_or_else(|_| source.clone(), |p| p.display().to_string())
        } else {
            source.clone()
        };
        ObjectiveSetup {
            format: SETUP_FORMAT.to_string(),
            model,
            model_fingerprint: objective.model().fingerprint.clone(),
            params: space.base().settings(),
            names: space.names().iter().map(|n| n.as_str().to_string()).collect(),
            bounds: space.bounds().to_vec(),
            kx: w.kx,
            ky: w.ky,
            fall_penalty: w.fall_penalty,
            options: objective
                .episode_options()
                .settings()
                .into_iter()
                .filter(|(_, v)| !v.is_null())
                .collect(),
        }
    }

    /// The record as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a set-up of finite numbers and strings serializes")
    }

    /// The record of [`Self::to_json`]; errors name `setup`: not JSON, another `format`, a missing or
    /// unknown field.
    pub fn from_json(text: &str) -> Result<Self> {
        let bad = |why: String| Error::invalid("setup", "<the driver's set-up>", why);
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {e}")))?;
        let format = v.get("format").and_then(|f| f.as_str()).unwrap_or("none");
        if format != SETUP_FORMAT {
            return Err(bad(format!(
                "format {format:?}, this worker reads {SETUP_FORMAT:?} (driver and workers must run the same cpgwalk)"
            )));
        }
        serde_json::from_value(v).map_err(|e| bad(format!("not an objective set-up: {e}")))
    }
}
