//! Bindings of `hsr_sim::optimize`: the walking optimization (GIL released, a per-generation callback that
//! re-acquires it briefly for Ctrl-C and progress) and the walking objective on a batch of vectors.
//!
//! Units: candidate vectors and bounds are those of `hsr_sim::optimize::space` (cm for AX, AY, AZ, Zc),
//! passed through unchanged. An argument given as `None` takes the core's default.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use cpg_core::qea::{QeaOptions, Termination, thread_pool};
use hsr_sim::optimize::{
    ALL_PARAMS, AskTell, Checkpoint, DEFAULT_PARAMS, EpisodeEvaluator, OptimizeOptions, PoolEvaluator, QeaOptimizer,
    Reevaluate, Rescore, SeedSchedule, optimize_with, paper_qea,
};
use numpy::PyArray1;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::ask_tell::PyAskTell;
use crate::conv::count;
use crate::conv::{self, arg};
use crate::errors::{core_err, sim_err, sim_err_for};
use crate::evaluator::PyEvaluator;
use crate::model::PyModel;
use crate::params::PyWalkParams;
use crate::records::{PyGenerationRecord, PyOptimizeResult};

// The same parser of episode options as `walk`, so both bindings agree.
use crate::objective::objective_from;
use crate::options::{Opts, options_from};

/// QEA options (population, bits, seed and the `qea_options` dict) and the termination the dict may set.
fn qea_from(
    population: Option<i128>,
    bits: Option<i128>,
    seed: i128,
    extra: Option<&Bound<'_, PyDict>>,
) -> PyResult<(QeaOptions, Termination)> {
    let d = paper_qea(0);
    let population = population.unwrap_or(d.population as i128);
    let bits = bits.unwrap_or(i128::from(d.bits));
    let mut qea = QeaOptions {
        population: count("population", population)?.min(u32::MAX.into()) as usize,
        bits: count("bits", bits)?.min(u32::MAX.into()) as u32,
        seed: count("seed", seed)?,
        ..d.clone()
    };
    let mut termination = Termination::default();
    if let Some(extra) = extra {
        let mut o = Opts::new(extra, "QEA");
        qea.delta = o.get("delta", d.delta)?;
        qea.local_group = count("local_group", o.get("local_group", d.local_group as i128)?)? as usize;
        let period = |name: &str, v: Option<i128>| v.map(|v| count(name, v)).transpose();
        let lp: Option<i128> = o.get("local_period", d.local_period.map(i128::from))?;
        let gp: Option<i128> = o.get("global_period", d.global_period.map(i128::from))?;
        qea.local_period = period("local_period", lp)?;
        qea.global_period = period("global_period", gp)?;
        qea.h_epsilon = o.get("h_epsilon", d.h_epsilon)?;
        qea.gray = o.get("gray", d.gray)?;
        termination.target = o.get("target", None)?;
        let me: Option<i128> = o.get("max_evaluations", None)?;
        termination.max_evaluations = me.map(|m| count("max_evaluations", m)).transpose()?;
        o.finish()
            .map_err(|e| crate::errors::wrong_type(format!("qea_options: {}", e.value(extra.py()))))?;
    }
    qea.validate().map_err(core_err)?;
    Ok((qea, termination))
}

/// The termination: `generations` (default 50), and `target` / `max_evaluations` given as arguments or (for
/// the QEA) in `qea_options`, not both.
fn termination_from(
    generations: Option<i128>,
    target: Option<f64>,
    max_evaluations: Option<i128>,
    from_qea: Termination,
) -> PyResult<Termination> {
    let twice = |name: &str| {
        crate::errors::invalid(format!(
            "invalid parameter `{name}`: given both as an argument and in qea_options"
        ))
    };
    if target.is_some() && from_qea.target.is_some() {
        return Err(twice("target"));
    }
    if max_evaluations.is_some() && from_qea.max_evaluations.is_some() {
        return Err(twice("max_evaluations"));
    }
    let default = OptimizeOptions::default().termination.generations;
    Ok(Termination {
        generations: generations.map_or(Ok(default), |g| count("generations", g).map(Some))?,
        target: target.or(from_qea.target),
        max_evaluations: max_evaluations
            .map(|m| count("max_evaluations", m))
            .transpose()?
            .or(from_qea.max_evaluations),
    })
}

