//! Gyro balance: joint offsets against the torso's rotation rate, beside the paper's sole-force feedback.
//!
//! The law of ROBOTIS OP3's walking module (`op3_walking_module`, `sensoryFeedback`): each balance joint's
//! target moves by 0.05 x its gain x the gyro's rate about the joint's axis, the roll rate (gyro x) driving
//! the hip roll and ankle roll joints and the pitch rate (gyro y) the knee and ankle pitch joints, with OP3's
//! gains ([`GyroGains::OP3`]: hip roll 0.35, knee 0.3, ankle pitch 0.9, ankle roll 0.7). OP3 writes the law
//! as `gain x (0 - gyro)` in its own joint and gyro sign conventions; here the sign is the one that resists
//! the rotation in any model's: with the foot on the ground, turning a joint by +dq turns everything above it
//! by -dq about the joint's axis, so an offset of `+K (w . axis)` turns the body against its rate w.
//!
//! Units: rates in rad/s in the torso frame, offsets in rad (OP3's 0.05 then has the unit s).

use crate::error::{Error, Result};

/// OP3's factor between gain x rate and the joint offset, s.
pub const GYRO_FACTOR: f64 = 0.05;

/// The balance gains per joint (dimensionless, multiplied by [`GYRO_FACTOR`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroGains {
    /// Hip roll, driven by the roll rate.
    pub hip_roll: f64,
    /// Knee, driven by the pitch rate.
    pub knee: f64,
    /// Ankle pitch, driven by the pitch rate.
    pub ankle_pitch: f64,
    /// Ankle roll, driven by the roll rate.
    pub ankle_roll: f64,
}

impl GyroGains {
    /// OP3's balance gains (`op3_walking_module/config/param.yaml`).
    pub const OP3: GyroGains = GyroGains {
        hip_roll: 0.35,
        knee: 0.3,
        ankle_pitch: 0.9,
        ankle_roll: 0.7,
    };

    /// Every gain multiplied by `scale` (0: the pathway off).
    pub fn scaled(&self, scale: f64) -> GyroGains {
        GyroGains {
            hip_roll: self.hip_roll * scale,
            knee: self.knee * scale,
            ankle_pitch: self.ankle_pitch * scale,
            ankle_roll: self.ankle_roll * scale,
        }
    }

    /// The offsets of one leg's six joints, rad, in the order hip yaw, hip roll, hip pitch, knee, ankle pitch,
    /// ankle roll, for the torso's rate `gyro` (rad/s, torso frame) and the joints' unit axes `axes` (torso
    /// frame at the zero pose): `GYRO_FACTOR x gain x (gyro . axis)`, 0 for the hip yaw and pitch.
    pub fn leg_offsets(&self, gyro: &[f64; 3], axes: &[[f64; 3]; 6]) -> [f64; 6] {
        let rate = |k: usize| gyro.iter().zip(&axes[k]).map(|(w, a)| w * a).sum::<f64>();
        let gains = [0.0, self.hip_roll, 0.0, self.knee, self.ankle_pitch, self.ankle_roll];
        std::array::from_fn(|k| GYRO_FACTOR * gains[k] * rate(k))
    }
}

/// A gain scale must be finite and in [0, `MAX_GYRO_SCALE`]; the error names `gyro_balance`.
pub fn check_gyro_scale(scale: f64) -> Result<f64> {
    if !(0.0..=MAX_GYRO_SCALE).contains(&scale) {
        return Err(Error::invalid(
            "gyro_balance",
            scale,
            format!("must be in [0, {MAX_GYRO_SCALE}] (0: off, 1: OP3's gains)"),
        ));
    }
    Ok(scale)
}

/// The largest gain scale, times OP3's gains.
pub const MAX_GYRO_SCALE: f64 = 10.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roll_drives_the_roll_joints_and_pitch_the_pitch_joints() {
        let axes = [
            [0., 0., 1.],
            [1., 0., 0.],
            [0., 1., 0.],
            [0., 1., 0.],
            [0., 1., 0.],
            [1., 0., 0.],
        ];
        let g = GyroGains::OP3;
        let roll = g.leg_offsets(&[1.0, 0.0, 0.3], &axes);
        assert_eq!(roll, [0.0, 0.05 * 0.35, 0.0, 0.0, 0.0, 0.05 * 0.7]);
        let pitch = g.leg_offsets(&[0.0, -2.0, 0.0], &axes);
        assert_eq!(pitch, [0.0, 0.0, 0.0, -2.0 * 0.05 * 0.3, -2.0 * 0.05 * 0.9, 0.0]);
        assert_eq!(g.scaled(0.0).leg_offsets(&[1.0, 1.0, 1.0], &axes), [0.0; 6]);
        assert!(check_gyro_scale(-0.1).unwrap_err().to_string().contains("gyro_balance"));
        assert!(check_gyro_scale(f64::NAN).is_err());
    }
}
