//! The walking objective of Park et al., eq. (15), minimised by the QEA:
//!
//! ```text
//! f = kx * T1 / d + ky * sum_k |Perr[k]| + BP
//! ```
//!
//! T1 is the episode duration (s), d the forward distance walked by T1 (m), Perr\[k\] the lateral position
//! error at control tick k (m), and BP the penalty added when the robot falls. The paper uses kx = 500
//! and ky = 100 or 200 (Fig. 5) and leaves BP unspecified ("assigned a priori as a constant"); an episode
//! ends after 15 steps or a fall (Sec. 3).
//!
//! # Degenerate episodes
//! The literal formula breaks on exactly the episodes an optimizer meets first, so three rules make it
//! total, finite, and ranking in the right direction:
//!
//! - **No progress (d <= 0 or tiny):** T1/d is inverse speed; d is floored at `min_speed_m_s * T1`, so
//!   the speed term is at most `kx / min_speed_m_s` (5e4 by default). A floor on the *speed* rather than
//!   on d keeps the cap independent of T1: standing still for 10 s is not ranked below falling at once,
//!   and walking backward scores as no progress. T1 <= 0 scores the cap.
//! - **Fall:** the constant BP of the paper, scaled by the steps not walked:
//!   `BP * (1 + missing / target_steps)` with `missing = target_steps - steps` (saturating). With a
//!   constant BP every faller would be ranked by the other two terms, which *reward* falling early (a
//!   shorter T1 accumulates less lateral error): the population would learn to fall at once. Scaling
//!   by the missing steps ranks a robot that walked longer before falling better, provided
//!   `BP / target_steps` exceeds the lateral term gathered in one step (1e5 / 15 = 6.7e3 by default,
//!   i.e. 67 m of summed lateral error per step at ky = 100). Every fall costs at least BP, so with the
//!   defaults a fall ranks below every completed episode whose other terms sum to less than 1e5.
//! - **Numerical failure** (the simulation produced non-finite or impossible values; also any outcome with
//!   a non-finite or negative T1, d or error sum): scored as a fall at step 0 with no progress,
//!   `kx / min_speed_m_s + ky * err + 2 BP` (err = the error sum if finite and >= 0, else 0). It never
//!   scores better than the same episode would as a fall, so the optimizer cannot profit from a blow-up.
//!
//! # Early ends
//! An optimizer may end hopeless episodes early (`hsr_sim::episode::EarlyStop`); each early end is
//! scored as the full-length episode it stands for, so that candidates rank as they would on full
//! episodes (measured: docs/guide/optimize.md, "Multi-fidelity search with early ends"):
//!
//! - **Falling** (the torso past the point of no return): scored as a fall with the steps walked so far.
//! - **Stalled** (no step for a while, `stalled_horizon_s` set): scored as if it had stood to the time
//!   limit without further progress: T1 = the horizon (the T1 of a time-limit episode), d = the
//!   distance so far, and the lateral sum extrapolated at its rate so far, `sum * horizon / T1`. A
//!   robot that stopped stepping would, run to the end, have gathered lateral error at that rate and
//!   no more distance; this is the score of the time-limit episode it would most likely have become.
//!
//! The result is always finite for weights that pass [`FitnessWeights::validate`].

use crate::error::{Error, Result};

/// The constants of eq. (15) and of the degenerate-episode rules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitnessWeights {
    /// kx, weight of the inverse speed T1/d (s/m). Default 500 (the paper, Fig. 5). >= 0.
    pub kx: f64,
    /// ky, weight of the summed lateral error (m). Default 100 (the paper, Fig. 5 "A"; "B" uses 200). >= 0.
    pub ky: f64,
    /// BP, the fall penalty. The paper gives no value; default 1e5, twice the capped speed term, so a
    /// fall outweighs a standstill. >= 0.
    pub fall_penalty: f64,
    /// Speed floor in m/s: d is taken as at least `min_speed_m_s * T1`, capping the speed term at
    /// `kx / min_speed_m_s`. Default 0.01 m/s (1 cm/s: below this the robot is not walking). > 0.
    pub min_speed_m_s: f64,
    /// Steps of a complete episode, the scale of the fall penalty. Default 15 (the paper, Sec. 3). >= 1.
    pub target_steps: u32,
}

