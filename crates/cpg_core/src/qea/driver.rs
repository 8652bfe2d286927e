//! Running the QEA to termination: the generation loop, parallel evaluation on a rayon pool, the stop
//! flag, and the [`minimize`] convenience driver.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use crate::error::{Error, Result};

use super::optimizer::{Best, GenerationRecord, Qea};
use super::options::{MinimizeOptions, Termination};

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StopReason {
    /// The best fitness reached the target.
    Target,
    /// The generation limit was reached.
    Generations,
    /// The next generation would have exceeded the evaluation budget.
    Evaluations,
    /// The stop flag was raised (e.g. Ctrl-C); the result is the best so far.
    Stopped,
    /// The population evaluator gave up (returned `None`); the caller knows why.
    Aborted,
}

impl StopReason {
    /// Lower-case name: "target", "generations", "evaluations", "stopped", "aborted".
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::Target => "target",
            StopReason::Generations => "generations",
            StopReason::Evaluations => "evaluations",
            StopReason::Stopped => "stopped",
            StopReason::Aborted => "aborted",
        }
    }
}

/// The outcome of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct QeaResult {
    /// Best solution found.
    pub best: Best,
    /// Generations evaluated (including generation 0).
    pub generations: u64,
    /// Objective evaluations.
    pub evaluations: u64,
    /// Evaluations that returned NaN (scored +inf).
    pub nan_evaluations: u64,
    /// Why the run ended.
    pub reason: StopReason,
    /// Per-generation history.
    pub history: Vec<GenerationRecord>,
    /// Resolution floor per parameter, (hi - lo) / (2^N - 1).
    pub resolution: Vec<f64>,
}

/// The most worker threads a pool may have: more than any machine this runs on has cores, few enough that
/// a mistyped count cannot start a hundred thousand OS threads.
pub const MAX_THREADS: usize = 1024;

/// A rayon pool with `threads` workers (`None` or `Some(0)` = one per core).
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    if let Some(t) = threads
        && t > MAX_THREADS
    {
        return Err(Error::invalid(
            "threads",
            t,
            format!("must be at most {MAX_THREADS} (0 or None: one per core)"),
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::invalid("threads", format!("{threads:?}"), format!("cannot start the pool: {e}")))
}

impl Termination {
    /// The criterion that ends a run before its next generation, if any, checked in the order target,
    /// generations, evaluations: `best` is the best fitness so far (`None` before the first generation),
    /// `generations` those evaluated, `next_evaluations` the evaluations once the next generation is done
    /// (`None`: not known before the optimizer asks, so the caller checks the budget then).
    pub fn stop_reason(
        &self,
        best: Option<f64>,
        generations: u64,
        next_evaluations: Option<u64>,
    ) -> Option<StopReason> {
        if let (Some(target), Some(best)) = (self.target, best)
            && best <= target
        {
            return Some(StopReason::Target);
        }
        if self.generations.is_some_and(|g| generations >= g) {
            return Some(StopReason::Generations);
        }
        if let (Some(m), Some(next)) = (self.max_evaluations, next_evaluations)
            && next > m
        {
            return Some(StopReason::Evaluations);
        }
        None
    }
}

impl Qea {
    /// The criterion that ends the run now, if any (checked in the order target, generations,
    /// evaluations).
    pub fn stop_reason(&self, termination: &Termination) -> Option<StopReason> {
        let next = self.evaluations.saturating_add(self.options.population as u64);
        termination.stop_reason(self.history.last().map(|h| h.best), self.generation, Some(next))
    }

    /// Runs generations until `termination` (or `stop`, checked between generations; a fresh optimizer
    /// always evaluates generation 0 first) with a population-level `evaluate`: it receives P(t) decoded
    /// (P rows of D) and returns P fitness values, or `None` to abort. `on_generation` sees the optimizer
    /// after every generation (progress, checkpoints). Continues from the current state, so a restored
    /// checkpoint resumes the run.
    ///
    /// Errors: invalid `termination`, or `evaluate` returning the wrong number of values.
    pub fn run_with<E, G>(
        &mut self,
        termination: &Termination,
        stop: Option<&AtomicBool>,
        mut evaluate: E,
        mut on_generation: G,
    ) -> Result<StopReason>
    where
        E: FnMut(&[Vec<f64>]) -> Option<Vec<f64>>,
        G: FnMut(&Qea),
    {
        termination.validate(self.options.population)?;
        loop {
            if let Some(reason) = self.stop_reason(termination) {
                return Ok(reason);
            }
            if self.generation > 0 && stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                return Ok(StopReason::Stopped);
            }
            let observed = self.observe();
            let xs = self.decode_all(&observed);
            let Some(fitness) = evaluate(&xs) else {
                return Ok(StopReason::Aborted);
            };
            self.tell_observed(observed, &fitness)?;
            on_generation(self);
        }
    }

    /// Runs to `termination` evaluating each population in parallel on `threads` workers (`None` = all
    /// cores) with rayon's indexed `par_iter().map().collect()`; every other step is sequential, so the
    /// result is bit-identical for any thread count. A panic in `objective` propagates to the caller.
    pub fn run<F, G>(
        &mut self,
        objective: &F,
        termination: &Termination,
        threads: Option<usize>,
        stop: Option<&AtomicBool>,
        on_generation: G,
    ) -> Result<StopReason>
    where
        F: Fn(&[f64]) -> f64 + Sync,
        G: FnMut(&Qea),
    {
        termination.validate(self.options.population)?;
        let pool = thread_pool(threads)?;
        let evaluate = |xs: &[Vec<f64>]| Some(pool.install(|| xs.par_iter().map(|x| objective(x)).collect()));
        self.run_with(termination, stop, evaluate, on_generation)
    }

    /// The result of the run so far, labelled with `reason`.
    ///
    /// Errors: no generation has been evaluated yet.
    pub fn result(&self, reason: StopReason) -> Result<QeaResult> {
        let best = self.best().ok_or_else(|| {
            Error::invalid(
                "generation",
                0,
                "no generation has been evaluated yet: there is no result",
            )
        })?;
        Ok(QeaResult {
            best,
            generations: self.generation,
            evaluations: self.evaluations,
            nan_evaluations: self.nan_evaluations,
            reason,
            history: self.history.clone(),
            resolution: self.resolution(),
        })
    }
}

/// Minimises `objective` over `bounds` with the QEA, evaluating each population in parallel (see
/// [`Qea::run`]). NaN from `objective` is scored +inf and counted.
///
/// ```
/// use cpg_core::qea::{MinimizeOptions, Termination, minimize};
/// let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
/// let opts = MinimizeOptions {
///     termination: Termination { generations: Some(200), ..Default::default() },
///     ..Default::default()
/// };
/// let r = minimize(&sphere, &[(-5.0, 5.0); 2], &opts).unwrap();
/// assert_eq!(r.evaluations, 2000);
/// assert!(r.best.fitness < 0.1);
/// ```
pub fn minimize<F>(objective: &F, bounds: &[(f64, f64)], options: &MinimizeOptions) -> Result<QeaResult>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let mut qea = Qea::new(bounds, options.qea.clone())?;
    let reason = qea.run(objective, &options.termination, options.threads, None, |_| {})?;
    qea.result(reason)
}
