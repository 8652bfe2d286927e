//! The search space of the walking optimization: which [`WalkParams`] fields are optimized, within which
//! bounds, on top of a base parameter set that supplies every other field.
//!
//! # Units of a candidate vector
//! Those of [`WalkParams`]: AX, AY, AZ, Zc in the paper's centimetres (`cpg_core::generator`), the others
//! dimensionless. A vector component is stored as is, so a saved best vector rebuilds the same parameters.
//!
//! # Parameters and default bounds
//! The defaults bracket what walks this robot:
//! the `walk` preset (AX 4.0, AY 5.0, AZ 0.9, Zc 19.8 cm, A_tau 1.4, k = -0.10, -0.05, -0.40), the random
//! search that found it (`examples/search.rs`: AX 1.5-4.5, AY 2-8, AZ 0.8-1.8, Zc 19-21 cm, A_tau 1.1-1.8,
//! k1 -0.5..0.1, k2 -0.3..0.3, k3 -0.8..0.1) and the paper's sections (AX 2-3, AZ 0.5-1.2 cm, A_tau 1.5).
//!
//! | name  | default bounds     | why |
//! |-------|--------------------|-----|
//! | ax    | 1 .. 6 cm          | forward strides only; 1 cm barely moves, 6 cm overreaches the 22 cm leg |
//! | ay    | 1 .. 8 cm          | hip sway toward the stance foot; >= 9 cm fell in the prototype |
//! | az    | 0.5 .. 2 cm        | foot lift; below 5 mm the servo sag eats the clearance |
//! | zc    | 19 .. 21 cm        | knees bent (the reach is 22 cm) but not crouching |
//! | a_tau | 1.0 .. 3.0         | oscillator period about 0.9 .. 2.6 s (two steps) |
//! | k1    | -0.5 .. 0.5        | feedback gains of both signs (the sign that helps is a result, not an input) |
//! | k2    | -0.5 .. 0.5        | |
//! | k3    | -1.0 .. 0.5        | the walking gains reach -0.8 |
//! | beta  | 1.0 .. 4.0         | not in the default set (not in the paper) |
//! | u0    | 0.5 .. 2.0         | not in the default set (not in the paper) |

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};
use crate::model::RobotModel;
use crate::params::WalkParams;

/// A numeric field of [`WalkParams`] that can be optimized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParamName {
    /// AX, sagittal ankle amplitude, cm.
    Ax,
    /// AY, lateral hip amplitude, cm.
    Ay,
    /// AZ, foot-lift amplitude, cm.
    Az,
    /// Zc, nominal hip-to-ankle height, cm.
    Zc,
    /// A_tau, the time-constant scale.
    ATau,
    /// k1, front-back feedback gain, per unit body weight.
    K1,
    /// k2, left-right foot feedback gain, per unit body weight.
    K2,
    /// k3, left-right edge feedback gain, per unit body weight.
    K3,
    /// beta, Matsuoka self-inhibition.
    Beta,
    /// u0, Matsuoka tonic input.
    U0,
}

/// Every optimizable name, in a fixed order.
pub const ALL_PARAMS: [ParamName; 10] = [
    ParamName::Ax,
    ParamName::Ay,
    ParamName::Az,
    ParamName::Zc,
    ParamName::ATau,
    ParamName::K1,
    ParamName::K2,
    ParamName::K3,
    ParamName::Beta,
    ParamName::U0,
];

/// The paper's eight (the default optimized set): AX, AY, AZ, Zc, A_tau, k1, k2, k3.
pub const DEFAULT_PARAMS: [ParamName; 8] = [
    ParamName::Ax,
    ParamName::Ay,
    ParamName::Az,
    ParamName::Zc,
    ParamName::ATau,
    ParamName::K1,
    ParamName::K2,
    ParamName::K3,
];

