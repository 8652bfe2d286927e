//! The settings of a QEA run: algorithm options (with the papers' defaults) and termination.

use std::f64::consts::{FRAC_PI_2, PI};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

use super::encoding::MAX_BITS;

/// Largest population: a bigger one is refused before its Q-bits are allocated (Han & Kim use 10, the paper
/// 20; 10^9 would ask for terabytes).
pub const MAX_POPULATION: usize = 100_000;

/// Algorithm options. The defaults follow Han & Kim: TEC 2002 (K.-H. Han, J.-H. Kim, "Quantum-inspired
/// evolutionary algorithm for a class of combinatorial optimization", IEEE TEC 6(6)) and TEC 2004
/// ("Quantum-inspired evolutionary algorithms with a new termination criterion, H-epsilon gate, and
/// two-phase scheme", IEEE TEC 8(2)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QeaOptions {
    /// Number of Q-bit individuals P, in 1..=[`MAX_POPULATION`]. Default 10 (TEC 2002 experiments; TEC 2004 recommends 10-20).
    pub population: usize,
    /// Bits N per real parameter, 1..=52. Default 16: resolution (hi - lo) / 65535, 1.5e-5 of the range.
    /// (The papers' benchmarks are binary; 10-16 bits is the usual choice for real parameters.)
    pub bits: u32,
    /// Rotation angle delta of the gate, rad, in (0, pi/2]. Default 0.01 pi (TEC 2002, which recommends
    /// 0.001 pi to 0.05 pi: larger converges faster and more prematurely).
    pub delta: f64,
    /// Size of the local-migration groups, >= 1 (1 disables local migration). Default 2 (TEC 2002: groups
    /// of two individuals).
    pub local_group: usize,
    /// Local migration every this many generations, >= 1; `None` disables it. Default 1 (TEC 2002).
    pub local_period: Option<u64>,
    /// Global migration every this many generations, >= 1; `None` disables it. Default 100 (TEC 2002;
    /// TEC 2004 finds 100-150 good for population 10-20). A generation due both migrations does the
    /// global one only, as in the paper's "if global ... else if local".
    pub global_period: Option<u64>,
    /// epsilon of the H-epsilon gate (TEC 2004), in (0, 0.5): keeps eps <= alpha^2, beta^2 <= 1 - eps so
    /// no Q-bit freezes. `None` (default) is the plain rotation gate of TEC 2002.
    pub h_epsilon: Option<f64>,
    /// Read each parameter's bits as a reflected Gray code (adjacent values differ in one bit). Default
    /// false (plain binary, as in the papers).
    pub gray: bool,
    /// Seed of every random draw. Default 0.
    pub seed: u64,
}

impl Default for QeaOptions {
    fn default() -> Self {
        QeaOptions {
            population: 10,
            bits: 16,
            delta: 0.01 * PI,
            local_group: 2,
            local_period: Some(1),
            global_period: Some(100),
            h_epsilon: None,
            gray: false,
            seed: 0,
        }
    }
}

impl QeaOptions {
    /// Checks every option; the error names the first invalid one.
    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_POPULATION).contains(&self.population) {
            return Err(Error::invalid(
                "population",
                self.population,
                format!("must be in 1..={MAX_POPULATION}"),
            ));
        }
        if self.bits == 0 || self.bits > MAX_BITS {
            return Err(Error::invalid("bits", self.bits, format!("must be in 1..={MAX_BITS}")));
        }
        if !(self.delta.is_finite() && self.delta > 0.0 && self.delta <= FRAC_PI_2) {
            return Err(Error::invalid(
                "delta",
                self.delta,
                "must be finite and in (0, pi/2] rad",
            ));
        }
        if self.local_group == 0 {
            return Err(Error::invalid("local_group", self.local_group, "must be >= 1"));
        }
        for (name, period) in [
            ("local_period", self.local_period),
            ("global_period", self.global_period),
        ] {
            if period == Some(0) {
                return Err(Error::invalid(name, 0, "must be >= 1 (or None to disable)"));
            }
        }
        if let Some(eps) = self.h_epsilon
            && !(eps.is_finite() && eps > 0.0 && eps < 0.5)
        {
            return Err(Error::invalid("h_epsilon", eps, "must be finite and in (0, 0.5)"));
        }
        Ok(())
    }
}

