//! # hsr_sim: a rapier3d simulation of an HSR-IX-like humanoid, walking with the CPG of `cpg_core`
//!
//! - [`model`]: the robot (URDF + servo config), validated.
//! - [`world`]: the rapier world (multibody robot, servos as joint motors, sole sensors, ground); the only
//!   module that uses rapier.
//! - [`sim`]: the simulation at control rate (servo targets in, sensor readings out); [`terrain`]: uneven
//!   ground.
//! - [`params`]: the walking parameters and presets; [`profile`]: named physics settings.
//! - [`controller`]: the paper's closed loop (feedback, oscillator, pattern, IK).
//! - [`episode`]: one episode with its end conditions and metrics; [`rollout`]: its record; [`judge`]: its
//!   rules for any engine; [`sole`]: the sole sensors' FSR model; [`imu`]: the torso IMU; [`push`]: pushes on
//!   the torso.
//! - [`mod@env`]: reinforcement-learning environments stepping an episode from outside (and many in threads).
//! - [`batch`]: many episodes in parallel; [`clearance`]: the distance between the feet.
//! - [`optimize`]: the QEA on eq. (15) of simulated episodes (the paper's optimization).
//!
//! Units: SI (m, s, rad, N). Frames: x forward, y left, z up; poses `[x, y, z, qx, qy, qz, qw]`.
#![warn(missing_docs)]

pub mod batch;
pub mod clearance;
pub mod controller;
pub mod env;
pub mod episode;
pub mod error;
pub mod imu;
pub mod judge;
pub mod model;
pub mod optimize;
pub mod options;
pub mod params;
pub mod profile;
pub mod push;
pub mod random;
pub mod rollout;
pub mod sim;
pub mod sole;
pub mod terrain;
pub mod world;

pub use error::{Error, Result};
