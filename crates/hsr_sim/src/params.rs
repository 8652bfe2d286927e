//! The walking parameters of the CPG controller, with the named presets.
//!
//! The paper's eight optimized parameters are AX, AY, AZ, Zc, A_tau, k1, k2, k3 (see the notes); the
//! lateral and feedback switches, the weight-matrix reading and beta, u0 complete the controller.
//! Lengths are metres here; the Python edge takes AX, AY, AZ, Zc in centimetres.
//!
//! # Presets
//! - `sec3.1`, `sec3.2`, `sec3.4`: the paper's sections (AX, AZ, A_tau as printed; AY 3 cm where the
//!   section gives none and Zc 20 cm, from `cpg_core::generator::PRESETS`). 3.1 runs without feedback;
//!   3.2 and 3.4 with the feedback gains of `walk` (the paper's optimized gains are not printed).
//! - `walk`: a gait of this simulated robot that walks 15 steps (found by a seeded random search around
//!   the MuJoCo prototype's region; see docs/model/robot.md, "Presets").

use cpg_core::error::fmt_num;
use cpg_core::feedback::FeedbackGains;
use cpg_core::generator::{PatternParams, pattern};
use cpg_core::oscillator::{
    DEFAULT_BETA, DEFAULT_U0, MatsuokaNetwork, MatsuokaParams, TAU_PER_A_TAU, TAU_PRIME_PER_A_TAU, WeightVariant,
};

use crate::error::{Error, Result, ensure_finite, ensure_non_negative, ensure_positive};

/// Everything the CPG controller needs to walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkParams {
    /// AX, AY, AZ, Zc (m) and the lateral switch (eqs. 4-8).
    pub pattern: PatternParams,
    /// A_tau: tau = 0.105 A_tau s, tau' = 0.132 A_tau s.
    pub a_tau: f64,
    /// k1, k2, k3 of eqs. (9)-(14), per unit body weight (the forces are divided by m g).
    pub gains: FeedbackGains,
    /// Whether the feedback pathways are on.
    pub feedback: bool,
    /// Which reading of the printed weight matrix.
    pub variant: WeightVariant,
    /// Self-inhibition weight beta (not in the paper).
    pub beta: f64,
    /// Tonic input u0 (not in the paper).
    pub u0: f64,
}

impl WalkParams {
    /// The fields under their Python names, in order (`ax`, `ay`, `az`, `zc` in cm, `a_tau`, `k1`..`k3`,
    /// `lateral`, `feedback`, `variant`, `beta`, `u0`): the keys of [`Self::settings`] and of the Python
    /// `WalkParams` (`WALK_PARAM_NAMES`).
    pub const FIELD_NAMES: [&'static str; 13] = [
        "ax", "ay", "az", "zc", "a_tau", "k1", "k2", "k3", "lateral", "feedback", "variant", "beta", "u0",
    ];

    /// The field values in [`Self::FIELD_NAMES`] order (numbers, bools, the variant's name).
    pub fn values(&self) -> [serde_json::Value; 13] {
        use serde_json::json;
        [
            json!(self.pattern.ax_cm),
            json!(self.pattern.ay_cm),
            json!(self.pattern.az_cm),
            json!(self.pattern.zc_cm),
            json!(self.a_tau),
            json!(self.gains.k1),
            json!(self.gains.k2),
            json!(self.gains.k3),
            json!(self.pattern.lateral),
            json!(self.feedback),
            json!(self.variant.name()),
            json!(self.beta),
            json!(self.u0),
        ]
    }

    /// The fields under their Python names ([`Self::FIELD_NAMES`]): the `params` of every JSON file a run
    /// writes.
    pub fn settings(&self) -> serde_json::Value {
        let names = Self::FIELD_NAMES.iter().map(|n| n.to_string());
        serde_json::Value::Object(names.zip(self.values()).collect())
    }
}

impl Default for WalkParams {
    fn default() -> Self {
        WalkParams::preset("walk").expect("the walk preset exists")
    }
}

/// The names of [`WalkParams::preset`].
pub const PRESET_NAMES: [&str; 4] = ["walk", "sec3.1", "sec3.2", "sec3.4"];

/// Feedback gains of the `walk` preset (also used by `sec3.2` and `sec3.4`), per unit body weight.
pub const WALK_GAINS: FeedbackGains = FeedbackGains {
    k1: -0.10,
    k2: -0.05,
    k3: -0.40,
};

