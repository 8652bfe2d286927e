//! Walking parameters and episode / simulation options from Python `dict`s: typed access by key, unknown
//! keys refused; the values are validated in `hsr_sim`.

use hsr_sim::episode::{EarlyStop, EpisodeOptions, Perturbations};
use hsr_sim::profile::PhysicsProfile;
use hsr_sim::push::{Push, RandomPushes};
use hsr_sim::sim::SimParams;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{OPTION_NAMES, sim_err, sim_renamed};

/// Typed access to a dict of keyword options; every key must be consumed ([`Opts::finish`]).
pub struct Opts<'a, 'py> {
    dict: &'a Bound<'py, PyDict>,
    what: &'static str,
    used: Vec<String>,
}

impl<'a, 'py> Opts<'a, 'py> {
    pub fn new(dict: &'a Bound<'py, PyDict>, what: &'static str) -> Self {
        Opts {
            dict,
            what,
            used: Vec::new(),
        }
    }

    pub fn get<T: pyo3::conversion::FromPyObjectOwned<'py> + crate::conv::Expected>(
        &mut self,
        key: &str,
        default: T,
    ) -> PyResult<T> {
        self.used.push(key.to_string());
        match self.dict.get_item(key)? {
            None => Ok(default),
            Some(v) if v.is_none() => Ok(default),
            Some(v) => crate::conv::named(&v, key),
        }
    }

    pub fn finish(self) -> PyResult<()> {
        for k in self.dict.keys() {
            let k: String = k.extract()?;
            if !self.used.contains(&k) {
                return Err(crate::errors::wrong_type(format!("unknown {} option `{k}`", self.what)));
            }
        }
        Ok(())
    }
}

/// Converts and checks a dict of episode options as every episode does (`EpisodeOptions.__post_init__` calls
/// it, so a bad value is refused where it is written): a `ParameterTypeError` naming the field for a wrong
/// type, an `InvalidParameterError` naming field and value for one out of range.
#[pyfunction]
pub fn check_episode_options(#[pyo3(from_py_with = crate::conv::arg)] options: Bound<'_, PyDict>) -> PyResult<()> {
    options_from(&options).map(|_| ())
}

/// The options a perturbation set gives (the names of [`EpisodeOptions::settings`]).
pub const PERTURBATION_KEYS: [&str; 16] = [
    "init_perturbation",
    "sensor_noise",
    "friction_jitter",
    "sensor_dropout",
    "sensor_delay",
    "roughness",
    "slope_pitch",
    "slope_roll",
    "payload",
    "kp_spread",
    "strength_spread",
    "push_count",
    "push_impulse",
    "push_impulse_spread",
    "push_duration",
    "push_window",
];

/// Every episode option's default, under the names of the Python `EpisodeOptions` (`dt`, `friction`,
/// `steps`, ...): `hsr_sim::options::EpisodeOptions::default()` resolved (the `accurate` profile, the
/// `nominal` perturbations).
#[pyfunction]
pub fn episode_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in EpisodeOptions::default().settings() {
        d.set_item(k, crate::conv::json_to_py(py, &v)?)?;
    }
    Ok(d)
}

/// The named perturbation sets: name -> the value of each perturbation option (SI units).
#[pyfunction]
pub fn perturbation_sets(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let out = PyDict::new(py);
    for name in Perturbations::NAMES {
        let p = Perturbations::named(name).map_err(sim_err)?;
        let mut e = EpisodeOptions::default();
        p.apply(&mut e);
        let settings = e.settings();
        let d = PyDict::new(py);
        for key in PERTURBATION_KEYS {
            d.set_item(key, crate::conv::json_to_py(py, &settings[key])?)?;
        }
        out.set_item(name, d)?;
    }
    Ok(out)
}

