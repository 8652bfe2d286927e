//! The Matsuoka network: explicit state `(u, v)`, stepping and multi-step runs.

use super::params::{Integrator, MatsuokaParams};
use super::rhs::{Scratch, integrate, update_outputs};
use super::weights::{PAPER_NEURONS, WeightVariant, paper_weights};
use crate::error::{Error, Result, ensure_all_finite, ensure_positive, fmt_num};

/// Inner state of the "active" neurons of the default initial state (see [`default_initial_state`]).
pub const DEFAULT_INITIAL_U: f64 = 0.1;

/// The documented deterministic initial state `(u, v)` for `n` neurons: `u_i = 0.1` for the first neuron
/// of each pair (0-based even `i`: neurons 1, 3, 5 of the paper), `u_i = 0` for the others, `v = 0`.
///
/// It breaks the symmetry inside each mutually inhibiting pair: a fully symmetric start is an equilibrium
/// of the paper's network (every row of its W sums to 2.5) that only round-off would leave. From this
/// start the paper's network is within 1e-6 of its limit cycle after five periods (the distance shrinks
/// about tenfold per period). Simulations add seeded perturbations on top.
pub fn default_initial_state(n: usize) -> (Vec<f64>, Vec<f64>) {
    let u = (0..n)
        .map(|i| if i % 2 == 0 { DEFAULT_INITIAL_U } else { 0.0 })
        .collect();
    (u, vec![0.0; n])
}

