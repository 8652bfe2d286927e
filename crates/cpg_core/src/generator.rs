//! The walking pattern generator of eqs. (4)-(8): ankle and hip-centre trajectories from the outputs of
//! the 6-neuron Matsuoka network.
//!
//! ```text
//! PLX = -AX (o1 - o2)        (4)      PLZ = Zc - AZ (o3 - o4)    (6)
//! PRX =  AX (o1 - o2)        (5)      PRZ = Zc + AZ (o3 - o4)    (7)
//! PCOHY = AY (o5 - o6)       (8)      (0 when the lateral trajectory is off)
//! ```
//!
//! PLX, PRX: sagittal distance from the hip centre to the left/right ankle (positive = ankle ahead).
//! PLZ, PRZ: vertical distance from the hip centre down to the ankle (smaller = foot lifted).
//! PCOHY: lateral distance from the hip centre to the centre between both ankles.
//!
//! # Units
//! AX, AY, AZ and Zc are in the paper's centimetres, and [`PatternParams`] is the one place in cpgwalk that
//! holds a length in anything but metres: every layer above (walking parameters, the optimizer's search
//! space, the Python API, JSON files) passes these four numbers through unchanged, and [`pattern`] and
//! [`PatternParams::zc_m`] are the only conversions. The trajectories are metres. The paper's amplitudes
//! multiply differences of raw oscillator outputs, which swing by about +-0.4 with u0 = 1, so AX = 2 cm
//! gives a sagittal ankle swing of about +-0.8 cm.
//!
//! # Sign of PCOHY
//! Positive PCOHY shifts the hip centre toward the right foot (-y relative to the feet): the ankles sit at
//! `y = +-hip_offset_y + PCOHY` in the pelvis frame ([`GaitCommand::ankle_positions`]). With the paper's
//! in-phase Z and COHY signals, the hip moves over the right (stance) foot while the left foot lifts
//! (o3 > o4), as section 2.2 asks.

use crate::error::{Error, Result, ensure_finite, ensure_positive};
use crate::oscillator::{FeedSchedule, MatsuokaNetwork, MatsuokaParams, PAPER_NEURONS, WeightVariant};

/// Metres per centimetre: the paper's unit of AX, AY, AZ, Zc.
const M_PER_CM: f64 = 0.01;

/// Largest |AX|, |AY|, |AZ| accepted, cm: beyond it the ankle targets leave any leg of this size.
pub const MAX_AMPLITUDE_CM: f64 = 50.0;

/// Amplitudes and offset of eqs. (4)-(8), in the paper's centimetres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatternParams {
    /// AX, sagittal amplitude scale, cm per unit of `o1 - o2` (a negative value mirrors the swing).
    pub ax_cm: f64,
    /// AY, lateral hip amplitude scale, cm per unit of `o5 - o6` (negative reverses the hip sway).
    pub ay_cm: f64,
    /// AZ, vertical amplitude scale, cm per unit of `o3 - o4`.
    pub az_cm: f64,
    /// Zc, nominal vertical hip-centre-to-ankle distance, cm (> 0).
    pub zc_cm: f64,
    /// Whether eq. (8) is on; off gives PCOHY = 0 (the "without lateral trajectory" runs of section 3.1).
    pub lateral: bool,
}

impl PatternParams {
    /// Validated parameters (cm).
    ///
    /// ```
    /// let p = cpg_core::generator::PatternParams::new(2.0, 3.0, 1.0, 20.0, true).unwrap();
    /// assert!((p.zc_m() - 0.2).abs() < 1e-15);
    /// ```
    pub fn new(ax_cm: f64, ay_cm: f64, az_cm: f64, zc_cm: f64, lateral: bool) -> Result<Self> {
        let p = PatternParams {
            ax_cm,
            ay_cm,
            az_cm,
            zc_cm,
            lateral,
        };
        p.validate()?;
        Ok(p)
    }

    /// Zc in metres.
    pub fn zc_m(&self) -> f64 {
        self.zc_cm * M_PER_CM
    }