/// Simulation settings: the `physics` profile (default `accurate`), then `dt` and `solver_iterations`
/// override the profile's values if given.
pub fn sim_params_from(o: &mut Opts<'_, '_>, base: SimParams) -> PyResult<SimParams> {
    let d = base;
    let mut s = d;
    let physics: String = o.get("physics", PhysicsProfile::default().name().to_string())?;
    let profile: PhysicsProfile = physics.parse().map_err(sim_err)?;
    s.world = profile.world(d.world);
    s.world.dt = o.get("dt", s.world.dt)?;
    s.world.solver_iterations = o.get("solver_iterations", s.world.solver_iterations)?;
    s.world.stabilization_iterations = o.get("stabilization_iterations", s.world.stabilization_iterations)?;
    let servo: String = o.get("servo_solver", s.world.servo_solver.as_str().to_string())?;
    s.world.servo_solver = servo.parse().map_err(sim_err)?;
    let collisions: String = o.get("collisions", s.world.collisions.as_str().to_string())?;
    s.world.collisions = collisions.parse().map_err(sim_err)?;
    s.world.ground_friction = o.get("friction", d.world.ground_friction)?;
    s.world.gravity = o.get("gravity", d.world.gravity)?;
    s.world.ground_contact_frequency = o.get("contact_frequency", d.world.ground_contact_frequency)?;
    s.control_period = o.get("control_period", d.control_period)?;
    s.sensor_noise = o.get("sensor_noise", d.sensor_noise)?;
    s.friction_jitter = o.get("friction_jitter", d.friction_jitter)?;
    s.sensor_dropout = o.get("sensor_dropout", d.sensor_dropout)?;
    s.sensor_delay = o.get("sensor_delay", d.sensor_delay)?;
    s.fsr.time_constant = o.get("fsr_time_constant", d.fsr.time_constant)?;
    s.fsr.saturation = o.get("fsr_saturation", d.fsr.saturation)?;
    s.roughness = o.get("roughness", d.roughness)?;
    s.kp_spread = o.get("kp_spread", d.kp_spread)?;
    s.strength_spread = o.get("strength_spread", d.strength_spread)?;
    s.imu.rate = o.get("imu_rate", d.imu.rate)?;
    s.imu.gyro_noise = o.get("gyro_noise", d.imu.gyro_noise)?;
    s.imu.gyro_bias = o.get("gyro_bias", d.imu.gyro_bias)?;
    s.imu.accel_noise = o.get("accel_noise", d.imu.accel_noise)?;
    s.imu.accel_bias = o.get("accel_bias", d.imu.accel_bias)?;
    s.world.slope = [
        o.get("slope_pitch", d.world.slope[0])?,
        o.get("slope_roll", d.world.slope[1])?,
    ];
    s.world.payload = o.get("payload", d.world.payload)?;
    Ok(s)
}

pub fn options_from(d: &Bound<'_, PyDict>) -> PyResult<EpisodeOptions> {
    let mut o = Opts::new(d, "episode");
    // A named perturbation set gives the defaults of its three fields; the fields themselves override it.
    let mut e = EpisodeOptions::default();
    let named: Option<String> = o.get("perturbations", None)?;
    if let Some(name) = named {
        Perturbations::named(&name).map_err(sim_err)?.apply(&mut e);
    }
    let sim = sim_params_from(&mut o, e.sim)?;
    let steps: i64 = o.get("steps", i64::from(e.max_steps))?;
    let pushes: Vec<(f64, f64, [f64; 3])> = o.get("pushes", Vec::new())?;
    let opts = EpisodeOptions {
        sim,
        startup: hsr_sim::controller::StartUp {
            stand_time: o.get("stand_time", e.startup.stand_time)?,
            ramp_time: o.get("ramp_time", e.startup.ramp_time)?,
        },
        // Out of u32: refused with the value given (`validate` would see a clamped one).
        max_steps: u32::try_from(steps).map_err(|_| {
            sim_err(hsr_sim::Error::invalid(
                "steps",
                steps,
                format!("must be in 1..={}", hsr_sim::episode::MAX_STEPS),
            ))
        })?,
        max_time: o.get("max_time", e.max_time)?,
        fall_height: o.get("fall_height", e.fall_height)?,
        fall_tilt: o.get("fall_tilt", e.fall_tilt)?,
        max_speed: o.get("max_speed", e.max_speed)?,
        touchdown: hsr_sim::episode::Touchdown {
            on: o.get("touchdown_on", e.touchdown.on)?,
            off: o.get("touchdown_off", e.touchdown.off)?,
            min_swing: o.get("min_swing", e.touchdown.min_swing)?,
        },
        init_perturbation: o.get("init_perturbation", e.init_perturbation)?,
        pushes: pushes
            .into_iter()
            .map(|(time, duration, force)| Push { time, duration, force })
            .collect(),
        random_pushes: {
            let d = e.random_pushes.unwrap_or_default();
            let count: i64 = o.get("push_count", i64::from(e.random_pushes.map_or(0, |p| p.count)))?;
            let rp = RandomPushes {
                count: u32::try_from(count).map_err(|_| {
                    sim_err(hsr_sim::Error::invalid(
                        "push_count",
                        count,
                        format!("must be an integer in 0..={}", hsr_sim::push::MAX_RANDOM_PUSHES),
                    ))
                })?,
                impulse: o.get("push_impulse", d.impulse)?,
                impulse_spread: o.get("push_impulse_spread", d.impulse_spread)?,
                duration: o.get("push_duration", d.duration)?,
                window: o.get("push_window", d.window)?,
            };
            // Checked whether or not a push is drawn, as the early-stop options.
            rp.validate().map_err(sim_err)?;
            (rp.count > 0).then_some(rp)
        },
        record_links: o.get("record_links", e.record_links)?,
        early_stop: {
            let on: bool = o.get("early_stop", false)?;
            let d = EarlyStop::default();
            let stop = EarlyStop {
                no_step_time: o.get("no_step_time", d.no_step_time)?,
                falling_tilt: o.get("falling_tilt", d.falling_tilt)?,
            };
            // Checked whether or not early ends are on: a NaN is an error even where it is not used.
            stop.validate().map_err(sim_err)?;
            on.then_some(stop)
        },
        gyro_balance: o.get("gyro_balance", e.gyro_balance)?,
    };
    o.finish()?;
    opts.validate().map_err(|e| sim_err(sim_renamed(e, &OPTION_NAMES)))?;
    Ok(opts)
}
