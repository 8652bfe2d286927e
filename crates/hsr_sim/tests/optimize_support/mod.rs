//! Small walking optimizations for the `optimize_*` tests: short episodes so a whole test stays in CI time.
#![allow(dead_code)] // Each test binary uses a different part.

use std::sync::Arc;

use cpg_core::fitness::FitnessWeights;
use std::sync::atomic::AtomicBool;

use cpg_core::qea::{GenerationRecord, QeaOptions, Termination};
use hsr_sim::episode::EpisodeOptions;
use hsr_sim::model::RobotModel;
use hsr_sim::optimize::{
    Checkpoint, EpisodeEvaluator, OptimizeOptions, OptimizeResult, ParamName, QeaOptimizer, SearchSpace,
    WalkingObjective, optimize, optimize_on,
};
use hsr_sim::params::WalkParams;

/// The paper's eight parameters within their default bounds around `base`, scored on `k` episodes of
/// `steps` steps (at most `max_time` s each).
pub fn objective(base: &str, steps: u32, max_time: f64, k: usize, seed: u64) -> WalkingObjective {
    let model = Arc::new(RobotModel::hsr9());
    let space = SearchSpace::paper(WalkParams::preset(base).unwrap(), &model).unwrap();
    objective_in(model, space, steps, max_time, k, seed)
}

/// The objective of `space`.
pub fn objective_in(
    model: Arc<RobotModel>,
    space: SearchSpace,
    steps: u32,
    max_time: f64,
    k: usize,
    seed: u64,
) -> WalkingObjective {
    let episode = EpisodeOptions {
        max_steps: steps,
        max_time,
        record_links: false,
        ..Default::default()
    };
    let weights = FitnessWeights {
        target_steps: steps,
        ..Default::default()
    };
    WalkingObjective::new(model, space, weights, episode, k, seed).unwrap()
}

/// Bounds around `sec3.2` for AX, AY and A_tau only.
pub fn sec32_space(model: &RobotModel) -> SearchSpace {
    SearchSpace::new(
        WalkParams::preset("sec3.2").unwrap(),
        vec![ParamName::Ax, ParamName::Ay, ParamName::ATau],
        vec![(2.0, 5.0), (2.0, 7.0), (1.2, 2.0)],
        model,
    )
    .unwrap()
}

/// A QEA run: its QEA options and the driver's.
pub struct Run {
    pub qea: QeaOptions,
    pub options: OptimizeOptions,
}

/// A QEA run of `population`, `generations`, `seed`, `threads`.
pub fn options(population: usize, generations: u64, seed: u64, threads: Option<usize>) -> Run {
    Run {
        qea: QeaOptions {
            population,
            seed,
            ..Default::default()
        },
        options: OptimizeOptions {
            seed,
            termination: Termination {
                generations: Some(generations),
                ..Default::default()
            },
            threads,
            checkpoint: None,
            rescore: None,
            reevaluate: None,
        },
    }
}

impl Run {
    /// [`optimize`] of this run.
    pub fn optimize(
        &self,
        obj: &WalkingObjective,
        resume: Option<Checkpoint>,
        stop: Option<&AtomicBool>,
        on_generation: impl FnMut(&GenerationRecord),
    ) -> hsr_sim::Result<OptimizeResult> {
        optimize(obj, &self.qea, &self.options, resume, stop, on_generation)
    }

    /// A fresh QEA of this run over `obj`'s space.
    pub fn optimizer(&self, obj: &WalkingObjective) -> hsr_sim::Result<QeaOptimizer> {
        QeaOptimizer::new(obj.space().bounds(), self.qea.clone())
    }

    /// [`optimize_on`] of this run with `evaluator`.
    pub fn optimize_on(
        &self,
        obj: &WalkingObjective,
        resume: Option<Checkpoint>,
        stop: Option<&AtomicBool>,
        evaluator: &mut dyn EpisodeEvaluator,
        on_generation: impl FnMut(&GenerationRecord),
    ) -> hsr_sim::Result<OptimizeResult> {
        let mut q = self.optimizer(obj)?;
        optimize_on(obj, &mut q, &self.options, resume, stop, evaluator, on_generation)
    }
}

/// The reproducible part of a history row (everything but the wall time), as bits.
pub fn record_bits(h: &[GenerationRecord]) -> Vec<(u64, u64, u64, u64, u64)> {
    h.iter()
        .map(|r| {
            (
                r.generation,
                r.best.to_bits(),
                r.mean.to_bits(),
                r.worst.to_bits(),
                r.evaluations,
            )
        })
        .collect()
}

/// Asserts that two results are bit-identical (history without wall time, best vector, fitness, the
/// best's re-simulated episodes).
pub fn assert_same(a: &OptimizeResult, b: &OptimizeResult) {
    assert_eq!(record_bits(&a.history), record_bits(&b.history));
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.x), bits(&b.x));
    assert_eq!(a.fitness.to_bits(), b.fitness.to_bits());
    assert_eq!(a.best, b.best);
    assert_eq!(a.params, b.params);
    assert_eq!((a.generations, a.evaluations), (b.generations, b.evaluations));
}