/// The arguments only the QEA takes must be `None` with another optimizer: an `InvalidParameterError` naming
/// the first one given and the optimizer.
fn only_for_qea(optimizer: &str, given: &[(&str, Option<String>)]) -> PyResult<()> {
    match given.iter().find_map(|(name, v)| v.as_ref().map(|v| (name, v))) {
        Some((name, value)) => Err(crate::errors::invalid(format!(
            "invalid parameter `{name}` = {value}: an option of the QEA, not of the optimizer {optimizer:?} \
             (give that optimizer's own options to it)"
        ))),
        None => Ok(()),
    }
}

/// The walking optimization: the QEA (or the ask/tell object `optimizer`) on eq. (15) of simulated episodes;
/// the GIL is released except in the per-generation callback and the optimizer's calls. An argument left
/// `None` takes the core's default.
#[pyfunction]
#[pyo3(signature = (params, options, *, names = None, bounds = None, kx = None, ky = None, fall_penalty = None,
    episodes_per_candidate = None, generations = None, population = None, bits = None, seed = 0, threads = None,
    qea_options = None, checkpoint = None, resume = None, progress = None, model = None, rescore_top = 0,
    rescore_options = None, reevaluate = 0, reevaluate_options = None, seed_schedule = None, evaluator = None,
    optimizer = None, target = None, max_evaluations = None, validator = None, validator_name = None, rescore_episodes = None))]