    /// Checks the ranges documented on the fields; the error names the field (`ax`, ...) in cm.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [("ax", self.ax_cm), ("ay", self.ay_cm), ("az", self.az_cm)] {
            ensure_finite(name, v)?;
            if v.abs() > MAX_AMPLITUDE_CM {
                return Err(Error::invalid(
                    name,
                    v,
                    format!("|{name}| must be <= {MAX_AMPLITUDE_CM} cm"),
                ));
            }
        }
        ensure_positive("zc", self.zc_cm)?;
        Ok(())
    }
}

impl Default for PatternParams {
    /// Section 3.1 ([`PRESETS`]`[0]`).
    fn default() -> Self {
        PRESETS[0].pattern
    }
}

/// One tick of eqs. (4)-(8): the commanded trajectories, metres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GaitCommand {
    /// Sagittal hip-to-left-ankle distance (positive = ankle ahead of the hip).
    pub plx: f64,
    /// Sagittal hip-to-right-ankle distance.
    pub prx: f64,
    /// Vertical hip-to-left-ankle distance (positive = ankle below the hip).
    pub plz: f64,
    /// Vertical hip-to-right-ankle distance.
    pub prz: f64,
    /// Lateral hip-centre offset (positive = hip toward the right foot).
    pub pcohy: f64,
}

impl GaitCommand {
    /// `[PLX, PRX, PLZ, PRZ, PCOHY]`, the column order of the Python `Rollout.commanded`.
    pub fn to_array(&self) -> [f64; 5] {
        [self.plx, self.prx, self.plz, self.prz, self.pcohy]
    }

    /// Left and right ankle targets in the pelvis frame (origin at the hip centre, x forward, y left,
    /// z up): left = (PLX, +hip_offset_y + PCOHY, -PLZ), right = (PRX, -hip_offset_y + PCOHY, -PRZ).
    /// `hip_offset_y` is the lateral distance of each hip joint from the hip centre, m.
    pub fn ankle_positions(&self, hip_offset_y: f64) -> ([f64; 3], [f64; 3]) {
        (
            [self.plx, hip_offset_y + self.pcohy, -self.plz],
            [self.prx, -hip_offset_y + self.pcohy, -self.prz],
        )
    }
}

/// Eqs. (4)-(8) applied to the outputs `o` (the paper's o1..o6 at indices 0..5).
///
/// Errors: `o` shorter than 6 (the generator is defined on the paper's 6-neuron network).
pub fn pattern(o: &[f64], p: &PatternParams) -> Result<GaitCommand> {
    if o.len() < PAPER_NEURONS {
        return Err(Error::shape("o", "(6,)", format!("({},)", o.len())));
    }
    let x = (o[0] - o[1]) * M_PER_CM;
    let z = (o[2] - o[3]) * M_PER_CM;
    let y = (o[4] - o[5]) * M_PER_CM;
    let zc = p.zc_m();
    Ok(GaitCommand {
        plx: -p.ax_cm * x,
        prx: p.ax_cm * x,
        plz: zc - p.az_cm * z,
        prz: zc + p.az_cm * z,
        pcohy: if p.lateral { p.ay_cm * y } else { 0.0 },
    })
}

/// A named parameter set from the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitPreset {
    /// The name used by the CLI and Python (`"sec3.1"`, ...).
    pub name: &'static str,
    /// Where the numbers come from and what was assumed.
    pub description: &'static str,
    /// AX, AY, AZ, Zc (cm) and the lateral switch.
    pub pattern: PatternParams,
    /// A_tau (tau = 0.105 A_tau s, tau' = 0.132 A_tau s).
    pub a_tau: f64,
}

/// Zc of every preset, cm: the paper gives none. 20 cm is 91% of the 0.22 m leg (thigh 0.110 m + shank
/// 0.110 m), a slightly bent knee that leaves room for the AZ lift.
pub const PRESET_ZC_CM: f64 = 20.0;
/// AY of the presets whose section gives none, cm: the only AY the paper prints (section 3.4).
pub const PRESET_AY_CM: f64 = 3.0;

