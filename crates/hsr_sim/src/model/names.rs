//! The names the controller drives and reads: the 12 leg joints and the 8 sole sensors.

/// The 12 actuated leg joints, in the order of every joint array (left leg, then right leg; per leg
/// hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll).
pub const LEG_JOINT_NAMES: [&str; 12] = [
    "l_hip_yaw",
    "l_hip_roll",
    "l_hip_pitch",
    "l_knee",
    "l_ankle_pitch",
    "l_ankle_roll",
    "r_hip_yaw",
    "r_hip_roll",
    "r_hip_pitch",
    "r_knee",
    "r_ankle_pitch",
    "r_ankle_roll",
];

/// The sole sensors' collision-element names, `[foot][corner]`: foot left, right; corner front-left,
/// front-right, back-left, back-right.
pub const SENSOR_NAMES: [[&str; 4]; 2] = [
    ["l_fsr_fl", "l_fsr_fr", "l_fsr_bl", "l_fsr_br"],
    ["r_fsr_fl", "r_fsr_fr", "r_fsr_bl", "r_fsr_br"],
];