/// When a run stops. Checked before each generation; at least one of `generations` and
/// `max_evaluations` must be set, so that every run ends.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Termination {
    /// Total number of generations, counting the initial population (generation 0): the run evaluates
    /// generations `0..generations`, i.e. `generations * population` evaluations. >= 1.
    pub generations: Option<u64>,
    /// Evaluation budget: a generation runs only if its whole population fits in it. >= population.
    pub max_evaluations: Option<u64>,
    /// Stop once the best fitness is <= target. Not NaN.
    pub target: Option<f64>,
}

impl Termination {
    /// Checks the criteria for a population of `population`.
    pub fn validate(&self, population: usize) -> Result<()> {
        if self.generations.is_none() && self.max_evaluations.is_none() {
            return Err(Error::invalid(
                "generations",
                "None",
                "set generations or max_evaluations",
            ));
        }
        if self.generations == Some(0) {
            return Err(Error::invalid("generations", 0, "must be >= 1"));
        }
        if let Some(m) = self.max_evaluations
            && m < population as u64
        {
            return Err(Error::invalid(
                "max_evaluations",
                m,
                format!("must be >= population ({population})"),
            ));
        }
        if let Some(t) = self.target
            && t.is_nan()
        {
            return Err(Error::invalid("target", t, "must not be NaN"));
        }
        Ok(())
    }
}

/// Options of the parallel [`minimize`](super::minimize) driver.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MinimizeOptions {
    /// Algorithm options.
    pub qea: QeaOptions,
    /// When to stop.
    pub termination: Termination,
    /// Worker threads evaluating the population; `None` = all cores. Results do not depend on it.
    pub threads: Option<usize>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_options_are_named() {
        assert!(QeaOptions::default().validate().is_ok());
        let bad = [
            (
                QeaOptions {
                    population: 0,
                    ..Default::default()
                },
                "population",
            ),
            (
                QeaOptions {
                    bits: 0,
                    ..Default::default()
                },
                "bits",
            ),
            (
                QeaOptions {
                    bits: 53,
                    ..Default::default()
                },
                "bits",
            ),
            (
                QeaOptions {
                    delta: f64::NAN,
                    ..Default::default()
                },
                "delta",
            ),
            (
                QeaOptions {
                    delta: f64::INFINITY,
                    ..Default::default()
                },
                "delta",
            ),
            (
                QeaOptions {
                    delta: 0.0,
                    ..Default::default()
                },
                "delta",
            ),
            (
                QeaOptions {
                    local_group: 0,
                    ..Default::default()
                },
                "local_group",
            ),
            (
                QeaOptions {
                    local_period: Some(0),
                    ..Default::default()
                },
                "local_period",
            ),
            (
                QeaOptions {
                    global_period: Some(0),
                    ..Default::default()
                },
                "global_period",
            ),
            (
                QeaOptions {
                    h_epsilon: Some(0.5),
                    ..Default::default()
                },
                "h_epsilon",
            ),
            (
                QeaOptions {
                    h_epsilon: Some(f64::NAN),
                    ..Default::default()
                },
                "h_epsilon",
            ),
        ];
        for (o, name) in bad {
            let e = o.validate().unwrap_err().to_string();
            assert!(e.contains(&format!("`{name}`")), "{e}");
        }
    }

    #[test]
    fn termination_needs_a_bound() {
        assert!(Termination::default().validate(10).is_err());
        let t = Termination {
            target: Some(1e-3),
            ..Default::default()
        };
        assert!(t.validate(10).is_err());
        let t = Termination {
            max_evaluations: Some(9),
            ..Default::default()
        };
        assert!(t.validate(10).is_err());
        let t = Termination {
            generations: Some(0),
            ..Default::default()
        };
        assert!(t.validate(10).is_err());
        let t = Termination {
            generations: Some(5),
            target: Some(f64::NAN),
            ..Default::default()
        };
        assert!(t.validate(10).is_err());
        let t = Termination {
            generations: Some(5),
            ..Default::default()
        };
        assert!(t.validate(10).is_ok());
    }
}