impl ParamName {
    /// The name as a [`WalkParams`] field in Python: `ax`, `ay`, `az`, `zc`, `a_tau`, `k1`, `k2`, `k3`,
    /// `beta`, `u0`.
    pub fn as_str(self) -> &'static str {
        match self {
            ParamName::Ax => "ax",
            ParamName::Ay => "ay",
            ParamName::Az => "az",
            ParamName::Zc => "zc",
            ParamName::ATau => "a_tau",
            ParamName::K1 => "k1",
            ParamName::K2 => "k2",
            ParamName::K3 => "k3",
            ParamName::Beta => "beta",
            ParamName::U0 => "u0",
        }
    }

    /// True for the pattern lengths (AX, AY, AZ, Zc), whose vector unit is the centimetre.
    pub fn is_length(self) -> bool {
        matches!(self, ParamName::Ax | ParamName::Ay | ParamName::Az | ParamName::Zc)
    }

    /// The unit of the parameter in a candidate vector: `"cm"` for the lengths, `""` otherwise.
    pub fn unit(self) -> &'static str {
        if self.is_length() { "cm" } else { "" }
    }

    /// The default bounds, in the vector's unit (see the module docs).
    pub fn default_bounds(self) -> (f64, f64) {
        match self {
            ParamName::Ax => (1.0, 6.0),
            ParamName::Ay => (1.0, 8.0),
            ParamName::Az => (0.5, 2.0),
            ParamName::Zc => (19.0, 21.0),
            ParamName::ATau => (1.0, 3.0),
            ParamName::K1 | ParamName::K2 => (-0.5, 0.5),
            ParamName::K3 => (-1.0, 0.5),
            ParamName::Beta => (1.0, 4.0),
            ParamName::U0 => (0.5, 2.0),
        }
    }

    /// The field's value in `p`, in the vector's unit (cm for the lengths).
    pub fn get(self, p: &WalkParams) -> f64 {
        match self {
            ParamName::Ax => p.pattern.ax_cm,
            ParamName::Ay => p.pattern.ay_cm,
            ParamName::Az => p.pattern.az_cm,
            ParamName::Zc => p.pattern.zc_cm,
            ParamName::ATau => p.a_tau,
            ParamName::K1 => p.gains.k1,
            ParamName::K2 => p.gains.k2,
            ParamName::K3 => p.gains.k3,
            ParamName::Beta => p.beta,
            ParamName::U0 => p.u0,
        }
    }

    /// Sets the field in `p` to `value`, given in the vector's unit (cm for the lengths).
    pub fn set(self, p: &mut WalkParams, value: f64) {
        let field = match self {
            ParamName::Ax => &mut p.pattern.ax_cm,
            ParamName::Ay => &mut p.pattern.ay_cm,
            ParamName::Az => &mut p.pattern.az_cm,
            ParamName::Zc => &mut p.pattern.zc_cm,
            ParamName::ATau => &mut p.a_tau,
            ParamName::K1 => &mut p.gains.k1,
            ParamName::K2 => &mut p.gains.k2,
            ParamName::K3 => &mut p.gains.k3,
            ParamName::Beta => &mut p.beta,
            ParamName::U0 => &mut p.u0,
        };
        *field = value;
    }
}

impl fmt::Display for ParamName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for ParamName {
    type Err = Error;

    /// Case-insensitive: `AX`, `ax`, `A_tau`, `Zc` all parse; the error lists the names.
    fn from_str(s: &str) -> Result<Self> {
        let lower = s.trim().to_ascii_lowercase();
        ALL_PARAMS.into_iter().find(|p| p.as_str() == lower).ok_or_else(|| {
            let names: Vec<&str> = ALL_PARAMS.iter().map(|p| p.as_str()).collect();
            Error::invalid(
                "names",
                format!("{s:?}"),
                format!("unknown parameter; one of {names:?}"),
            )
        })
    }
}

/// The bounds of `names`: the override where one is given, else the default.
///
/// Errors: an override for a name that is not optimized (a typo would otherwise be ignored silently).
pub fn resolve_bounds(names: &[ParamName], overrides: &[(ParamName, (f64, f64))]) -> Result<Vec<(f64, f64)>> {
    if let Some((n, b)) = overrides.iter().find(|(n, _)| !names.contains(n)) {
        return Err(Error::invalid(
            format!("bounds[{n}]"),
            format!("{b:?}"),
            format!("`{n}` is not among the optimized names"),
        ));
    }
    Ok(names
        .iter()
        .map(|n| {
            overrides
                .iter()
                .rev()
                .find(|(m, _)| m == n)
                .map_or_else(|| n.default_bounds(), |(_, b)| *b)
        })
        .collect())
}

