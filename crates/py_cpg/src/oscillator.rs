//! Bindings of `cpg_core::oscillator`: the paper's weights and the Matsuoka network (eqs. 1-3).
//! Multi-step runs loop in Rust with the GIL released.

use cpg_core::Error;
use cpg_core::oscillator::{
    self, DEFAULT_A_TAU, DEFAULT_BETA, DEFAULT_U0, FeedSchedule, Integrator, MatsuokaNetwork, MatsuokaParams,
    PAPER_NEURONS, TAU_PER_A_TAU, TAU_PRIME_PER_A_TAU, WeightVariant,
};
use numpy::{PyArray1, PyArray2};

use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};

use crate::conv::{self, arg};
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

/// The weight matrix from `variant` (a reading's name) or `weights` (an explicit `(N, N)` array), the
/// printed reading if neither is given; returns row-major data, N and the reading (`None` for an array).
pub fn weights_arg(
    variant: Option<&Bound<'_, PyAny>>,
    weights: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Vec<f64>, usize, Option<WeightVariant>)> {
    match (variant, weights) {
        (Some(_), Some(_)) => Err(crate::errors::invalid(
            "invalid parameter `weights`: give `variant` (a reading's name) or `weights` (an (N, N) array), not both",
        )),
        (None, Some(o)) if o.is_instance_of::<PyString>() => Err(crate::errors::wrong_type(format!(
            "`weights` must be an (N, N) array, got the str {}: name a reading with `variant=`",
            o.repr().map_or_else(|_| "?".to_string(), |r| r.to_string())
        ))),
        (None, Some(o)) => {
            let (data, [r, c]) = conv::matrix(o, "weights", None, None)?;
            if r != c {
                return Err(conv::shape_err("weights", "(N, N)", &[r, c]));
            }
            Ok((data, r, None))
        }
        (v, None) => {
            let v = variant_arg(v)?;
            let w = oscillator::paper_weights(v);
            Ok((w.iter().flatten().copied().collect(), PAPER_NEURONS, Some(v)))
        }
    }
}

/// A weight reading's name, `None` for the default (printed).
fn variant_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<WeightVariant> {
    obj.map_or(Ok(WeightVariant::default()), |o| {
        parse_name(o, "variant", "\"printed\" or \"w15\"")
    })
}

/// An optional `(n,)` state vector.
fn state_arg(obj: Option<&Bound<'_, PyAny>>, name: &str, n: usize) -> PyResult<Option<Vec<f64>>> {
    obj.map(|o| conv::vector(o, name, Some(n))).transpose()
}

/// Builds a network (integrator name: `None` = RK4) and applies the optional initial state (`u` and `v`
/// default to the default initial state); returns it with its weight reading (`None` for an array).
pub fn build_network(
    variant: Option<&Bound<'_, PyAny>>,
    weights: Option<&Bound<'_, PyAny>>,
    params: MatsuokaParams,
    u: Option<&Bound<'_, PyAny>>,
    v: Option<&Bound<'_, PyAny>>,
    integrator: Option<&Bound<'_, PyAny>>,
) -> PyResult<(MatsuokaNetwork, Option<WeightVariant>)> {
    let integrator = match integrator {
        None => Integrator::default(),
        Some(o) => parse_name(o, "integrator", "\"rk4\" or \"euler\"")?,
    };
    let (w, n, reading) = weights_arg(variant, weights)?;
    let mut net = MatsuokaNetwork::new(w, n, params, integrator).map_err(core_err)?;
    let (u, v) = (state_arg(u, "u", n)?, state_arg(v, "v", n)?);
    if u.is_some() || v.is_some() {
        let (du, dv) = oscillator::default_initial_state(n);
        net.set_state(u.as_deref().unwrap_or(&du), v.as_deref().unwrap_or(&dv))
            .map_err(core_err)?;
    }
    Ok((net, reading))
}