impl WalkParams {
    /// A named preset (see the module docs); the error lists the names.
    pub fn preset(name: &str) -> Result<Self> {
        let paper = |n: &str| cpg_core::generator::preset(n).map_err(Error::from);
        let base = |pattern: PatternParams, a_tau: f64, feedback: bool| WalkParams {
            pattern,
            a_tau,
            gains: WALK_GAINS,
            feedback,
            variant: WeightVariant::Printed,
            beta: DEFAULT_BETA,
            u0: DEFAULT_U0,
        };
        Ok(match name {
            "walk" => base(
                PatternParams {
                    ax_cm: 4.0,
                    ay_cm: 5.0,
                    az_cm: 0.9,
                    zc_cm: 19.8,
                    lateral: true,
                },
                1.4,
                true,
            ),
            "sec3.1" => {
                let p = paper("sec3.1")?;
                base(p.pattern, p.a_tau, false)
            }
            "sec3.2" | "sec3.4" => {
                let p = paper(name)?;
                base(p.pattern, p.a_tau, true)
            }
            _ => {
                return Err(Error::invalid(
                    "preset",
                    format!("{name:?}"),
                    format!("must be one of {PRESET_NAMES:?}"),
                ));
            }
        })
    }

    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<()> {
        self.pattern.validate()?;
        ensure_positive("a_tau", self.a_tau)?;
        self.gains.validate()?;
        ensure_non_negative("beta", self.beta)?;
        ensure_finite("u0", self.u0)?;
        if self.a_tau > 100.0 {
            return Err(Error::invalid("a_tau", fmt_num(self.a_tau), "must be <= 100"));
        }
        Ok(())
    }

    /// The Matsuoka network of these parameters, at its documented initial state.
    pub fn network(&self) -> Result<MatsuokaNetwork> {
        let mut mp = MatsuokaParams::from_a_tau(self.a_tau)?;
        mp.beta = self.beta;
        mp.u0 = self.u0;
        Ok(MatsuokaNetwork::paper(self.variant, mp)?)
    }

    /// The open-loop gait the pattern commands: oscillator period (s), stride (the peak-to-peak sagittal
    /// ankle excursion, m: how far the body advances per step if the stance foot does not slip) and the
    /// commanded speed 2 stride / period (two steps per period), m/s. Measured on the network alone
    /// (no feedback) over 10 periods after a 10-period transient, at step `dt` (s).
    pub fn commanded_gait(&self, dt: f64) -> Result<CommandedGait> {
        if !(crate::world::MIN_DT..=crate::sim::MAX_CONTROL_PERIOD).contains(&dt) {
            return Err(crate::Error::invalid(
                "control_period",
                fmt_num(dt),
                format!(
                    "must be in [{}, {}] s",
                    crate::world::MIN_DT,
                    crate::sim::MAX_CONTROL_PERIOD
                ),
            ));
        }
        let (network, x) = self.sagittal(dt)?;
        let period = cpg_core::analysis::period(&x, dt).map_err(|e| self.no_period(dt, &network, x.len(), &e))?;
        let (lo, hi) = x
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
        let stride = hi - lo;
        Ok(CommandedGait {
            period,
            stride,
            speed: 2.0 * stride / period,
        })
    }
}

