//! The result records every user gets: defined once, here, as frozen classes over the Rust results.
//!
//! - [`PyMetrics`]: an episode's scalar metrics (`hsr_sim::rollout::Metrics::NAMES`), by attribute or key.
//! - [`PyEpisodeScore`]: one episode of a scored candidate.
//! - [`PyGenerationRecord`] and [`PyHistory`]: one generation, and every generation as columns.
//! - [`PyQeaResult`] and [`PyOptimizeResult`]: the outcomes of the two optimizers, under scipy's names
//!   (`x`, `fun`, `nit`, `nfev`) and a `stop_reason`.
//!
//! Arrays are built once, read-only NumPy arrays, so a getter returns the same object every time.

use cpg_core::qea::GenerationRecord;
use hsr_sim::optimize::report;
use hsr_sim::optimize::{CandidateScore, EpisodeScore};
use hsr_sim::rollout::{Metric, Metrics};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use serde_json::Value;

use crate::conv::{self, arg, json_to_py};
use crate::errors::{FileError, invalid};
use crate::params::PyWalkParams;

/// A NumPy array made read-only: the records are immutable.
pub(crate) fn frozen<'py, T>(a: Bound<'py, T>) -> PyResult<Py<PyAny>> {
    let a = a.into_any();
    a.getattr("flags")?.setattr("writeable", false)?;
    Ok(a.unbind())
}

/// An episode's scalar metrics: `m.steps` or `m["steps"]`; a candidate scored on several episodes holds
/// their means. Counts are whole floats.
#[pyclass(name = "Metrics", module = "cpgwalk._core", frozen)]
#[derive(Clone)]
pub struct PyMetrics {
    values: [f64; Metrics::LEN],
}

impl PyMetrics {
    pub fn new(values: [f64; Metrics::LEN]) -> Self {
        PyMetrics { values }
    }

    pub fn of(m: &Metrics) -> Self {
        PyMetrics { values: m.values() }
    }

    pub fn value(&self, key: &str) -> Option<f64> {
        Metrics::NAMES.iter().position(|n| *n == key).map(|i| self.values[i])
    }
}

#[pymethods]
impl PyMetrics {
    /// Steps counted, min(n, target).
    #[getter]
    fn steps(&self) -> f64 {
        self.values[Metric::steps as usize]
    }

    /// T1: walking time after the standing phase, s.
    #[getter]
    #[allow(non_snake_case)]
    fn T1(&self) -> f64 {
        self.values[Metric::t1 as usize]
    }

    /// d: forward distance of the hip centre along the initial heading, m.
    #[getter]
    fn distance(&self) -> f64 {
        self.values[Metric::distance as usize]
    }

    /// T1 / d, s/m (d floored at 1 cm/s times T1).
    #[getter]
    #[allow(non_snake_case)]
    fn T1_over_d(&self) -> f64 {
        self.values[Metric::t1_over_d as usize]
    }

    /// d / T1, m/s.
    #[getter]
    fn mean_speed(&self) -> f64 {
        self.values[Metric::mean_speed as usize]
    }

    /// Sum over the walking ticks of |Perr|, m.
    #[getter]
    fn perr_sum(&self) -> f64 {
        self.values[Metric::perr_sum as usize]
    }

    /// Largest |Perr|, m.
    #[getter]
    fn perr_max(&self) -> f64 {
        self.values[Metric::perr_max as usize]
    }

    /// Change of the torso's heading from start to end, rad.
    #[getter]
    fn heading_drift(&self) -> f64 {
        self.values[Metric::heading_drift as usize]
    }

    /// 2 stride / period of the open-loop pattern, m/s.
    #[getter]
    fn commanded_speed(&self) -> f64 {
        self.values[Metric::commanded_speed as usize]
    }

    /// mean_speed / commanded_speed.
    #[getter]
    fn speed_ratio(&self) -> f64 {
        self.values[Metric::speed_ratio as usize]
    }

