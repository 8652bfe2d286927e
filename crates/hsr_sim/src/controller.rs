//! The closed loop of the paper, once per control tick: sole forces -> feedback (eqs. 9-14) ->
//! Matsuoka network (eqs. 1-3) -> pattern generator (eqs. 4-8) -> leg IK (feet level) -> servo targets.
//!
//! # Start-up
//! For `stand_time` the robot holds the standing posture of the gait (ankles below the hips at depth
//! Zc) and the network does not run; then the network starts from its initial state and the pattern's
//! excursions (PLX, PRX, Zc - PLZ, Zc - PRZ, PCOHY) and the feed are scaled by a ramp that rises
//! linearly from 0 to 1 over `ramp_time`. A command jump would kick the robot over.
//!
//! # Feedback units
//! The eight sensor forces are divided by the body weight m g before eqs. (9)-(14), so k1..k3 are per
//! unit body weight: a gain of 1 feeds 1 (the neuron's tonic input u0 is 1) when the compared loads
//! differ by the whole body weight.
//!
//! # Sagittal sign
//! With the paper's printed weights a foot's sagittal position (PLX) lags its lift (Zc - PLZ) by about
//! 105 deg (90 deg would be the paper's semi-ellipse): within (0, 180) deg, so the lifted foot moves
//! forward and positive AX walks forward (+x), as the walking tests confirm. [`SAGITTAL_SIGN`] is the one
//! place to flip it (tested in this module).
//!
//! # Gyro balance
//! Off by default. With [`CpgController::set_gyro_balance`] the servo targets move by ROBOTIS OP3's gyro law
//! ([`cpg_core::balance`]) from the torso IMU's rate given to [`CpgController::tick_with_gyro`], before the joint
//! limits are applied; each joint's axis is taken from the model (its parent frame, the torso's at the zero pose).
//!
//! # IK failures
//! A commanded ankle out of the leg's reach is moved onto the reachable shell (same direction from the
//! hip centre, distance clamped into [|thigh - shank|, thigh + shank] less 0.1 mm) and counted;
//! angles outside the joint limits are clamped and counted.

use cpg_core::balance::{GyroGains, check_gyro_scale};
use cpg_core::feedback::feedback;
use cpg_core::generator::{GaitCommand, pattern};
use cpg_core::ik::{LegGeometry, LegLimits, Side, leg_ik_level};
use cpg_core::oscillator::MatsuokaNetwork;
use nalgebra::Vector3;

use crate::error::{Result, ensure_non_negative};
use crate::model::RobotModel;
use crate::params::WalkParams;

/// Multiplies AX's contribution to PLX and PRX: +1 walks forward with positive AX (see module docs).
pub const SAGITTAL_SIGN: f64 = 1.0;

/// Timing of the start-up phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartUp {
    /// Time standing still before the network starts, s.
    pub stand_time: f64,
    /// Time over which the amplitudes and the feed ramp from 0 to 1, s.
    pub ramp_time: f64,
}

impl Default for StartUp {
    fn default() -> Self {
        StartUp {
            stand_time: 0.5,
            ramp_time: 1.0,
        }
    }
}

impl StartUp {
    /// Checks both times are finite and >= 0.
    pub fn validate(&self) -> Result<()> {
        ensure_non_negative("stand_time", self.stand_time)?;
        ensure_non_negative("ramp_time", self.ramp_time)?;
        Ok(())
    }

    /// The ramp factor at time `t` (s from the episode start).
    pub fn ramp(&self, t: f64) -> f64 {
        if t < self.stand_time {
            0.0
        } else if self.ramp_time <= 0.0 {
            1.0
        } else {
            ((t - self.stand_time) / self.ramp_time).min(1.0)
        }
    }
}

/// What one control tick computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// Oscillator outputs o1..o6 after the tick.
    pub outputs: [f64; 6],
    /// The commanded trajectories, ramped (m).
    pub command: GaitCommand,
    /// The feed applied (zero without feedback).
    pub feed: [f64; 6],
    /// Servo targets, rad.
    pub targets: [f64; 12],
}

/// `init_perturbation` must be finite and >= 0 (the error names it), as an episode's options check it.
pub fn check_init_perturbation(init_perturbation: f64) -> Result<f64> {
    ensure_non_negative("init_perturbation", init_perturbation)
}

/// The initial inner state of an episode's network: the documented initial state with each u_i moved by
/// U(-`init_perturbation`, `init_perturbation`) from `seed` (random stream 3); `None` for no perturbation
/// (the documented state itself).
pub fn initial_u(seed: u64, init_perturbation: f64) -> Option<[f64; 6]> {
    if init_perturbation > 0.0 {
        let mut rng = crate::random::Random::new(seed, 3);
        let (u, _) = cpg_core::oscillator::default_initial_state(6);
        Some(std::array::from_fn(|i| u[i] + init_perturbation * rng.symmetric()))
    } else {
        None
    }
}