/// The paper's 6x6 weight matrix (section 2.2), `W[i, j]` = weight of neuron j's output on neuron i
/// (0-based; the paper is 1-based).
///
/// Args:
///     variant: `"printed"` (section 2.2 as printed) [default] or `"w15"` (w1,5 in place of w1,4).
///
/// Raises:
///     InvalidParameterError: unknown variant. ParameterTypeError: variant is not a str.
#[pyfunction]
#[pyo3(signature = (variant = None))]
fn paper_weights<'py>(py: Python<'py>, variant: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let w = oscillator::paper_weights(variant_arg(variant)?);
    conv::pyarray2(py, w.iter().flatten().copied().collect(), 6, 6)
}

/// A `(u, v)` state pair of NumPy arrays.
type StatePair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// The deterministic default initial state `(u, v)` of an `n`-neuron network: u = 0.1 on the even
/// (0-based) neurons, 0 elsewhere; v = 0.
///
/// Raises:
///     InvalidParameterError: n < 1.
#[pyfunction]
fn default_initial_state(py: Python<'_>, #[pyo3(from_py_with = arg)] n: i64) -> PyResult<StatePair<'_>> {
    if n < 1 {
        return Err(crate::errors::invalid(format!(
            "invalid parameter `n` = {n}: must be >= 1"
        )));
    }
    let (u, v) = oscillator::default_initial_state(n as usize);
    Ok((conv::pyarray1(py, u), conv::pyarray1(py, v)))
}

/// A network of N Matsuoka neurons (eqs. 1-3) with explicit state (u, v), integrated in Rust.
///
/// Args:
///     variant: the paper's 6x6 weights in this reading, `"printed"` or `"w15"` (default: printed).
///     weights: an explicit (N, N) array instead (`W[i, j]` = weight of neuron j on neuron i).
///     tau: time constant of u, s (> 0) [0.1575 = 0.105 * 1.5]. tau_prime: time constant of v, s (> 0)
///         [0.198 = 0.132 * 1.5].
///     beta: self-inhibition weight (>= 0) [2.5]. u0: tonic input (finite) [1.0].
///     u: initial inner state (N,) [0.1 on the even (0-based) neurons, 0 elsewhere]. v: initial
///         self-inhibition state (N,) [zeros].
///     integrator: `"rk4"` [default] or `"euler"`.
///
/// Raises:
///     InvalidParameterError: a non-positive or non-finite time constant, negative beta, non-finite values,
///         wrong shapes, an unknown name, or both `variant` and `weights` (the message names the argument).
///     ParameterTypeError: wrong argument types.
#[pyclass(name = "MatsuokaNetwork", module = "cpgwalk._core")]
pub struct PyMatsuokaNetwork {
    pub inner: MatsuokaNetwork,
    variant: Option<WeightVariant>,
}

#[pymethods]
impl PyMatsuokaNetwork {
    #[new]
    #[pyo3(signature = (*, variant = None, weights = None, tau = TAU_PER_A_TAU * DEFAULT_A_TAU,
        tau_prime = TAU_PRIME_PER_A_TAU * DEFAULT_A_TAU, beta = DEFAULT_BETA, u0 = DEFAULT_U0, u = None, v = None,
        integrator = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        variant: Option<&Bound<'_, PyAny>>,
        weights: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = arg)] tau: f64,
        #[pyo3(from_py_with = arg)] tau_prime: f64,
        #[pyo3(from_py_with = arg)] beta: f64,
        #[pyo3(from_py_with = arg)] u0: f64,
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
        let (inner, variant) = build_network(variant, weights, params, u, v, integrator)?;
        Ok(PyMatsuokaNetwork { inner, variant })
    }

    /// The paper's time constants `tau = 0.105 a_tau` s, `tau' = 0.132 a_tau` s (a_tau > 0); the other
    /// arguments as for the constructor.
    #[staticmethod]
    #[pyo3(signature = (a_tau, *, variant = None, weights = None, beta = DEFAULT_BETA, u0 = DEFAULT_U0, u = None,
        v = None, integrator = None))]
    #[allow(clippy::too_many_arguments)]
    fn from_a_tau(
        #[pyo3(from_py_with = arg)] a_tau: f64,
        variant: Option<&Bound<'_, PyAny>>,
        weights: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = arg)] beta: f64,
        #[pyo3(from_py_with = arg)] u0: f64,
        u: Option<&Bound<'_, PyAny>>,
        v: Option<&Bound<'_, PyAny>>,
        integrator: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let params = MatsuokaParams {
            beta,
            u0,
            ..MatsuokaParams::from_a_tau(a_tau).map_err(core_err)?
        };
        let (inner, variant) = build_network(variant, weights, params, u, v, integrator)?;
        Ok(PyMatsuokaNetwork { inner, variant })
    }

    /// Advances one step of `dt` s (> 0) with the external input `feed` (N,) held over the step (`None`:
    /// zero); returns the outputs (N,) after the step.
    #[pyo3(signature = (dt, feed = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg)] dt: f64,
        feed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.inner.len();
        let feed = feed.map(|f| conv::vector(f, "feed", Some(n))).transpose()?;
        self.inner.step(dt, feed.as_deref()).map_err(core_err)?;
        Ok(conv::pyarray1(py, self.inner.outputs().to_vec()))
    }

    /// Advances `n_steps` (>= 0) steps of `dt` s with the GIL released; `feed` is `None`, (N,) constant or
    /// (n_steps, N) with row k applied during step k. Returns the (n_steps, N) outputs after each step.
    #[pyo3(signature = (n_steps, dt, feed = None))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg)] n_steps: i64,
        #[pyo3(from_py_with = arg)] dt: f64,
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

    /// Replaces the state: `u` and `v` are (N,) each, finite.
    fn set_state(&mut self, u: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let n = self.inner.len();
        let (u, v) = (conv::vector(u, "u", Some(n))?, conv::vector(v, "v", Some(n))?);
        self.inner.set_state(&u, &v).map_err(core_err)
    }

    /// Back to the default initial state.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// An independent copy with the same parameters and state.
    fn copy(&self) -> Self {
        PyMatsuokaNetwork {
            inner: self.inner.clone(),
            variant: self.variant,
        }
    }

    /// Inner states (N,) (a copy).
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.u().to_vec())
    }

    /// Self-inhibition states (N,) (a copy).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.v().to_vec())
    }

    /// Outputs max(0, u) (N,) of the current state.
    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        conv::pyarray1(py, self.inner.outputs().to_vec())
    }

    /// (N, N) weights (a copy).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.inner.len();
        conv::pyarray2(py, self.inner.weights().to_vec(), n, n)
    }

    /// The weight reading, `"printed"` or `"w15"`; `None` for explicit `weights`.
    #[getter]
    fn variant(&self) -> Option<&'static str> {
        self.variant.map(WeightVariant::name)
    }

    /// Number of neurons N.
    #[getter]
    fn n(&self) -> usize {
        self.inner.len()
    }

    /// Time constant of u, s.
    #[getter]
    fn tau(&self) -> f64 {
        self.inner.params().tau
    }

    /// Time constant of v, s.
    #[getter]
    fn tau_prime(&self) -> f64 {
        self.inner.params().tau_prime
    }

    /// Self-inhibition weight.
    #[getter]
    fn beta(&self) -> f64 {
        self.inner.params().beta
    }

    /// Tonic input.
    #[getter]
    fn u0(&self) -> f64 {
        self.inner.params().u0
    }

    /// `"rk4"` or `"euler"`.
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
            "MatsuokaNetwork(n={}, variant={}, tau={:?}, tau_prime={:?}, beta={:?}, u0={:?}, integrator={:?})",
            self.inner.len(),
            self.variant
                .map_or_else(|| "None".to_string(), |v| format!("{:?}", v.name())),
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
    m.add_function(wrap_pyfunction!(default_initial_state, m)?)?;
    m.add_class::<PyMatsuokaNetwork>()?;
    let names: Vec<&str> = WeightVariant::ALL.iter().map(|v| v.name()).collect();
    m.add("WEIGHT_VARIANTS", PyTuple::new(m.py(), names)?)?;
    Ok(())
}