    /// Simulated time at the end, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.values[Metric::duration as usize]
    }

    /// Ankle targets moved onto the reachable shell by the IK.
    #[getter]
    fn ik_reach_clamps(&self) -> f64 {
        self.values[Metric::ik_reach_clamps as usize]
    }

    /// Joint targets clamped into the joint limits.
    #[getter]
    fn ik_limit_clamps(&self) -> f64 {
        self.values[Metric::ik_limit_clamps as usize]
    }

    /// Joint-steps in which a servo's torque limit may have bound.
    #[getter]
    fn torque_limited_steps(&self) -> f64 {
        self.values[Metric::torque_limited_steps as usize]
    }

    /// Smallest signed foot-to-foot distance after the standing phase, m (negative: overlapping).
    #[getter]
    fn foot_clearance_min(&self) -> f64 {
        self.values[Metric::foot_clearance_min as usize]
    }

    /// Steps counted from the true contact forces (the rule of `steps` without the sensor model): what the
    /// robot did; not capped.
    #[getter]
    fn contact_steps(&self) -> f64 {
        self.values[Metric::contact_steps as usize]
    }

    /// The hip centre's forward displacement over the walking part (after the stand and the ramp), m.
    #[getter]
    fn walking_distance(&self) -> f64 {
        self.values[Metric::walking_distance as usize]
    }

    /// The servos' positive mechanical work over the walking part, J (NaN if the engine gave none).
    #[getter]
    fn positive_work(&self) -> f64 {
        self.values[Metric::positive_work as usize]
    }

    /// The servos' absolute mechanical work over the walking part, J (NaN if the engine gave none).
    #[getter]
    fn absolute_work(&self) -> f64 {
        self.values[Metric::absolute_work as usize]
    }

    /// The metric names, in order.
    fn keys(&self) -> Vec<&'static str> {
        Metrics::NAMES.to_vec()
    }

    /// `{name: value}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in Metrics::NAMES.iter().zip(self.values) {
            d.set_item(*k, v)?;
        }
        Ok(d)
    }

    fn __getitem__(&self, #[pyo3(from_py_with = arg)] key: String) -> PyResult<f64> {
        self.value(&key)
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(format!("no metric {key:?}")))
    }

    fn __contains__(&self, #[pyo3(from_py_with = arg)] key: String) -> bool {
        self.value(&key).is_some()
    }

    fn __len__(&self) -> usize {
        Metrics::NAMES.len()
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        PyList::new(py, Metrics::NAMES)?.try_iter().map(|i| i.into_any())
    }

    /// Pickles as its values (rollouts and scores travel to and from worker processes).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Vec<f64>,))> {
        Ok((
            py.import("cpgwalk._core")?.getattr("_metrics_from_values")?,
            (self.values.to_vec(),),
        ))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyMetrics>().is_ok_and(|o| o.get().values == self.values)
    }

    fn __repr__(&self) -> String {
        let parts: Vec<String> = Metrics::NAMES
            .iter()
            .zip(self.values)
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        format!("Metrics({})", parts.join(", "))
    }
}

/// One episode of a scored candidate: its seed, eq. (15) `fitness`, end reason, metrics and, for an
/// episode that could not be simulated, the error.
#[pyclass(name = "EpisodeScore", module = "cpgwalk._core", frozen, get_all)]
pub struct PyEpisodeScore {
    /// The episode seed.
    seed: u64,
    /// Eq. (15) of this episode.
    fitness: f64,
    /// Why it ended.
    end_reason: &'static str,
    /// Its metrics.
    metrics: Py<PyMetrics>,
    /// The error of an episode that could not be simulated (scored as a numerical failure).
    error: Option<String>,
}

#[pymethods]
impl PyEpisodeScore {
    fn __repr__(&self) -> String {
        format!(
            "EpisodeScore(seed={}, fitness={}, end_reason={:?})",
            self.seed, self.fitness, self.end_reason
        )
    }
}

fn episodes(py: Python<'_>, c: &CandidateScore) -> PyResult<Vec<Py<PyEpisodeScore>>> {
    c.episodes.iter().map(|e| episode(py, e)).collect()
}

fn episode(py: Python<'_>, e: &EpisodeScore) -> PyResult<Py<PyEpisodeScore>> {
    Py::new(
        py,
        PyEpisodeScore {
            seed: e.seed,
            fitness: e.fitness,
            end_reason: e.end_reason.as_str(),
            metrics: Py::new(py, PyMetrics::of(&e.metrics))?,
            error: e.error.clone(),
        },
    )
}

