//! Episodes of the walking optimization simulated outside this process: the driver side
//! ([`PyEvaluator`], an `hsr_sim::optimize::EpisodeEvaluator` that hands each batch to a Python callable:
//! `cpgwalk.parallel`'s executors and Ray actors) and the worker side ([`score_episodes`]).
//!
//! The wire format is plain Python data, so any `concurrent.futures` executor or Ray can carry it: the
//! objective's set-up as the JSON text of one record, `hsr_sim::optimize::ObjectiveSetup` (the model's
//! source and fingerprint, base parameters, names, bounds, weights, episode options), candidates as a float64 array and seeds as
//! integers one way; fitness, end reasons, ticks, metrics and errors back. Floats travel as float64, so a
//! worker's scores are the driver's, bit for bit.

use cpg_core::qea::thread_pool;
use hsr_sim::optimize::{EpisodeEvaluator, EpisodeScore, ObjectiveSetup, PoolEvaluator, WalkingObjective};
use hsr_sim::rollout::{EndReason, Metrics};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::conv::count;
use crate::conv::json_to_py;
use crate::conv::{self, arg};
use crate::errors::{ModelError, core_err, sim_err};
use crate::model::PyModel;
use crate::objective::objective_from;
use crate::params::PyWalkParams;

/// The set-up a worker needs to score episodes of `objective` exactly as the driver would: the JSON of
/// `hsr_sim::optimize::ObjectiveSetup`.
pub fn setup_json(objective: &WalkingObjective) -> String {
    ObjectiveSetup::of(objective).to_json()
}

/// Hands every batch of episodes to a Python callable `evaluate(setup, x, seeds) -> dict` (see
/// [`score_episodes`] for both sides of the call). The GIL is taken for the call only.
pub struct PyEvaluator {
    callable: Py<PyAny>,
    /// The exception the callable raised, re-raised by the binding once the run has ended.
    pub error: Option<PyErr>,
}

impl PyEvaluator {
    pub fn new(callable: Py<PyAny>) -> Self {
        PyEvaluator { callable, error: None }
    }

    fn call(
        &self,
        py: Python<'_>,
        objective: &WalkingObjective,
        jobs: &[(&[f64], u64)],
    ) -> PyResult<Vec<EpisodeScore>> {
        let dim = objective.space().dimension();
        let data: Vec<f64> = jobs.iter().flat_map(|(x, _)| x.iter().copied()).collect();
        let x = conv::pyarray2(py, data, jobs.len(), dim)?;
        let seeds: Vec<u64> = jobs.iter().map(|&(_, s)| s).collect();
        let setup = setup_json(objective);
        let out = self.callable.bind(py).call1((setup, x, seeds.clone()))?;
        scores_from(&out, &seeds)
    }
}

impl EpisodeEvaluator for PyEvaluator {
    fn score_episodes(
        &mut self,
        objective: &WalkingObjective,
        jobs: &[(&[f64], u64)],
    ) -> hsr_sim::Result<Vec<EpisodeScore>> {
        let r = Python::attach(|py| self.call(py, objective, jobs));
        r.map_err(|e| {
            let message = e.to_string();
            self.error = Some(e);
            hsr_sim::Error::Evaluation(message)
        })
    }
}

/// The scores of a worker's answer (a dict of [`score_episodes`]), one per seed, checked.
fn scores_from(out: &Bound<'_, PyAny>, seeds: &[u64]) -> PyResult<Vec<EpisodeScore>> {
    let n = seeds.len();
    let bad = |what: &str| sim_err(hsr_sim::Error::Evaluation(format!("a worker answered {what}")));
    let get = |key: &str| -> PyResult<Bound<'_, PyAny>> {
        out.get_item(key)
            .map_err(|_| {
                bad(&format!(
                    "without `{key}` (expected the dict of cpgwalk._core.score_episodes)"
                ))
            })?
            .call_method0("tolist")
            .or_else(|_| out.get_item(key))
    };
    let fitness: Vec<f64> = get("fitness")?.extract()?;
    let ticks: Vec<u64> = get("ticks")?.extract()?;
    let metrics: Vec<Vec<f64>> = get("metrics")?.extract()?;
    let ends: Vec<String> = out.get_item("end_reason")?.extract()?;
    let errors: Vec<Option<String>> = out.get_item("error")?.extract()?;
    let answered: Vec<u64> = get("seed")?.extract()?;
    if [fitness.len(), ticks.len(), metrics.len(), ends.len(), errors.len()] != [n; 5] || answered != seeds {
        return Err(bad(&format!("for other episodes than the {n} it was sent")));
    }
    (0..n)
        .map(|i| {
            let values: [f64; Metrics::LEN] = metrics[i]
                .as_slice()
                .try_into()
                .map_err(|_| bad(&format!("{} metrics instead of {}", metrics[i].len(), Metrics::LEN)))?;
            Ok(EpisodeScore {
                seed: seeds[i],
                fitness: fitness[i],
                end_reason: EndReason::parse(&ends[i]).ok_or_else(|| bad(&format!("end reason {:?}", ends[i])))?,
                metrics: Metrics::from_values(&values).map_err(sim_err)?,
                error: errors[i].clone(),
                ticks: ticks[i],
            })
        })
        .collect()
}

