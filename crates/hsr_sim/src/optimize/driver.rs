//! Running an optimizer ([`AskTell`]) on the walking objective: parallel population evaluation, a checkpoint
//! file written after every generation, the stop flag, resume, re-scoring, re-evaluation, and the result
//! with the best candidate's episodes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use std::time::Instant;

use cpg_core::qea::{GenerationRecord, MAX_POPULATION, QeaOptions, StopReason, Termination, thread_pool};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use sha2::{Digest, Sha256};

use crate::episode::EpisodeOptions;
use crate::error::{Error, Result};
use crate::params::WalkParams;

use super::ask_tell::{AskTell, QeaOptimizer};
use super::objective::{
    CandidateScore, EpisodeEvaluator, EpisodeStats, PoolEvaluator, WalkingObjective, reevaluation_seed,
};

/// How the optimization runs, whatever the optimizer.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// The run seed: recorded, checked on resume, and the base of the re-evaluation seeds (the episode
    /// seeds are the objective's, see [`WalkingObjective::new`]; the optimizer's draws are its own, the QEA
    /// takes the same seed in its options).
    pub seed: u64,
    /// When to stop (generations count the initial population; `max_evaluations` counts candidates: a
    /// generation runs only if its whole population fits).
    pub termination: Termination,
    /// Worker threads simulating the population (`None` = one per core). Results do not depend on it.
    pub threads: Option<usize>,
    /// Write the whole state here after every generation (atomically: a temporary file renamed).
    pub checkpoint: Option<PathBuf>,
    /// Multi-fidelity: re-score the best candidates of the search on other (more exact) episode options
    /// after the run, and pick the result among them by that score (`None`: the search's best).
    pub rescore: Option<Rescore>,
    /// Re-evaluate the result on fresh episodes after the run (`None`: no re-evaluation).
    pub reevaluate: Option<Reevaluate>,
}

/// The re-evaluation of a run's result on episodes it was not selected on: the generalisation check of a
/// gait chosen on K training episodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Reevaluate {
    /// Fresh episodes, seeded [`super::objective::reevaluation_seed`]`(run seed, 0 .. episodes)`. >= 1.
    pub episodes: usize,
    /// Their options (typically the re-scoring's: `accurate`, full episodes, the same perturbations).
    pub episode: EpisodeOptions,
}

/// The final re-scoring of a search run on a cheaper physics profile (multi-fidelity).
#[derive(Debug, Clone, PartialEq)]
pub struct Rescore {
    /// How many of the search's best distinct candidates (the optimizer's [`AskTell::leaders`], e.g. the
    /// QEA's per-individual bests B(t), else the best evaluated) are re-scored. >= 1.
    pub top_k: usize,
    /// The episode options they are re-scored on (typically the `accurate` profile without early
    /// stops); the same seeds and weights as the search.
    pub episode: EpisodeOptions,
    /// The name of the engine that validates the re-scored candidates ([`optimize_with`]'s validator,
    /// e.g. "mujoco"), recorded in `best.json`; `None`: no validation.
    pub validator: Option<String>,
    /// Episodes per re-scored candidate, on seeds `episode_seed(run seed, 0 .. n)` (a larger sample than the
    /// search's K for a choice that must hold on new episodes); `None`: the search's K seeds.
    pub episodes: Option<usize>,
}

/// One re-scored candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct RescoredCandidate {
    /// The candidate vector (cm for the lengths).
    pub x: Vec<f64>,
    /// Its fitness in the search.
    pub search_fitness: f64,
    /// Its episodes and fitness on the re-scoring options.
    pub score: CandidateScore,
    /// With a validator (a second physics engine, [`optimize_with`]): its episodes and fitness there, on
    /// the same options and seeds.
    pub validation: Option<CandidateScore>,
}

impl RescoredCandidate {
    /// What the result is chosen by: the re-scored fitness, or with a validation the worse of the two
    /// engines' (a gait is only as good as it is in the engine it does worst in).
    pub fn selection_fitness(&self) -> f64 {
        match &self.validation {
            Some(v) => self.score.fitness.max(v.fitness),
            None => self.score.fitness,
        }
    }
}

impl Default for OptimizeOptions {
    /// The paper-sized run's termination (50 generations), seed 0, all cores, no checkpoint.
    fn default() -> Self {
        OptimizeOptions {
            seed: 0,
            termination: Termination {
                generations: Some(50),
                ..Default::default()
            },
            threads: None,
            checkpoint: None,
            rescore: None,
            reevaluate: None,
        }
    }
}