/// The CPG controller: the paper's loop from sole forces to servo targets, one control tick at a time.
/// cpgwalk's episode ([`crate::episode`]) drives it; so can any other simulator or a robot (the Python
/// `cpgwalk.Controller`).
#[derive(Debug, Clone)]
pub struct CpgController {
    network: MatsuokaNetwork,
    params: WalkParams,
    geom: LegGeometry,
    limits: [LegLimits; 2],
    weight: f64,
    startup: StartUp,
    time: f64,
    /// The gyro balance gains (all 0: off) and each leg joint's axis.
    gyro: GyroGains,
    axes: [[[f64; 3]; 6]; 2],
    /// Ankle targets moved onto the reachable shell so far.
    pub reach_clamps: u64,
    /// Joint targets clamped into the joint limits so far.
    pub limit_clamps: u64,
}

impl CpgController {
    /// A controller for `model`; `initial_u` replaces the network's initial inner state if given.
    pub fn new(model: &RobotModel, params: &WalkParams, startup: StartUp, initial_u: Option<[f64; 6]>) -> Result<Self> {
        params.validate()?;
        startup.validate()?;
        let mut network = params.network()?;
        if let Some(u) = initial_u {
            network.set_state(&u, &[0.0; 6])?;
        }
        let l = &model.legs;
        let geom = LegGeometry {
            hip_offset_y: l.hip_offset_y,
            thigh: l.thigh,
            shank: l.shank,
            ankle_height: l.ankle_height,
        };
        geom.validate()?;
        let limits = std::array::from_fn(|s| LegLimits {
            lower: std::array::from_fn(|k| model.joints[s * 6 + k].lower),
            upper: std::array::from_fn(|k| model.joints[s * 6 + k].upper),
        });
        Ok(CpgController {
            network,
            params: *params,
            geom,
            limits,
            weight: model.total_mass() * 9.81,
            startup,
            time: 0.0,
            gyro: GyroGains::OP3.scaled(0.0),
            axes: std::array::from_fn(|s| std::array::from_fn(|k| model.joints[s * 6 + k].axis.into_inner().into())),
            reach_clamps: 0,
            limit_clamps: 0,
        })
    }

    /// Turns the gyro balance on with OP3's gains times `scale` (0: off, the default). Errors: a scale that is
    /// not finite or outside [0, 10], named `gyro_balance`.
    pub fn set_gyro_balance(&mut self, scale: f64) -> Result<()> {
        self.gyro = GyroGains::OP3.scaled(check_gyro_scale(scale)?);
        Ok(())
    }

    /// The gyro balance gains in use (all 0 when it is off).
    pub fn gyro_gains(&self) -> &GyroGains {
        &self.gyro
    }

    /// Back to the start of an episode: time 0, no clamps counted, the network at its documented initial
    /// state, or with the inner state `initial_u` if given ([`initial_u`]).
    pub fn reset(&mut self, initial_u: Option<[f64; 6]>) -> Result<()> {
        self.network.reset();
        if let Some(u) = initial_u {
            self.network.set_state(&u, &[0.0; 6])?;
        }
        self.time = 0.0;
        self.reach_clamps = 0;
        self.limit_clamps = 0;
        Ok(())
    }

    /// Replaces the walking parameters from the next tick on, keeping the network's state (u, v): the
    /// parameters may change while walking (the CPG-modulating environment does so every tick).
    /// Errors: invalid parameters (the controller is unchanged).
    pub fn set_params(&mut self, params: &WalkParams) -> Result<()> {
        params.validate()?;
        if params.a_tau != self.params.a_tau
            || params.variant != self.params.variant
            || params.beta != self.params.beta
            || params.u0 != self.params.u0
        {
            let mut network = params.network()?;
            network.set_state(self.network.u(), self.network.v())?;
            self.network = network;
        }
        self.params = *params;
        Ok(())
    }

    /// The walking parameters in use.
    pub fn params(&self) -> &WalkParams {
        &self.params
    }

    /// The Matsuoka network (its state u, v and outputs).
    pub fn network(&self) -> &MatsuokaNetwork {
        &self.network
    }

    /// Time since the reset, s: the sum of the ticks' durations.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The start-up timing.
    pub fn startup(&self) -> &StartUp {
        &self.startup
    }

    /// The body weight m g the feedback divides the sole forces by, N.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// The servo targets of the standing posture of this gait (no clamping counted).
    pub fn stand_targets(&mut self) -> [f64; 12] {
        let (r, l) = (self.reach_clamps, self.limit_clamps);
        let q = self.targets(&self.stand_command(), None);
        (self.reach_clamps, self.limit_clamps) = (r, l);
        q
    }

    fn stand_command(&self) -> GaitCommand {
        GaitCommand {
            plx: 0.0,
            prx: 0.0,
            plz: self.params.pattern.zc_m(),
            prz: self.params.pattern.zc_m(),
            pcohy: 0.0,
        }
    }