/// The objective a worker rebuilds from the driver's set-up ([`setup_json`]), on its own `model` (checked
/// against the driver's fingerprint, `Model.fingerprint`).
fn objective_of(setup: &ObjectiveSetup, model: &Bound<'_, PyModel>) -> PyResult<WalkingObjective> {
    let py = model.py();
    if model.get().inner.fingerprint != setup.model_fingerprint {
        return Err(ModelError::new_err(format!(
            "the worker's model (from {:?}) differs from the driver's ({:?}): workers must load the same URDF and \
             servo config",
            model.get().inner.source,
            setup.model
        )));
    }
    let params = py
        .get_type::<PyWalkParams>()
        .call_method1("from_dict", (json_to_py(py, &setup.params)?,))?;
    let params = params.cast::<PyWalkParams>()?;
    let options = PyDict::new(py);
    for (k, v) in &setup.options {
        options.set_item(k, json_to_py(py, v)?)?;
    }
    let bounds = setup.names.iter().cloned().zip(setup.bounds.iter().copied()).collect();
    objective_from(
        Some(params),
        &options,
        Some(setup.names.clone()),
        Some(bounds),
        Some(setup.kx),
        Some(setup.ky),
        Some(setup.fall_penalty),
        Some(1),
        0,
        Some(model),
    )
}

/// The model source of a driver's set-up (what a worker loads, `cpgwalk.parallel.worker_model`).
///
/// Raises:
///     InvalidParameterError: `setup` is not a set-up of this cpgwalk.
#[pyfunction]
fn setup_model_source(#[pyo3(from_py_with = arg)] setup: String) -> PyResult<String> {
    Ok(ObjectiveSetup::from_json(&setup).map_err(sim_err)?.model)
}

/// Worker side of `cpgwalk.parallel`: scores row `i` of `x` (n, D) on `seeds[i]` with the objective of
/// the driver's `setup` on the worker's `model` (checked against the setup's fingerprint), with the GIL
/// released and `threads` threads (`None` = 1: a worker is one core). Returns a dict of `seed`,
/// `fitness` (n,), `end_reason` (n strings), `ticks` (n,), `metrics` (n, M) in `Metrics.keys()` order
/// and `error` (n, None or the message of an episode that could not be simulated).
#[pyfunction]
#[pyo3(signature = (setup, x, seeds, model, threads = None))]
fn score_episodes<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg)] setup: String,
    x: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = arg)] seeds: Vec<u64>,
    #[pyo3(from_py_with = arg)] model: Bound<'py, PyModel>,
    #[pyo3(from_py_with = arg)] threads: Option<i128>,
) -> PyResult<Bound<'py, PyDict>> {
    let setup = ObjectiveSetup::from_json(&setup).map_err(sim_err)?;
    let objective = objective_of(&setup, &model)?;
    let dim = objective.space().dimension();
    let (data, [rows, _]) = conv::matrix(x, "x", Some(seeds.len()), Some(dim))?;
    let xs: Vec<&[f64]> = data.chunks(dim.max(1)).take(rows).collect();
    for (i, row) in xs.iter().enumerate() {
        objective.space().check(row, i).map_err(sim_err)?;
    }
    let jobs: Vec<(&[f64], u64)> = xs.into_iter().zip(seeds.iter().copied()).collect();
    let threads = count("threads", threads.unwrap_or(1))? as usize;
    let pool = thread_pool(Some(threads)).map_err(core_err)?;
    let scores = py
        .detach(|| PoolEvaluator(&pool).score_episodes(&objective, &jobs))
        .map_err(sim_err)?;
    let d = PyDict::new(py);
    d.set_item("seed", seeds)?;
    d.set_item(
        "fitness",
        conv::pyarray1(py, scores.iter().map(|s| s.fitness).collect()),
    )?;
    d.set_item(
        "end_reason",
        PyList::new(py, scores.iter().map(|s| s.end_reason.as_str()))?,
    )?;
    d.set_item("ticks", scores.iter().map(|s| s.ticks).collect::<Vec<_>>())?;
    let m: Vec<f64> = scores.iter().flat_map(|s| s.metrics.values()).collect();
    d.set_item("metrics", conv::pyarray2(py, m, scores.len(), Metrics::LEN)?)?;
    d.set_item("error", scores.iter().map(|s| s.error.clone()).collect::<Vec<_>>())?;
    Ok(d)
}