/// The paper's QEA options for a run seeded `seed`: population 20, 16 bits, the paper's gates.
pub fn paper_qea(seed: u64) -> QeaOptions {
    QeaOptions {
        population: 20,
        seed,
        ..Default::default()
    }
}

/// The outcome of [`optimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeResult {
    /// The best candidate's walking parameters (SI).
    pub params: WalkParams,
    /// The best candidate vector, one value per name (cm for the lengths, see [`super::space`]).
    pub x: Vec<f64>,
    /// Its fitness (eq. 15, mean over its episodes).
    pub fitness: f64,
    /// Its episodes, simulated again after the run (the simulation is deterministic, so their mean is
    /// `fitness` bit for bit).
    pub best: CandidateScore,
    /// Why the run ended.
    pub reason: StopReason,
    /// Per-generation history (best so far, mean and worst of the generation; evaluations; wall time).
    pub history: Vec<GenerationRecord>,
    /// Generations evaluated (including generation 0).
    pub generations: u64,
    /// Candidates evaluated (each `episodes_per_candidate` episodes).
    pub evaluations: u64,
    /// The optimizer's smallest step per parameter (vector units): the QEA's (hi - lo) / (2^bits - 1),
    /// 0 for a continuous optimizer.
    pub resolution: Vec<f64>,
    /// The optimizer's name ([`AskTell::name`]).
    pub optimizer: String,
    /// The optimizer's settings ([`AskTell::settings`]).
    pub optimizer_settings: Value,
    /// What the search simulated in this call (a resumed run counts from the resume): episodes,
    /// simulated seconds, and what early ends saved. The final re-simulation of `best` and the
    /// re-scoring are not included.
    pub search_stats: EpisodeStats,
    /// With [`OptimizeOptions::rescore`]: the re-scored candidates, best search fitness first. The
    /// result (`params`, `x`, `fitness`, `best`) is then the one with the best re-scored fitness.
    pub rescored: Vec<RescoredCandidate>,
    /// With [`OptimizeOptions::reevaluate`]: the result's episodes and fitness on the fresh seeds.
    pub reevaluated: Option<CandidateScore>,
}

const FORMAT: &str = "cpgwalk.optimize/3";
/// The formats of older versions' checkpoints: refused by name (/1 has no checksum, /2 holds a QEA only).
const OLDER_FORMATS: [&str; 2] = ["cpgwalk.optimize/1", "cpgwalk.optimize/2"];
/// The checkpoint file's key of the checksum.
const CHECKSUM_KEY: &str = "sha256";

/// A candidate the driver remembers: its vector and (search) fitness.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Candidate {
    /// The vector (cm for the lengths).
    pub x: Vec<f64>,
    /// Its fitness in the search.
    #[serde(with = "cpg_core::qea::serde_float")]
    pub fitness: f64,
}

/// What the driver knows of a run between generations, whatever the optimizer: the generation count, the
/// history and the best candidates evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunState {
    /// Generations evaluated (the next one's index).
    pub generation: u64,
    /// Candidates evaluated.
    pub evaluations: u64,
    /// One record per generation.
    pub history: Vec<GenerationRecord>,
    /// The best distinct candidates evaluated, best first (the earlier among equal fitness), at most
    /// `archive_size`: what the re-scoring takes for an optimizer without its own memory.
    pub archive: Vec<Candidate>,
    /// How many candidates `archive` keeps.
    pub archive_size: usize,
    /// Wall time of the generations so far, s (summed over resumed runs).
    pub wall_time_s: f64,
}

impl RunState {
    fn new(archive_size: usize) -> Self {
        RunState {
            generation: 0,
            evaluations: 0,
            history: Vec::new(),
            archive: Vec::new(),
            archive_size,
            wall_time_s: 0.0,
        }
    }

    /// The criterion that ends the run before the next generation, if any (target, then generations; the
    /// budget is checked once the optimizer has asked for its population).
    fn stop_reason(&self, termination: &Termination) -> Option<StopReason> {
        termination.stop_reason(self.history.last().map(|h| h.best), self.generation, None)
    }