/// One generation: what the progress callback receives, and one row of a `History`.
#[pyclass(name = "GenerationRecord", module = "cpgwalk._core", frozen, get_all)]
pub struct PyGenerationRecord {
    /// Generation index (0 = the initial population).
    generation: u64,
    /// Best fitness so far.
    best: f64,
    /// Mean fitness of this generation's population (+inf if any was NaN or +inf).
    mean: f64,
    /// Worst fitness of this generation's population.
    worst: f64,
    /// Objective evaluations so far, this generation included.
    nfev: u64,
    /// Wall time since the optimization started, s (summed over resumed runs; not reproducible).
    wall_time_s: f64,
}

impl PyGenerationRecord {
    pub fn of(r: &GenerationRecord) -> Self {
        PyGenerationRecord {
            generation: r.generation,
            best: r.best,
            mean: r.mean,
            worst: r.worst,
            nfev: r.evaluations,
            wall_time_s: r.wall_time_s,
        }
    }
}

#[pymethods]
impl PyGenerationRecord {
    fn __repr__(&self) -> String {
        format!(
            "GenerationRecord(generation={}, best={}, mean={}, worst={}, nfev={}, wall_time_s={:.3})",
            self.generation, self.best, self.mean, self.worst, self.nfev, self.wall_time_s
        )
    }
}

/// The names of the [`PyHistory`] columns (and of the CSV a run writes).
pub const HISTORY_COLUMNS: [&str; 6] = ["generation", "best", "mean", "worst", "nfev", "wall_time_s"];

/// Every generation, as read-only column arrays with the names of `GenerationRecord`.
#[pyclass(name = "History", module = "cpgwalk._core", frozen, get_all)]
pub struct PyHistory {
    /// Generation index t.
    generation: Py<PyAny>,
    /// Best fitness so far.
    best: Py<PyAny>,
    /// Mean fitness of each generation.
    mean: Py<PyAny>,
    /// Worst fitness of each generation.
    worst: Py<PyAny>,
    /// Evaluations so far.
    nfev: Py<PyAny>,
    /// Wall time since the start, s.
    wall_time_s: Py<PyAny>,
    /// The column names, in order.
    columns: (
        &'static str,
        &'static str,
        &'static str,
        &'static str,
        &'static str,
        &'static str,
    ),
}

impl PyHistory {
    pub fn of(py: Python<'_>, h: &[GenerationRecord]) -> PyResult<Self> {
        Ok(PyHistory {
            generation: frozen(PyArray1::from_iter(py, h.iter().map(|r| r.generation)))?,
            best: frozen(PyArray1::from_iter(py, h.iter().map(|r| r.best)))?,
            mean: frozen(PyArray1::from_iter(py, h.iter().map(|r| r.mean)))?,
            worst: frozen(PyArray1::from_iter(py, h.iter().map(|r| r.worst)))?,
            nfev: frozen(PyArray1::from_iter(py, h.iter().map(|r| r.evaluations)))?,
            wall_time_s: frozen(PyArray1::from_iter(py, h.iter().map(|r| r.wall_time_s)))?,
            columns: HISTORY_COLUMNS.into(),
        })
    }
}

#[pymethods]
impl PyHistory {
    /// Generations recorded.
    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.generation.bind(py).len()
    }

    /// `{column: array}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in HISTORY_COLUMNS.iter().zip([
            &self.generation,
            &self.best,
            &self.mean,
            &self.worst,
            &self.nfev,
            &self.wall_time_s,
        ]) {
            d.set_item(*k, v.clone_ref(py))?;
        }
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("History({} generations)", self.__len__(py)?))
    }
}

/// The outcome of `qea_minimize` or `QEA.result()` (scipy's names).
#[pyclass(name = "QeaResult", module = "cpgwalk._core", frozen, get_all)]
pub struct PyQeaResult {
    /// Best parameters, shape (D,).
    x: Py<PyAny>,
    /// Best fitness.
    fun: f64,
    /// Generations evaluated (generation 0 included).
    nit: u64,
    /// Objective evaluations.
    nfev: u64,
    /// Evaluations that returned NaN (scored +inf).
    nan_evaluations: u64,
    /// Why the run ended: "target", "generations", "evaluations" or "stopped".
    stop_reason: String,
    /// Per-generation history.
    history: Py<PyHistory>,
    /// Resolution floor per parameter, (hi - lo) / (2**bits - 1).
    resolution: Py<PyAny>,
}

