//! A torso IMU: a 3-axis gyro and a 3-axis accelerometer fixed to the torso (pelvis) frame, sampled at a rate
//! of its own.
//!
//! Each sample averages the window since the previous one, as a sensor's anti-aliasing filter does: the gyro
//! reads the mean angular velocity over the window (the rotation vector of the torso's rotation over the
//! window, in the torso frame at its start, over the window's length: exact for a constant rate), the
//! accelerometer the mean specific force (dv/dt - g, from the change of the torso's velocity over the window)
//! in the torso frame at its end (at rest upright it reads +g along the torso's z). Only the window's ends
//! are read, so the sensor costs nothing between samples. To each axis are added a constant bias, drawn
//! from the seed at every reset (N(0, `gyro_bias`), N(0, `accel_bias`)), and white noise per sample
//! (N(0, `gyro_noise`), N(0, `accel_noise`)), from a random stream of its own: turning the IMU's noise on
//! changes no other draw and no motion. A reader between samples gets the last one (zero-order hold).
//!
//! Defaults: a sample every control period (125 Hz at the paper's 8 ms) and no noise or bias (an ideal sensor). For scale, a MEMS IMU of the class on OP3's OpenCR
//! board (MPU-9250: gyro noise density 0.01 deg/s/sqrt(Hz), accelerometer 300 ug/sqrt(Hz), its datasheet) read
//! with a 500 Hz bandwidth has a noise of about 0.004 rad/s and 0.066 m/s^2 per sample. The episode records the
//! reading at the end of every control tick.

use nalgebra::{UnitQuaternion, Vector3};

use crate::error::{Error, Result, ensure_non_negative};
use crate::random::Random;

/// The random stream of the IMU's bias and noise ([`Random::new`]'s `stream`).
const STREAM: u64 = 9;

/// The highest sample rate, Hz.
pub const MAX_RATE_HZ: f64 = 10_000.0;
/// The lowest sample rate, Hz.
pub const MIN_RATE_HZ: f64 = 1.0;

/// The IMU's rate and errors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuParams {
    /// Samples per second, Hz: its period must be a whole number of physics steps; 0 samples once per control
    /// period.
    pub rate: f64,
    /// Standard deviation of the gyro's white noise per sample and axis, rad/s.
    pub gyro_noise: f64,
    /// Standard deviation of the gyro's constant bias per axis, drawn at each reset, rad/s.
    pub gyro_bias: f64,
    /// Standard deviation of the accelerometer's white noise per sample and axis, m/s^2.
    pub accel_noise: f64,
    /// Standard deviation of the accelerometer's constant bias per axis, drawn at each reset, m/s^2.
    pub accel_bias: f64,
}

impl Default for ImuParams {
    fn default() -> Self {
        ImuParams {
            rate: 0.0,
            gyro_noise: 0.0,
            gyro_bias: 0.0,
            accel_noise: 0.0,
            accel_bias: 0.0,
        }
    }
}

impl ImuParams {
    /// Checks every field against the physics step `dt` s and the control period's `substeps` physics steps;
    /// returns the physics steps per sample.
    pub fn validate(&self, dt: f64, substeps: usize) -> Result<usize> {
        let n = if self.rate == 0.0 {
            substeps as f64
        } else if (MIN_RATE_HZ..=MAX_RATE_HZ).contains(&self.rate) {
            (1.0 / (self.rate * dt)).round()
        } else {
            return Err(Error::invalid(
                "imu_rate",
                self.rate,
                format!("must be 0 (once per control period) or in [{MIN_RATE_HZ}, {MAX_RATE_HZ}] Hz"),
            ));
        };
        if self.rate != 0.0 && (n < 1.0 || (n * dt * self.rate - 1.0).abs() > 1e-9) {
            return Err(Error::invalid(
                "imu_rate",
                self.rate,
                format!("its period must be a whole number of physics steps of dt = {dt} s"),
            ));
        }
        for (name, v) in [
            ("gyro_noise", self.gyro_noise),
            ("gyro_bias", self.gyro_bias),
            ("accel_noise", self.accel_noise),
            ("accel_bias", self.accel_bias),
        ] {
            ensure_non_negative(name, v)?;
        }
        Ok(n as usize)
    }
}

/// One IMU sample, torso frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImuReading {
    /// Angular velocity, rad/s.
    pub gyro: [f64; 3],
    /// Specific force (acceleration minus gravity), m/s^2.
    pub accel: [f64; 3],
}

