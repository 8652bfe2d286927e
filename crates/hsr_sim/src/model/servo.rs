//! Servo parameters a URDF cannot hold, read from a JSON config (`assets/hsr9/servo.json`).
//!
//! A servo is a position controller: torque = clamp(kp (q* - q) - kd qdot, +-tau_max), plus the joint's
//! passive damping and dry friction and the rotor's reflected inertia (armature). The torque limit
//! tau_max comes from the URDF `effort` through a [`TorqueModel`]. Precedence for damping and friction:
//! the config's defaults, then a URDF `<dynamics>` element, then a per-joint entry of the config.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, ensure_non_negative};

/// How the servo's torque limit depends on its state.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum TorqueModel {
    /// tau_max = URDF effort, whatever the speed.
    Constant,
    /// A DC motor at its supply voltage: tau_max = effort * max(min_fraction, 1 - |qdot| / velocity), with
    /// velocity the URDF no-load speed. rapier's motor bound is symmetric, so braking is derated too;
    /// `min_fraction` keeps some authority above the no-load speed.
    DcMotor {
        /// Floor of the derating, in [0, 1].
        #[serde(default = "default_min_fraction")]
        min_fraction: f64,
    },
}

fn default_min_fraction() -> f64 {
    0.1
}

impl TorqueModel {
    /// The torque limit, N m, for stall torque `effort` (N m), no-load speed `velocity` (rad/s) and joint
    /// speed `qdot` (rad/s).
    pub fn max_torque(&self, effort: f64, velocity: f64, qdot: f64) -> f64 {
        match *self {
            TorqueModel::Constant => effort,
            TorqueModel::DcMotor { min_fraction } => effort * (1.0 - qdot.abs() / velocity).max(min_fraction),
        }
    }

    fn validate(&self, name: &str) -> Result<()> {
        if let TorqueModel::DcMotor { min_fraction } = *self
            && !(0.0..=1.0).contains(&min_fraction)
        {
            return Err(Error::invalid(
                format!("{name}.min_fraction"),
                min_fraction,
                "must be in [0, 1]",
            ));
        }
        Ok(())
    }
}

/// The resolved servo parameters of one joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoParams {
    /// Position gain, N m/rad.
    pub kp: f64,
    /// Velocity gain of the servo loop, N m s/rad.
    pub kd: f64,
    /// Reflected rotor inertia added to the joint, kg m^2.
    pub armature: f64,
    /// Passive viscous joint damping, N m s/rad.
    pub damping: f64,
    /// Dry joint friction (largest friction torque), N m.
    pub friction: f64,
    /// The torque-limit model.
    pub torque_model: TorqueModel,
}

/// A partial set of servo fields (every field optional), for the per-joint overrides.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ServoOverride {
    /// Position gain, N m/rad.
    pub kp: Option<f64>,
    /// Velocity gain, N m s/rad.
    pub kd: Option<f64>,
    /// Armature, kg m^2.
    pub armature: Option<f64>,
    /// Joint damping, N m s/rad.
    pub damping: Option<f64>,
    /// Dry friction, N m.
    pub friction: Option<f64>,
    /// Torque model.
    pub torque_model: Option<TorqueModel>,
}

/// The servo config file: defaults for every joint plus per-joint overrides.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ServoConfig {
    /// Free text (ignored, also by the model fingerprint).
    #[serde(rename = "_doc", default, skip_serializing)]
    pub doc: Option<String>,
    /// Position gain, N m/rad.
    pub kp: f64,
    /// Velocity gain, N m s/rad.
    pub kd: f64,
    /// Armature, kg m^2.
    pub armature: f64,
    /// Joint damping, N m s/rad (used when the URDF joint has no `<dynamics>`).
    pub damping: f64,
    /// Dry friction, N m (used when the URDF joint has no `<dynamics>`).
    pub friction: f64,
    /// Torque model.
    pub torque_model: TorqueModel,
    /// Per-joint overrides by joint name.
    #[serde(default)]
    pub joints: BTreeMap<String, ServoOverride>,
}

impl ServoConfig {
    /// Parses and validates a config; `source` names it in errors.
    pub fn from_json(text: &str, source: &str) -> Result<Self> {
        let config: ServoConfig = serde_json::from_str(text).map_err(|e| Error::Read {
            path: source.to_string(),
            reason: e.to_string(),
        })?;
        config.validate()?;
        Ok(config)
    }

