//! The walking objective (`hsr_sim::optimize::WalkingObjective`) built from Python arguments: one builder
//! for the optimization (`optimize_walk`), the objective on a batch of vectors (`walking_objective`) and the
//! workers that rebuild the driver's objective (`score_episodes`), so all three agree.

use cpg_core::fitness::FitnessWeights;
use hsr_sim::optimize::{DEFAULT_PARAMS, ParamName, SearchSpace, WalkingObjective, resolve_bounds};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::count;
use crate::errors::{OPTION_NAMES, sim_err, sim_renamed};
use crate::model::{PyModel, model_arg};
use crate::options::options_from;
use crate::params::PyWalkParams;

fn names_from(names: Option<Vec<String>>) -> PyResult<Vec<ParamName>> {
    match names {
        None => Ok(DEFAULT_PARAMS.to_vec()),
        Some(v) => v.iter().map(|s| s.parse::<ParamName>().map_err(sim_err)).collect(),
    }
}

/// Bounds for `names` from `(name, (lo, hi))` overrides.
fn bounds_from(names: &[ParamName], overrides: Option<Vec<(String, (f64, f64))>>) -> PyResult<Vec<(f64, f64)>> {
    let mut parsed = Vec::new();
    for (key, (lo, hi)) in overrides.unwrap_or_default() {
        let n: ParamName = key.parse().map_err(|_| {
            sim_err(hsr_sim::Error::invalid(
                "bounds",
                format!("{key:?}"),
                "unknown parameter name",
            ))
        })?;
        parsed.push((n, (lo, hi)));
    }
    resolve_bounds(names, &parsed).map_err(sim_err)
}

/// The objective every entry point builds the same way.
#[allow(clippy::too_many_arguments)]
pub(crate) fn objective_from(
    params: Option<&Bound<'_, PyWalkParams>>,
    options: &Bound<'_, PyDict>,
    names: Option<Vec<String>>,
    bounds: Option<Vec<(String, (f64, f64))>>,
    kx: Option<f64>,
    ky: Option<f64>,
    fall_penalty: Option<f64>,
    episodes_per_candidate: Option<i128>,
    seed: i128,
    model: Option<&Bound<'_, PyModel>>,
) -> PyResult<WalkingObjective> {
    let base = params.map_or_else(hsr_sim::params::WalkParams::default, |p| p.get().inner);
    let episode = options_from(options)?;
    let names = names_from(names)?;
    let bounds = bounds_from(&names, bounds)?;
    let model = model_arg(model);
    let space = SearchSpace::new(base, names, bounds, &model).map_err(sim_err)?;
    let defaults = FitnessWeights::default();
    let weights = FitnessWeights {
        kx: kx.unwrap_or(defaults.kx),
        ky: ky.unwrap_or(defaults.ky),
        fall_penalty: fall_penalty.unwrap_or(defaults.fall_penalty),
        ..defaults
    };
    let k = count("episodes_per_candidate", episodes_per_candidate.unwrap_or(1))? as usize;
    WalkingObjective::new(model, space, weights, episode, k, count("seed", seed)?)
        .map_err(|e| sim_err(sim_renamed(e, &OPTION_NAMES)))
}
