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
pub const END_REASONS: [EndReason; 6] = [
    EndReason::Steps,
    EndReason::Fall,
    EndReason::TimeLimit,
    EndReason::NumericalFailure,
    EndReason::Stalled,
    EndReason::Falling,
];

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
        if episodes_per_candidate == 0 {
            return Err(Error::invalid("episodes_per_candidate", 0, "must be >= 1"));
        }
        episode.record_links = false;
        let seeds = (0..episodes_per_candidate).map(|e| episode_seed(run_seed, e)).collect();
        Ok(WalkingObjective {
            model,
            space,
            weights,
            episode,
            seeds,
            counters: Arc::default(),
        })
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

    fn count(&self, end: EndReason, ticks: usize, stalled_full_ticks: usize) {
        let c = &self.counters;
        c.episodes.fetch_add(1, Ordering::Relaxed);
        c.ticks.fetch_add(ticks as u64, Ordering::Relaxed);
        let full = if end == EndReason::Stalled {
            stalled_full_ticks
        } else {
            ticks
        };
        c.full_ticks.fetch_add(full as u64, Ordering::Relaxed);
        let i = END_REASONS
            .iter()
            .position(|&e| e == end)
            .expect("every end reason is listed");
        c.ends[i].fetch_add(1, Ordering::Relaxed);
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
            Ok(r) => {
                let end_reason = r.end_reason.unwrap_or(EndReason::TimeLimit);
                self.count(end_reason, r.len(), self.episode.max_ticks());
                EpisodeScore {
                    seed,
                    fitness: walking_fitness(&r.outcome(), &self.weights),
                    end_reason,
                    metrics: r.metrics,
                    error: None,
                }
            }
            Err(e) => {
                self.count(EndReason::NumericalFailure, 0, 0);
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
        self.combine(self.seeds.iter().map(|&s| self.score_episode(x, s)).collect())
    }

    /// The fitness of candidate `x`, sequentially on this thread.
    pub fn evaluate(&self, x: &[f64]) -> f64 {
        self.score(x).fitness
    }

    /// Every candidate's episodes on `pool`: the `rows * K` episodes are one parallel job list (one
    /// world and one task each), collected in order and combined sequentially, so the result does not
    /// depend on the pool's size.
    pub fn score_all(&self, xs: &[Vec<f64>], pool: &rayon::ThreadPool) -> Vec<CandidateScore> {
        let k = self.seeds.len();
        let jobs: Vec<(usize, u64)> = (0..xs.len())
            .flat_map(|i| self.seeds.iter().map(move |&s| (i, s)))
            .collect();
        // One task per episode (`with_max_len(1)`): episodes last from 0.1 s (an early fall) to the whole
        // time limit, and rayon's default splitting into runs of several episodes leaves a thread idle.
        let episodes: Vec<EpisodeScore> = pool.install(|| {
            jobs.par_iter()
                .with_max_len(1)
                .map(|&(i, seed)| self.score_episode(&xs[i], seed))
                .collect()
        });
        let mut episodes = episodes.into_iter();
        (0..xs.len())
            .map(|_| self.combine(episodes.by_ref().take(k).collect()))
            .collect()
    }

    /// Every candidate's fitness on `pool` (see [`Self::score_all`]).
    pub fn evaluate_all(&self, xs: &[Vec<f64>], pool: &rayon::ThreadPool) -> Vec<f64> {
        self.score_all(xs, pool).into_iter().map(|c| c.fitness).collect()
    }

    /// Like [`Self::evaluate_all`] for vectors from outside the optimizer: each row is checked first
    /// (one finite value per name, inside the bounds; the error names the row and field).
    pub fn evaluate_checked(&self, xs: &[Vec<f64>], pool: &rayon::ThreadPool) -> Result<Vec<f64>> {
        for (i, x) in xs.iter().enumerate() {
            self.space.check(x, i)?;
        }
        Ok(self.evaluate_all(xs, pool))
    }
}