/// What another physics engine needs to score candidate `x` (one row, vector units: cm for ax, ay, az, zc) of
/// the driver's `setup` as the driver would: its walking parameters and the episode options (a dict of
/// `EpisodeOptions` fields), on the worker's `model` (checked against the setup's fingerprint).
///
/// Raises:
///     InvalidParameterError: `x` outside the setup's bounds, or not a setup of this cpgwalk.
///     ModelError: the worker's model differs from the driver's.
#[pyfunction]
fn setup_candidate<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg)] setup: String,
    #[pyo3(from_py_with = arg)] x: Vec<f64>,
    #[pyo3(from_py_with = arg)] model: Bound<'py, PyModel>,
) -> PyResult<(PyWalkParams, Bound<'py, PyDict>)> {
    let setup = ObjectiveSetup::from_json(&setup).map_err(sim_err)?;
    let objective = objective_of(&setup, &model)?;
    objective.space().check(&x, 0).map_err(sim_err)?;
    let options = PyDict::new(py);
    for (k, v) in &setup.options {
        options.set_item(k, json_to_py(py, v)?)?;
    }
    Ok((PyWalkParams::from(objective.space().params(&x)), options))
}

/// Eq. (15) of one episode under the driver's `setup` weights, from its end reason and metrics (an episode
/// simulated elsewhere, e.g. in MuJoCo, judged by `EpisodeJudge`): the same `cpg_core::fitness` as the
/// driver's own episodes (`model`: the worker's, checked against the setup's fingerprint).
///
/// Raises:
///     InvalidParameterError: an unknown end reason, or not a setup of this cpgwalk.
#[pyfunction]
fn setup_fitness(
    #[pyo3(from_py_with = arg)] setup: String,
    #[pyo3(from_py_with = arg)] end_reason: String,
    #[pyo3(from_py_with = arg)] metrics: Bound<'_, crate::records::PyMetrics>,
    #[pyo3(from_py_with = arg)] model: Bound<'_, PyModel>,
) -> PyResult<f64> {
    let setup = ObjectiveSetup::from_json(&setup).map_err(sim_err)?;
    let objective = objective_of(&setup, &model)?;
    let end = EndReason::parse(&end_reason).ok_or_else(|| {
        crate::errors::invalid(format!(
            "invalid parameter `end_reason` = {end_reason:?}: not an end reason of an episode"
        ))
    })?;
    let metrics = metrics.get();
    let m = |k: &str| metrics.value(k).unwrap_or(0.0);
    let outcome = cpg_core::fitness::EpisodeOutcome {
        t1_s: m("T1"),
        distance_m: m("distance"),
        perr_abs_sum_m: m("perr_sum"),
        steps: m("steps") as u32,
        fell: matches!(end, EndReason::Fall | EndReason::Falling),
        numerical_failure: end == EndReason::NumericalFailure,
        stalled_horizon_s: None,
    };
    Ok(cpg_core::fitness::walking_fitness(&outcome, objective.weights()))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(setup_candidate, m)?)?;
    m.add_function(wrap_pyfunction!(setup_fitness, m)?)?;
    m.add_function(wrap_pyfunction!(score_episodes, m)?)?;
    m.add_function(wrap_pyfunction!(setup_model_source, m)?)?;
    Ok(())
}
