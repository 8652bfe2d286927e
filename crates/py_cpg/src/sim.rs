//! Bindings of `hsr_sim`: the robot model, whole walking episodes (GIL released, arrays returned as
//! NumPy) and the control-rate `Simulation`.
//!
//! Walking parameters and episode options cross the boundary as `dict`s (the Python dataclasses'
//! fields); they are parsed here, unknown keys refused, and validated once in `hsr_sim`.

use hsr_sim::batch::{EpisodeSpec, run_episodes as run_batch};
use hsr_sim::episode::run_episode;
use hsr_sim::model::LEG_JOINT_NAMES;
use hsr_sim::params::{PRESET_NAMES, WalkParams};
use hsr_sim::rollout::Rollout;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::conv;
pub(crate) use crate::errors::sim_err;
pub(crate) use crate::model::{PyModel, model_arg};

pub(crate) mod options;
mod simulation;

use options::{options_from, params_from, params_to};
use simulation::PySimulation;

fn flat<const N: usize>(rows: &[[f64; N]]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

fn rollout_dict<'py>(py: Python<'py>, r: Rollout) -> PyResult<Bound<'py, PyDict>> {
    let t = r.len();
    let d = PyDict::new(py);
    d.set_item("time", conv::pyarray1(py, r.time))?;
    d.set_item("oscillator", conv::pyarray2(py, flat(&r.oscillator), t, 6)?)?;
    d.set_item("commanded", conv::pyarray2(py, flat(&r.commanded), t, 5)?)?;
    d.set_item("joint_targets", conv::pyarray2(py, flat(&r.joint_targets), t, 12)?)?;
    d.set_item("joint_angles", conv::pyarray2(py, flat(&r.joint_angles), t, 12)?)?;
    let forces: Vec<f64> = r.sole_forces.iter().flatten().flatten().copied().collect();
    d.set_item("sole_forces", conv::pyarray3(py, forces, [t, 2, 4])?)?;
    let ankles: Vec<f64> = r.ankle_positions.iter().flatten().flatten().copied().collect();
    d.set_item("ankle_positions", conv::pyarray3(py, ankles, [t, 2, 3])?)?;
    d.set_item("torso_pose", conv::pyarray2(py, flat(&r.torso_pose), t, 7)?)?;
    d.set_item("perr", conv::pyarray1(py, r.perr))?;
    let nl = if r.link_poses.is_empty() { 0 } else { r.link_names.len() };
    let links: Vec<f64> = r.link_poses.iter().flatten().flatten().copied().collect();
    d.set_item(
        "link_poses",
        conv::pyarray3(py, links, [if nl == 0 { 0 } else { t }, nl, 7])?,
    )?;
    d.set_item("link_names", PyList::new(py, &r.link_names)?)?;
    d.set_item("joint_names", PyList::new(py, LEG_JOINT_NAMES)?)?;
    let s = r.steps.len();
    d.set_item(
        "step_times",
        conv::pyarray1(py, r.steps.iter().map(|e| e.time).collect()),
    )?;
    d.set_item(
        "step_feet",
        PyArray1::from_vec(py, r.steps.iter().map(|e| e.foot as i64).collect()),
    )?;
    let pos: Vec<f64> = r.steps.iter().flat_map(|e| e.position).collect();
    d.set_item("step_positions", conv::pyarray2(py, pos, s, 3)?)?;
    d.set_item("end_reason", r.end_reason.map_or("time_limit", |e| e.as_str()))?;
    d.set_item("metrics", metrics_dict(py, &r.metrics)?)?;
    d.set_item("model_path", r.model_path)?;
    Ok(d)
}

/// An episode's metrics as the dict of `Rollout.metrics` (also the optimizer's per-episode metrics).
pub(crate) fn metrics_dict<'py>(py: Python<'py>, m: &hsr_sim::rollout::Metrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("steps", m.steps)?;
    d.set_item("T1", m.t1)?;
    d.set_item("distance", m.distance)?;
    d.set_item("T1_over_d", m.t1_over_d)?;
    d.set_item("mean_speed", m.mean_speed)?;
    d.set_item("perr_sum", m.perr_sum)?;
    d.set_item("perr_max", m.perr_max)?;
    d.set_item("heading_drift", m.heading_drift)?;
    d.set_item("commanded_speed", m.commanded_speed)?;
    d.set_item("speed_ratio", m.speed_ratio)?;
    d.set_item("duration", m.duration)?;
    d.set_item("ik_reach_clamps", m.ik_reach_clamps)?;
    d.set_item("ik_limit_clamps", m.ik_limit_clamps)?;
    d.set_item("torque_limited_steps", m.torque_limited_steps)?;
    Ok(d)
}


