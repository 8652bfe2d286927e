//! Bindings of `hsr_sim`: whole walking episodes (GIL released, returned as a `Rollout` record) and the
//! control-rate `Simulation`.
//!
//! Episode options cross the boundary as the `dict` of the Python `EpisodeOptions` fields; they are
//! parsed here, unknown keys refused, and validated once in `hsr_sim`.

use hsr_sim::batch::{EpisodeSpec, run_episodes as run_batch};
use hsr_sim::episode::run_episode;
use hsr_sim::profile::PhysicsProfile;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::arg;
use crate::errors::sim_err;
use crate::model::{PyModel, model_arg};
use crate::params::PyWalkParams;
use crate::rollout::PyRollout;

use crate::options::options_from;

/// One episode; the GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (params, options, seed = 0, model = None))]
fn walk(
    py: Python<'_>,
    #[pyo3(from_py_with = arg)] params: Py<PyWalkParams>,
    #[pyo3(from_py_with = arg)] options: Bound<'_, PyDict>,
    #[pyo3(from_py_with = arg)] seed: u64,
    #[pyo3(from_py_with = arg)] model: Option<Bound<'_, PyModel>>,
) -> PyResult<PyRollout> {
    let p = params.get().inner;
    let o = options_from(&options)?;
    let m = model_arg(model.as_ref());
    let r = py.detach(|| run_episode(&m, &p, &o, seed)).map_err(sim_err)?;
    PyRollout::new(py, r, params)
}

/// Many episodes in parallel (one world per episode, `threads` None or 0: all cores); the GIL is released.
#[pyfunction]
#[pyo3(signature = (params, options, seeds, threads = None, model = None))]
fn walk_many(
    py: Python<'_>,
    #[pyo3(from_py_with = arg)] params: Vec<Py<PyWalkParams>>,
    #[pyo3(from_py_with = arg)] options: Bound<'_, PyDict>,
    #[pyo3(from_py_with = arg)] seeds: Vec<u64>,
    #[pyo3(from_py_with = arg)] threads: Option<i128>,
    #[pyo3(from_py_with = arg)] model: Option<Bound<'_, PyModel>>,
) -> PyResult<Vec<PyRollout>> {
    let threads = threads.map_or(Ok(0), |t| crate::conv::count("threads", t))? as usize;
    if params.len() != seeds.len() {
        return Err(crate::errors::invalid(format!(
            "`params` and `seeds` must have the same length, got {} and {}",
            params.len(),
            seeds.len()
        )));
    }
    let o = options_from(&options)?;
    let specs = params
        .iter()
        .zip(&seeds)
        .map(|(p, &seed)| EpisodeSpec {
            params: p.get().inner,
            options: o.clone(),
            seed,
        })
        .collect::<Vec<_>>();
    let m = model_arg(model.as_ref());
    let results = py.detach(|| run_batch(&m, &specs, threads)).map_err(sim_err)?;
    results
        .into_iter()
        .zip(params)
        .map(|(r, p)| PyRollout::new(py, r.map_err(sim_err)?, p))
        .collect()
}

/// The URDF text of a built-in model (`"hsr9"`), so a wheel install can draw the robot without the source
/// tree.
///
/// Raises:
///     InvalidParameterError: an unknown name.
#[pyfunction]
fn builtin_model_urdf(#[pyo3(from_py_with = arg)] name: String) -> PyResult<&'static str> {
    match name.as_str() {
        "hsr9" => Ok(hsr_sim::model::HSR9_URDF),
        _ => Err(crate::errors::invalid(format!(
            "unknown built-in model `name` = {name:?}: the built-in models are [\"hsr9\"]"
        ))),
    }
}

/// The named physics profiles: name -> their settings (`dt` s, `solver_iterations`,
/// `stabilization_iterations`, `servo_solver` "motor"|"implicit", `collisions` "all"|"feet").
#[pyfunction]
fn physics_profiles(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let out = PyDict::new(py);
    for p in PhysicsProfile::ALL {
        out.set_item(p.name(), profile_settings(py, p)?)?;
    }
    Ok(out)
}

/// The settings of the physics profile `name`, as in `physics_profiles`.
///
/// Raises:
///     InvalidParameterError: an unknown name (the error, naming `physics`, lists the profiles).
#[pyfunction]
fn physics_profile(py: Python<'_>, #[pyo3(from_py_with = arg)] name: String) -> PyResult<Bound<'_, PyDict>> {
    let p: PhysicsProfile = name.parse().map_err(sim_err)?;
    profile_settings(py, p)
}

fn profile_settings(py: Python<'_>, p: PhysicsProfile) -> PyResult<Bound<'_, PyDict>> {
    let w = p.world(hsr_sim::world::WorldParams::default());
    let d = PyDict::new(py);
    d.set_item("dt", w.dt)?;
    d.set_item("solver_iterations", w.solver_iterations)?;
    d.set_item("stabilization_iterations", w.stabilization_iterations)?;
    d.set_item("servo_solver", w.servo_solver.as_str())?;
    d.set_item("collisions", w.collisions.as_str())?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CONTROL_PERIOD", hsr_sim::sim::CONTROL_PERIOD)?;
    m.add_function(wrap_pyfunction!(physics_profiles, m)?)?;
    m.add_function(wrap_pyfunction!(physics_profile, m)?)?;
    m.add_function(wrap_pyfunction!(crate::options::perturbation_sets, m)?)?;
    m.add_function(wrap_pyfunction!(crate::options::episode_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(crate::options::check_episode_options, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_model_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(walk, m)?)?;
    m.add_function(wrap_pyfunction!(walk_many, m)?)?;
    Ok(())
}
