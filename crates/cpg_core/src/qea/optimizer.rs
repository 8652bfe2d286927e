//! The QEA optimizer state and its ask/tell interface: one call of [`Qea::tell`] is one generation of
//! Han & Kim's loop.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

use super::encoding::Encoding;
use super::migration::{Solution, best_index, global_migration, local_migration};
use super::options::QeaOptions;
use super::qbit::{THETA_INIT, angle_range, individual_rng, observe, p_one, rotate_toward};
use super::serde_float as float;

/// One row of the per-generation history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GenerationRecord {
    /// Generation index t (0 = the initial population).
    pub generation: u64,
    /// Best fitness found so far: the best of B(t).
    #[serde(with = "float")]
    pub best: f64,
    /// Mean fitness of this generation's population P(t) (NaN counted as +inf, so then +inf).
    #[serde(with = "float")]
    pub mean: f64,
    /// Worst fitness of P(t).
    #[serde(with = "float")]
    pub worst: f64,
    /// Evaluations so far, this generation included (`nfev` in files and in Python).
    #[serde(rename = "nfev", alias = "evaluations")]
    pub evaluations: u64,
    /// Wall time since the optimizer was created when this generation was told, s (summed over resumed
    /// runs; the time a checkpoint spends on disk is not counted). Not part of the reproducible result.
    pub wall_time_s: f64,
}

/// The best solution found.
#[derive(Debug, Clone, PartialEq)]
pub struct Best {
    /// Decoded parameters, one per bound.
    pub x: Vec<f64>,
    /// Its fitness.
    pub fitness: f64,
    /// Its observed bits, one word per parameter.
    pub bits: Vec<u64>,
}

/// Han & Kim's Quantum-inspired Evolutionary Algorithm on real parameters, driven by ask/tell.
///
/// `ask()` observes the current population P(t) from Q(t-1) (pure: asking twice gives the same
/// population); `tell(fitness)` scores it and advances one generation: rotate each Q-bit individual
/// toward its own b_j of B(t-1), update B(t), migrate. See the [module docs](super) for the loop and the
/// defaults.
///
/// ```
/// use cpg_core::qea::{Qea, QeaOptions};
/// let mut qea = Qea::new(&[(-5.0, 5.0); 2], QeaOptions::default()).unwrap();
/// for _ in 0..50 {
///     let xs = qea.ask();
///     let f: Vec<f64> = xs.iter().map(|x| x.iter().map(|v| v * v).sum()).collect();
///     qea.tell(&f).unwrap();
/// }
/// assert!(qea.best().unwrap().fitness < 1.0);
/// ```
///
/// `Serialize` and `Deserialize` (implemented in the `checkpoint` module) write and validate the complete
/// state, see [`Qea::to_json`].
#[derive(Debug, Clone)]
pub struct Qea {
    pub(super) options: QeaOptions,
    pub(super) encoding: Encoding,
    /// Index of the next generation to observe (= generations told so far).
    pub(super) generation: u64,
    pub(super) evaluations: u64,
    pub(super) nan_evaluations: u64,
    /// Q-bit angles, individual-major: `theta[i * D * N + j * N + k]` is bit k (MSB first) of parameter j.
    pub(super) theta: Vec<f64>,
    /// `p_one(theta)` for every Q-bit, kept in step with `theta` (not serialized: recomputed on restore).
    pub(super) p_one: Vec<f64>,
    /// B(t), one per individual; empty before generation 0 is told.
    pub(super) best: Vec<Solution>,
    pub(super) history: Vec<GenerationRecord>,
    pub(super) clock_start: Instant,
    pub(super) clock_offset_s: f64,
}

