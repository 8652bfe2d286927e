//! Named physics profiles: the physics settings a study picks by name instead of by knob.
//!
//! | profile | dt | iterations | servos | contacts | use |
//! |---|---|---|---|---|---|
//! | `reference` | 0.5 ms | 4 | motors | every collider | the yardstick the others are measured against |
//! | `accurate` (default) | 1 ms | 1 | motors | every collider | every result the docs report |
//! | `fast` | see [`FAST_DT`] | 1 | implicit where the torque limit cannot bind | feet only | the optimizer's search; re-scored on `accurate` |
//!
//! `accurate` is the simulation every test and table was built on. `fast` changes three things, each
//! measured against `reference` on the `walk` gait and the paper's presets (docs/model/physics.md;
//! `cargo run --release -p hsr_sim --example profile_study`): a coarser time step, servos as implicit
//! joint springs wherever the torque limit cannot bind ([`ServoSolver::Implicit`]: the limit is still
//! applied where it may bind, and [`crate::world::World::torque_limited_steps`] counts those), and only
//! the feet colliding ([`Collisions::Feet`]: the rest of the body reaches the ground only in a fall,
//! which ends the episode), with rapier's position-stabilization pass off.

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};
use crate::world::{Collisions, ServoSolver, WorldParams};

/// Physics time step of the `fast` profile, s.
pub const FAST_DT: f64 = 0.002;

/// A named set of physics settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PhysicsProfile {
    /// 0.5 ms, 4 solver iterations, motors, every collider: the yardstick.
    Reference,
    /// 1 ms, 1 solver iteration, motors, every collider: the default.
    #[default]
    Accurate,
    /// A coarse step with implicit servos and only the feet colliding: the optimizer's search.
    Fast,
}

impl PhysicsProfile {
    /// Every profile, from the most to the least exact.
    pub const ALL: [PhysicsProfile; 3] = [
        PhysicsProfile::Reference,
        PhysicsProfile::Accurate,
        PhysicsProfile::Fast,
    ];

    /// The profile's name.
    pub fn name(self) -> &'static str {
        match self {
            PhysicsProfile::Reference => "reference",
            PhysicsProfile::Accurate => "accurate",
            PhysicsProfile::Fast => "fast",
        }
    }

    /// `base` with this profile's physics settings (dt, iterations, stabilization, servo solver,
    /// collisions); friction, gravity and the fixed base are kept.
    pub fn world(self, base: WorldParams) -> WorldParams {
        let (dt, solver_iterations, stabilization_iterations, servo_solver, collisions) = match self {
            PhysicsProfile::Reference => (0.0005, 4, 1, ServoSolver::Motor, Collisions::All),
            PhysicsProfile::Accurate => (0.001, 1, 1, ServoSolver::Motor, Collisions::All),
            PhysicsProfile::Fast => (FAST_DT, 1, 0, ServoSolver::Implicit, Collisions::Feet),
        };
        WorldParams {
            dt,
            solver_iterations,
            stabilization_iterations,
            servo_solver,
            collisions,
            ..base
        }
    }
}

impl fmt::Display for PhysicsProfile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PhysicsProfile {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        PhysicsProfile::ALL.into_iter().find(|p| p.name() == s).ok_or_else(|| {
            let names = PhysicsProfile::ALL.map(|p| p.name()).join(", ");
            Error::invalid("physics", format!("{s:?}"), format!("must be one of {names}"))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for p in PhysicsProfile::ALL {
            assert_eq!(p.name().parse::<PhysicsProfile>().unwrap(), p);
        }
        let e = "quick".parse::<PhysicsProfile>().unwrap_err().to_string();
        assert!(e.contains("physics") && e.contains("quick"), "{e}");
    }

    #[test]
    fn accurate_is_the_default_world() {
        assert_eq!(
            PhysicsProfile::Accurate.world(WorldParams::default()),
            WorldParams::default()
        );
    }

    #[test]
    fn a_profile_keeps_friction_gravity_and_the_fixed_base() {
        let base = WorldParams {
            ground_friction: 0.5,
            gravity: 1.6,
            fixed_base: true,
            ..Default::default()
        };
        let w = PhysicsProfile::Fast.world(base);
        assert_eq!((w.ground_friction, w.gravity, w.fixed_base), (0.5, 1.6, true));
        assert_eq!(w.dt, FAST_DT);
    }
}