    /// Records one generation: its history row (best so far, the generation's mean and worst) and the
    /// archive.
    fn record(&mut self, xs: &[Vec<f64>], fitness: &[f64], wall_time_s: f64) {
        for (x, &f) in xs.iter().zip(fitness) {
            if self.archive.iter().any(|c| c.x == *x) {
                continue;
            }
            let at = self.archive.partition_point(|c| c.fitness <= f);
            if at < self.archive_size {
                self.archive.insert(
                    at,
                    Candidate {
                        x: x.clone(),
                        fitness: f,
                    },
                );
                self.archive.truncate(self.archive_size);
            }
        }
        self.evaluations += xs.len() as u64;
        let previous = self.history.last().map_or(f64::INFINITY, |h| h.best);
        let least = fitness.iter().copied().fold(f64::INFINITY, f64::min);
        self.history.push(GenerationRecord {
            generation: self.generation,
            best: previous.min(least),
            mean: fitness.iter().sum::<f64>() / fitness.len() as f64,
            worst: fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            evaluations: self.evaluations,
            wall_time_s,
        });
        self.generation += 1;
    }
}

/// The optimizer's part of a checkpoint.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OptimizerState {
    name: String,
    settings: Value,
    state: Value,
}

/// A checkpoint: the optimizer's state and the driver's, with a description of the objective they were
/// optimizing, so a resume with a different set-up or optimizer is refused instead of silently mixing two
/// problems.
///
/// The file is this struct as a JSON object plus a `sha256` key: the SHA-256 (64 lowercase hex digits)
/// of the UTF-8 bytes of the rest of the object written by serde_json as a `serde_json::Value`, compact,
/// keys sorted, numbers as serde_json writes them (an f64 as the shortest decimal that reads back to it).
/// A file whose checksum does not match (an edited fitness, a damaged byte) is refused by name.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    format: String,
    /// The objective's set-up, part by part (model, names, bounds, base, weights, episode, seeds).
    setup: BTreeMap<String, String>,
    /// The run seed.
    seed: u64,
    /// The optimizer: name, settings and state ([`AskTell::state`]).
    optimizer: OptimizerState,
    /// The driver's state.
    run: RunState,
}