/// The named walking preset's fields (Python units: cm).
#[pyfunction]
fn walk_preset<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    params_to(py, &WalkParams::preset(name).map_err(sim_err)?)
}

/// The preset names.
#[pyfunction]
fn walk_preset_names() -> Vec<&'static str> {
    PRESET_NAMES.to_vec()
}

/// Checks walking parameters (raises like `walk` would) and returns them normalised.
#[pyfunction]
fn check_walk_params<'py>(py: Python<'py>, params: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyDict>> {
    params_to(py, &params_from(params)?)
}

/// The open-loop gait the pattern commands: period (s), stride (m), speed (m/s).
#[pyfunction]
#[pyo3(signature = (params, dt = 0.008))]
fn commanded_gait(params: &Bound<'_, PyDict>, dt: f64) -> PyResult<(f64, f64, f64)> {
    let g = params_from(params)?.commanded_gait(dt).map_err(sim_err)?;
    Ok((g.period, g.stride, g.speed))
}

/// One episode; the GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (params, options, seed = 0, model = None))]
fn walk<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyDict>,
    options: &Bound<'py, PyDict>,
    seed: u64,
    model: Option<&Bound<'py, PyModel>>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from(params)?;
    let o = options_from(options)?;
    let m = model_arg(model);
    let r = py.detach(|| run_episode(&m, &p, &o, seed)).map_err(sim_err)?;
    rollout_dict(py, r)
}

/// Many episodes in parallel (one world per episode, `threads` = 0: all cores); the GIL is released.
#[pyfunction]
#[pyo3(signature = (params, options, seeds, threads = 0, model = None))]
fn walk_many<'py>(
    py: Python<'py>,
    params: Vec<Bound<'py, PyDict>>,
    options: &Bound<'py, PyDict>,
    seeds: Vec<u64>,
    threads: usize,
    model: Option<&Bound<'py, PyModel>>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    if params.len() != seeds.len() {
        return Err(crate::errors::invalid(format!(
            "`params` and `seeds` must have the same length, got {} and {}",
            params.len(),
            seeds.len()
        )));
    }
    let o = options_from(options)?;
    let specs = params
        .iter()
        .zip(&seeds)
        .map(|(p, &seed)| {
            Ok(EpisodeSpec {
                params: params_from(p)?,
                options: o.clone(),
                seed,
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let m = model_arg(model);
    let results = py.detach(|| run_batch(&m, &specs, threads)).map_err(sim_err)?;
    results
        .into_iter()
        .map(|r| rollout_dict(py, r.map_err(sim_err)?))
        .collect()
}

/// The URDF text of a built-in model, so a wheel install can draw the robot without the source tree.
#[pyfunction]
fn builtin_model_urdf(name: &str) -> PyResult<&'static str> {
    match name {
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
    for p in hsr_sim::profile::PhysicsProfile::ALL {
        let w = p.world(hsr_sim::world::WorldParams::default());
        let d = PyDict::new(py);
        d.set_item("dt", w.dt)?;
        d.set_item("solver_iterations", w.solver_iterations)?;
        d.set_item("stabilization_iterations", w.stabilization_iterations)?;
        d.set_item("servo_solver", w.servo_solver.as_str())?;
        d.set_item("collisions", w.collisions.as_str())?;
        out.set_item(p.name(), d)?;
    }
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(physics_profiles, m)?)?;
    m.add_class::<PySimulation>()?;
    m.add_function(wrap_pyfunction!(builtin_model_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(walk_preset, m)?)?;
    m.add_function(wrap_pyfunction!(walk_preset_names, m)?)?;
    m.add_function(wrap_pyfunction!(check_walk_params, m)?)?;
    m.add_function(wrap_pyfunction!(commanded_gait, m)?)?;
    m.add_function(wrap_pyfunction!(walk, m)?)?;
    m.add_function(wrap_pyfunction!(walk_many, m)?)?;
    Ok(())
}
