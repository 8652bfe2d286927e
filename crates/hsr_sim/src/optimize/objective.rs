//! The walking objective: a candidate vector -> [`WalkParams`] -> K simulated episodes -> the mean of
//! eq. (15) over them (lower is better).

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use cpg_core::fitness::{EpisodeOutcome, FitnessWeights, walking_fitness};
use rayon::prelude::*;

use crate::episode::{EpisodeOptions, run_episode};
use crate::error::{Error, Result};
use crate::model::RobotModel;
use crate::params::WalkParams;
use crate::rollout::{EndReason, Metrics};

use super::space::SearchSpace;

/// The seed of episode `index` of every candidate of a run seeded `run_seed`: `run_seed + index`
/// (wrapping). Episode 0 uses the run seed itself, so `cpgwalk walk --params best.json --seed S` replays
/// the best candidate's first episode exactly.
pub fn episode_seed(run_seed: u64, index: usize) -> u64 {
    run_seed.wrapping_add(index as u64)
}

/// Offset of the re-evaluation seeds from the run seed: far from the training seeds `run_seed + 0 .. K`.
const REEVALUATION_OFFSET: u64 = 1 << 32;

/// Most episodes per candidate, and per re-evaluation: more is refused before their seeds are allocated
/// (10^9 would take gigabytes before the first episode, and years).
pub const MAX_EPISODES: usize = 100_000;

/// The seed of re-evaluation episode `index` of a run seeded `run_seed`: `run_seed + 2^32 + index`
/// (wrapping), fresh for any run with fewer than 2^32 training episodes per candidate.
pub fn reevaluation_seed(run_seed: u64, index: usize) -> u64 {
    run_seed.wrapping_add(REEVALUATION_OFFSET).wrapping_add(index as u64)
}

/// One episode of a candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeScore {
    /// The episode's seed.
    pub seed: u64,
    /// Eq. (15) of the episode.
    pub fitness: f64,
    /// Why it ended ([`EndReason::NumericalFailure`] also when the episode could not be simulated).
    pub end_reason: EndReason,
    /// Its metrics (all zero when the episode could not be simulated).
    pub metrics: Metrics,
    /// The error, when the episode could not be simulated at all (scored as a numerical failure).
    pub error: Option<String>,
    /// Control ticks simulated (0 when the episode could not be simulated).
    pub ticks: u64,
}

/// A candidate's episodes and their mean fitness.
#[derive(Debug, Clone, PartialEq)]
pub struct CandidateScore {
    /// Mean of the episodes' fitness (summed in episode order, divided by K).
    pub fitness: f64,
    /// One entry per episode, in seed order.
    pub episodes: Vec<EpisodeScore>,
}

/// What an objective has simulated so far (counted with atomics, so only integers: the same totals
/// whatever the thread count).
#[derive(Debug, Default)]
struct Counters {
    episodes: AtomicU64,
    ticks: AtomicU64,
    /// Ticks the episodes would have run without early ends (a stalled episode counted to its time
    /// limit, as the fitness scores it).
    full_ticks: AtomicU64,
    /// Per [`EndReason`], in [`END_REASONS`] order.
    ends: [AtomicU64; END_REASONS.len()],
}

/// Every end reason, in the order of [`EpisodeStats::ends`].
pub const END_REASONS: [EndReason; 6] = EndReason::ALL;

/// A snapshot of what an objective has simulated ([`WalkingObjective::stats`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EpisodeStats {
    /// Episodes simulated.
    pub episodes: u64,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Simulated time the same episodes would have taken without early ends, s (a stalled episode
    /// counted to its time limit, as the fitness scores it).
    pub full_length_s: f64,
    /// Episodes per end reason, in [`END_REASONS`] order.
    pub ends: [u64; END_REASONS.len()],
}

impl EpisodeStats {
    /// What was simulated after the snapshot `before` of the same objective.
    pub fn since(&self, before: &EpisodeStats) -> EpisodeStats {
        EpisodeStats {
            episodes: self.episodes - before.episodes,
            simulated_s: self.simulated_s - before.simulated_s,
            full_length_s: self.full_length_s - before.full_length_s,
            ends: std::array::from_fn(|i| self.ends[i] - before.ends[i]),
        }
    }

    /// The share of the full-length simulated time that early ends saved, in [0, 1].
    pub fn saved_share(&self) -> f64 {
        if self.full_length_s > 0.0 {
            1.0 - self.simulated_s / self.full_length_s
        } else {
            0.0
        }
    }
}