#[allow(clippy::too_many_arguments)]
fn optimize_walk<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = arg)] params: Option<Bound<'py, PyWalkParams>>,
    #[pyo3(from_py_with = arg)] options: Bound<'py, PyDict>,
    #[pyo3(from_py_with = arg)] names: Option<Vec<String>>,
    #[pyo3(from_py_with = arg)] bounds: Option<Vec<(String, (f64, f64))>>,
    #[pyo3(from_py_with = arg)] kx: Option<f64>,
    #[pyo3(from_py_with = arg)] ky: Option<f64>,
    #[pyo3(from_py_with = arg)] fall_penalty: Option<f64>,
    #[pyo3(from_py_with = arg)] episodes_per_candidate: Option<i128>,
    #[pyo3(from_py_with = arg)] generations: Option<i128>,
    #[pyo3(from_py_with = arg)] population: Option<i128>,
    #[pyo3(from_py_with = arg)] bits: Option<i128>,
    #[pyo3(from_py_with = arg)] seed: i128,
    #[pyo3(from_py_with = arg)] threads: Option<i128>,
    #[pyo3(from_py_with = arg)] qea_options: Option<Bound<'py, PyDict>>,
    #[pyo3(from_py_with = arg)] checkpoint: Option<PathBuf>,
    #[pyo3(from_py_with = arg)] resume: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
    #[pyo3(from_py_with = arg)] model: Option<Bound<'py, PyModel>>,
    #[pyo3(from_py_with = arg)] rescore_top: i128,
    #[pyo3(from_py_with = arg)] rescore_options: Option<Bound<'py, PyDict>>,
    #[pyo3(from_py_with = arg)] reevaluate: i128,
    #[pyo3(from_py_with = arg)] reevaluate_options: Option<Bound<'py, PyDict>>,
    #[pyo3(from_py_with = arg)] seed_schedule: Option<String>,
    evaluator: Option<Py<PyAny>>,
    optimizer: Option<Bound<'py, PyAny>>,
    #[pyo3(from_py_with = arg)] target: Option<f64>,
    #[pyo3(from_py_with = arg)] max_evaluations: Option<i128>,
    validator: Option<Py<PyAny>>,
    #[pyo3(from_py_with = arg)] validator_name: Option<String>,
    #[pyo3(from_py_with = arg)] rescore_episodes: Option<i128>,
) -> PyResult<PyOptimizeResult> {
    if let Some(p) = &progress {
        conv::callable("progress", p.bind(py))?;
    }
    if let Some(e) = &evaluator {
        conv::callable("evaluator", e.bind(py))?;
    }
    if let Some(v) = &validator {
        conv::callable("validator", v.bind(py))?;
    }
    if validator.is_some() != validator_name.is_some() {
        return Err(crate::errors::invalid(
            "invalid parameter `validator`: give it with validator_name (the engine's name), or neither",
        ));
    }
    let schedule: SeedSchedule = seed_schedule.as_deref().unwrap_or("run").parse().map_err(sim_err)?;
    let objective = objective_from(
        params.as_ref(),
        &options,
        names,
        bounds,
        kx,
        ky,
        fall_penalty,
        episodes_per_candidate,
        seed,
        model.as_ref(),
    )?
    .with_schedule(schedule);
    let dimension = objective.space().dimension();
    let mut python_optimizer = optimizer.as_ref().map(|o| PyAskTell::new(o, dimension)).transpose()?;
    let (qea, from_qea) = match &python_optimizer {
        Some(o) => {
            only_for_qea(
                &o.name(),
                &[
                    ("population", population.map(|p| p.to_string())),
                    ("bits", bits.map(|b| b.to_string())),
                    ("qea_options", qea_options.as_ref().map(|d| d.to_string())),
                ],
            )?;
            (None, Termination::default())
        }
        None => {
            let (q, t) = qea_from(population, bits, seed, qea_options.as_ref())?;
            (Some(q), t)
        }
    };
    let termination = termination_from(generations, target, max_evaluations, from_qea)?;
    let threads = threads.map(|t| count("threads", t).map(|t| t as usize)).transpose()?;
    let resume = resume
        .map(|p| Checkpoint::read(&p))
        .transpose()
        .map_err(|e| sim_err_for("resume", e))?;
    let rescore_top = count("rescore_top", rescore_top)? as usize;
    let rescore = match (rescore_top, rescore_options) {
        (0, _) => None,
        (top_k, Some(d)) => Some(Rescore {
            top_k,
            episode: options_from(&d)?,
            validator: validator_name.clone(),
            episodes: rescore_episodes
                .map(|n| count("rescore_episodes", n).map(|n| n as usize))
                .transpose()?,
        }),
        (_, None) => {
            return Err(crate::errors::invalid(
                "invalid parameter `rescore_options` = None: required when rescore_top > 0",
            ));
        }
    };
    let reevaluate = match (count("reevaluate", reevaluate)? as usize, reevaluate_options) {
        (0, _) => None,
        (episodes, Some(d)) => Some(Reevaluate {
            episodes,
            episode: options_from(&d)?,
        }),
        (_, None) => {
            return Err(crate::errors::invalid(
                "invalid parameter `reevaluate_options` = None: required when reevaluate > 0",
            ));
        }
    };
    let opts = OptimizeOptions {
        seed: count("seed", seed)?,
        termination,
        threads,
        checkpoint,
        rescore,
        reevaluate,
    };
    let stop = AtomicBool::new(false);
    let mut callback_error: Option<PyErr> = None;
    let mut remote = evaluator.map(PyEvaluator::new);
    let pool = if remote.is_none() {
        Some(thread_pool(threads).map_err(core_err)?)
    } else {
        None
    };
    let mut local = pool.as_ref().map(PoolEvaluator);
    let evaluator: &mut (dyn EpisodeEvaluator + Send) = match (&mut remote, &mut local) {
        (Some(r), _) => r,
        (None, Some(l)) => l,
        (None, None) => unreachable!("a pool is built when there is no evaluator"),
    };
    let mut native = match qea {
        Some(q) => Some(QeaOptimizer::new(objective.space().bounds(), q).map_err(sim_err)?),
        None => None,
    };
    if let Some(o) = &python_optimizer
        && resume.is_none()
    {
        o.setup(py, objective.space().bounds(), opts.seed)?;
    }
    let chosen: &mut (dyn AskTell + Send) = match (&mut python_optimizer, &mut native) {
        (Some(o), _) => o,
        (None, Some(q)) => q,
        (None, None) => unreachable!("the QEA is built when there is no Python optimizer"),
    };
    if validator.is_some() && opts.rescore.is_none() {
        return Err(crate::errors::invalid(
            "invalid parameter `validator`: the validation scores the re-scored candidates: set rescore_top > 0",
        ));
    }
    let mut validating = validator.map(PyEvaluator::new);
    let result = py.detach(|| {
        let validate = validating.as_mut().map(|v| v as &mut dyn EpisodeEvaluator);
        optimize_with(
            &objective,
            chosen,
            &opts,
            resume,
            Some(&stop),
            &mut *evaluator,
            validate,
            |r| {
                Python::attach(|py| {
                    let outcome = py.check_signals().and_then(|()| match &progress {
                        Some(f) => f.call1(py, (PyGenerationRecord::of(r),)).map(|_| ()),
                        None => Ok(()),
                    });
                    if let Err(e) = outcome {
                        stop.store(true, Ordering::Relaxed);
                        if !e.is_instance_of::<PyKeyboardInterrupt>(py) {
                            callback_error = Some(e);
                        }
                    }
                });
            },
        )
    });
    let result = match result {
        Ok(r) => r,
        // The worker's own exception (a model it cannot load, a Ctrl-C while waiting for it), not a copy.
        // A file the driver could not write is the checkpoint.
        Err(e) => {
            return Err(python_optimizer
                .and_then(|o| o.error)
                .or_else(|| remote.and_then(|r| r.error))
                .or_else(|| validating.and_then(|v| v.error))
                .unwrap_or_else(|| sim_err_for("checkpoint", e)));
        }
    };
    if let Some(e) = callback_error {
        return Err(e);
    }
    // A Ctrl-C after the last generation's check: the run is complete, the result is what it asked for.
    if let Err(e) = py.check_signals()
        && !e.is_instance_of::<PyKeyboardInterrupt>(py)
    {
        return Err(e);
    }
    PyOptimizeResult::new(py, &result, &objective, &opts)
}