impl WalkParams {
    /// The network alone at step `dt` (s) over 10 rough periods after 10 of transient: each step's sagittal
    /// output difference o_1 - o_2 (the oscillation AX scales) and the left ankle's sagittal command plx, m.
    fn sagittal(&self, dt: f64) -> Result<(Vec<f64>, Vec<f64>)> {
        let mut net = self.network()?;
        let n = self.steps(dt);
        for _ in 0..n {
            net.step(dt, None)?;
        }
        let (mut network, mut x) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            net.step(dt, None)?;
            let o = net.outputs();
            network.push(o[0] - o[1]);
            x.push(pattern(o, &self.pattern)?.plx);
        }
        Ok((network, x))
    }

    /// The steps of 10 rough periods at step `dt` (s).
    fn steps(&self, dt: f64) -> usize {
        let rough = 8.0 * self.a_tau * 0.105 + 0.1;
        (10.0 * rough / dt) as usize
    }

    /// Whether the network oscillates at step `dt` (s).
    fn oscillates(&self, dt: f64) -> bool {
        self.sagittal(dt)
            .is_ok_and(|(network, _)| cpg_core::analysis::period(&network, dt).is_ok())
    }

    /// The error of a pattern without a period at step `dt` (`network`: its oscillator's signal over `n`
    /// steps), naming what stops it: AX (the oscillator oscillates, the pattern does not), the step (the
    /// oscillator oscillates at a step of tau / 20), or beta and u0 (those of them whose default makes it
    /// oscillate; both if neither alone does). a_tau only scales time, so it matters through the step.
    fn no_period(&self, dt: f64, network: &[f64], n: usize, e: &cpg_core::Error) -> Error {
        let tau = TAU_PER_A_TAU * self.a_tau;
        let setting = format!(
            "tau = {} s, tau_prime = {} s (a_tau = {}), beta = {}, u0 = {}, variant {}, at a step of {} s",
            fmt_num(tau),
            fmt_num(TAU_PRIME_PER_A_TAU * self.a_tau),
            fmt_num(self.a_tau),
            fmt_num(self.beta),
            fmt_num(self.u0),
            self.variant.name(),
            fmt_num(dt)
        );
        if cpg_core::analysis::period(network, dt).is_ok() {
            return Error::invalid(
                "ax",
                fmt_num(self.pattern.ax_cm),
                format!("the oscillator oscillates but the sagittal ankle pattern AX scales it to does not ({e})"),
            );
        }
        // The finer step is tried only where it costs at most 2 x 100 000 network steps.
        let fine = Some(tau / 20.0).filter(|&f| f < dt && self.steps(f) <= 100_000);
        if let Some(fine) = fine
            && self.oscillates(fine)
        {
            return Error::invalid(
                "control_period",
                fmt_num(dt),
                format!(
                    "too coarse for the oscillator ({setting}): no period measured over {n} steps, but one at a \
                     step of tau / 20 = {} s",
                    fmt_num(fine)
                ),
            );
        }
        let step = fine.unwrap_or(dt);
        let beta = WalkParams {
            beta: DEFAULT_BETA,
            ..*self
        };
        let u0 = WalkParams {
            u0: DEFAULT_U0,
            ..*self
        };
        let culprits: Vec<(&str, f64, f64)> =
            [("beta", self.beta, DEFAULT_BETA, beta), ("u0", self.u0, DEFAULT_U0, u0)]
                .into_iter()
                .filter(|(_, value, default, p)| value != default && p.oscillates(step))
                .map(|(name, value, default, _)| (name, value, default))
                .collect();
        let (names, values, fix) = match culprits.as_slice() {
            [] => (
                "beta and u0".to_string(),
                format!("{} and {}", fmt_num(self.beta), fmt_num(self.u0)),
                "(nor with the default beta or u0 alone)".to_string(),
            ),
            c => (
                c.iter().map(|c| c.0).collect::<Vec<_>>().join(" and "),
                c.iter().map(|c| fmt_num(c.1)).collect::<Vec<_>>().join(" and "),
                format!(
                    "(it does with {})",
                    c.iter()
                        .map(|c| format!("{} = {}", c.0, fmt_num(c.2)))
                        .collect::<Vec<_>>()
                        .join(" or ")
                ),
            ),
        };
        Error::invalid(
            names,
            values,
            format!("the oscillator does not oscillate with {setting} {fix}"),
        )
    }
}

/// What a pattern commands, open loop ([`WalkParams::commanded_gait`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandedGait {
    /// Oscillator period, s (one left and one right step).
    pub period: f64,
    /// Peak-to-peak sagittal ankle excursion, m.
    pub stride: f64,
    /// 2 stride / period, m/s.
    pub speed: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_validate_and_unknown_names_are_listed() {
        for name in PRESET_NAMES {
            WalkParams::preset(name).unwrap().validate().unwrap();
        }
        let e = WalkParams::preset("run").unwrap_err().to_string();
        assert!(e.contains("walk") && e.contains("sec3.4"), "{e}");
        let p = WalkParams {
            a_tau: f64::NAN,
            ..Default::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("a_tau"));
        let mut p = WalkParams::default();
        p.pattern.ax_cm = 300.0;
        assert!(p.validate().unwrap_err().to_string().contains("ax"));
    }

    #[test]
    fn commanded_gait_scales_with_a_tau() {
        let p = WalkParams::preset("sec3.1").unwrap();
        let g = p.commanded_gait(0.002).unwrap();
        let mut q = p;
        q.a_tau *= 2.0;
        let h = q.commanded_gait(0.002).unwrap();
        assert!((h.period / g.period - 2.0).abs() < 0.01, "{} {}", g.period, h.period);
        assert!((h.stride - g.stride).abs() < 1e-3 * g.stride);
        assert!(g.stride > 0.005 && g.stride < 0.05, "{}", g.stride);
    }
}