/// The IMU of one episode (module docs).
#[derive(Debug, Clone)]
pub struct Imu {
    params: ImuParams,
    dt: f64,
    per_sample: usize,
    gravity: Vector3<f64>,
    rng: Random,
    gyro_bias: Vector3<f64>,
    accel_bias: Vector3<f64>,
    /// Physics steps into the open window.
    steps: usize,
    /// The torso's orientation and velocity (world frame, m/s) at the start of the open window.
    rotation_start: UnitQuaternion<f64>,
    v_start: Vector3<f64>,
    reading: ImuReading,
}

impl Imu {
    /// The IMU of `params` at physics step `dt` s with `substeps` physics steps per control period, under
    /// `gravity` (world frame, m/s^2), its bias drawn from `seed`, at rest with the torso's velocity `v0` (m/s)
    /// and orientation `rotation`: its first reading is that of a still torso.
    pub fn new(
        params: ImuParams,
        (dt, substeps): (f64, usize),
        gravity: Vector3<f64>,
        seed: u64,
        v0: Vector3<f64>,
        rotation: &UnitQuaternion<f64>,
    ) -> Result<Self> {
        let per_sample = params.validate(dt, substeps)?;
        let mut rng = Random::new(seed, STREAM);
        let mut draw = |sd: f64| Vector3::from_fn(|_, _| if sd > 0.0 { sd * rng.normal() } else { 0.0 });
        let gyro_bias = draw(params.gyro_bias);
        let accel_bias = draw(params.accel_bias);
        let still = rotation.inverse() * (-gravity) + accel_bias;
        Ok(Imu {
            params,
            dt,
            per_sample,
            gravity,
            rng,
            gyro_bias,
            accel_bias,
            steps: 0,
            rotation_start: *rotation,
            v_start: v0,
            reading: ImuReading {
                gyro: gyro_bias.into(),
                accel: still.into(),
            },
        })
    }

    /// Counts a physics step; whether a sample is due now ([`Imu::sample`] then takes it).
    pub fn step(&mut self) -> bool {
        self.steps += 1;
        self.steps >= self.per_sample
    }

    /// Takes the sample that closes the window: the torso's velocity (world frame, m/s) and orientation now.
    pub fn sample(&mut self, v: Vector3<f64>, rotation: &UnitQuaternion<f64>) {
        let window = self.steps as f64 * self.dt;
        let turned = self.rotation_start.inverse() * rotation;
        let gyro = turned.scaled_axis() / window + self.gyro_bias;
        let accel = rotation.inverse() * ((v - self.v_start) / window - self.gravity) + self.accel_bias;
        let (gn, an) = (self.params.gyro_noise, self.params.accel_noise);
        let mut noisy = |x: Vector3<f64>, sd: f64| {
            if sd > 0.0 {
                x + Vector3::from_fn(|_, _| sd * self.rng.normal())
            } else {
                x
            }
        };
        self.reading = ImuReading {
            gyro: noisy(gyro, gn).into(),
            accel: noisy(accel, an).into(),
        };
        self.steps = 0;
        self.rotation_start = *rotation;
        self.v_start = v;
    }

    /// The last sample.
    pub fn reading(&self) -> ImuReading {
        self.reading
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_rate_and_acceleration_read_exactly_and_the_rate_must_fit_the_physics_step() {
        // A torso turning at a constant 0.7 rad/s about a tilted axis and accelerating at a constant rate: the
        // ideal sensor reads the rate and (a - g) in the torso frame, sample after sample.
        let (dt, w, a) = (0.001, Vector3::new(0.3, -0.5, 0.4), Vector3::new(0.2, 0.0, -1.0));
        let g = Vector3::new(0.0, 0.0, -9.81);
        let pose = |t: f64| UnitQuaternion::from_scaled_axis(w * t);
        let mut imu = Imu::new(ImuParams::default(), (dt, 8), g, 0, Vector3::zeros(), &pose(0.0)).unwrap();
        for k in 1..=80 {
            let t = k as f64 * dt;
            if imu.step() {
                imu.sample(a * t, &pose(t));
                let r = imu.reading();
                assert!((Vector3::from(r.gyro) - w).norm() < 1e-12, "{r:?}");
                let want = pose(t).inverse() * (a - g);
                assert!((Vector3::from(r.accel) - want).norm() < 1e-9, "{r:?}");
            }
        }
        let rate = |rate| ImuParams {
            rate,
            ..Default::default()
        };
        assert_eq!(rate(0.0).validate(dt, 8).unwrap(), 8);
        assert_eq!(rate(500.0).validate(dt, 8).unwrap(), 2);
        for bad in [300.0, -1.0, f64::NAN, 20_000.0] {
            let e = rate(bad).validate(dt, 8).unwrap_err().to_string();
            assert!(e.contains("imu_rate"), "{e}");
        }
    }
}
