//! # cpg_core: the computations of Park et al.'s CPG walking pattern generator
//!
//! Pure computation, no I/O, no physics engine, no Python:
//!
//! - [`oscillator`]: the Matsuoka neural oscillator network, eqs. (1)-(3), with the paper's 6-neuron weights.
//! - [`generator`]: the walking pattern generator, eqs. (4)-(8): ankle and hip trajectories from
//!   oscillator outputs.
//! - [`feedback`]: the FSR sensory feedback pathways, eqs. (9)-(14); [`balance`]: a gyro balance pathway beside
//!   them (ROBOTIS OP3's law).
//! - [`ik`]: closed-form inverse (and forward) kinematics of a 6-DOF leg.
//! - [`analysis`]: period and phase lag of periodic signals.
//! - [`qea`]: Han & Kim's Quantum-inspired Evolutionary Algorithm.
//! - [`fitness`]: the walking objective of eq. (15).
//!
//! ## Units and frames
//! SI everywhere inside: metres, seconds, radians, newtons. The paper's amplitudes AX, AY, AZ are given
//! in centimetres at the API edges where documented (see [`generator`]). Robot frame: x forward, y left,
//! z up.
#![warn(missing_docs)]

pub mod analysis;
pub mod balance;
pub mod error;
pub mod feedback;
pub mod fitness;
pub mod generator;
pub mod ik;
pub mod oscillator;
pub mod qea;

pub use error::{Error, Result};
