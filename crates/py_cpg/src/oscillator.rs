//! Bindings of `cpg_core::oscillator`: the paper's weights and the Matsuoka network (eqs. 1-3).
//! Multi-step runs loop in Rust with the GIL released.

use cpg_core::Error;
use cpg_core::oscillator::{
    self, DEFAULT_A_TAU, DEFAULT_BETA, DEFAULT_U0, FeedSchedule, Integrator, MatsuokaNetwork, MatsuokaParams,
    TAU_PER_A_TAU, TAU_PRIME_PER_A_TAU, WeightVariant,
};
use numpy::{PyArray1, PyArray2};

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::conv;
use crate::errors::core_err;

/// Runs at least this long (steps) release the GIL; below it the release costs more than it frees.
const DETACH_STEPS: usize = 256;

/// A `str` argument parsed by `FromStr`; errors name the argument (`TypeError` if it is not a `str`).
pub fn parse_name<T: std::str::FromStr<Err = Error>>(
    obj: &Bound<'_, PyAny>,
    name: &str,
    expected: &str,
) -> PyResult<T> {
    let s: String = obj.extract().map_err(|_| {
        let t = obj
            .get_type()
            .name()
            .map_or_else(|_| "?".to_string(), |n| n.to_string());
        crate::errors::wrong_type(format!("`{name}` must be a str ({expected}), got {t}"))
    })?;
    s.parse().map_err(|e| {
        // The core's parse errors name a generic argument ("variant"); report the caller's name.
        core_err(match e {
            Error::InvalidParameter { value, reason, .. } => Error::InvalidParameter {
                name: name.to_string(),
                value,
                reason,
            },
            other => other,
        })
    })
}

/// Weights from `None` (the printed paper matrix), a variant name (`"printed"`, `"w15"`) or an `(N, N)`
/// array-like; returns row-major data and N.
pub fn weights_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<(Vec<f64>, usize)> {
    let rows = |v: WeightVariant| (oscillator::paper_weights(v).iter().flatten().copied().collect(), 6);
    match obj {
        None => Ok(rows(WeightVariant::Printed)),
        Some(o) if o.is_instance_of::<PyString>() => Ok(rows(parse_name(
            o,
            "weights",
            "\"printed\", \"w15\" or an (N, N) array",
        )?)),
        Some(o) => {
            let (data, [r, c]) = conv::matrix(o, "weights", None, None)?;
            if r != c {
                return Err(conv::shape_err("weights", "(N, N)", &[r, c]));
            }
            Ok((data, r))
        }
    }
}

/// An optional `(n,)` state vector.
fn state_arg(obj: Option<&Bound<'_, PyAny>>, name: &str, n: usize) -> PyResult<Option<Vec<f64>>> {
    obj.map(|o| conv::vector(o, name, Some(n))).transpose()
}

/// Builds a network (integrator name: `None` = RK4) and applies the optional initial state (`u` and `v`
/// default to the default initial state).
pub fn build_network(
    weights: Option<&Bound<'_, PyAny>>,
    params: MatsuokaParams,
    u: Option<&Bound<'_, PyAny>>,
    v: Option<&Bound<'_, PyAny>>,
    integrator: Option<&Bound<'_, PyAny>>,
) -> PyResult<MatsuokaNetwork> {
    let integrator = match integrator {
        None => Integrator::Rk4,
        Some(o) => parse_name(o, "integrator", "\"rk4\" or \"euler\"")?,
    };
    let (w, n) = weights_arg(weights)?;
    let mut net = MatsuokaNetwork::new(w, n, params, integrator).map_err(core_err)?;
    let (u, v) = (state_arg(u, "u", n)?, state_arg(v, "v", n)?);
    if u.is_some() || v.is_some() {
        let (du, dv) = oscillator::default_initial_state(n);
        net.set_state(u.as_deref().unwrap_or(&du), v.as_deref().unwrap_or(&dv))
            .map_err(core_err)?;
    }
    Ok(net)
}

/// The paper's 6x6 weight matrix, `W[i, j]` = weight of neuron j's output on neuron i.
#[pyfunction]
#[pyo3(signature = (variant = None))]
fn paper_weights<'py>(py: Python<'py>, variant: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let v = match variant {
        None => WeightVariant::Printed,
        Some(o) => parse_name(o, "variant", "\"printed\" or \"w15\"")?,
    };
    let w = oscillator::paper_weights(v);
    conv::pyarray2(py, w.iter().flatten().copied().collect(), 6, 6)
}

/// The defaults and constants of the oscillator (s for time constants).
#[pyfunction]
fn matsuoka_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let p = MatsuokaParams::default();
    d.set_item("a_tau", DEFAULT_A_TAU)?;
    d.set_item("tau", p.tau)?;
    d.set_item("tau_prime", p.tau_prime)?;
    d.set_item("beta", DEFAULT_BETA)?;
    d.set_item("u0", DEFAULT_U0)?;
    d.set_item("tau_per_a_tau", TAU_PER_A_TAU)?;
    d.set_item("tau_prime_per_a_tau", TAU_PRIME_PER_A_TAU)?;
    Ok(d)
}