impl PyQeaResult {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        py: Python<'_>,
        x: Vec<f64>,
        fun: f64,
        nit: u64,
        nfev: u64,
        nan_evaluations: u64,
        stop_reason: &str,
        history: &[GenerationRecord],
        resolution: Vec<f64>,
    ) -> PyResult<Self> {
        Ok(PyQeaResult {
            x: frozen(conv::pyarray1(py, x))?,
            fun,
            nit,
            nfev,
            nan_evaluations,
            stop_reason: stop_reason.to_string(),
            history: Py::new(py, PyHistory::of(py, history)?)?,
            resolution: frozen(conv::pyarray1(py, resolution))?,
        })
    }
}

#[pymethods]
impl PyQeaResult {
    fn __repr__(&self) -> String {
        format!(
            "QeaResult(fun={}, nit={}, nfev={}, stop_reason={:?})",
            self.fun, self.nit, self.nfev, self.stop_reason
        )
    }
}

/// A candidate of the search re-scored on the re-scoring profile with full episodes.
#[pyclass(name = "RescoredCandidate", module = "cpgwalk._core", frozen, get_all)]
pub struct PyRescoredCandidate {
    /// The candidate vector.
    x: Py<PyAny>,
    /// Its fitness in the search.
    search_fun: f64,
    /// Its fitness re-scored.
    fun: f64,
    /// Its mean metrics re-scored.
    metrics: Py<PyMetrics>,
    /// Its re-scored episodes.
    episodes: Vec<Py<PyEpisodeScore>>,
    /// Its fitness in the validating engine (`None` without validation).
    validation_fun: Option<f64>,
    /// Its mean metrics in the validating engine (`None` without validation).
    validation_metrics: Option<Py<PyMetrics>>,
    /// Its episodes in the validating engine (empty without validation).
    validation_episodes: Vec<Py<PyEpisodeScore>>,
}

/// The outcome of `cpgwalk.optimize`: the optimizer's result fields plus the walking set-up. `save(path)` writes
/// `best.json` (`cpgwalk walk --params best.json` replays it).
#[pyclass(name = "OptimizeResult", module = "cpgwalk._core", frozen)]
pub struct PyOptimizeResult {
    /// The best candidate vector over `names` (cm for ax, ay, az, zc).
    #[pyo3(get)]
    x: Py<PyAny>,
    /// Its fitness in the search (eq. 15, mean over its episodes; lower is better).
    #[pyo3(get)]
    fun: f64,
    /// Generations evaluated (generation 0 included).
    #[pyo3(get)]
    nit: u64,
    /// Candidates evaluated (each `episodes_per_candidate` episodes).
    #[pyo3(get)]
    nfev: u64,
    /// Why the run ended: "generations", "evaluations", "target" or "stopped" (Ctrl-C).
    #[pyo3(get)]
    stop_reason: &'static str,
    /// Per-generation history.
    #[pyo3(get)]
    history: Py<PyHistory>,
    /// The optimizer's smallest step per name: the QEA's (hi - lo) / (2**bits - 1), 0 for a continuous optimizer.
    #[pyo3(get)]
    resolution: Py<PyAny>,
    /// The best candidate's walking parameters.
    #[pyo3(get)]
    params: Py<PyWalkParams>,
    /// The optimized names, in the order of `x`.
    #[pyo3(get)]
    names: Py<PyTuple>,
    /// `name -> (lo, hi)` as optimized.
    #[pyo3(get)]
    bounds: Py<PyDict>,
    /// The best candidate's search metrics (the mean over its episodes).
    #[pyo3(get)]
    metrics: Py<PyMetrics>,
    /// The best candidate's search episodes.
    #[pyo3(get)]
    episodes: Vec<Py<PyEpisodeScore>>,
    /// With re-scoring: the re-scored candidates, best search fitness first. The result is the one with
    /// the best re-scored fitness.
    #[pyo3(get)]
    rescored: Vec<Py<PyRescoredCandidate>>,
    /// The result's fitness re-scored (`None` without re-scoring).
    #[pyo3(get)]
    rescore_fun: Option<f64>,
    /// The result's mean metrics re-scored (`None` without re-scoring).
    #[pyo3(get)]
    rescore_metrics: Option<Py<PyMetrics>>,
    /// The result's fitness on fresh episodes (`None` without re-evaluation).
    #[pyo3(get)]
    reevaluation_fun: Option<f64>,
    /// The share of the re-evaluation episodes that fell (`None` without re-evaluation).
    #[pyo3(get)]
    reevaluation_fall_rate: Option<f64>,
    /// The result's mean metrics on fresh episodes (`None` without re-evaluation).
    #[pyo3(get)]
    reevaluation_metrics: Option<Py<PyMetrics>>,
    /// The re-evaluation episodes (empty without re-evaluation).
    #[pyo3(get)]
    reevaluation_episodes: Vec<Py<PyEpisodeScore>>,
    /// What the search simulated: `episodes`, `simulated_s`, `full_length_s`, `saved_share`, `ends`.
    #[pyo3(get)]
    search_stats: Py<PyAny>,
    /// The run seed.
    #[pyo3(get)]
    seed: u64,
    /// The set-up (weights, names, bounds, base, model, episode seeds and options, QEA, re-scoring).
    #[pyo3(get)]
    settings: Py<PyAny>,
    json: Value,
}