/// External feed over a multi-step run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FeedSchedule<'a> {
    /// No feed (all zero).
    None,
    /// The same `(N,)` feed at every step.
    Constant(&'a [f64]),
    /// A row-major `(n_steps, N)` feed, row `k` applied during step `k`.
    PerStep(&'a [f64]),
}

/// A network of N Matsuoka neurons with explicit state `(u, v)`.
///
/// ```
/// use cpg_core::oscillator::{MatsuokaNetwork, MatsuokaParams, WeightVariant};
/// let mut net = MatsuokaNetwork::paper(WeightVariant::Printed, MatsuokaParams::default()).unwrap();
/// for _ in 0..1000 {
///     net.step(1e-3, None).unwrap();
/// }
/// assert_eq!(net.outputs().len(), 6);
/// ```
#[derive(Debug, Clone)]
pub struct MatsuokaNetwork {
    n: usize,
    weights: Vec<f64>,
    params: MatsuokaParams,
    integrator: Integrator,
    u: Vec<f64>,
    v: Vec<f64>,
    o: Vec<f64>,
    scratch: Scratch,
}

impl MatsuokaNetwork {
    /// A network of `n` neurons from row-major `weights` (`n * n` values, `weights[i * n + j]` = weight of
    /// neuron `j` on neuron `i`), starting from [`default_initial_state`].
    pub fn new(weights: Vec<f64>, n: usize, params: MatsuokaParams, integrator: Integrator) -> Result<Self> {
        if n == 0 {
            return Err(Error::invalid("n", n, "a network needs at least one neuron"));
        }
        if weights.len() != n * n {
            return Err(Error::shape(
                "weights",
                format!("({n}, {n})"),
                format!("({},)", weights.len()),
            ));
        }
        ensure_all_finite("weights", &weights)?;
        params.validate()?;
        let (u, v) = default_initial_state(n);
        let o = u.iter().map(|&x| x.max(0.0)).collect();
        Ok(MatsuokaNetwork {
            n,
            weights,
            params,
            integrator,
            u,
            v,
            o,
            scratch: Scratch::new(n),
        })
    }

    /// A network from weight rows (`rows[i][j]` = weight of neuron `j` on neuron `i`).
    pub fn from_rows<const N: usize>(
        rows: &[[f64; N]; N],
        params: MatsuokaParams,
        integrator: Integrator,
    ) -> Result<Self> {
        Self::new(rows.iter().flatten().copied().collect(), N, params, integrator)
    }

    /// The paper's 6-neuron walking network ([`paper_weights`]) with RK4.
    pub fn paper(variant: WeightVariant, params: MatsuokaParams) -> Result<Self> {
        Self::from_rows(&paper_weights(variant), params, Integrator::Rk4)
    }

    /// The same network with another integrator (state kept).
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// Number of neurons N.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: a network has at least one neuron.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Row-major `(N, N)` weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The parameters.
    pub fn params(&self) -> &MatsuokaParams {
        &self.params
    }

    /// The integration scheme.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// Inner states `u` (N,).
    pub fn u(&self) -> &[f64] {
        &self.u
    }

    /// Self-inhibition states `v` (N,).
    pub fn v(&self) -> &[f64] {
        &self.v
    }

    /// Outputs `o = max(0, u)` (N,) of the current state.
    pub fn outputs(&self) -> &[f64] {
        &self.o
    }

    /// Copies the outputs into `out` (length N).
    pub fn output_into(&self, out: &mut [f64]) -> Result<()> {
        if out.len() != self.n {
            return Err(Error::shape(
                "out",
                format!("({},)", self.n),
                format!("({},)", out.len()),
            ));
        }
        out.copy_from_slice(&self.o);
        Ok(())
    }

    /// Replaces the state; both must have length N and be finite.
    pub fn set_state(&mut self, u: &[f64], v: &[f64]) -> Result<()> {
        for (name, x) in [("u", u), ("v", v)] {
            if x.len() != self.n {
                return Err(Error::shape(name, format!("({},)", self.n), format!("({},)", x.len())));
            }
            ensure_all_finite(name, x)?;
        }
        self.u.copy_from_slice(u);
        self.v.copy_from_slice(v);
        update_outputs(&self.u, &mut self.o);
        Ok(())
    }

    /// Back to [`default_initial_state`].
    pub fn reset(&mut self) {
        let (u, v) = default_initial_state(self.n);
        self.u.copy_from_slice(&u);
        self.v.copy_from_slice(&v);
        update_outputs(&self.u, &mut self.o);
    }

    /// Advances the state by `dt` seconds with the feed (N,) held constant over the step (`None` = zero).
    ///
    /// Errors: `dt` not finite and > 0, wrong feed length or non-finite feed, and [`Error::Numerical`] if
    /// the new state is not finite (the state is then left unchanged).
    pub fn step(&mut self, dt: f64, feed: Option<&[f64]>) -> Result<()> {
        ensure_positive("dt", dt)?;
        if let Some(f) = feed {
            self.check_feed(f)?;
        }
        self.advance(dt, feed)
    }

    /// Runs `n_steps` steps of `dt` seconds; returns the row-major `(n_steps, N)` outputs after each step.
    ///
    /// Every argument is checked before the first step. On [`Error::Numerical`] the state is the last
    /// finite one.
    pub fn run(&mut self, n_steps: usize, dt: f64, feed: FeedSchedule<'_>) -> Result<Vec<f64>> {
        ensure_positive("dt", dt)?;
        let len = n_steps
            .checked_mul(self.n)
            .ok_or_else(|| Error::invalid("n_steps", n_steps, "too many steps"))?;
        let mut out = Vec::new();
        out.try_reserve_exact(len)
            .map_err(|_| Error::invalid("n_steps", n_steps, format!("{len} outputs do not fit in memory")))?;
        out.resize(len, 0.0);
        self.run_into(dt, feed, &mut out)?;
        Ok(out)
    }

    /// [`run`](Self::run) into a caller-owned buffer of `n_steps * N` values (`n_steps = out.len() / N`).
    pub fn run_into(&mut self, dt: f64, feed: FeedSchedule<'_>, out: &mut [f64]) -> Result<()> {
        ensure_positive("dt", dt)?;
        let n = self.n;
        if out.len() % n != 0 {
            return Err(Error::shape(
                "out",
                format!("(n_steps * {n},)"),
                format!("({},)", out.len()),
            ));
        }
        let n_steps = out.len() / n;
        match feed {
            FeedSchedule::None => {}
            FeedSchedule::Constant(f) => self.check_feed(f)?,
            FeedSchedule::PerStep(f) => {
                if f.len() != n_steps * n {
                    return Err(Error::shape(
                        "feed",
                        format!("({n_steps}, {n})"),
                        format!("({} values)", f.len()),
                    ));
                }
                ensure_all_finite("feed", f)?;
            }
        }
        for (k, row) in out.chunks_exact_mut(n).enumerate() {
            let f = match feed {
                FeedSchedule::None => None,
                FeedSchedule::Constant(f) => Some(f),
                FeedSchedule::PerStep(f) => Some(&f[k * n..(k + 1) * n]),
            };
            self.advance(dt, f)?;
            row.copy_from_slice(&self.o);
        }
        Ok(())
    }

    fn check_feed(&self, feed: &[f64]) -> Result<()> {
        if feed.len() != self.n {
            return Err(Error::shape(
                "feed",
                format!("({},)", self.n),
                format!("({},)", feed.len()),
            ));
        }
        ensure_all_finite("feed", feed)
    }

    /// One step without argument checks; commits the new state only if it is finite.
    fn advance(&mut self, dt: f64, feed: Option<&[f64]>) -> Result<()> {
        let Self {
            n,
            weights,
            params,
            integrator,
            u,
            v,
            o,
            scratch,
        } = self;
        // The paper's size gets its own inlined copy with a constant N: fully unrolled, no bounds checks.
        if *n == PAPER_NEURONS {
            integrate(PAPER_NEURONS, weights, params, *integrator, u, v, feed, scratch, dt);
        } else {
            integrate(*n, weights, params, *integrator, u, v, feed, scratch, dt);
        }
        let s = scratch;
        if let Some(i) = (0..*n).find(|&i| !(s.next_u[i].is_finite() && s.next_v[i].is_finite())) {
            // Every number the step used, so the message names the culprit: a dt much longer than tau or
            // tau_prime, a huge u0, beta, weight or feed.
            return Err(Error::Numerical(format!(
                "Matsuoka state of neuron {i} became non-finite (u = {}, v = {}) with dt = {}, tau = {}, \
                 tau_prime = {}, beta = {}, u0 = {}, largest |feed| = {} (a step much longer than tau, or huge \
                 weights, u0 or feed)",
                fmt_num(s.next_u[i]),
                fmt_num(s.next_v[i]),
                fmt_num(dt),
                fmt_num(params.tau),
                fmt_num(params.tau_prime),
                fmt_num(params.beta),
                fmt_num(params.u0),
                fmt_num(feed.map_or(0.0, |f| f.iter().fold(0.0, |m, x| x.abs().max(m))))
            )));
        }
        std::mem::swap(u, &mut s.next_u);
        std::mem::swap(v, &mut s.next_v);
        update_outputs(u, o);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_step_leaves_the_state_unchanged() {
        let p = MatsuokaParams {
            tau: 1.0,
            tau_prime: 1.0,
            beta: 0.0,
            u0: 1.0,
        };
        let mut net = MatsuokaNetwork::new(vec![-1e300], 1, p, Integrator::Euler).unwrap();
        net.set_state(&[1e10], &[0.0]).unwrap();
        let err = net.step(1e10, None).unwrap_err();
        assert!(matches!(err, Error::Numerical(_)), "{err}");
        assert_eq!(net.u(), &[1e10]);
        // Every number compact (no 300-digit values) and the inputs named.
        let m = err.to_string();
        assert!(
            m.contains("dt = 1e10,") && m.contains("tau = 1,") && m.contains("u0 = 1,"),
            "{m}"
        );
        assert!(!m.contains("000000"), "{m}");
    }
}