/// Which seeds a generation's candidates are simulated on. Within a generation every candidate gets the
/// same K seeds either way (common random numbers: candidates are compared on the same perturbations).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeedSchedule {
    /// The same K seeds `run_seed + 0 .. K` in every generation: a fitness is a pure function of the
    /// candidate, so fitnesses of different generations compare exactly (but the search may fit those K
    /// draws).
    #[default]
    Run,
    /// Fresh seeds every generation, `run_seed + g K + 0 .. K` in generation g (generation 0 as `Run`):
    /// the search cannot fit a fixed set of draws, at the price of comparing B(t) across generations on
    /// different draws. Re-scoring and the result's episodes use generation 0's seeds.
    Generation,
}

impl SeedSchedule {
    /// `"run"` or `"generation"`, the names of the Python API and `best.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            SeedSchedule::Run => "run",
            SeedSchedule::Generation => "generation",
        }
    }
}

impl std::str::FromStr for SeedSchedule {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "run" => Ok(SeedSchedule::Run),
            "generation" => Ok(SeedSchedule::Generation),
            _ => Err(Error::invalid(
                "seed_schedule",
                format!("{s:?}"),
                "must be \"run\" or \"generation\"",
            )),
        }
    }
}

/// Where episodes are simulated: a thread pool here ([`PoolEvaluator`]) or workers elsewhere (the Python
/// binding's executors and Ray actors).
///
/// An implementation returns one score per job, in the order of `jobs`, each computed as
/// [`WalkingObjective::score_episode`] of the job's candidate and seed on `objective`'s set-up. Episodes are
/// pure functions of those, so a run's result does not depend on where (or how many times) they ran.
pub trait EpisodeEvaluator {
    /// Scores every `(candidate, seed)` job on `objective`. Errors end the run (a worker that cannot
    /// load the model, a lost cluster); an episode that fails to simulate is a score, not an error.
    fn score_episodes(&mut self, objective: &WalkingObjective, jobs: &[(&[f64], u64)]) -> Result<Vec<EpisodeScore>>;
}

/// Episodes on a rayon pool, one task per episode.
pub struct PoolEvaluator<'a>(pub &'a rayon::ThreadPool);

impl EpisodeEvaluator for PoolEvaluator<'_> {
    fn score_episodes(&mut self, objective: &WalkingObjective, jobs: &[(&[f64], u64)]) -> Result<Vec<EpisodeScore>> {
        // One task per episode (`with_max_len(1)`): episodes last from 0.1 s (an early fall) to the whole
        // time limit, and rayon's default splitting into runs of several episodes leaves a thread idle.
        Ok(self.0.install(|| {
            jobs.par_iter()
                .with_max_len(1)
                .map(|&(x, seed)| objective.score_episode(x, seed))
                .collect()
        }))
    }
}

/// Eq. (15) of simulated walking episodes, for candidates of a [`SearchSpace`].
///
/// Every candidate is simulated on the same K seeds ([`episode_seed`]), so candidates are compared on
/// equal terms and the score is a pure function of the candidate. An episode that cannot be simulated
/// (an error from [`run_episode`]; the space's bounds are checked up front, so this means a bug or a
/// model the candidate cannot drive) is scored as a numerical failure, the worst class of eq. (15)
/// (`cpg_core::fitness`), and its error is kept in [`EpisodeScore::error`]: the optimization goes on.
#[derive(Debug, Clone)]
pub struct WalkingObjective {
    model: Arc<RobotModel>,
    space: SearchSpace,
    weights: FitnessWeights,
    episode: EpisodeOptions,
    seeds: Vec<u64>,
    schedule: SeedSchedule,
    counters: Arc<Counters>,
}

impl WalkingObjective {
    /// The objective of `space` on `model`: episodes run with `episode` (link poses are never recorded),
    /// `episodes_per_candidate` of them per candidate with seeds derived from `run_seed`, scored with
    /// `weights`.
    ///
    /// The fall penalty scales with the steps missing from a complete episode, so `weights.target_steps`
    /// is replaced by the episode's `max_steps`.
    ///
    /// Errors: invalid `weights` or `episode` options, or `episodes_per_candidate` = 0.
    pub fn new(
        model: Arc<RobotModel>,
        space: SearchSpace,
        weights: FitnessWeights,
        mut episode: EpisodeOptions,
        episodes_per_candidate: usize,
        run_seed: u64,
    ) -> Result<Self> {
        episode.validate()?;
        let weights = FitnessWeights {
            target_steps: episode.max_steps,
            ..weights
        };
        weights.validate()?;
        if !(1..=MAX_EPISODES).contains(&episodes_per_candidate) {
            return Err(Error::invalid(
                "episodes_per_candidate",
                episodes_per_candidate,
                format!("must be in 1..={MAX_EPISODES}"),
            ));
        }
        episode.record_links = false;
        let seeds = (0..episodes_per_candidate).map(|e| episode_seed(run_seed, e)).collect();
        Ok(WalkingObjective {
            model,
            space,
            weights,
            episode,
            seeds,
            schedule: SeedSchedule::Run,
            counters: Arc::default(),
        })
    }