impl PyOptimizeResult {
    pub fn new(
        py: Python<'_>,
        r: &hsr_sim::optimize::OptimizeResult,
        objective: &hsr_sim::optimize::WalkingObjective,
        options: &hsr_sim::optimize::OptimizeOptions,
    ) -> PyResult<Self> {
        let json = report::best_json(r, objective, options);
        let space = objective.space();
        let names: Vec<&str> = space.names().iter().map(|n| n.as_str()).collect();
        let bounds = PyDict::new(py);
        for (n, b) in names.iter().zip(space.bounds()) {
            bounds.set_item(*n, *b)?;
        }
        let rescored = r
            .rescored
            .iter()
            .map(|c| {
                Py::new(
                    py,
                    PyRescoredCandidate {
                        x: frozen(conv::pyarray1(py, c.x.clone()))?,
                        search_fun: c.search_fitness,
                        fun: c.score.fitness,
                        metrics: Py::new(py, PyMetrics::new(report::candidate_metrics(&c.score)))?,
                        episodes: episodes(py, &c.score)?,
                        validation_fun: c.validation.as_ref().map(|v| v.fitness),
                        validation_metrics: c
                            .validation
                            .as_ref()
                            .map(|v| Py::new(py, PyMetrics::new(report::candidate_metrics(v))))
                            .transpose()?,
                        validation_episodes: c.validation.as_ref().map_or(Ok(Vec::new()), |v| episodes(py, v))?,
                    },
                )
            })
            .collect::<PyResult<Vec<_>>>()?;
        // The result is one of the re-scored candidates (when there was re-scoring): its record, shared.
        let (rescore_fun, rescore_metrics) = match r.rescored.iter().position(|c| c.x == r.x) {
            Some(i) => {
                let c = rescored[i].get();
                (Some(c.fun), Some(c.metrics.clone_ref(py)))
            }
            None => (None, None),
        };
        Ok(PyOptimizeResult {
            x: frozen(conv::pyarray1(py, r.x.clone()))?,
            fun: r.fitness,
            nit: r.generations,
            nfev: r.evaluations,
            stop_reason: r.reason.as_str(),
            history: Py::new(py, PyHistory::of(py, &r.history)?)?,
            resolution: frozen(conv::pyarray1(py, r.resolution.clone()))?,
            params: Py::new(py, PyWalkParams::from(r.params))?,
            names: PyTuple::new(py, &names)?.unbind(),
            bounds: bounds.unbind(),
            metrics: Py::new(py, PyMetrics::new(report::candidate_metrics(&r.best)))?,
            episodes: episodes(py, &r.best)?,
            rescored,
            rescore_fun,
            rescore_metrics,
            reevaluation_fun: r.reevaluated.as_ref().map(|c| c.fitness),
            reevaluation_fall_rate: r.reevaluated.as_ref().map(report::fall_rate),
            reevaluation_metrics: r
                .reevaluated
                .as_ref()
                .map(|c| Py::new(py, PyMetrics::new(report::candidate_metrics(c))))
                .transpose()?,
            reevaluation_episodes: r.reevaluated.as_ref().map_or(Ok(Vec::new()), |c| episodes(py, c))?,
            search_stats: json_to_py(py, &json["search_stats"])?,
            seed: options.seed,
            settings: json_to_py(py, &json["settings"])?,
            json,
        })
    }
}