    /// One control tick of `dt` seconds with the sole forces read at its start (N, `[foot][corner]`).
    /// Errors: a numerical failure of the network (non-finite state).
    pub fn tick(&mut self, dt: f64, sole_forces: &[[f64; 4]; 2]) -> Result<Tick> {
        self.tick_with_gyro(dt, sole_forces, None)
    }

    /// [`CpgController::tick`] with the torso IMU's rate read at the tick's start (rad/s, torso frame) for the
    /// gyro balance (module docs); `None`, or the balance off, gives [`CpgController::tick`]'s targets.
    /// Errors: as [`CpgController::tick`]; a non-finite rate, named `gyro`.
    pub fn tick_with_gyro(&mut self, dt: f64, sole_forces: &[[f64; 4]; 2], gyro: Option<&[f64; 3]>) -> Result<Tick> {
        if let Some(w) = gyro {
            cpg_core::error::ensure_all_finite("gyro", w)?;
        }
        let ramp = self.startup.ramp(self.time);
        let mut feed = [0.0; 6];
        if self.time >= self.startup.stand_time {
            if self.params.feedback {
                let norm = |f: &[f64; 4]| f.map(|x| x / self.weight);
                feed = feedback(&norm(&sole_forces[0]), &norm(&sole_forces[1]), &self.params.gains).map(|x| x * ramp);
            }
            self.network.step(dt, self.params.feedback.then_some(&feed[..]))?;
        }
        self.time += dt;
        let raw = pattern(self.network.outputs(), &self.params.pattern)?;
        let zc = self.params.pattern.zc_m();
        let command = if self.time > self.startup.stand_time {
            GaitCommand {
                plx: SAGITTAL_SIGN * raw.plx * ramp,
                prx: SAGITTAL_SIGN * raw.prx * ramp,
                plz: zc + (raw.plz - zc) * ramp,
                prz: zc + (raw.prz - zc) * ramp,
                pcohy: raw.pcohy * ramp,
            }
        } else {
            self.stand_command()
        };
        let balance = gyro
            .filter(|_| self.gyro != GyroGains::OP3.scaled(0.0))
            .map(|w| std::array::from_fn(|s| self.gyro.leg_offsets(w, &self.axes[s])));
        let targets = self.targets(&command, balance.as_ref());
        let mut outputs = [0.0; 6];
        outputs.copy_from_slice(self.network.outputs());
        Ok(Tick {
            outputs,
            command,
            feed,
            targets,
        })
    }

    /// The servo targets of `command`, each leg's IK moved by `offsets` (rad, per leg) if given, then clamped.
    fn targets(&mut self, command: &GaitCommand, offsets: Option<&[[f64; 6]; 2]>) -> [f64; 12] {
        let (left, right) = command.ankle_positions(self.geom.hip_offset_y);
        let mut q = [0.0; 12];
        for (s, (side, p)) in [(Side::Left, left), (Side::Right, right)].into_iter().enumerate() {
            let target = Vector3::from(p);
            let leg = match leg_ik_level(&self.geom, side, &target) {
                Ok(q) => q,
                Err(_) => {
                    self.reach_clamps += 1;
                    let hip = self.geom.hip_centre(side);
                    let d = target - hip;
                    let eps = 1e-4;
                    let (lo, hi) = (self.geom.min_reach() + eps, self.geom.max_reach() - eps);
                    let n = d.norm();
                    let dir = if n > 1e-12 { d / n } else { -Vector3::z() };
                    let moved = hip + dir * n.clamp(lo, hi);
                    leg_ik_level(&self.geom, side, &moved).unwrap_or([0.0; 6])
                }
            };
            let mut leg = leg;
            if let Some(o) = offsets {
                for (q, d) in leg.iter_mut().zip(&o[s]) {
                    *q += d;
                }
            }
            let clamped = self.limits[s].clamp(&leg);
            if clamped != leg {
                self.limit_clamps += 1;
            }
            q[s * 6..s * 6 + 6].copy_from_slice(&clamped);
        }
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sign claim of the module docs: while a foot is lifted (its PZ below Zc) it moves forward
    /// (PX increasing), so positive AX walks forward; and X lags Z.
    #[test]
    fn the_lifted_foot_moves_forward_and_x_lags_z() {
        let p = WalkParams::preset("sec3.1").unwrap();
        let mut net = p.network().unwrap();
        let dt = 0.002;
        let (mut x, mut z) = (Vec::new(), Vec::new());
        for k in 0..20000 {
            net.step(dt, None).unwrap();
            if k >= 5000 {
                let c = pattern(net.outputs(), &p.pattern).unwrap();
                x.push(SAGITTAL_SIGN * c.plx);
                z.push(p.pattern.zc_m() - c.plz);
            }
        }
        let lift_times_advance: f64 = (1..x.len()).map(|k| z[k].max(0.0) * (x[k] - x[k - 1])).sum();
        assert!(lift_times_advance > 0.0, "{lift_times_advance}");
        let lag = cpg_core::analysis::phase_lag(&z, &x, dt).unwrap();
        println!("X lags the lift by {:.1} deg", lag.to_degrees());
        assert!(lag > 0.0);
    }
}