impl Qea {
    /// A new optimizer over `bounds` (one `(lo, hi)` per parameter), every Q-bit at pi/4.
    ///
    /// Errors: invalid options or bounds (see [`QeaOptions::validate`], [`Encoding::new`]).
    pub fn new(bounds: &[(f64, f64)], options: QeaOptions) -> Result<Qea> {
        options.validate()?;
        let encoding = Encoding::new(bounds, options.bits, options.gray)?;
        // Many parameters times a large population may not fit: refused, not an abort.
        let n = options.population.saturating_mul(encoding.qbits());
        let filled = |value: f64| -> Result<Vec<f64>> {
            let mut v = Vec::new();
            v.try_reserve_exact(n).map_err(|_| {
                Error::invalid(
                    "population",
                    options.population,
                    format!("{n} Q-bits ({} per individual) do not fit in memory", encoding.qbits()),
                )
            })?;
            v.resize(n, value);
            Ok(v)
        };
        let theta = filled(THETA_INIT)?;
        let p_one = filled(p_one(THETA_INIT))?;
        Ok(Qea {
            options,
            encoding,
            generation: 0,
            evaluations: 0,
            nan_evaluations: 0,
            theta,
            p_one,
            best: Vec::new(),
            history: Vec::new(),
            clock_start: Instant::now(),
            clock_offset_s: 0.0,
        })
    }

    /// The options.
    pub fn options(&self) -> &QeaOptions {
        &self.options
    }

    /// The encoding (bounds, bits, code).
    pub fn encoding(&self) -> &Encoding {
        &self.encoding
    }

    /// Population size P.
    pub fn population(&self) -> usize {
        self.options.population
    }

    /// Number of parameters D.
    pub fn dimension(&self) -> usize {
        self.encoding.dimension()
    }

    /// Generations told so far; also the index t of the population the next `ask()` returns.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Objective evaluations told so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Evaluations that returned NaN (each scored as +inf).
    pub fn nan_evaluations(&self) -> u64 {
        self.nan_evaluations
    }

    /// Q-bit angles theta (rad, in [0, pi/2]; P(1) = sin^2 theta), individual-major, P * D * N values.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// B(t): each individual's best solution (after migration); empty before the first `tell`.
    pub fn best_solutions(&self) -> &[Solution] {
        &self.best
    }

    /// The per-generation history.
    pub fn history(&self) -> &[GenerationRecord] {
        &self.history
    }

    /// The resolution floor per parameter, (hi - lo) / (2^N - 1).
    pub fn resolution(&self) -> Vec<f64> {
        self.encoding.resolution()
    }

    /// The best solution so far (lowest index among equals in B(t)); `None` before the first `tell`.
    pub fn best(&self) -> Option<Best> {
        best_index(&self.best).map(|i| {
            let s = &self.best[i];
            Best {
                x: self.encoding.decode(&s.bits),
                fitness: s.fitness,
                bits: s.bits.clone(),
            }
        })
    }

    /// Observes P(t) from the current Q-bits: one vector of words (one per parameter) per individual.
    /// Individual i draws from [`individual_rng`]`(seed, t, P, i)`, nothing else.
    pub fn observe(&self) -> Vec<Vec<u64>> {
        let m = self.encoding.qbits();
        let p = self.options.population;
        (0..p)
            .map(|i| {
                let mut rng = individual_rng(self.options.seed, self.generation, p, i);
                observe(&self.p_one[i * m..(i + 1) * m], self.encoding.bits(), &mut rng)
            })
            .collect()
    }

    /// The population P(t) to evaluate, decoded: P rows of D parameters.
    pub fn ask(&self) -> Vec<Vec<f64>> {
        self.decode_all(&self.observe())
    }

    pub(super) fn decode_all(&self, observed: &[Vec<u64>]) -> Vec<Vec<f64>> {
        observed.iter().map(|w| self.encoding.decode(w)).collect()
    }

    /// Scores the population `ask()` returns (one fitness per row, lower is better) and advances one
    /// generation. NaN fitness is scored as +inf (worst) and counted in [`Qea::nan_evaluations`];
    /// infinities are kept as given.
    ///
    /// Errors: `fitness.len() != population` (the state is then unchanged).
    pub fn tell(&mut self, fitness: &[f64]) -> Result<()> {
        let observed = self.observe();
        self.tell_observed(observed, fitness)
    }

