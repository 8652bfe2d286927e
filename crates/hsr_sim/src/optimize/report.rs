//! The record of an optimization run as JSON (`best.json`): the one rendering of an [`OptimizeResult`],
//! whose names are those of the Python `OptimizeResult` record (scipy's: `x`, `fun`, `nit`, `nfev`, and
//! `stop_reason`). Non-finite numbers become `null`.

use serde_json::{Map, Value, json};

use crate::rollout::{EndReason, Metrics};

use super::driver::{OptimizeOptions, OptimizeResult};
use super::objective::{CandidateScore, END_REASONS, EpisodeScore, EpisodeStats, WalkingObjective};

/// The format tag of `best.json`.
pub const FORMAT: &str = "cpgwalk.best/3";

/// Names and values of [`Metrics`] as a JSON object.
pub fn metrics_json(values: &[f64; Metrics::LEN]) -> Value {
    Value::Object(
        Metrics::NAMES
            .iter()
            .zip(values)
            .map(|(k, v)| (k.to_string(), json!(v)))
            .collect(),
    )
}

fn episode_json(e: &EpisodeScore) -> Value {
    json!({
        "seed": e.seed,
        "fitness": e.fitness,
        "end_reason": e.end_reason.as_str(),
        "metrics": metrics_json(&e.metrics.values()),
        "error": e.error,
    })
}

/// The mean metrics of a candidate's episodes (all zero for none).
pub fn candidate_metrics(c: &CandidateScore) -> [f64; Metrics::LEN] {
    let ms: Vec<Metrics> = c.episodes.iter().map(|e| e.metrics).collect();
    Metrics::mean_values(&ms).unwrap_or([0.0; Metrics::LEN])
}

fn candidate_json(c: &CandidateScore) -> (Value, Value) {
    (
        metrics_json(&candidate_metrics(c)),
        Value::Array(c.episodes.iter().map(episode_json).collect()),
    )
}

/// The share of a candidate's episodes that fell (end reason `fall`, or `falling` with early ends).
pub fn fall_rate(c: &CandidateScore) -> f64 {
    if c.episodes.is_empty() {
        return 0.0;
    }
    let fell = c
        .episodes
        .iter()
        .filter(|e| matches!(e.end_reason, EndReason::Fall | EndReason::Falling))
        .count();
    fell as f64 / c.episodes.len() as f64
}

/// [`EpisodeStats`] as JSON: `episodes`, `simulated_s`, `full_length_s`, `saved_share`, `ends`.
pub fn stats_json(s: &EpisodeStats) -> Value {
    let ends: Map<String, Value> = END_REASONS
        .iter()
        .zip(s.ends)
        .map(|(r, n)| (r.as_str().to_string(), json!(n)))
        .collect();
    json!({
        "episodes": s.episodes,
        "simulated_s": s.simulated_s,
        "full_length_s": s.full_length_s,
        "saved_share": s.saved_share(),
        "ends": ends,
    })
}

/// The run's set-up: what, together with the code, defines its result.
pub fn settings_json(result: &OptimizeResult, objective: &WalkingObjective, options: &OptimizeOptions) -> Value {
    let w = objective.weights();
    let space = objective.space();
    let names: Vec<&str> = space.names().iter().map(|n| n.as_str()).collect();
    json!({
        "kx": w.kx,
        "ky": w.ky,
        "fall_penalty": w.fall_penalty,
        "min_speed_m_s": w.min_speed_m_s,
        "target_steps": w.target_steps,
        "names": names,
        "bounds": space.bounds(),
        "base": space.base().settings(),
        "model": objective.model().source,
        "episodes_per_candidate": objective.seeds().len(),
        "episode_seeds": objective.seeds(),
        "seed_schedule": objective.schedule().as_str(),
        "episode_options": objective.episode_options().settings(),
        "optimizer": result.optimizer,
        "optimizer_settings": result.optimizer_settings,
        "termination": options.termination,
        "rescore_top": options.rescore.as_ref().map_or(0, |r| r.top_k),
        "validator": options.rescore.as_ref().and_then(|r| r.validator.clone()),
        "rescore_episodes": options.rescore.as_ref().and_then(|r| r.episodes),
        "reevaluate": options.reevaluate.as_ref().map_or(0, |r| r.episodes),
        "reevaluate_options": options.reevaluate.as_ref().map(|r| {
            let mut e = r.episode.clone();
            e.record_links = false;
            e.settings()
        }),
        "rescore_options": options.rescore.as_ref().map(|r| {
            let mut e = r.episode.clone();
            e.record_links = false;
            e.settings()
        }),
    })
}

/// `best.json` of `result`, the outcome of optimizing `objective` with `options`.
pub fn best_json(result: &OptimizeResult, objective: &WalkingObjective, options: &OptimizeOptions) -> Value {
    let names: Vec<&str> = objective.space().names().iter().map(|n| n.as_str()).collect();
    let bounds: Map<String, Value> = names
        .iter()
        .zip(objective.space().bounds())
        .map(|(n, b)| (n.to_string(), json!([b.0, b.1])))
        .collect();
    let (metrics, episodes) = candidate_json(&result.best);
    let mut d = json!({
        "format": FORMAT,
        "params": result.params.settings(),
        "x": result.x,
        "fun": result.fitness,
        "metrics": metrics,
        "names": names,
        "bounds": bounds,
        "seed": options.seed,
        "stop_reason": result.reason.as_str(),
        "nit": result.generations,
        "nfev": result.evaluations,
        "resolution": result.resolution,
        "episodes": episodes,
        "search_stats": stats_json(&result.search_stats),
        "settings": settings_json(result, objective, options),
    });
    if let Some(me) = result.rescored.iter().find(|c| c.x == result.x) {
        let (metrics, episodes) = candidate_json(&me.score);
        let candidates: Vec<Value> = result
            .rescored
            .iter()
            .map(|c| {
                json!({
                    "x": c.x,
                    "search_fun": c.search_fitness,
                    "fun": c.score.fitness,
                    "validation_fun": c.validation.as_ref().map(|v| v.fitness),
                })
            })
            .collect();
        d["rescore"] = json!({
            "fun": me.score.fitness,
            "metrics": metrics,
            "episodes": episodes,
            "candidates": candidates,
        });
        if let Some(v) = &me.validation {
            let (metrics, episodes) = candidate_json(v);
            d["validation"] = json!({
                "engine": options.rescore.as_ref().and_then(|r| r.validator.clone()),
                "fun": v.fitness,
                "fall_rate": fall_rate(v),
                "metrics": metrics,
                "episodes": episodes,
            });
        }
    }
    if let Some(c) = &result.reevaluated {
        let (metrics, episodes) = candidate_json(c);
        d["reevaluation"] = json!({
            "fun": c.fitness,
            "fall_rate": fall_rate(c),
            "metrics": metrics,
            "episodes": episodes,
        });
    }
    d
}