/// The widest indent of `OptimizeResult.to_json` (each level pads every line by it).
const MAX_INDENT: usize = 64;

#[pymethods]
impl PyOptimizeResult {
    /// The `best.json` record as a dict (non-finite numbers are `None`).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        json_to_py(py, &self.json)
    }

    /// The `best.json` text.
    #[pyo3(signature = (indent = 2))]
    fn to_json(&self, #[pyo3(from_py_with = arg)] indent: Option<usize>) -> PyResult<String> {
        let text = match indent {
            None => serde_json::to_string(&self.json),
            Some(n) if n > MAX_INDENT => {
                return Err(invalid(format!(
                    "invalid parameter `indent` = {n}: must be in 0..={MAX_INDENT} (or None)"
                )));
            }
            Some(n) => {
                let pad = vec![b' '; n];
                let mut out = Vec::new();
                let fmt = serde_json::ser::PrettyFormatter::with_indent(&pad);
                let mut ser = serde_json::Serializer::with_formatter(&mut out, fmt);
                serde::Serialize::serialize(&self.json, &mut ser).map(|()| String::from_utf8(out).unwrap_or_default())
            }
        };
        text.map_err(|e| invalid(format!("cannot render the result as JSON: {e}")))
    }

    /// Writes `to_json()` to `path` (`cpgwalk walk --params PATH` replays the best gait);
    /// returns the path.
    fn save(&self, #[pyo3(from_py_with = arg)] path: std::path::PathBuf) -> PyResult<std::path::PathBuf> {
        let text = self.to_json(Some(2))? + "\n";
        // Atomically: a temporary file in the same folder, renamed, so an interrupted write leaves the
        // previous file or the new one, never half of it.
        let mut tmp = path.clone().into_os_string();
        tmp.push(".tmp");
        let tmp = std::path::PathBuf::from(tmp);
        let fail = |p: &std::path::Path, e: std::io::Error| {
            FileError::new_err(format!("path: cannot write `{}`: {e}", p.display()))
        };
        std::fs::write(&tmp, text).map_err(|e| fail(&tmp, e))?;
        std::fs::rename(&tmp, &path).map_err(|e| fail(&path, e))?;
        Ok(path)
    }

    fn __repr__(&self) -> String {
        format!(
            "OptimizeResult(fun={}, nit={}, nfev={}, stop_reason={:?}, rescore_fun={})",
            self.fun,
            self.nit,
            self.nfev,
            self.stop_reason,
            self.rescore_fun.map_or_else(|| "None".to_string(), |f| f.to_string())
        )
    }
}

/// The `Metrics` of `values` in `Metrics.keys()` order (the unpickler of `Metrics`).
#[pyfunction]
fn _metrics_from_values(#[pyo3(from_py_with = arg)] values: Vec<f64>) -> PyResult<PyMetrics> {
    let v: [f64; Metrics::LEN] = values.try_into().map_err(|v: Vec<f64>| {
        crate::errors::invalid(format!("Metrics needs {} values, got {}", Metrics::LEN, v.len()))
    })?;
    Ok(PyMetrics::new(v))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_metrics_from_values, m)?)?;
    m.add_class::<PyMetrics>()?;
    m.add_class::<PyEpisodeScore>()?;
    m.add_class::<PyGenerationRecord>()?;
    m.add_class::<PyHistory>()?;
    m.add_class::<PyQeaResult>()?;
    m.add_class::<PyRescoredCandidate>()?;
    m.add_class::<PyOptimizeResult>()?;
    m.add("HISTORY_COLUMNS", HISTORY_COLUMNS.to_vec())?;
    m.add("METRIC_NAMES", Metrics::NAMES.to_vec())?;
    Ok(())
}