/// The paper's parameter sets (sections 3.1, 3.2, 3.4); AY and Zc where the paper gives none are
/// [`PRESET_AY_CM`] and [`PRESET_ZC_CM`].
pub const PRESETS: [GaitPreset; 3] = [
    GaitPreset {
        name: "sec3.1",
        description: "section 3.1 (lateral trajectory): AX 2.0, AZ 1.0, A_tau 1.5; AY 3.0 and Zc 20 cm assumed",
        pattern: PatternParams {
            ax_cm: 2.0,
            ay_cm: PRESET_AY_CM,
            az_cm: 1.0,
            zc_cm: PRESET_ZC_CM,
            lateral: true,
        },
        a_tau: 1.5,
    },
    GaitPreset {
        name: "sec3.2",
        description: "section 3.2 (sensory feedback, faster): AX 3.0, AZ 1.2, A_tau 1.5; AY 3.0 and Zc 20 cm assumed",
        pattern: PatternParams {
            ax_cm: 3.0,
            ay_cm: PRESET_AY_CM,
            az_cm: 1.2,
            zc_cm: PRESET_ZC_CM,
            lateral: true,
        },
        a_tau: 1.5,
    },
    GaitPreset {
        name: "sec3.4",
        description: "section 3.4 (HSR-IX experiment): AX 2.0, AY 3.0, AZ 0.5, A_tau 4; Zc 20 cm assumed",
        pattern: PatternParams {
            ax_cm: 2.0,
            ay_cm: 3.0,
            az_cm: 0.5,
            zc_cm: PRESET_ZC_CM,
            lateral: true,
        },
        a_tau: 4.0,
    },
];

/// The preset called `name`; the error lists the known names.
pub fn preset(name: &str) -> Result<GaitPreset> {
    PRESETS.iter().find(|p| p.name == name).copied().ok_or_else(|| {
        let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        Error::invalid("preset", format!("{name:?}"), format!("must be one of {names:?}"))
    })
}

/// Whole trajectories of a [`PatternGenerator::run`], one row per step (the state after the step).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GaitRun {
    /// Time after each step, s: `dt, 2 dt, ...` (from the generator's current time).
    pub time: Vec<f64>,
    /// Row-major `(T, 6)` oscillator outputs o1..o6.
    pub outputs: Vec<f64>,
    /// PLX, m (T,).
    pub plx: Vec<f64>,
    /// PRX, m (T,).
    pub prx: Vec<f64>,
    /// PLZ, m (T,).
    pub plz: Vec<f64>,
    /// PRZ, m (T,).
    pub prz: Vec<f64>,
    /// PCOHY, m (T,).
    pub pcohy: Vec<f64>,
}

impl GaitRun {
    /// Number of rows T.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

/// The Matsuoka network and eqs. (4)-(8) stepped together.
#[derive(Debug, Clone)]
pub struct PatternGenerator {
    network: MatsuokaNetwork,
    params: PatternParams,
    time_s: f64,
}

impl PatternGenerator {
    /// From a 6-neuron network (errors on another size) and validated pattern parameters.
    pub fn new(network: MatsuokaNetwork, params: PatternParams) -> Result<Self> {
        if network.len() != PAPER_NEURONS {
            return Err(Error::shape(
                "network",
                "6 neurons",
                format!("{} neurons", network.len()),
            ));
        }
        params.validate()?;
        Ok(PatternGenerator {
            network,
            params,
            time_s: 0.0,
        })
    }

    /// The paper's network (`variant`, RK4, default beta and u0, A_tau of the preset) with a preset's
    /// pattern parameters.
    pub fn from_preset(preset: &GaitPreset, variant: WeightVariant) -> Result<Self> {
        let network = MatsuokaNetwork::paper(variant, MatsuokaParams::from_a_tau(preset.a_tau)?)?;
        Self::new(network, preset.pattern)
    }

    /// The oscillator network.
    pub fn network(&self) -> &MatsuokaNetwork {
        &self.network
    }

    /// Mutable access to the network (to set its state).
    pub fn network_mut(&mut self) -> &mut MatsuokaNetwork {
        &mut self.network
    }