/// The set-up of `objective` as text, part by part (`{:?}` of f64 is exact, so equal text is equal values).
fn setup_of(objective: &WalkingObjective) -> BTreeMap<String, String> {
    let space = objective.space();
    let names: Vec<&str> = space.names().iter().map(|n| n.as_str()).collect();
    [
        ("model", objective.model().source.clone()),
        ("names", format!("{names:?}")),
        ("bounds", format!("{:?}", space.bounds())),
        ("base", format!("{:?}", space.base())),
        ("weights", format!("{:?}", objective.weights())),
        ("episode", format!("{:?}", objective.episode_options())),
        ("seeds", format!("{:?}", objective.seeds())),
        ("seed_schedule", objective.schedule().as_str().to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

/// Settings added to the episode after checkpoints were written, as they print at the default that reproduces
/// the episodes from before: a checkpoint that does not show one ran with its default.
const ADDED_DEFAULTS: &[&str] = &[
    ", ground_contact_frequency: 60.0",
    ", imu: ImuParams { rate: 0.0, gyro_noise: 0.0, gyro_bias: 0.0, accel_noise: 0.0, accel_bias: 0.0 }",
    ", gyro_balance: 0.0",
];

/// Whether a checkpoint's setup value `saved` is the run's `now`, the [`ADDED_DEFAULTS`] that `saved` predates
/// left out.
fn same_setup(saved: &str, now: &str) -> bool {
    if saved == now {
        return true;
    }
    let stripped = ADDED_DEFAULTS
        .iter()
        .filter(|a| !saved.contains(**a))
        .fold(now.to_string(), |s, a| s.replacen(a, "", 1));
    saved == stripped
}

/// The checksum of a checkpoint's `value` without its checksum (see [`Checkpoint`]).
fn checksum(value: &Value) -> Result<String> {
    let text = serde_json::to_string(value).map_err(|e| Error::invalid("checkpoint", "(state)", e.to_string()))?;
    Ok(Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

impl Checkpoint {
    /// The checkpoint of `optimizer` and `run` optimizing `objective` with run seed `seed`.
    fn new(objective: &WalkingObjective, seed: u64, optimizer: &dyn AskTell, run: &RunState) -> Result<Self> {
        Ok(Checkpoint {
            format: FORMAT.to_string(),
            setup: setup_of(objective),
            seed,
            optimizer: OptimizerState {
                name: optimizer.name(),
                settings: optimizer.settings()?,
                state: optimizer.state()?,
            },
            run: run.clone(),
        })
    }

    /// The optimizer's name.
    pub fn optimizer(&self) -> &str {
        &self.optimizer.name
    }

    /// The optimizer's state ([`AskTell::state`]).
    pub fn optimizer_state(&self) -> &Value {
        &self.optimizer.state
    }

    /// The driver's state.
    pub fn run(&self) -> &RunState {
        &self.run
    }

    /// As JSON (f64 exact), with its checksum.
    pub fn to_json(&self) -> Result<String> {
        let bad = |e: serde_json::Error| Error::invalid("checkpoint", "(state)", e.to_string());
        let mut value = serde_json::to_value(self).map_err(bad)?;
        let sum = checksum(&value)?;
        value
            .as_object_mut()
            .expect("a struct serializes to an object")
            .insert(CHECKSUM_KEY.to_string(), sum.into());
        serde_json::to_string(&value).map_err(bad)
    }

    /// From [`Self::to_json`] output: the checksum is verified, then the layout.
    pub fn from_json(json: &str) -> Result<Self> {
        let bad = |e: serde_json::Error| Error::invalid("checkpoint", "(file)", e.to_string());
        let mut value: Value = serde_json::from_str(json).map_err(bad)?;
        let format = value
            .get("format")
            .and_then(|f| f.as_str())
            .unwrap_or("(none)")
            .to_string();
        if OLDER_FORMATS.contains(&format.as_str()) {
            return Err(Error::invalid(
                "checkpoint",
                format!("{format:?}"),
                format!("written by an older cpgwalk: {FORMAT} checkpoints hold any optimizer; start a new run"),
            ));
        }
        if format != FORMAT {
            return Err(Error::invalid(
                "checkpoint",
                format!("{format:?}"),
                format!("not a {FORMAT} checkpoint"),
            ));
        }
        let saved = value.as_object_mut().and_then(|o| o.remove(CHECKSUM_KEY));
        let Some(saved) = saved.as_ref().and_then(|s| s.as_str()) else {
            return Err(Error::invalid(
                "checkpoint",
                "(sha256)",
                "missing: the file was modified or damaged",
            ));
        };
        if saved != checksum(&value)? {
            return Err(Error::invalid(
                "checkpoint",
                "(sha256)",
                "does not match the contents: the file was modified or damaged after it was written",
            ));
        }
        serde_json::from_value(value).map_err(bad)
    }

    /// Reads a checkpoint file.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::file(path, &e))?;
        Checkpoint::from_json(&text).map_err(|e| Error::invalid("resume", path.display(), e.to_string()))
    }

    /// Writes the checkpoint to `path` atomically (a temporary file in the same folder, renamed).
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        let tmp = PathBuf::from(tmp);
        std::fs::write(&tmp, self.to_json()?).map_err(|e| Error::file(&tmp, &e))?;
        std::fs::rename(&tmp, path).map_err(|e| Error::file(path, &e))
    }

    /// Checks that this checkpoint was optimizing `objective` with run seed `seed` and an optimizer of
    /// `optimizer`'s name and settings; the error names the part that differs and shows both values.
    pub fn check_matches(&self, objective: &WalkingObjective, seed: u64, optimizer: &dyn AskTell) -> Result<()> {
        let differs = |what: &str, saved: &dyn std::fmt::Display, now: &dyn std::fmt::Display| {
            Error::invalid(
                "resume",
                format!("(checkpoint {what})"),
                format!("the checkpoint optimized with a different {what}: {saved}; this run: {now}"),
            )
        };
        let name = optimizer.name();
        if self.optimizer.name != name {
            return Err(differs("optimizer", &self.optimizer.name, &name));
        }
        let settings = optimizer.settings()?;
        if self.optimizer.settings != settings {
            return Err(differs("optimizer settings", &self.optimizer.settings, &settings));
        }
        for (key, value) in &setup_of(objective) {
            let saved = self.setup.get(key).map_or("(missing)", String::as_str);
            if !same_setup(saved, value) {
                return Err(differs(key, &saved, value));
            }
        }
        if self.seed != seed {
            return Err(differs("seed", &self.seed, &seed));
        }
        Ok(())
    }
}

/// Minimises `objective` with the QEA of `qea` options (seeded `options.seed`, see [`paper_qea`]), simulating
/// each population in parallel on a pool of `options.threads` workers: [`optimize_on`] with a
/// [`QeaOptimizer`] and a [`PoolEvaluator`].
///
/// Errors: as [`optimize_on`]; `qea.seed != options.seed`.
pub fn optimize<G>(
    objective: &WalkingObjective,
    qea: &QeaOptions,
    options: &OptimizeOptions,
    resume: Option<Checkpoint>,
    stop: Option<&AtomicBool>,
    on_generation: G,
) -> Result<OptimizeResult>
where
    G: FnMut(&GenerationRecord),
{
    if qea.seed != options.seed {
        return Err(Error::invalid(
            "seed",
            qea.seed,
            format!("the QEA's seed must be the run seed ({})", options.seed),
        ));
    }
    let pool = thread_pool(options.threads)?;
    let mut optimizer = QeaOptimizer::new(objective.space().bounds(), qea.clone())?;
    optimize_on(
        objective,
        &mut optimizer,
        options,
        resume,
        stop,
        &mut PoolEvaluator(&pool),
        on_generation,
    )
}

/// Checks a population the optimizer asked for: at least one row, at most [`MAX_POPULATION`], each inside
/// the search space (the error names the optimizer, the row and the field).
fn check_population(objective: &WalkingObjective, name: &str, xs: &[Vec<f64>]) -> Result<()> {
    if xs.is_empty() || xs.len() > MAX_POPULATION {
        return Err(Error::invalid(
            "optimizer",
            name,
            format!("asked for {} candidates: must be 1..={MAX_POPULATION}", xs.len()),
        ));
    }
    for (i, x) in xs.iter().enumerate() {
        objective.space().check(x, i).map_err(|e| {
            Error::invalid(
                "optimizer",
                name,
                format!("asked for a candidate outside the space: {e}"),
            )
        })?;
    }
    Ok(())
}

/// Minimises `objective` with `optimizer`, every episode (search, re-scoring, the result's episodes and
/// its re-evaluation) simulated by `evaluator`; `options.threads` is not used.
///
/// - Each generation: `optimizer.ask()`, the population checked, its `P * K` episodes as one job list
///   to `evaluator`, `optimizer.tell(...)`; everything but the episodes is sequential, so the result is
///   bit-identical for any thread count and any evaluator that meets [`EpisodeEvaluator`]'s contract.
/// - Before the first and after every generation the checkpoint (if asked) is written; then
///   `on_generation` sees the generation's record (progress display, live logging).
/// - `stop` is checked between generations: raising it (Ctrl-C) ends the run cleanly with the best so far
///   ([`StopReason::Stopped`]), as does [`Error::Interrupted`] from the optimizer after generation 0;
///   generation 0 always completes.
/// - `resume`: continue from a checkpoint of the same set-up, seed and optimizer
///   ([`Checkpoint::check_matches`]); the final result equals that of the uninterrupted run when the
///   optimizer restores exactly. `termination` counts from the start of the optimization.
/// - The result is the optimizer's best ([`AskTell::leaders`]) or the best candidate evaluated; with
///   [`OptimizeOptions::rescore`], the best re-scored of its top candidates.
///
/// Errors: invalid options, a mismatched checkpoint, a checkpoint that cannot be written, an optimizer
/// that fails or asks for candidates outside the space, the evaluator's (the checkpoint then holds the
/// last complete generation).
pub fn optimize_on<G>(
    objective: &WalkingObjective,
    optimizer: &mut dyn AskTell,
    options: &OptimizeOptions,
    resume: Option<Checkpoint>,
    stop: Option<&AtomicBool>,
    evaluator: &mut dyn EpisodeEvaluator,
    on_generation: G,
) -> Result<OptimizeResult>
where
    G: FnMut(&GenerationRecord),
{
    optimize_with(
        objective,
        optimizer,
        options,
        resume,
        stop,
        evaluator,
        None,
        on_generation,
    )
}

/// [`optimize_on`] with the re-scored candidates also scored by `validator` (another physics engine, e.g.
/// MuJoCo through the evaluator protocol) on the re-scoring's options and seeds: the result is then the
/// candidate whose worse engine is best ([`RescoredCandidate::selection_fitness`]), so the search's choice
/// does not rest on one engine's contact model. Without [`OptimizeOptions::rescore`] the validator is not
/// used.
///
/// Errors: as [`optimize_on`], and the validator's.
#[allow(clippy::too_many_arguments)]
pub fn optimize_with<G>(
    objective: &WalkingObjective,
    optimizer: &mut dyn AskTell,
    options: &OptimizeOptions,
    resume: Option<Checkpoint>,
    stop: Option<&AtomicBool>,
    evaluator: &mut dyn EpisodeEvaluator,
    validator: Option<&mut dyn EpisodeEvaluator>,
    mut on_generation: G,
) -> Result<OptimizeResult>
where
    G: FnMut(&GenerationRecord),
{
    let stats_before = objective.stats();
    let termination = &options.termination;
    termination.validate(1)?;
    if let Some(r) = &options.rescore {
        if r.top_k == 0 {
            return Err(Error::invalid("rescore_top", 0, "must be >= 1"));
        }
        r.episode.validate()?;
    }
    let named = options.rescore.as_ref().and_then(|r| r.validator.as_deref());
    if named.is_some() != validator.is_some() {
        return Err(Error::invalid(
            "validator",
            named.unwrap_or("None"),
            "a validation needs both the validator's name (with re-scoring) and the validator",
        ));
    }
    let reevaluation = options
        .reevaluate
        .as_ref()
        .map(|r| {
            if r.episodes > super::objective::MAX_EPISODES {
                return Err(Error::invalid(
                    "reevaluate",
                    r.episodes,
                    format!("must be at most {}", super::objective::MAX_EPISODES),
                ));
            }
            let seeds = (0..r.episodes).map(|i| reevaluation_seed(options.seed, i)).collect();
            objective.with_seeds(r.episode.clone(), seeds)
        })
        .transpose()?;
    let top_k = options.rescore.as_ref().map_or(1, |r| r.top_k);
    let mut run = match resume {
        Some(c) => {
            c.check_matches(objective, options.seed, optimizer)?;
            if c.run.archive_size < top_k {
                return Err(Error::invalid(
                    "rescore_top",
                    top_k,
                    format!(
                        "the checkpoint kept the best {} candidates: resume with rescore_top <= that",
                        c.run.archive_size
                    ),
                ));
            }
            optimizer.restore(c.optimizer.state)?;
            c.run
        }
        None => RunState::new(top_k),
    };
    let name = optimizer.name();
    let save = |optimizer: &dyn AskTell, run: &RunState| match &options.checkpoint {
        Some(path) => Checkpoint::new(objective, options.seed, optimizer, run)?.write(path),
        None => Ok(()),
    };
    // Written once up front as well, so an unwritable path fails now rather than after a generation.
    save(optimizer, &run)?;
    let (clock, wall_before) = (Instant::now(), run.wall_time_s);
    let reason = loop {
        if let Some(reason) = run.stop_reason(termination) {
            break reason;
        }
        let started = run.generation > 0;
        if started && stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            break StopReason::Stopped;
        }
        let xs = match optimizer.ask() {
            Ok(xs) => xs,
            Err(Error::Interrupted) if started => break StopReason::Stopped,
            Err(e) => return Err(e),
        };
        check_population(objective, &name, &xs)?;
        if let Some(m) = termination.max_evaluations
            && run.evaluations + xs.len() as u64 > m
        {
            if !started {
                return Err(Error::invalid(
                    "max_evaluations",
                    m,
                    format!("must be >= the population the optimizer asks for ({})", xs.len()),
                ));
            }
            break StopReason::Evaluations;
        }
        let seeds = objective.generation_seeds(run.generation);
        let fitness: Vec<f64> = objective
            .score_all_on(&xs, &seeds, &mut *evaluator)?
            .into_iter()
            .map(|c| c.fitness)
            .collect();
        match optimizer.tell(&xs, &fitness) {
            Ok(()) => {}
            Err(Error::Interrupted) if started => break StopReason::Stopped,
            Err(e) => return Err(e),
        }
        run.wall_time_s = wall_before + clock.elapsed().as_secs_f64();
        run.record(&xs, &fitness, run.wall_time_s);
        save(optimizer, &run)?;
        on_generation(run.history.last().expect("a generation was just recorded"));
    };
    let leaders = optimizer.leaders(top_k).unwrap_or_else(|| {
        run.archive
            .iter()
            .take(top_k)
            .map(|c| (c.x.clone(), c.fitness))
            .collect()
    });
    let (mut x, mut fitness) = leaders
        .first()
        .cloned()
        .ok_or_else(|| Error::invalid("generations", 0, "no generation was evaluated"))?;
    let search_stats = objective.stats().since(&stats_before);
    let mut rescored = Vec::new();
    if let Some(r) = &options.rescore {
        let exact = match r.episodes {
            Some(n) if n > super::objective::MAX_EPISODES || n == 0 => {
                return Err(Error::invalid(
                    "rescore_episodes",
                    n,
                    format!("must be in 1..={}", super::objective::MAX_EPISODES),
                ));
            }
            Some(n) => objective.with_seeds(
                r.episode.clone(),
                (0..n)
                    .map(|i| super::objective::episode_seed(options.seed, i))
                    .collect(),
            )?,
            None => objective.with_episode_options(r.episode.clone())?,
        };
        let xs: Vec<Vec<f64>> = leaders.iter().map(|(x, _)| x.clone()).collect();
        let scores = exact.score_all_on(&xs, exact.seeds(), &mut *evaluator)?;
        let validations: Vec<Option<CandidateScore>> = match validator {
            Some(v) => exact
                .score_all_on(&xs, exact.seeds(), v)?
                .into_iter()
                .map(Some)
                .collect(),
            None => vec![None; xs.len()],
        };
        rescored = leaders
            .into_iter()
            .zip(scores)
            .zip(validations)
            .map(|(((x, search_fitness), score), validation)| RescoredCandidate {
                x,
                search_fitness,
                score,
                validation,
            })
            .collect();
        // The lowest selection fitness; the better search fitness among equals (the list is sorted).
        let pick = rescored
            .iter()
            .enumerate()
            .min_by(|a, b| {
                a.1.selection_fitness()
                    .total_cmp(&b.1.selection_fitness())
                    .then(a.0.cmp(&b.0))
            })
            .map(|(_, c)| c)
            .expect("top_k >= 1 and one generation evaluated");
        (x, fitness) = (pick.x.clone(), pick.search_fitness);
    }
    let one = std::slice::from_ref(&x);
    let scored = objective
        .score_all_on(one, objective.seeds(), &mut *evaluator)?
        .pop()
        .expect("one candidate in, one score out");
    let reevaluated = match reevaluation {
        Some(o) => o.score_all_on(one, o.seeds(), &mut *evaluator)?.pop(),
        None => None,
    };
    Ok(OptimizeResult {
        params: objective.params(&x),
        x,
        fitness,
        best: scored,
        reason,
        resolution: optimizer.resolution(objective.space().dimension()),
        optimizer: name,
        optimizer_settings: optimizer.settings()?,
        history: run.history,
        generations: run.generation,
        evaluations: run.evaluations,
        search_stats,
        rescored,
        reevaluated,
    })
}

#[cfg(test)]
mod tests {
    use super::same_setup;

    #[test]
    fn a_checkpoint_from_before_an_added_setting_matches_the_setting_at_its_default() {
        let before = "WorldParams { dt: 0.002, payload: 0.0 }, control_period: 0.008";
        let now = "WorldParams { dt: 0.002, payload: 0.0, ground_contact_frequency: 60.0 }, control_period: 0.008";
        assert!(same_setup(before, now));
        assert!(same_setup(now, now));
        // Another value of the added setting is another episode, and so is any other difference.
        let softer = now.replace("60.0", "30.0");
        assert!(!same_setup(before, &softer));
        assert!(!same_setup(now, &softer));
        assert!(!same_setup(&before.replace("0.002", "0.001"), now));
    }

    #[test]
    fn every_added_default_is_in_the_episode_as_it_prints_now() {
        // A checkpoint's episode printed before every added setting is today's default episode without them.
        let now = format!("{:?}", crate::options::EpisodeOptions::default());
        let mut before = now.clone();
        for a in super::ADDED_DEFAULTS {
            assert_eq!(now.matches(a).count(), 1, "{a} in {now}");
            before = before.replacen(a, "", 1);
        }
        assert!(same_setup(&before, &now));
        assert!(!same_setup(
            &before,
            &now.replace("gyro_balance: 0.0", "gyro_balance: 1.0")
        ));
    }
}