    /// The same objective with the seeds of each generation chosen by `schedule`.
    pub fn with_schedule(self, schedule: SeedSchedule) -> Self {
        WalkingObjective { schedule, ..self }
    }

    /// The seed schedule of the search.
    pub fn schedule(&self) -> SeedSchedule {
        self.schedule
    }

    /// The seeds of generation `generation`'s candidates (see [`SeedSchedule`]).
    pub fn generation_seeds(&self, generation: u64) -> Vec<u64> {
        match self.schedule {
            SeedSchedule::Run => self.seeds.clone(),
            SeedSchedule::Generation => {
                let k = self.seeds.len() as u64;
                let first = generation.wrapping_mul(k);
                self.seeds.iter().map(|s| s.wrapping_add(first)).collect()
            }
        }
    }

    /// The same objective (space, weights, seeds) on other episode options: the re-scoring of a
    /// multi-fidelity run. Errors: invalid options, or a different number of steps (the fall penalty's
    /// scale).
    pub fn with_episode_options(&self, mut episode: EpisodeOptions) -> Result<Self> {
        episode.validate()?;
        if episode.max_steps != self.episode.max_steps {
            return Err(Error::invalid(
                "steps",
                episode.max_steps,
                format!("must equal the search's steps ({})", self.episode.max_steps),
            ));
        }
        episode.record_links = false;
        Ok(WalkingObjective {
            episode,
            counters: Arc::default(),
            ..self.clone()
        })
    }

    /// The same objective (space, weights) on other episode options and `seeds`: the re-evaluation of a
    /// run's result on fresh episodes. Errors: invalid options, no seed, or a different number of steps.
    pub fn with_seeds(&self, episode: EpisodeOptions, seeds: Vec<u64>) -> Result<Self> {
        if seeds.is_empty() {
            return Err(Error::invalid("reevaluate", 0, "must be >= 1 episodes"));
        }
        Ok(WalkingObjective {
            seeds,
            schedule: SeedSchedule::Run,
            ..self.with_episode_options(episode)?
        })
    }

    /// What this objective has simulated so far (clones share the count).
    pub fn stats(&self) -> EpisodeStats {
        let c = &self.counters;
        let dt = self.episode.sim.control_period;
        EpisodeStats {
            episodes: c.episodes.load(Ordering::Relaxed),
            simulated_s: c.ticks.load(Ordering::Relaxed) as f64 * dt,
            full_length_s: c.full_ticks.load(Ordering::Relaxed) as f64 * dt,
            ends: std::array::from_fn(|i| c.ends[i].load(Ordering::Relaxed)),
        }
    }

    /// Counts scored episodes into [`Self::stats`] (on the driver, whatever simulated them).
    fn count(&self, episodes: &[EpisodeScore]) {
        let c = &self.counters;
        for e in episodes {
            c.episodes.fetch_add(1, Ordering::Relaxed);
            c.ticks.fetch_add(e.ticks, Ordering::Relaxed);
            let full = if e.end_reason == EndReason::Stalled {
                self.episode.max_ticks() as u64
            } else {
                e.ticks
            };
            c.full_ticks.fetch_add(full, Ordering::Relaxed);
            let i = END_REASONS
                .iter()
                .position(|&r| r == e.end_reason)
                .expect("every end reason is listed");
            c.ends[i].fetch_add(1, Ordering::Relaxed);
        }
    }

    /// The search space.
    pub fn space(&self) -> &SearchSpace {
        &self.space
    }

    /// The robot.
    pub fn model(&self) -> &Arc<RobotModel> {
        &self.model
    }

    /// The fitness weights.
    pub fn weights(&self) -> &FitnessWeights {
        &self.weights
    }

    /// The episode options.
    pub fn episode_options(&self) -> &EpisodeOptions {
        &self.episode
    }

    /// The seeds every candidate is simulated on.
    pub fn seeds(&self) -> &[u64] {
        &self.seeds
    }

    /// The walking parameters of candidate `x` (cm for the lengths).
    pub fn params(&self, x: &[f64]) -> WalkParams {
        self.space.params(x)
    }