/// Which fields are optimized within which bounds, and the base that supplies the others.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSpace {
    base: WalkParams,
    names: Vec<ParamName>,
    bounds: Vec<(f64, f64)>,
}

impl SearchSpace {
    /// The space of `names` within `bounds` (one `(lo, hi)` per name, cm for the lengths) on top of `base`.
    ///
    /// Errors (each naming the parameter): no names, a repeated name, a length mismatch, bounds not
    /// finite or `lo >= hi`, an invalid `base`, or a bound the robot cannot walk with (a value that
    /// [`WalkParams::validate`] refuses, or a Zc outside the leg's reach of `model`). Both ends are
    /// checked, so every point inside is valid too (each check is an interval).
    pub fn new(base: WalkParams, names: Vec<ParamName>, bounds: Vec<(f64, f64)>, model: &RobotModel) -> Result<Self> {
        base.validate()?;
        if names.is_empty() {
            return Err(Error::invalid("names", "[]", "optimize at least one parameter"));
        }
        if bounds.len() != names.len() {
            return Err(Error::Core(cpg_core::Error::shape(
                "bounds",
                format!("({},) pairs, one per name", names.len()),
                format!("({},)", bounds.len()),
            )));
        }
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(Error::invalid("names", n, "appears twice"));
            }
        }
        for (&n, &(lo, hi)) in names.iter().zip(&bounds) {
            let what = format!("bounds[{n}]");
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(Error::invalid(what, format!("({lo}, {hi})"), "must be finite"));
            }
            if lo >= hi {
                return Err(Error::invalid(what, format!("({lo}, {hi})"), "needs lo < hi"));
            }
            for v in [lo, hi] {
                let mut p = base;
                n.set(&mut p, v);
                let reach = if n == ParamName::Zc {
                    model.legs.crouch(p.pattern.zc_m(), "zc_m").map(|_| ())
                } else {
                    Ok(())
                };
                if let Err(e) = p.validate().and(reach) {
                    return Err(Error::invalid(
                        what,
                        format!("({lo}, {hi})"),
                        format!("{v} is not a valid value: {e}"),
                    ));
                }
            }
        }
        Ok(SearchSpace { base, names, bounds })
    }

    /// The paper's eight parameters within their default bounds, on top of `base`.
    pub fn paper(base: WalkParams, model: &RobotModel) -> Result<Self> {
        let names = DEFAULT_PARAMS.to_vec();
        let bounds = names.iter().map(|n| n.default_bounds()).collect();
        SearchSpace::new(base, names, bounds, model)
    }

    /// The base parameters.
    pub fn base(&self) -> &WalkParams {
        &self.base
    }

    /// The optimized names, in the order of a candidate vector.
    pub fn names(&self) -> &[ParamName] {
        &self.names
    }

    /// `(lo, hi)` per name (cm for the lengths).
    pub fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    /// Number of optimized parameters D.
    pub fn dimension(&self) -> usize {
        self.names.len()
    }

    /// The walking parameters of candidate `x` (one value per name, cm for the lengths): the base with
    /// those fields set.
    /// Values are used as given (a vector outside the bounds is not clamped; [`Self::check`] refuses it).
    pub fn params(&self, x: &[f64]) -> WalkParams {
        let mut p = self.base;
        for (&n, &v) in self.names.iter().zip(x) {
            n.set(&mut p, v);
        }
        p
    }

    /// The base's values of the optimized fields (cm for the lengths).
    pub fn base_vector(&self) -> Vec<f64> {
        self.names.iter().map(|n| n.get(&self.base)).collect()
    }

    /// Checks that `x` has one finite value per name inside its bounds; the error names the row and field.
    pub fn check(&self, x: &[f64], row: usize) -> Result<()> {
        if x.len() != self.names.len() {
            return Err(Error::Core(cpg_core::Error::shape(
                "x",
                format!("(n, {})", self.names.len()),
                format!("(n, {})", x.len()),
            )));
        }
        for ((&n, &(lo, hi)), &v) in self.names.iter().zip(&self.bounds).zip(x) {
            if !(v >= lo && v <= hi) {
                return Err(Error::invalid(
                    format!("x[{row}, {n}]"),
                    v,
                    format!("must be finite and within the bounds [{lo}, {hi}]"),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> RobotModel {
        RobotModel::hsr9()
    }

    #[test]
    fn names_parse_case_insensitively_and_round_trip() {
        for n in ALL_PARAMS {
            assert_eq!(n.as_str().parse::<ParamName>().unwrap(), n);
            assert_eq!(n.as_str().to_uppercase().parse::<ParamName>().unwrap(), n);
        }
        assert_eq!("A_tau".parse::<ParamName>().unwrap(), ParamName::ATau);
        let e = "speed".parse::<ParamName>().unwrap_err().to_string();
        assert!(
            e.contains("`names`") && e.contains("speed") && e.contains("a_tau"),
            "{e}"
        );
    }

    #[test]
    fn set_then_get_and_params_apply_only_the_named_fields() {
        let base = WalkParams::preset("walk").unwrap();
        for (i, n) in ALL_PARAMS.into_iter().enumerate() {
            let mut p = base;
            n.set(&mut p, 0.5 + i as f64);
            assert!((n.get(&p) - (0.5 + i as f64)).abs() < 1e-12);
        }
        let s = SearchSpace::paper(base, &model()).unwrap();
        let mut x = s.base_vector();
        x[0] = 2.5;
        let p = s.params(&x);
        // The exact product the Python edge uses for a length in cm.
        assert_eq!(p.pattern.ax_cm, 2.5);
        assert_eq!(p.pattern.ay_cm, base.pattern.ay_cm);
    }

    #[test]
    fn default_bounds_are_valid_and_contain_the_walk_preset() {
        let base = WalkParams::preset("walk").unwrap();
        let s = SearchSpace::paper(base, &model()).unwrap();
        s.check(&s.base_vector(), 0).unwrap();
    }

    #[test]
    fn bad_spaces_are_refused_naming_the_parameter() {
        let base = WalkParams::preset("walk").unwrap();
        let m = model();
        let err = |names: Vec<ParamName>, bounds: Vec<(f64, f64)>| {
            SearchSpace::new(base, names, bounds, &m).unwrap_err().to_string()
        };
        let e = err(vec![ParamName::Ax], vec![(3.0, 3.0)]);
        assert!(e.contains("bounds[ax]") && e.contains("lo < hi"), "{e}");
        let e = err(vec![ParamName::K1], vec![(f64::NAN, 0.1)]);
        assert!(e.contains("bounds[k1]") && e.contains("finite"), "{e}");
        let e = err(vec![ParamName::Zc], vec![(19.0, 30.0)]);
        assert!(e.contains("bounds[zc]") && e.contains("reach"), "{e}");
        let e = err(vec![ParamName::ATau], vec![(-1.0, 2.0)]);
        assert!(e.contains("bounds[a_tau]"), "{e}");
        let e = err(vec![ParamName::Ax, ParamName::Ax], vec![(1.0, 2.0); 2]);
        assert!(e.contains("twice"), "{e}");
        let e = err(vec![], vec![]);
        assert!(e.contains("`names`"), "{e}");
        let e = err(vec![ParamName::Ax], vec![]);
        assert!(e.contains("`bounds`"), "{e}");
        let e = resolve_bounds(&[ParamName::Ax], &[(ParamName::K1, (0.0, 1.0))])
            .unwrap_err()
            .to_string();
        assert!(e.contains("bounds[k1]") && e.contains("not among"), "{e}");
        let b = resolve_bounds(&[ParamName::Ax, ParamName::K1], &[(ParamName::K1, (0.0, 1.0))]).unwrap();
        assert_eq!(b, vec![ParamName::Ax.default_bounds(), (0.0, 1.0)]);
        let s = SearchSpace::new(base, vec![ParamName::Ax], vec![(1.0, 2.0)], &m).unwrap();
        let e = s.check(&[5.0], 3).unwrap_err().to_string();
        assert!(e.contains("x[3, ax]"), "{e}");
        assert!(s.check(&[f64::NAN], 0).is_err());
    }
}