/// A `(u, v)` state pair of NumPy arrays.
type StatePair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// The deterministic default initial state `(u, v)` of an `n`-neuron network.
#[pyfunction]
fn default_initial_state(py: Python<'_>, n: i64) -> PyResult<StatePair<'_>> {
    if n < 1 {
        return Err(crate::errors::invalid(format!(
            "invalid parameter `n` = {n}: must be >= 1"
        )));
    }
    let (u, v) = oscillator::default_initial_state(n as usize);
    Ok((conv::pyarray1(py, u), conv::pyarray1(py, v)))
}

/// The native Matsuoka network; the public class is `cpgwalk.MatsuokaNetwork`.
#[pyclass(name = "MatsuokaNetwork", module = "cpgwalk._core")]
pub struct PyMatsuokaNetwork {
    pub inner: MatsuokaNetwork,
}

#[pymethods]
impl PyMatsuokaNetwork {
    #[new]
    #[pyo3(signature = (weights = None, *, tau = TAU_PER_A_TAU * DEFAULT_A_TAU, tau_prime = TAU_PRIME_PER_A_TAU * DEFAULT_A_TAU,
        beta = DEFAULT_BETA, u0 = DEFAULT_U0, u = None, v = None, integrator = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        weights: Option<&Bound<'_, PyAny>>,
        tau: f64,
        tau_prime: f64,
        beta: f64,
        u0: f64,
        u: Option<&Bound<'_, PyAny>>,
        v: Option<&Bound<'_, PyAny>>,
        integrator: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let params = MatsuokaParams {
            tau,
            tau_prime,
            beta,
            u0,
        };
        let inner = build_network(weights, params, u, v, integrator)?;
        Ok(PyMatsuokaNetwork { inner })
    }

    /// tau = 0.105 a_tau, tau' = 0.132 a_tau (s).
    #[staticmethod]
    #[pyo3(signature = (a_tau, weights = None, *, beta = DEFAULT_BETA, u0 = DEFAULT_U0, u = None, v = None, integrator = None))]
    #[allow(clippy::too_many_arguments)]
    fn from_a_tau(
        a_tau: f64,
        weights: Option<&Bound<'_, PyAny>>,
        beta: f64,
        u0: f64,
        u: Option<&Bound<'_, PyAny>>,
        v: Option<&Bound<'_, PyAny>>,
        integrator: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let params = MatsuokaParams {
            beta,
            u0,
            ..MatsuokaParams::from_a_tau(a_tau).map_err(core_err)?
        };
        Self::new(weights, params.tau, params.tau_prime, beta, u0, u, v, integrator)
    }

    /// Advances one step of `dt` s (feed (N,) held over the step); returns the outputs (N,).
    #[pyo3(signature = (dt, feed = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        dt: f64,
        feed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.inner.len();
        let feed = feed.map(|f| conv::vector(f, "feed", Some(n))).transpose()?;
        self.inner.step(dt, feed.as_deref()).map_err(core_err)?;
        Ok(conv::pyarray1(py, self.inner.outputs().to_vec()))
    }

    /// `n_steps` steps of `dt` s; feed (N,) constant or (n_steps, N) per step. Returns (n_steps, N).
    #[pyo3(signature = (n_steps, dt, feed = None))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        n_steps: i64,
        dt: f64,
        feed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if n_steps < 0 {
            return Err(core_err(Error::invalid("n_steps", n_steps, "must be >= 0")));
        }
        let (steps, n) = (n_steps as usize, self.inner.len());
        let feed = match feed {
            None => None,
            Some(f) => {
                let a = conv::array(f, "feed")?;
                match a.shape.as_slice() {
                    [m] if *m == n => Some((a.data, false)),
                    [k, m] if *k == steps && *m == n => Some((a.data, true)),
                    _ => return Err(conv::shape_err("feed", &format!("({n},) or ({steps}, {n})"), &a.shape)),
                }
            }
        };
        let schedule = match &feed {
            None => FeedSchedule::None,
            Some((f, false)) => FeedSchedule::Constant(f),
            Some((f, true)) => FeedSchedule::PerStep(f),
        };
        let inner = &mut self.inner;
        let out = if steps >= DETACH_STEPS {
            py.detach(|| inner.run(steps, dt, schedule))
        } else {
            inner.run(steps, dt, schedule)
        }
        .map_err(core_err)?;
        conv::pyarray2(py, out, steps, n)
    }

    /// Replaces the state (each (N,)).
    fn set_state(&mut self, u: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let n = self.inner.len();
        let (u, v) = (conv::vector(u, "u", Some(n))?, conv::vector(v, "v", Some(n))?);
        self.inner.set_state(&u, &v).map_err(core_err)
    }

    /// Back to the default initial state.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// An independent copy (same parameters and state).
    fn copy(&self) -> Self {
        PyMatsuokaNetwork {
            inner: self.inner.clone(),
        }
    }

    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.u().to_vec())
    }

    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.v().to_vec())
    }

    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.outputs().to_vec())
    }

    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.inner.len();
        conv::pyarray2(py, self.inner.weights().to_vec(), n, n)
    }

    #[getter]
    fn n(&self) -> usize {
        self.inner.len()
    }

    #[getter]
    fn tau(&self) -> f64 {
        self.inner.params().tau
    }

    #[getter]
    fn tau_prime(&self) -> f64 {
        self.inner.params().tau_prime
    }

    #[getter]
    fn beta(&self) -> f64 {
        self.inner.params().beta
    }

    #[getter]
    fn u0(&self) -> f64 {
        self.inner.params().u0
    }

    #[getter]
    fn integrator(&self) -> &'static str {
        self.inner.integrator().name()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        format!(
            "MatsuokaNetwork(n={}, tau={}, tau_prime={}, beta={}, u0={}, integrator={:?})",
            self.inner.len(),
            p.tau,
            p.tau_prime,
            p.beta,
            p.u0,
            self.inner.integrator().name()
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(paper_weights, m)?)?;
    m.add_function(wrap_pyfunction!(matsuoka_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(default_initial_state, m)?)?;
    m.add_class::<PyMatsuokaNetwork>()?;
    Ok(())
}