/// Eq. (15) of each row of `x` (n, D; cm for lengths) in parallel, with the same code path as the
/// optimization.
#[pyfunction]
#[pyo3(signature = (x, params, options, *, names = None, bounds = None, kx = None, ky = None, fall_penalty = None,
    episodes_per_candidate = None, seed = 0, threads = None, model = None, evaluator = None))]
#[allow(clippy::too_many_arguments)]
fn walking_objective<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = arg)] params: Option<Bound<'py, PyWalkParams>>,
    #[pyo3(from_py_with = arg)] options: Bound<'py, PyDict>,
    #[pyo3(from_py_with = arg)] names: Option<Vec<String>>,
    #[pyo3(from_py_with = arg)] bounds: Option<Vec<(String, (f64, f64))>>,
    #[pyo3(from_py_with = arg)] kx: Option<f64>,
    #[pyo3(from_py_with = arg)] ky: Option<f64>,
    #[pyo3(from_py_with = arg)] fall_penalty: Option<f64>,
    #[pyo3(from_py_with = arg)] episodes_per_candidate: Option<i128>,
    #[pyo3(from_py_with = arg)] seed: i128,
    #[pyo3(from_py_with = arg)] threads: Option<i128>,
    #[pyo3(from_py_with = arg)] model: Option<Bound<'py, PyModel>>,
    evaluator: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let objective = objective_from(
        params.as_ref(),
        &options,
        names,
        bounds,
        kx,
        ky,
        fall_penalty,
        episodes_per_candidate,
        seed,
        model.as_ref(),
    )?;
    let space = objective.space();
    let dim = space.dimension();
    let (data, [rows, _]) = conv::matrix(x, "x", None, Some(dim))?;
    let xs: Vec<Vec<f64>> = data.chunks(dim.max(1)).take(rows).map(<[f64]>::to_vec).collect();
    let threads = threads.map(|t| count("threads", t).map(|t| t as usize)).transpose()?;
    let f = match evaluator {
        Some(f) => {
            let mut remote = PyEvaluator::new(f);
            let r = py.detach(|| objective.evaluate_checked_on(&xs, &mut remote));
            r.map_err(|e| remote.error.take().unwrap_or_else(|| sim_err(e)))?
        }
        None => {
            let pool = thread_pool(threads).map_err(core_err)?;
            py.detach(|| objective.evaluate_checked(&xs, &pool)).map_err(sim_err)?
        }
    };
    Ok(conv::pyarray1(py, f))
}

/// `names` (every optimizable name), `default` (the paper's eight) and `bounds` (name -> default
/// `(lo, hi)`, cm for ax, ay, az, zc).
#[pyfunction]
fn optimize_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("names", ALL_PARAMS.iter().map(|n| n.as_str()).collect::<Vec<_>>())?;
    d.set_item("default", DEFAULT_PARAMS.iter().map(|n| n.as_str()).collect::<Vec<_>>())?;
    let bounds = PyDict::new(py);
    for &n in &ALL_PARAMS {
        let (lo, hi) = n.default_bounds();
        bounds.set_item(n.as_str(), (lo, hi))?;
    }
    d.set_item("bounds", bounds)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(optimize_walk, m)?)?;
    m.add_function(wrap_pyfunction!(walking_objective, m)?)?;
    m.add_function(wrap_pyfunction!(optimize_defaults, m)?)?;
    Ok(())
}