    /// One generation given the observation P(t) (from [`Qea::observe`], kept so it is not drawn twice) and
    /// its fitness.
    pub fn tell_observed(&mut self, observed: Vec<Vec<u64>>, fitness: &[f64]) -> Result<()> {
        let p = self.options.population;
        if fitness.len() != p {
            return Err(Error::shape(
                "fitness",
                format!("({p},)"),
                format!("({},)", fitness.len()),
            ));
        }
        let nans = fitness.iter().filter(|f| f.is_nan()).count() as u64;
        let f: Vec<f64> = fitness
            .iter()
            .map(|&v| if v.is_nan() { f64::INFINITY } else { v })
            .collect();
        let t = self.generation;
        if t == 0 {
            // B(0) = P(0); Q(0) stays at pi/4.
            self.best = observed
                .into_iter()
                .zip(&f)
                .map(|(bits, &fitness)| Solution { bits, fitness })
                .collect();
        } else {
            // Q(t): rotate toward the *previous* b_j (updating B first would leave nothing to rotate).
            let m = self.encoding.qbits();
            let range = angle_range(self.options.h_epsilon);
            for (i, (x, &fx)) in observed.iter().zip(&f).enumerate() {
                let b = &self.best[i];
                if fx > b.fitness {
                    let (theta, probs) = (&mut self.theta[i * m..(i + 1) * m], &mut self.p_one[i * m..(i + 1) * m]);
                    rotate_toward(
                        theta,
                        probs,
                        x,
                        &b.bits,
                        self.encoding.bits(),
                        self.options.delta,
                        range,
                    );
                }
            }
            // B(t): keep b_j unless x_j is strictly better.
            for (i, (bits, &fx)) in observed.into_iter().zip(&f).enumerate() {
                if fx < self.best[i].fitness {
                    self.best[i] = Solution { bits, fitness: fx };
                }
            }
            let due = |period: Option<u64>| period.is_some_and(|g| t % g == 0);
            if due(self.options.global_period) {
                global_migration(&mut self.best);
            } else if due(self.options.local_period) {
                local_migration(&mut self.best, self.options.local_group);
            }
        }
        self.generation += 1;
        self.evaluations += p as u64;
        self.nan_evaluations += nans;
        let best = best_index(&self.best).map_or(f64::INFINITY, |i| self.best[i].fitness);
        let mean = f.iter().sum::<f64>() / p as f64;
        let worst = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        self.history.push(GenerationRecord {
            generation: t,
            best,
            mean,
            worst,
            evaluations: self.evaluations,
            wall_time_s: self.clock_offset_s + self.clock_start.elapsed().as_secs_f64(),
        });
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ask_is_pure_and_tell_checks_the_shape() {
        let mut q = Qea::new(&[(0.0, 1.0); 3], QeaOptions::default()).unwrap();
        assert_eq!(q.ask(), q.ask());
        assert_eq!(q.ask().len(), 10);
        assert!(q.best().is_none());
        let e = q.tell(&[0.0; 9]).unwrap_err();
        assert!(e.to_string().contains("`fitness`"), "{e}");
        assert_eq!(q.generation(), 0);
        q.tell(&[1.0; 10]).unwrap();
        assert_eq!((q.generation(), q.evaluations()), (1, 10));
        assert_ne!(
            q.ask(),
            Qea::new(&[(0.0, 1.0); 3], QeaOptions::default()).unwrap().ask()
        );
    }

    #[test]
    fn nan_fitness_is_worst_and_counted() {
        let mut q = Qea::new(
            &[(0.0, 1.0)],
            QeaOptions {
                population: 3,
                ..Default::default()
            },
        )
        .unwrap();
        q.tell(&[f64::NAN, 2.0, f64::NAN]).unwrap();
        assert_eq!(q.nan_evaluations(), 2);
        assert_eq!(q.best().unwrap().fitness, 2.0);
        let h = &q.history()[0];
        assert_eq!((h.best, h.mean, h.worst), (2.0, f64::INFINITY, f64::INFINITY));
    }
}