    /// Reads and validates a config file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::file(path, &e))?;
        Self::from_json(&text, &path.display().to_string())
    }

    fn validate(&self) -> Result<()> {
        let all = std::iter::once(("servo".to_string(), self.as_override())).chain(
            self.joints
                .iter()
                .map(|(n, o)| (format!("servo.joints.{n}"), o.clone())),
        );
        for (prefix, o) in all {
            for (field, v) in [
                ("kp", o.kp),
                ("kd", o.kd),
                ("armature", o.armature),
                ("damping", o.damping),
                ("friction", o.friction),
            ] {
                if let Some(v) = v {
                    ensure_non_negative(&format!("{prefix}.{field}"), v)?;
                }
            }
            if let Some(t) = o.torque_model {
                t.validate(&format!("{prefix}.torque_model"))?;
            }
        }
        if let Some(name) = self
            .joints
            .keys()
            .find(|n| !super::names::LEG_JOINT_NAMES.contains(&n.as_str()))
        {
            return Err(Error::invalid(
                "servo.joints",
                name,
                "names no actuated leg joint (see LEG_JOINT_NAMES)",
            ));
        }
        Ok(())
    }

    fn as_override(&self) -> ServoOverride {
        ServoOverride {
            kp: Some(self.kp),
            kd: Some(self.kd),
            armature: Some(self.armature),
            damping: Some(self.damping),
            friction: Some(self.friction),
            torque_model: Some(self.torque_model),
        }
    }

    /// The parameters of joint `name`, with `urdf_dynamics` = `(damping, friction)` from the URDF if it has
    /// a `<dynamics>` element.
    pub fn resolve(&self, name: &str, urdf_dynamics: Option<(f64, f64)>) -> ServoParams {
        let mut p = ServoParams {
            kp: self.kp,
            kd: self.kd,
            armature: self.armature,
            damping: self.damping,
            friction: self.friction,
            torque_model: self.torque_model,
        };
        if let Some((d, f)) = urdf_dynamics {
            p.damping = d;
            p.friction = f;
        }
        if let Some(o) = self.joints.get(name) {
            p.kp = o.kp.unwrap_or(p.kp);
            p.kd = o.kd.unwrap_or(p.kd);
            p.armature = o.armature.unwrap_or(p.armature);
            p.damping = o.damping.unwrap_or(p.damping);
            p.friction = o.friction.unwrap_or(p.friction);
            p.torque_model = o.torque_model.unwrap_or(p.torque_model);
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_config_parses_and_overrides_apply() {
        let c = ServoConfig::from_json(super::super::HSR9_SERVO, "servo.json").unwrap();
        assert_eq!(c.resolve("l_knee", None).kp, 21.1);
        let text = r#"{"kp": 10, "kd": 0, "armature": 0.01, "damping": 1, "friction": 0,
            "torque_model": {"type": "dc_motor"}, "joints": {"l_knee": {"kp": 30}}}"#;
        let c = ServoConfig::from_json(text, "t").unwrap();
        assert_eq!(c.resolve("l_knee", Some((2.0, 0.1))).kp, 30.0);
        assert_eq!(c.resolve("l_knee", Some((2.0, 0.1))).damping, 2.0);
        assert_eq!(c.resolve("r_knee", None).kp, 10.0);
        let t = c.torque_model;
        assert_eq!(t.max_torque(4.0, 5.0, 0.0), 4.0);
        assert!((t.max_torque(4.0, 5.0, -2.5) - 2.0).abs() < 1e-12);
        assert!((t.max_torque(4.0, 5.0, 50.0) - 0.4).abs() < 1e-12);
    }

    #[test]
    fn bad_configs_name_the_field() {
        let bad =
            r#"{"kp": -1, "kd": 0, "armature": 0, "damping": 0, "friction": 0, "torque_model": {"type": "constant"}}"#;
        let e = ServoConfig::from_json(bad, "t").unwrap_err().to_string();
        assert!(e.contains("servo.kp"), "{e}");
        let bad = r#"{"kp": 1, "kd": 0, "armature": 0, "damping": 0, "friction": 0, "torque_model": {"type": "constant"},
            "joints": {"l_elbow": {"kp": 3}}}"#;
        let e = ServoConfig::from_json(bad, "t").unwrap_err().to_string();
        assert!(e.contains("l_elbow"), "{e}");
        let e = ServoConfig::from_json("{", "t").unwrap_err().to_string();
        assert!(e.contains("cannot read"), "{e}");
    }
}
