//! The walking optimization of Park et al. (Sec. 2.4): an optimizer (the paper's QEA of `cpg_core::qea`, or
//! any other behind [`AskTell`]) minimising eq. (15) of simulated episodes over a configurable set of
//! [`WalkParams`](crate::params::WalkParams) fields.
//!
//! - [`space`]: which fields (default the paper's eight: AX, AY, AZ, Zc, A_tau, k1, k2, k3), within
//!   which bounds (documented there), on top of a base parameter set.
//! - [`objective`]: a candidate's fitness = eq. (15) (`cpg_core::fitness::walking_fitness`) of its
//!   episode, or the mean over K episodes on seeds `run_seed + 0 .. K-1`, the same for every candidate.
//!   An episode that cannot be simulated scores as a numerical failure (the worst class of eq. 15).
//! - [`ask_tell`]: the seam an optimizer implements ([`AskTell`]: ask for a population, tell its fitness,
//!   save and restore its state); the QEA is [`QeaOptimizer`].
//! - [`driver`]: [`optimize_on`] runs an optimizer with the population's episodes in parallel (one world
//!   per episode), a checkpoint every generation, a stop flag, and exact resume; optionally on a cheap
//!   physics profile with early ends, its best candidates re-scored on an exact one ([`Rescore`]).
//!   [`optimize`] is the QEA on a local thread pool.
//! - [`report`]: the run as JSON (`best.json`), under the names of the Python result record.
//!
//! # Determinism
//! Every episode is a pure function of its parameters and seed (rapier's enhanced determinism), every
//! QEA draw a pure function of (seed, generation, individual), and everything order-dependent (the mean
//! over episodes, the optimizer's update) runs sequentially in index order: the history and the best
//! solution are bit-identical for any thread count, and a run resumed from a checkpoint ends exactly as
//! the uninterrupted one (for any optimizer that restores its state exactly).
//!
//! ```no_run
//! use std::sync::Arc;
//! use cpg_core::fitness::FitnessWeights;
//! use hsr_sim::episode::EpisodeOptions;
//! use hsr_sim::model::RobotModel;
//! use hsr_sim::optimize::{OptimizeOptions, SearchSpace, WalkingObjective, optimize, paper_qea};
//! use hsr_sim::params::WalkParams;
//! let model = Arc::new(RobotModel::hsr9());
//! let space = SearchSpace::paper(WalkParams::preset("walk")?, &model)?;
//! let objective =
//!     WalkingObjective::new(model, space, FitnessWeights::default(), EpisodeOptions::default(), 1, 0)?;
//! let r = optimize(&objective, &paper_qea(0), &OptimizeOptions::default(), None, None, |_| {})?;
//! println!("best fitness {} with {:?}", r.fitness, r.params);
//! # Ok::<(), hsr_sim::Error>(())
//! ```

pub mod ask_tell;
pub mod driver;
pub mod objective;
pub mod report;
pub mod setup;
pub mod space;

pub use ask_tell::{AskTell, QeaOptimizer};
pub use driver::{
    Candidate, Checkpoint, OptimizeOptions, OptimizeResult, Reevaluate, Rescore, RescoredCandidate, RunState, optimize,
    optimize_on, optimize_with, paper_qea,
};
pub use objective::{
    CandidateScore, END_REASONS, EpisodeEvaluator, EpisodeScore, EpisodeStats, PoolEvaluator, SeedSchedule,
    WalkingObjective, episode_seed, reevaluation_seed,
};
pub use setup::{ObjectiveSetup, SETUP_FORMAT};
pub use space::{ALL_PARAMS, DEFAULT_PARAMS, ParamName, SearchSpace, resolve_bounds};