    /// Simulates one episode of candidate `x` with `seed` and scores it.
    pub fn score_episode(&self, x: &[f64], seed: u64) -> EpisodeScore {
        let params = self.space.params(x);
        match run_episode(&self.model, &params, &self.episode, seed) {
            Ok(r) => EpisodeScore {
                seed,
                fitness: walking_fitness(&r.outcome(), &self.weights),
                end_reason: r.end_reason.unwrap_or(EndReason::TimeLimit),
                metrics: r.metrics,
                error: None,
                ticks: r.len() as u64,
            },
            Err(e) => {
                let failed = EpisodeOutcome {
                    numerical_failure: true,
                    ..Default::default()
                };
                EpisodeScore {
                    seed,
                    fitness: walking_fitness(&failed, &self.weights),
                    end_reason: EndReason::NumericalFailure,
                    metrics: Metrics::default(),
                    error: Some(e.to_string()),
                    ticks: 0,
                }
            }
        }
    }

    fn combine(&self, episodes: Vec<EpisodeScore>) -> CandidateScore {
        let sum: f64 = episodes.iter().map(|e| e.fitness).sum();
        CandidateScore {
            fitness: sum / episodes.len() as f64,
            episodes,
        }
    }

    /// Candidate `x`'s episodes, sequentially on this thread.
    pub fn score(&self, x: &[f64]) -> CandidateScore {
        let episodes: Vec<EpisodeScore> = self.seeds.iter().map(|&s| self.score_episode(x, s)).collect();
        self.count(&episodes);
        self.combine(episodes)
    }

    /// The fitness of candidate `x`, sequentially on this thread.
    pub fn evaluate(&self, x: &[f64]) -> f64 {
        self.score(x).fitness
    }

    /// Every candidate's episodes on `seeds` by `evaluator`: the `rows * K` episodes are one job list,
    /// collected in order and combined sequentially, so the result does not depend on where they ran.
    ///
    /// Errors: the evaluator's, or a wrong number of scores from it.
    pub fn score_all_on(
        &self,
        xs: &[Vec<f64>],
        seeds: &[u64],
        evaluator: &mut dyn EpisodeEvaluator,
    ) -> Result<Vec<CandidateScore>> {
        let jobs: Vec<(&[f64], u64)> = xs
            .iter()
            .flat_map(|x| seeds.iter().map(move |&s| (x.as_slice(), s)))
            .collect();
        let episodes = evaluator.score_episodes(self, &jobs)?;
        if episodes.len() != jobs.len() {
            return Err(Error::invalid(
                "evaluator",
                episodes.len(),
                format!("returned that many episode scores for {} episodes", jobs.len()),
            ));
        }
        self.count(&episodes);
        let mut episodes = episodes.into_iter();
        Ok((0..xs.len())
            .map(|_| self.combine(episodes.by_ref().take(seeds.len()).collect()))
            .collect())
    }

    /// Every candidate's episodes on `pool` (see [`Self::score_all_on`]), on this objective's seeds.
    pub fn score_all(&self, xs: &[Vec<f64>], pool: &rayon::ThreadPool) -> Vec<CandidateScore> {
        self.score_all_on(xs, &self.seeds, &mut PoolEvaluator(pool))
            .expect("the pool evaluator scores every job")
    }

    /// Every candidate's fitness on `pool` (see [`Self::score_all`]).
    pub fn evaluate_all(&self, xs: &[Vec<f64>], pool: &rayon::ThreadPool) -> Vec<f64> {
        self.score_all(xs, pool).into_iter().map(|c| c.fitness).collect()
    }

    /// Like [`Self::evaluate_all`] for vectors from outside the optimizer: each row is checked first
    /// (one finite value per name, inside the bounds; the error names the row and field).
    pub fn evaluate_checked(&self, xs: &[Vec<f64>], pool: &rayon::ThreadPool) -> Result<Vec<f64>> {
        self.evaluate_checked_on(xs, &mut PoolEvaluator(pool))
    }

    /// [`Self::evaluate_checked`] with the episodes simulated by `evaluator`.
    pub fn evaluate_checked_on(&self, xs: &[Vec<f64>], evaluator: &mut dyn EpisodeEvaluator) -> Result<Vec<f64>> {
        for (i, x) in xs.iter().enumerate() {
            self.space.check(x, i)?;
        }
        let scores = self.score_all_on(xs, &self.seeds, evaluator)?;
        Ok(scores.into_iter().map(|c| c.fitness).collect())
    }
}
