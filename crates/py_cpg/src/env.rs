//! The cores of the Gymnasium environments (`cpgwalk.envs`): one environment, and many stepped in Rust
//! threads with the GIL released. Actions, observations and rewards are documented in `hsr_sim::env`.

use hsr_sim::env::{
    ActionKind, CpgMode, DEFAULT_ACTION_SCALE, DEFAULT_JOINT_SCALE, DEFAULT_MAX_TIME, Env, EnvConfig, RewardWeights,
    StepResult, VecEnv, observation_names,
};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::controller::params_arg;
use crate::conv::{self, arg};
use crate::errors::{invalid, sim_err};
use crate::model::{PyModel, model_arg};
use crate::options::options_from;
use crate::params::PyWalkParams;
use crate::rollout::PyRollout;

/// The configuration from the constructor's arguments.
#[allow(clippy::too_many_arguments)]
fn config(
    kind: &str,
    params: Option<&Bound<'_, PyAny>>,
    options: &Bound<'_, PyDict>,
    action_mode: &str,
    action_scale: f64,
    joint_scale: f64,
    reward: RewardWeights,
) -> PyResult<(EnvConfig, PyWalkParams)> {
    let action = match kind {
        "cpg" => ActionKind::Cpg {
            mode: CpgMode::parse(action_mode).map_err(sim_err)?,
            scale: action_scale,
        },
        "joints" => ActionKind::Joints { joint_scale },
        _ => {
            return Err(invalid(format!(
                "invalid parameter `kind` = {kind:?}: must be \"cpg\" or \"joints\""
            )));
        }
    };
    let p = match params {
        Some(p) if !p.is_none() => params_arg(p, "params")?,
        _ => PyWalkParams::from(hsr_sim::params::WalkParams::default()),
    };
    let c = EnvConfig {
        params: p.inner,
        options: options_from(options)?,
        action,
        reward,
    };
    c.validate().map_err(sim_err)?;
    Ok((c, p))
}

fn end_name(r: &StepResult) -> Option<&'static str> {
    r.end.map(|e| e.as_str())
}

/// One environment (the core of `cpgwalk.envs.CPGWalkEnv` and `JointWalkEnv`).
#[pyclass(name = "_EnvCore", module = "cpgwalk._core")]
pub struct PyEnvCore {
    inner: Env,
    params: Py<PyWalkParams>,
}

#[pymethods]
impl PyEnvCore {
    #[new]
    #[pyo3(signature = (kind, params, options, seed = 0, model = None, *, action_mode = None, action_scale = DEFAULT_ACTION_SCALE, joint_scale = DEFAULT_JOINT_SCALE, forward_weight = RewardWeights::DEFAULT.forward, lateral_weight = RewardWeights::DEFAULT.lateral, fall_penalty = RewardWeights::DEFAULT.fall, alive_bonus = RewardWeights::DEFAULT.alive))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = arg)] kind: String,
        params: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = arg)] options: Bound<'_, PyDict>,
        #[pyo3(from_py_with = arg)] seed: u64,
        #[pyo3(from_py_with = arg)] model: Option<Bound<'_, PyModel>>,
        #[pyo3(from_py_with = arg)] action_mode: Option<String>,
        #[pyo3(from_py_with = arg)] action_scale: f64,
        #[pyo3(from_py_with = arg)] joint_scale: f64,
        #[pyo3(from_py_with = arg)] forward_weight: f64,
        #[pyo3(from_py_with = arg)] lateral_weight: f64,
        #[pyo3(from_py_with = arg)] fall_penalty: f64,
        #[pyo3(from_py_with = arg)] alive_bonus: f64,
    ) -> PyResult<Self> {
        let reward = RewardWeights {
            forward: forward_weight,
            lateral: lateral_weight,
            fall: fall_penalty,
            alive: alive_bonus,
        };
        let (c, p) = config(
            &kind,
            params,
            &options,
            action_mode.as_deref().unwrap_or(CpgMode::Residual.as_str()),
            action_scale,
            joint_scale,
            reward,
        )?;
        let m = model_arg(model.as_ref());
        let inner = py.detach(|| Env::new(&m, c, seed)).map_err(sim_err)?;
        Ok(PyEnvCore {
            inner,
            params: Py::new(py, p)?,
        })
    }

    /// A new episode, of `seed` or of the next seed of the sequence; returns the observation.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg)] seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let env = &mut self.inner;
        py.detach(|| env.reset(seed)).map_err(sim_err)?;
        Ok(conv::pyarray1(py, self.inner.observation()))
    }

    /// One control period; returns `(observation, reward, terminated, truncated, end_reason or None)`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64, bool, bool, Option<&'static str>)> {
        let a = conv::vector(action, "action", Some(self.inner.config().action_len()))?;
        let env = &mut self.inner;
        let r = py.detach(|| env.step(&a)).map_err(sim_err)?;
        Ok((
            conv::pyarray1(py, self.inner.observation()),
            r.reward,
            r.terminated,
            r.truncated,
            end_name(&r),
        ))
    }

    /// The episode so far as a `Rollout` (its `params` are the base gait's).
    fn rollout(&self, py: Python<'_>) -> PyResult<PyRollout> {
        PyRollout::new(py, self.inner.rollout(), self.params.clone_ref(py))
    }

    /// Length of an observation.
    #[getter]
    fn observation_len(&self) -> usize {
        self.inner.config().observation_len()
    }

    /// `(low, high)`: the bounds of each observation component.
    fn observation_bounds<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (lo, hi) = self.inner.observation_bounds();
        (conv::pyarray1(py, lo), conv::pyarray1(py, hi))
    }

    /// Length of an action.
    #[getter]
    fn action_len(&self) -> usize {
        self.inner.config().action_len()
    }

    /// The seed of the current episode.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed()
    }

    /// Steps counted in the current episode.
    #[getter]
    fn steps(&self) -> u32 {
        self.inner.episode().steps()
    }

    /// `(d, Perr)`: the hip centre's progress along the initial heading and its lateral offset, m.
    #[getter]
    fn progress(&self) -> (f64, f64) {
        self.inner.episode().progress()
    }

    /// Simulated time of the current episode, s.
    #[getter]
    fn time(&self) -> f64 {
        self.inner.episode().simulation().time()
    }

    /// The walking parameters the controller used in the last tick.
    #[getter]
    fn current_params(&self) -> PyWalkParams {
        PyWalkParams::from(*self.inner.episode().controller().params())
    }
}

