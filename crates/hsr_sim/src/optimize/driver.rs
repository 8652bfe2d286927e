//! Running the QEA on the walking objective: parallel population evaluation, a checkpoint file written
//! after every generation, the stop flag, resume, and the result with the best candidate's episodes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use cpg_core::qea::{GenerationRecord, Qea, QeaOptions, StopReason, Termination, thread_pool};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::episode::EpisodeOptions;
use crate::error::{Error, Result};
use crate::params::WalkParams;

use super::objective::{
    CandidateScore, EpisodeEvaluator, EpisodeStats, PoolEvaluator, WalkingObjective, reevaluation_seed,
};

/// How the optimization runs.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// QEA options: population, bits per parameter, the run seed (which also derives the episode seeds,
    /// see [`WalkingObjective::new`]), gate and migration settings.
    pub qea: QeaOptions,
    /// When to stop (generations count the initial population).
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
    /// How many of the search's best distinct candidates (from the QEA's per-individual bests B(t)) are
    /// re-scored. >= 1.
    pub top_k: usize,
    /// The episode options they are re-scored on (typically the `accurate` profile without early
    /// stops); the same seeds and weights as the search.
    pub episode: EpisodeOptions,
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
}

impl Default for OptimizeOptions {
    /// The paper-sized run: population 20, 50 generations, 16 bits, seed 0, all cores, no checkpoint.
    fn default() -> Self {
        OptimizeOptions {
            qea: QeaOptions {
                population: 20,
                ..Default::default()
            },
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
    /// Per-generation history (best, mean, worst fitness; evaluations; wall time).
    pub history: Vec<GenerationRecord>,
    /// Generations evaluated (including generation 0).
    pub generations: u64,
    /// Candidates evaluated (each `episodes_per_candidate` episodes).
    pub evaluations: u64,
    /// Resolution floor of the encoding per parameter (vector units), (hi - lo) / (2^bits - 1).
    pub resolution: Vec<f64>,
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

const FORMAT: &str = "cpgwalk.optimize/2";
/// The format of the checkpoints of older versions, which have no checksum: refused by name.
const FORMAT_WITHOUT_CHECKSUM: &str = "cpgwalk.optimize/1";
/// The checkpoint file's key of the checksum.
const CHECKSUM_KEY: &str = "sha256";

/// A checkpoint: the QEA state with a description of the objective it was optimizing, so a resume with
/// a different set-up is refused instead of silently mixing two problems.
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
    /// The optimizer (see `cpg_core::qea` checkpoints).
    qea: Qea,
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

/// The checksum of a checkpoint's `value` without its checksum (see [`Checkpoint`]).
fn checksum(value: &serde_json::Value) -> Result<String> {
    let text = serde_json::to_string(value).map_err(|e| Error::invalid("checkpoint", "(state)", e.to_string()))?;
    Ok(Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

impl Checkpoint {
    /// The checkpoint of `qea` optimizing `objective`.
    pub fn new(objective: &WalkingObjective, qea: &Qea) -> Self {
        Checkpoint {
            format: FORMAT.to_string(),
            setup: setup_of(objective),
            qea: qea.clone(),
        }
    }

    /// The optimizer state.
    pub fn qea(&self) -> &Qea {
        &self.qea
    }

    /// As JSON (f64 exact, see `cpg_core::qea`), with its checksum.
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

    /// From [`Self::to_json`] output: the checksum is verified, then the QEA state validated.
    pub fn from_json(json: &str) -> Result<Self> {
        let bad = |e: serde_json::Error| Error::invalid("checkpoint", "(file)", e.to_string());
        let mut value: serde_json::Value = serde_json::from_str(json).map_err(bad)?;
        let format = value
            .get("format")
            .and_then(|f| f.as_str())
            .unwrap_or("(none)")
            .to_string();
        if format == FORMAT_WITHOUT_CHECKSUM {
            return Err(Error::invalid(
                "checkpoint",
                format!("{format:?}"),
                format!(
                    "written by an older cpgwalk, without the checksum that {FORMAT} checkpoints carry: it cannot \
                     be verified, start a new run"
                ),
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

    /// Checks that this checkpoint was optimizing `objective` with `options`; the error names the part
    /// that differs and shows both values.
    pub fn check_matches(&self, objective: &WalkingObjective, options: &QeaOptions) -> Result<()> {
        let now = setup_of(objective);
        for (key, value) in &now {
            let saved = self.setup.get(key).map_or("(missing)", String::as_str);
            if saved != value {
                return Err(Error::invalid(
                    "resume",
                    format!("(checkpoint {key})"),
                    format!("the checkpoint optimized a different {key}: {saved}; this run: {value}"),
                ));
            }
        }
        if self.qea.options() != options {
            return Err(Error::invalid(
                "resume",
                "(checkpoint QEA options)",
                format!("the checkpoint used {:?}; this run: {options:?}", self.qea.options()),
            ));
        }
        Ok(())
    }
}

/// Minimises `objective` with the QEA, simulating each population in parallel.
///
/// - Each generation's `P * K` episodes are one parallel job list on a pool of `options.threads`
///   workers; everything else is sequential, so the result is bit-identical for any thread count.
/// - Before the first and after every generation the checkpoint (if asked) is written; then
///   `on_generation` sees the optimizer (progress display, live logging).
/// - `stop` is checked between generations: raising it (Ctrl-C) ends the run cleanly with the best so
///   far ([`StopReason::Stopped`]); generation 0 always completes.
/// - `resume`: continue from a checkpoint of the same set-up ([`Checkpoint::check_matches`]); the final
///   result equals that of the uninterrupted run (the random draws are pure functions of the seed,
///   generation and individual). `termination` counts from the start of the optimization.
///
/// Errors: invalid options, a mismatched checkpoint, a checkpoint that cannot be written.
pub fn optimize<G>(
    objective: &WalkingObjective,
    options: &OptimizeOptions,
    resume: Option<Checkpoint>,
    stop: Option<&AtomicBool>,
    on_generation: G,
) -> Result<OptimizeResult>
where
    G: FnMut(&Qea),
{
    let pool = thread_pool(options.threads)?;
    optimize_on(
        objective,
        options,
        resume,
        stop,
        &mut PoolEvaluator(&pool),
        on_generation,
    )
}

/// [`optimize`] with every episode (search, re-scoring, the result's episodes and its re-evaluation)
/// simulated by `evaluator` instead of a local thread pool; `options.threads` is not used. The result is
/// the same as [`optimize`]'s, bit for bit, for any evaluator that meets [`EpisodeEvaluator`]'s contract.
///
/// Errors: as [`optimize`], and the evaluator's (the run ends; the checkpoint holds the last complete
/// generation).
pub fn optimize_on<G>(
    objective: &WalkingObjective,
    options: &OptimizeOptions,
    resume: Option<Checkpoint>,
    stop: Option<&AtomicBool>,
    evaluator: &mut dyn EpisodeEvaluator,
    mut on_generation: G,
) -> Result<OptimizeResult>
where
    G: FnMut(&Qea),
{
    let space = objective.space();
    let stats_before = objective.stats();
    let mut qea = match resume {
        Some(c) => {
            c.check_matches(objective, &options.qea)?;
            c.qea
        }
        None => Qea::new(space.bounds(), options.qea.clone())?,
    };
    options.termination.validate(options.qea.population)?;
    if let Some(r) = &options.rescore {
        if r.top_k == 0 {
            return Err(Error::invalid("rescore_top", 0, "must be >= 1"));
        }
        r.episode.validate()?;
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
            let seeds = (0..r.episodes)
                .map(|i| reevaluation_seed(options.qea.seed, i))
                .collect();
            objective.with_seeds(r.episode.clone(), seeds)
        })
        .transpose()?;
    // Written once up front as well, so an unwritable path fails now rather than after a generation.
    if let Some(path) = &options.checkpoint {
        Checkpoint::new(objective, &qea).write(path)?;
    }
    let halt = AtomicBool::new(false);
    let mut failure: Option<Error> = None;
    let mut evaluation_failure: Option<Error> = None;
    let mut generation = qea.generation();
    let reason = qea.run_with(
        &options.termination,
        Some(&halt),
        |xs| {
            let seeds = objective.generation_seeds(generation);
            generation += 1;
            match objective.score_all_on(xs, &seeds, &mut *evaluator) {
                Ok(scores) => Some(scores.into_iter().map(|c| c.fitness).collect()),
                Err(e) => {
                    evaluation_failure = Some(e);
                    None
                }
            }
        },
        |q| {
            if let Some(path) = &options.checkpoint
                && failure.is_none()
                && let Err(e) = Checkpoint::new(objective, q).write(path)
            {
                failure = Some(e);
                halt.store(true, Ordering::Relaxed);
                return;
            }
            on_generation(q);
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                halt.store(true, Ordering::Relaxed);
            }
        },
    )?;
    if let Some(e) = evaluation_failure.or(failure) {
        return Err(e);
    }
    let best = qea
        .best()
        .ok_or_else(|| Error::invalid("generations", 0, "no generation was evaluated"))?;
    let search_stats = objective.stats().since(&stats_before);
    let (mut x, mut fitness) = (best.x, best.fitness);
    let mut rescored = Vec::new();
    if let Some(r) = &options.rescore {
        let exact = objective.with_episode_options(r.episode.clone())?;
        let leaders = top_distinct(&qea, r.top_k);
        let xs: Vec<Vec<f64>> = leaders.iter().map(|(x, _)| x.clone()).collect();
        let scores = exact.score_all_on(&xs, exact.seeds(), &mut *evaluator)?;
        rescored = leaders
            .into_iter()
            .zip(scores)
            .map(|((x, search_fitness), score)| RescoredCandidate {
                x,
                search_fitness,
                score,
            })
            .collect();
        // The lowest re-scored fitness; the better search fitness among equals (the list is sorted).
        let pick = rescored
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.score.fitness.total_cmp(&b.1.score.fitness).then(a.0.cmp(&b.0)))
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
        history: qea.history().to_vec(),
        generations: qea.generation(),
        evaluations: qea.evaluations(),
        resolution: qea.resolution(),
        search_stats,
        rescored,
        reevaluated,
    })
}

/// Up to `k` distinct candidates of the QEA's per-individual bests B(t), best fitness first (the lower
/// individual index among equals): the population's memory of the best it has seen, which a resumed run
/// restores from its checkpoint, so the re-scoring is the same after a resume.
fn top_distinct(qea: &Qea, k: usize) -> Vec<(Vec<f64>, f64)> {
    let mut order: Vec<usize> = (0..qea.best_solutions().len()).collect();
    let b = qea.best_solutions();
    order.sort_by(|&i, &j| b[i].fitness.total_cmp(&b[j].fitness).then(i.cmp(&j)));
    let mut out: Vec<(Vec<f64>, f64)> = Vec::new();
    for i in order {
        if out.len() == k {
            break;
        }
        let x = qea.encoding().decode(&b[i].bits);
        if !out.iter().any(|(y, _)| *y == x) {
            out.push((x, b[i].fitness));
        }
    }
    out
}
