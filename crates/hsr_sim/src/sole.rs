//! The sole sensors' reading: the FSR model that turns the contact forces of a control period's physics
//! steps into what the controller reads, for any engine (the rapier [`crate::sim::Simulation`] and the
//! episode judge of [`crate::judge`], which the MuJoCo twin feeds).
//!
//! Each sole sensor is a force sensing resistor read once per control period. Its reading is built in
//! this order, each stage a field of [`SimParams`](crate::sim::SimParams):
//! 1. the contact's normal force at every physics step (the engine's: in rapier the sum of the sensor's
//!    contact impulses / dt);
//! 2. a first-order response with time constant `fsr_time_constant` (backward Euler at the physics dt):
//!    the sensor's compliant pad and its conditioning filter. A rigid contact hands the whole touchdown
//!    impulse to one 4 mm sphere within a step or two; a real sole spreads it over milliseconds. The
//!    response starts at the first physics step's force (the robot stood still before t = 0);
//! 3. saturation at `fsr_saturation` N (the sensor's range; the response itself is not saturated);
//! 4. the mean over the control period (an ADC oversampling and averaging between two control ticks:
//!    this removes the step-to-step redistribution between the sensors of a rigid four-point foot);
//! 5. Gaussian noise of `sensor_noise` N (clipped at 0 N), from the seed's stream 1;
//! 6. dropout: with probability `sensor_dropout` per sensor and tick the reading is lost and reads 0 N
//!    (the seed's stream 7);
//! 7. delay: the controller receives the reading of `sensor_delay` s earlier (whole control periods;
//!    until that many readings exist it keeps the first one).
//!
//! With a time constant of 0, no saturation, no noise, dropout or delay ([`Fsr::IDEAL`]) a reading is the
//! mean contact force over the period, exactly.

use std::collections::VecDeque;

use crate::error::{Error, Result, ensure_non_negative};
use crate::random::Random;

/// The sole sensors' response: a first-order response, then saturation (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fsr {
    /// Time constant, s (0 = the contact force itself).
    pub time_constant: f64,
    /// Largest reading, N (0 = none: JSON, where the settings of a run are kept, has no infinity).
    pub saturation: f64,
}

impl Fsr {
    /// The ideal sensor: the mean contact force over the control period.
    pub const IDEAL: Fsr = Fsr {
        time_constant: 0.0,
        saturation: 0.0,
    };

    /// Checks both fields.
    pub fn validate(&self) -> Result<()> {
        ensure_non_negative("fsr_time_constant", self.time_constant)?;
        if self.time_constant > 1.0 {
            return Err(Error::invalid(
                "fsr_time_constant",
                self.time_constant,
                "must be at most 1 s",
            ));
        }
        ensure_non_negative("fsr_saturation", self.saturation)?;
        Ok(())
    }

    /// The saturation as a bound (infinite for none).
    pub fn bound(&self) -> f64 {
        if self.saturation > 0.0 {
            self.saturation
        } else {
            f64::INFINITY
        }
    }
}

impl Default for Fsr {
    /// A 10 ms first-order response saturating at 30 N.
    ///
    /// Why: the rigid contact of the ideal sensor reads up to 51 N on one sphere in the tick of a `walk`
    /// touchdown (seed 1), more than the robot's 37.8 N weight, where MuJoCo's soft contact (its default
    /// 20 ms contact time constant) peaks at 25 N on the same robot. A sole pad and an FSR's conditioning
    /// filter respond in milliseconds, not within one 1 ms physics step: with 10 ms the same touchdown
    /// peaks at 23 N, the standing readings are unchanged (a constant passes a first-order filter), and the
    /// `walk` preset's 15 steps and speed stay within 3 % of the ideal sensor's. 30 N is the range of a
    /// sensor sized for this robot (80 % of its weight on one corner); it binds only at impacts.
    fn default() -> Self {
        Fsr {
            time_constant: 0.010,
            saturation: 30.0,
        }
    }
}

/// The eight sole sensors' forces, N, `[foot][corner]`.
pub type SoleForces = [[f64; 4]; 2];

/// The FSR model of eight sole sensors (module docs), one control period at a time.
#[derive(Debug, Clone)]
pub struct SolePressure {
    /// Stage 2's gain per physics step: a = dt / (tau + dt).
    gain: f64,
    /// Stage 3's bound, N (infinite for none).
    cap: f64,
    sigma: f64,
    p_drop: f64,
    delay: usize,
    noise: Random,
    dropout: Random,
    /// Stage 2's state, N (`None` before the first physics step).
    response: Option<SoleForces>,
    /// Readings not yet delivered (the newest last), for the delay.
    pending: VecDeque<SoleForces>,
    reading: SoleForces,
}

impl SolePressure {
    /// The sensors with response `fsr`, Gaussian noise of `sensor_noise` N, dropout probability
    /// `sensor_dropout` per sensor and tick and a delay of `delay_ticks` control periods, at physics step
    /// `dt` s, their random streams drawn from `seed`; the reading is 0 N until the first period is read.
    pub fn new(fsr: Fsr, sensor_noise: f64, sensor_dropout: f64, delay_ticks: usize, dt: f64, seed: u64) -> Self {
        SolePressure {
            // Backward Euler of tau y' = f - y: y += a (f - y) (a = 1: y = f).
            gain: dt / (fsr.time_constant + dt),
            cap: fsr.bound(),
            sigma: sensor_noise,
            p_drop: sensor_dropout,
            delay: delay_ticks,
            noise: Random::new(seed, 1),
            dropout: Random::new(seed, 7),
            response: None,
            pending: VecDeque::new(),
            reading: [[0.0; 4]; 2],
        }
    }

    /// Reads one control period from the contact forces of its physics steps (N, at least one step), and
    /// returns what the controller receives (stages 2-7).
    pub fn read(&mut self, contact_forces: &[SoleForces]) -> SoleForces {
        let mut sum = [[0.0; 4]; 2];
        let cap = self.cap;
        let a = self.gain;
        for f in contact_forces {
            let y = self.response.get_or_insert(*f);
            for ((s, ya), fa) in sum.iter_mut().zip(y.iter_mut()).zip(f) {
                for ((x, yk), fk) in s.iter_mut().zip(ya.iter_mut()).zip(fa) {
                    *yk += a * (fk - *yk);
                    *x += yk.min(cap);
                }
            }
        }
        let n = contact_forces.len() as f64;
        for s in sum.iter_mut().flatten() {
            *s /= n;
            if self.sigma > 0.0 {
                *s = (*s + self.sigma * self.noise.normal()).max(0.0);
            }
            if self.p_drop > 0.0 && self.dropout.uniform() < self.p_drop {
                *s = 0.0;
            }
        }
        if self.delay == 0 {
            self.reading = sum;
        } else {
            if self.pending.is_empty() {
                self.pending.extend(std::iter::repeat_n(sum, self.delay));
            }
            self.pending.push_back(sum);
            self.reading = self.pending.pop_front().expect("the delay line is never empty");
        }
        self.reading
    }

    /// The last reading (0 N before the first), N.
    pub fn reading(&self) -> SoleForces {
        self.reading
    }

    /// The last reading, by reference.
    pub fn reading_ref(&self) -> &SoleForces {
        &self.reading
    }
}