impl Default for FitnessWeights {
    fn default() -> Self {
        FitnessWeights {
            kx: 500.0,
            ky: 100.0,
            fall_penalty: 1e5,
            min_speed_m_s: 0.01,
            target_steps: 15,
        }
    }
}

impl FitnessWeights {
    /// Checks the weights; the error names the first invalid one.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [("kx", self.kx), ("ky", self.ky), ("fall_penalty", self.fall_penalty)] {
            crate::error::ensure_non_negative(name, v)?;
        }
        crate::error::ensure_positive("min_speed_m_s", self.min_speed_m_s)?;
        if self.target_steps == 0 {
            return Err(Error::invalid("target_steps", 0, "must be >= 1"));
        }
        Ok(())
    }
}

/// What one simulated episode produced (filled by the simulation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EpisodeOutcome {
    /// T1: episode duration, s (until the last step, a fall or the time limit).
    pub t1_s: f64,
    /// d: forward (x) distance of the robot at T1 from its start, m (negative when it went backward).
    pub distance_m: f64,
    /// sum over control ticks of |Perr|, the lateral position error, m.
    pub perr_abs_sum_m: f64,
    /// Walking steps completed before the episode ended.
    pub steps: u32,
    /// The robot lost its balance and fell.
    pub fell: bool,
    /// The simulation produced non-finite values (or the episode could not be simulated).
    pub numerical_failure: bool,
    /// Set when the episode was ended early because it stopped stepping: the T1 of a full (time-limit)
    /// episode, s, at which it is scored (see the module docs, "Early ends").
    pub stalled_horizon_s: Option<f64>,
}

/// The three terms of eq. (15) and their sum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitnessTerms {
    /// kx * T1 / d, with d floored at `min_speed_m_s * T1`.
    pub speed: f64,
    /// ky * sum |Perr|.
    pub lateral: f64,
    /// The fall (or numerical-failure) penalty; 0 for a completed episode.
    pub fall: f64,
    /// The fitness, `speed + lateral + fall` (finite; lower is better).
    pub total: f64,
}

/// The fitness of eq. (15), term by term; see the [module docs](self) for the degenerate cases.
pub fn walking_fitness_terms(outcome: &EpisodeOutcome, w: &FitnessWeights) -> FitnessTerms {
    let o = outcome;
    let speed_cap = w.kx / w.min_speed_m_s;
    let valid = o.t1_s.is_finite()
        && o.t1_s >= 0.0
        && o.distance_m.is_finite()
        && o.perr_abs_sum_m.is_finite()
        && o.perr_abs_sum_m >= 0.0;
    let (speed, lateral, fall) = if o.numerical_failure || !valid {
        let err = if o.perr_abs_sum_m.is_finite() {
            o.perr_abs_sum_m.max(0.0)
        } else {
            0.0
        };
        (speed_cap, w.ky * err, 2.0 * w.fall_penalty)
    } else {
        // A stalled episode is scored at its horizon (module docs, "Early ends").
        let (t1, perr) = match o.stalled_horizon_s {
            Some(h) if h.is_finite() && h > o.t1_s && o.t1_s > 0.0 => (h, o.perr_abs_sum_m * (h / o.t1_s)),
            _ => (o.t1_s, o.perr_abs_sum_m),
        };
        let speed = if t1 > 0.0 {
            w.kx * t1 / o.distance_m.max(w.min_speed_m_s * t1)
        } else {
            speed_cap
        };
        let fall = if o.fell {
            let missing = w.target_steps.saturating_sub(o.steps);
            w.fall_penalty * (1.0 + f64::from(missing) / f64::from(w.target_steps))
        } else {
            0.0
        };
        (speed, w.ky * perr, fall)
    };
    let finite = |v: f64| v.min(f64::MAX);
    let (speed, lateral, fall) = (finite(speed), finite(lateral), finite(fall));
    FitnessTerms {
        speed,
        lateral,
        fall,
        total: finite(speed + lateral + fall),
    }
}

/// The fitness of eq. (15) (lower is better, always finite for valid weights).
pub fn walking_fitness(outcome: &EpisodeOutcome, weights: &FitnessWeights) -> f64 {
    walking_fitness_terms(outcome, weights).total
}