/// Many environments stepped together in Rust threads, with next-step autoreset (the core of
/// `cpgwalk.envs.CPGWalkVectorEnv`).
#[pyclass(name = "_VecEnvCore", module = "cpgwalk._core")]
pub struct PyVecEnvCore {
    inner: VecEnv,
    params: Py<PyWalkParams>,
}

#[pymethods]
impl PyVecEnvCore {
    #[new]
    #[pyo3(signature = (kind, params, options, num_envs, seed = 0, threads = 0, model = None, *, action_mode = None, action_scale = DEFAULT_ACTION_SCALE, joint_scale = DEFAULT_JOINT_SCALE, forward_weight = RewardWeights::DEFAULT.forward, lateral_weight = RewardWeights::DEFAULT.lateral, fall_penalty = RewardWeights::DEFAULT.fall, alive_bonus = RewardWeights::DEFAULT.alive))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = arg)] kind: String,
        params: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = arg)] options: Bound<'_, PyDict>,
        #[pyo3(from_py_with = arg)] num_envs: i128,
        #[pyo3(from_py_with = arg)] seed: u64,
        #[pyo3(from_py_with = arg)] threads: i128,
        #[pyo3(from_py_with = arg)] model: Option<Bound<'_, PyModel>>,
        #[pyo3(from_py_with = arg)] action_mode: Option<String>,
        #[pyo3(from_py_with = arg)] action_scale: f64,
        #[pyo3(from_py_with = arg)] joint_scale: f64,
        #[pyo3(from_py_with = arg)] forward_weight: f64,
        #[pyo3(from_py_with = arg)] lateral_weight: f64,
        #[pyo3(from_py_with = arg)] fall_penalty: f64,
        #[pyo3(from_py_with = arg)] alive_bonus: f64,
    ) -> PyResult<Self> {
        let n = conv::count("num_envs", num_envs)? as usize;
        let threads = conv::count("threads", threads)? as usize;
        let reward = RewardWeights {
            forward: forward_weight,
            lateral: lateral_weight,
            fall: fall_penalty,
            alive: alive_bonus,
        };
        let (c, p) = config(
            &kind,
            params,
            &options,
            action_mode.as_deref().unwrap_or(CpgMode::Residual.as_str()),
            action_scale,
            joint_scale,
            reward,
        )?;
        let m = model_arg(model.as_ref());
        let inner = py.detach(|| VecEnv::new(&m, &c, n, seed, threads)).map_err(sim_err)?;
        Ok(PyVecEnvCore {
            inner,
            params: Py::new(py, p)?,
        })
    }

    /// Resets every environment (i to `seeds[i]`, or its next seed where None); returns the (N, O)
    /// observations.
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg)] seeds: Vec<Option<u64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let env = &mut self.inner;
        py.detach(|| env.reset(&seeds)).map_err(sim_err)?;
        self.observations(py)
    }

    /// One control period of every environment with the (N, A) actions; returns `(observations (N, O),
    /// rewards (N,), terminated (N,), truncated (N,), end reasons (list of str or None))`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Vec<Option<&'static str>>,
    )> {
        let n = self.inner.len();
        let a_len = self.inner.envs()[0].config().action_len();
        let o_len = self.inner.envs()[0].config().observation_len();
        let (a, _) = conv::matrix(actions, "actions", Some(n), Some(a_len))?;
        let mut obs = vec![0.0; n * o_len];
        let env = &mut self.inner;
        let results = py.detach(|| env.step(&a, &mut obs)).map_err(sim_err)?;
        Ok((
            conv::pyarray2(py, obs, n, o_len)?,
            conv::pyarray1(py, results.iter().map(|r| r.reward).collect()),
            PyArray1::from_vec(py, results.iter().map(|r| r.terminated).collect()),
            PyArray1::from_vec(py, results.iter().map(|r| r.truncated).collect()),
            results.iter().map(end_name).collect(),
        ))
    }

    /// The (N, O) observations now.
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let envs = self.inner.envs();
        let o = envs[0].config().observation_len();
        let data: Vec<f64> = envs.iter().flat_map(|e| e.observation()).collect();
        conv::pyarray2(py, data, envs.len(), o)
    }

    /// Environment `index`'s episode so far as a `Rollout`.
    fn rollout(&self, py: Python<'_>, #[pyo3(from_py_with = arg)] index: usize) -> PyResult<PyRollout> {
        let e = self.inner.envs().get(index).ok_or_else(|| {
            invalid(format!(
                "invalid parameter `index` = {index}: there are {} environments",
                self.inner.len()
            ))
        })?;
        PyRollout::new(py, e.rollout(), self.params.clone_ref(py))
    }

    /// `(steps (N,), progress d (N,) m, seeds (N,))` of the current episodes.
    #[allow(clippy::type_complexity)]
    fn episode_state<'py>(
        &self,
        py: Python<'py>,
    ) -> (
        Bound<'py, PyArray1<u32>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<u64>>,
    ) {
        let envs = self.inner.envs();
        (
            PyArray1::from_vec(py, envs.iter().map(|e| e.episode().steps()).collect()),
            conv::pyarray1(py, envs.iter().map(|e| e.episode().progress().0).collect()),
            PyArray1::from_vec(py, envs.iter().map(|e| e.seed()).collect()),
        )
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.inner.len()
    }

    /// Length of an observation.
    #[getter]
    fn observation_len(&self) -> usize {
        self.inner.envs()[0].config().observation_len()
    }

    /// `(low, high)`: the bounds of each observation component.
    fn observation_bounds<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (lo, hi) = self.inner.envs()[0].observation_bounds();
        (conv::pyarray1(py, lo), conv::pyarray1(py, hi))
    }

    /// Length of an action.
    #[getter]
    fn action_len(&self) -> usize {
        self.inner.envs()[0].config().action_len()
    }
}

