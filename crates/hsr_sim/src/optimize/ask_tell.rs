//! The seam between the walking driver and an optimizer: ask for a population, tell its fitness.
//!
//! The driver ([`super::driver`]) owns everything that does not depend on the optimizer (the episodes, the
//! history, the best so far, checkpoints, the stop flag, re-scoring and re-evaluation), so every optimizer
//! gets the same features. An optimizer only proposes candidates and learns from their fitness; its state
//! goes into the checkpoint as JSON ([`AskTell::state`]) and comes back through [`AskTell::restore`].
//!
//! The QEA of `cpg_core::qea` is [`QeaOptimizer`]; the Python binding adds any Python object with `ask`
//! and `tell` (CMA-ES, a GA, random search, ... in `cpgwalk.optimizers`).

use cpg_core::qea::{Qea, QeaOptions};
use serde_json::Value;

use crate::error::{Error, Result};

/// A population-based optimizer driven by ask/tell, minimising.
///
/// Contract: `ask` returns one or more candidate vectors inside the search space's bounds (the driver
/// checks); `tell` receives exactly those vectors with their fitness (finite, lower is better). After
/// `restore(state())` the optimizer continues as the one that wrote the state would have, so a resumed
/// run ends as the uninterrupted one.
pub trait AskTell: Send {
    /// Short name ("qea", "cmaes", ...), recorded in `best.json` and checked when a run resumes.
    fn name(&self) -> String;
    /// The options that, with the seed, define its run (JSON), recorded and checked when a run resumes.
    fn settings(&self) -> Result<Value>;
    /// The next population: rows of the search space's dimension.
    fn ask(&mut self) -> Result<Vec<Vec<f64>>>;
    /// The fitness of the population `ask` returned, row by row.
    fn tell(&mut self, xs: &[Vec<f64>], fitness: &[f64]) -> Result<()>;
    /// The complete state, for a checkpoint.
    fn state(&self) -> Result<Value>;
    /// Continue from a [`AskTell::state`] of an optimizer with the same name and settings.
    fn restore(&mut self, state: Value) -> Result<()>;
    /// The smallest step it can make per parameter (vector units); 0 for a continuous search.
    fn resolution(&self, dimension: usize) -> Vec<f64> {
        vec![0.0; dimension]
    }
    /// Up to `k` distinct candidates it holds as its best, best first, if it keeps such a memory (the QEA's
    /// B(t)); `None` leaves the choice to the driver's record of the best candidates evaluated.
    fn leaders(&self, _k: usize) -> Option<Vec<(Vec<f64>, f64)>> {
        None
    }
}

/// Han & Kim's QEA (`cpg_core::qea::Qea`) behind the seam: `ask` observes P(t) (pure, so asking again
/// gives the same population), `tell` advances one generation, and the re-scoring takes its candidates
/// from B(t), the population's memory of the best each individual has seen.
#[derive(Debug, Clone)]
pub struct QeaOptimizer {
    qea: Qea,
    observed: Option<Vec<Vec<u64>>>,
}

impl QeaOptimizer {
    /// A fresh QEA over `bounds` (the search space's, vector units).
    pub fn new(bounds: &[(f64, f64)], options: QeaOptions) -> Result<Self> {
        Ok(QeaOptimizer {
            qea: Qea::new(bounds, options)?,
            observed: None,
        })
    }

    /// The optimizer state.
    pub fn qea(&self) -> &Qea {
        &self.qea
    }
}

impl AskTell for QeaOptimizer {
    fn name(&self) -> String {
        "qea".to_string()
    }

    fn settings(&self) -> Result<Value> {
        serde_json::to_value(self.qea.options()).map_err(|e| Error::invalid("optimizer", "qea", e.to_string()))
    }

    fn ask(&mut self) -> Result<Vec<Vec<f64>>> {
        let observed = self.qea.observe();
        let xs = observed.iter().map(|w| self.qea.encoding().decode(w)).collect();
        self.observed = Some(observed);
        Ok(xs)
    }

    fn tell(&mut self, _xs: &[Vec<f64>], fitness: &[f64]) -> Result<()> {
        match self.observed.take() {
            Some(observed) => self.qea.tell_observed(observed, fitness)?,
            None => self.qea.tell(fitness)?,
        }
        Ok(())
    }

    fn state(&self) -> Result<Value> {
        serde_json::to_value(&self.qea).map_err(|e| Error::invalid("checkpoint", "(QEA state)", e.to_string()))
    }

    fn restore(&mut self, state: Value) -> Result<()> {
        let qea: Qea =
            serde_json::from_value(state).map_err(|e| Error::invalid("resume", "(QEA state)", e.to_string()))?;
        if qea.options() != self.qea.options() {
            return Err(Error::invalid(
                "resume",
                "(checkpoint QEA options)",
                format!(
                    "the checkpoint used {:?}; this run: {:?}",
                    qea.options(),
                    self.qea.options()
                ),
            ));
        }
        self.qea = qea;
        self.observed = None;
        Ok(())
    }

    fn resolution(&self, _dimension: usize) -> Vec<f64> {
        self.qea.resolution()
    }

    /// Up to `k` distinct candidates of B(t), best fitness first (the lower individual index among
    /// equals), so the re-scoring is the same after a resume (B(t) is in the checkpoint).
    fn leaders(&self, k: usize) -> Option<Vec<(Vec<f64>, f64)>> {
        let b = self.qea.best_solutions();
        let mut order: Vec<usize> = (0..b.len()).collect();
        order.sort_by(|&i, &j| b[i].fitness.total_cmp(&b[j].fitness).then(i.cmp(&j)));
        let mut out: Vec<(Vec<f64>, f64)> = Vec::new();
        for i in order {
            if out.len() == k {
                break;
            }
            let x = self.qea.encoding().decode(&b[i].bits);
            if !out.iter().any(|(y, _)| *y == x) {
                out.push((x, b[i].fitness));
            }
        }
        Some(out)
    }
}
