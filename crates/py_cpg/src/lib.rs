//! `cpgwalk._core`: the Python extension module. Glue only: argument conversion, GIL release and error
//! mapping; every algorithm lives in `cpg_core` or `hsr_sim`.

use pyo3::prelude::*;

mod analysis;
mod ask_tell;
mod controller;
mod conv;
mod env;
mod errors;
mod evaluator;
mod feedback;
mod generator;
mod ik;
mod judge;
mod model;
mod objective;
mod optimize;
mod options;
mod oscillator;
mod params;
mod qea;
mod records;
mod rollout;
mod sim;
mod simulation;

/// The compiled extension `cpgwalk._core` (built from `crates/py_cpg`): cpgwalk's Rust core for Python.
///
/// Units: SI (m, s, rad, N) unless a docstring says otherwise. Bad input raises `ValueError` naming the
/// argument; wrong types raise `TypeError`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    oscillator::register(m)?;
    generator::register(m)?;
    feedback::register(m)?;
    ik::register(m)?;
    analysis::register(m)?;
    qea::register(m)?;
    params::register(m)?;
    records::register(m)?;
    rollout::register(m)?;
    model::register(m)?;
    sim::register(m)?;
    simulation::register(m)?;
    controller::register(m)?;
    env::register(m)?;
    judge::register(m)?;
    optimize::register(m)?;
    evaluator::register(m)?;
    Ok(())
}