    /// The pattern parameters.
    pub fn params(&self) -> &PatternParams {
        &self.params
    }

    /// Simulated time since construction, s.
    pub fn time(&self) -> f64 {
        self.time_s
    }

    /// Eqs. (4)-(8) on the current outputs.
    pub fn command(&self) -> GaitCommand {
        // The network has 6 neurons (checked in `new`), so `pattern` cannot fail.
        pattern(self.network.outputs(), &self.params).unwrap_or_default()
    }

    /// Steps the network by `dt` s with the feed (6,) (eqs. 9-14 output, or `None`) and returns the new
    /// command.
    pub fn step(&mut self, dt: f64, feed: Option<&[f64]>) -> Result<GaitCommand> {
        self.network.step(dt, feed)?;
        self.time_s += dt;
        Ok(self.command())
    }

    /// Runs without feed for `duration_s` (at least one step of `dt_s`): `floor(duration/dt)` steps
    /// (duration rounded to the nearest step when within 1e-9 of one).
    pub fn run(&mut self, duration_s: f64, dt_s: f64) -> Result<GaitRun> {
        ensure_positive("duration", duration_s)?;
        ensure_positive("dt", dt_s)?;
        let steps = (duration_s / dt_s + 1e-9).floor();
        if steps < 1.0 {
            return Err(Error::invalid(
                "duration",
                duration_s,
                format!("must be at least one step (dt = {dt_s})"),
            ));
        }
        if steps > 1e9 {
            return Err(Error::invalid(
                "duration",
                duration_s,
                format!("more than 1e9 steps of dt = {dt_s}"),
            ));
        }
        let steps = steps as usize;
        let column = || -> Result<Vec<f64>> {
            let mut v = Vec::new();
            v.try_reserve_exact(steps)
                .map_err(|_| Error::invalid("duration", duration_s, format!("{steps} steps do not fit in memory")))?;
            Ok(v)
        };
        let mut run = GaitRun {
            time: column()?,
            outputs: Vec::new(),
            plx: column()?,
            prx: column()?,
            plz: column()?,
            prz: column()?,
            pcohy: column()?,
        };
        run.outputs = self.network.run(steps, dt_s, FeedSchedule::None)?;
        let t0 = self.time_s;
        for k in 0..steps {
            let c = pattern(&run.outputs[k * PAPER_NEURONS..(k + 1) * PAPER_NEURONS], &self.params)?;
            run.time.push(t0 + (k + 1) as f64 * dt_s);
            run.plx.push(c.plx);
            run.prx.push(c.prx);
            run.plz.push(c.plz);
            run.prz.push(c.prz);
            run.pcohy.push(c.pcohy);
        }
        self.time_s = t0 + steps as f64 * dt_s;
        Ok(run)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_on_hand_values() {
        let p = PatternParams::new(2.0, 3.0, 1.0, 20.0, true).unwrap();
        let c = pattern(&[0.5, 0.1, 0.3, 0.0, 0.2, 0.6], &p).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() < 1e-15;
        assert!(close(c.plx, -0.008) && close(c.prx, 0.008), "{c:?}");
        assert!(close(c.plz, 0.197) && close(c.prz, 0.203), "{c:?}");
        assert!(close(c.pcohy, -0.012), "{c:?}");
        let (l, r) = c.ankle_positions(0.035);
        assert_eq!(l, [c.plx, 0.035 + c.pcohy, -c.plz]);
        assert_eq!(r, [c.prx, -0.035 + c.pcohy, -c.prz]);
    }

    #[test]
    fn presets_are_valid_and_found_by_name() {
        for p in &PRESETS {
            p.pattern.validate().unwrap();
            assert_eq!(preset(p.name).unwrap(), *p);
        }
        let e = preset("sec9").unwrap_err().to_string();
        assert!(e.contains("`preset`") && e.contains("sec3.4"), "{e}");
    }

    #[test]
    fn short_outputs_are_a_shape_error() {
        let e = pattern(&[0.0; 5], &PatternParams::default()).unwrap_err();
        assert!(matches!(e, Error::Shape { .. }));
    }
}