/// The environments' defaults (`hsr_sim::env`): `action_mode`, `action_scale`, `joint_scale` rad, the
/// reward weights `forward_weight`, `lateral_weight`, `fall_penalty`, `alive_bonus`, and `max_time` s.
#[pyfunction]
fn env_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let r = RewardWeights::DEFAULT;
    let d = PyDict::new(py);
    d.set_item("action_mode", CpgMode::Residual.as_str())?;
    d.set_item("action_scale", DEFAULT_ACTION_SCALE)?;
    d.set_item("joint_scale", DEFAULT_JOINT_SCALE)?;
    d.set_item("forward_weight", r.forward)?;
    d.set_item("lateral_weight", r.lateral)?;
    d.set_item("fall_penalty", r.fall)?;
    d.set_item("alive_bonus", r.alive)?;
    d.set_item("max_time", DEFAULT_MAX_TIME)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyEnvCore>()?;
    m.add_class::<PyVecEnvCore>()?;
    m.add_function(wrap_pyfunction!(env_defaults, m)?)?;
    let cpg = hsr_sim::optimize::DEFAULT_PARAMS.map(|n| n.as_str());
    m.add("CPG_ACTION_NAMES", pyo3::types::PyTuple::new(m.py(), cpg)?)?;
    m.add(
        "OBSERVATION_NAMES",
        pyo3::types::PyTuple::new(m.py(), observation_names(true))?,
    )?;
    Ok(())
}
