//! Pushes on the torso: the scheduled ones an episode is given ([`Push`]) and the random ones it draws
//! from its seed ([`RandomPushes`]). A module of its own because both the episode (which applies them) and
//! its record (`crate::rollout::Rollout::pushes`) use the type.

use crate::error::{Error, Result, ensure_non_negative, ensure_positive};
use crate::random::Random;

/// An external push on the torso.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// Start time, s.
    pub time: f64,
    /// Duration, s.
    pub duration: f64,
    /// Force, world frame, N.
    pub force: [f64; 3],
}

/// Random pushes on the torso, drawn from the episode's seed: each at a time uniform in `window`, in a
/// horizontal direction uniform in [0, 2 pi) (ground frame), of an impulse uniform in
/// `impulse` x [1 - `impulse_spread`, 1 + `impulse_spread`], applied as a constant force for `duration`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomPushes {
    /// How many pushes.
    pub count: u32,
    /// Impulse of a push, N s.
    pub impulse: f64,
    /// Relative spread of the impulse.
    pub impulse_spread: f64,
    /// Duration of a push, s.
    pub duration: f64,
    /// Times a push may start, `[from, to]` s.
    pub window: [f64; 2],
}

impl Default for RandomPushes {
    /// One push of 0.5 N s over 0.1 s (5 N) between 2 and 6 s: while the `walk` preset walks (its
    /// 15 steps end after about 8 s).
    fn default() -> Self {
        RandomPushes {
            count: 1,
            impulse: 0.5,
            impulse_spread: 0.0,
            duration: 0.1,
            window: [2.0, 6.0],
        }
    }
}

/// The most random pushes of an episode.
pub const MAX_RANDOM_PUSHES: u32 = 1000;

impl RandomPushes {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        if self.count > MAX_RANDOM_PUSHES {
            return Err(Error::invalid(
                "push_count",
                self.count,
                format!("must be at most {MAX_RANDOM_PUSHES}"),
            ));
        }
        ensure_non_negative("push_impulse", self.impulse)?;
        if !(0.0..=1.0).contains(&self.impulse_spread) {
            return Err(Error::invalid(
                "push_impulse_spread",
                self.impulse_spread,
                "must be in [0, 1]",
            ));
        }
        ensure_positive("push_duration", self.duration)?;
        let [a, b] = self.window;
        ensure_non_negative("push_window[0]", a)?;
        ensure_non_negative("push_window[1]", b)?;
        if a > b {
            return Err(Error::invalid("push_window", format!("[{a}, {b}]"), "needs from <= to"));
        }
        Ok(())
    }

    /// The pushes of `seed`, by time.
    pub fn draw(&self, seed: u64) -> Vec<Push> {
        let mut rng = Random::new(seed, 6);
        let mut out: Vec<Push> = (0..self.count)
            .map(|_| {
                let time = self.window[0] + (self.window[1] - self.window[0]) * rng.uniform();
                let angle = std::f64::consts::TAU * rng.uniform();
                let j = self.impulse * (1.0 + self.impulse_spread * rng.symmetric());
                let f = j / self.duration;
                Push {
                    time,
                    duration: self.duration,
                    force: [f * angle.cos(), f * angle.sin(), 0.0],
                }
            })
            .collect();
        out.sort_by(|a, b| a.time.total_cmp(&b.time));
        out
    }
}
