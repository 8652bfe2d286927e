//! Many episodes in parallel: one world per episode, episodes spread over a rayon pool. Each episode
//! depends only on its own inputs and seed, so the results do not depend on the thread count.

use std::sync::Arc;

use rayon::prelude::*;

use crate::episode::{EpisodeOptions, run_episode};
use crate::error::Result;
use crate::model::RobotModel;
use crate::params::WalkParams;
use crate::rollout::Rollout;

/// One episode to run.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeSpec {
    /// Walking parameters.
    pub params: WalkParams,
    /// Options.
    pub options: EpisodeOptions,
    /// Seed of every random element.
    pub seed: u64,
}

/// Runs `specs` on `threads` threads (0 = all cores), results in the order of `specs`.
pub fn run_episodes(model: &Arc<RobotModel>, specs: &[EpisodeSpec], threads: usize) -> Result<Vec<Result<Rollout>>> {
    let pool = cpg_core::qea::thread_pool(Some(threads))?;
    Ok(pool.install(|| {
        specs
            .par_iter()
            .map(|s| run_episode(model, &s.params, &s.options, s.seed))
            .collect()
    }))
}
