//! `WalkParams`: the CPG controller's parameters, validated by `hsr_sim::params` when they are made.

use cpg_core::feedback::FeedbackGains;
use cpg_core::generator::PatternParams;
use hsr_sim::optimize::{ALL_PARAMS, DEFAULT_PARAMS};
use hsr_sim::params::{PRESET_NAMES, WalkParams};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::conv::arg;
use crate::errors::{sim_err, sim_renamed, wrong_type};

/// The CPG controller's parameters: the paper's eight (AX, AY, AZ, Zc, A_tau, k1, k2, k3) and switches.
///
/// AX, AY, AZ, Zc are the paper's centimetres (the Rust core's pattern generator is the one place they are converted);
/// everything else is dimensionless. Every field is checked when the parameters are made
/// (`InvalidParameterError` naming it). Keyword-only fields default to the core's values.
///
/// Fields: `ax` (AX, cm per unit of o1 - o2; positive walks forward), `ay` (AY, cm per unit of o5 - o6;
/// lateral hip sway), `az` (AZ, cm per unit of o3 - o4; foot lift), `zc` (Zc, hip-centre-to-ankle height,
/// cm), `a_tau` (tau = 0.105 A_tau s, tau' = 0.132 A_tau s), `k1`, `k2`, `k3` (feedback gains of eqs. 9,
/// 11, 13, per unit body weight), `lateral` (eq. 8 on), `feedback` (eqs. 9-14 on), `variant` (reading of
/// the paper's weights: "printed" or "w15"), `beta` and `u0` (Matsuoka self-inhibition and tonic input;
/// not in the paper).
#[pyclass(name = "WalkParams", module = "cpgwalk._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyWalkParams {
    pub(crate) inner: WalkParams,
}

impl From<WalkParams> for PyWalkParams {
    fn from(inner: WalkParams) -> Self {
        PyWalkParams { inner }
    }
}

/// The field names, in order.
const FIELDS: [&str; 13] = WalkParams::FIELD_NAMES;

impl PyWalkParams {
    fn with(&self, changes: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut p = self.inner;
        for (k, v) in changes.iter() {
            let key: String = k.extract()?;
            let num = || -> PyResult<f64> {
                v.extract::<f64>().map_err(|_| {
                    wrong_type(format!(
                        "walking parameter `{key}` must be a number, got {}",
                        type_name(&v)
                    ))
                })
            };
            let flag = || -> PyResult<bool> {
                v.extract::<bool>().map_err(|_| {
                    wrong_type(format!(
                        "walking parameter `{key}` must be a bool, got {}",
                        type_name(&v)
                    ))
                })
            };
            // The numeric fields are the optimizable ones, set through the core's name -> field map.
            if let Some(n) = ALL_PARAMS.into_iter().find(|n| n.as_str() == key) {
                n.set(&mut p, num()?);
                continue;
            }
            match key.as_str() {
                "lateral" => p.pattern.lateral = flag()?,
                "feedback" => p.feedback = flag()?,
                "variant" => {
                    let s: String = v.extract().map_err(|_| {
                        wrong_type(format!(
                            "walking parameter `variant` must be a str, got {}",
                            type_name(&v)
                        ))
                    })?;
                    p.variant = s.parse().map_err(crate::errors::core_err)?;
                }
                _ => {
                    return Err(wrong_type(format!(
                        "unknown walking parameter `{key}` (the fields are {FIELDS:?})"
                    )));
                }
            }
        }
        p.validate().map_err(sim_err)?;
        Ok(PyWalkParams { inner: p })
    }
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map_or_else(|_| "?".to_string(), |n| n.to_string())
}

#[pymethods]
impl PyWalkParams {
    #[new]
    #[pyo3(signature = (ax, ay, az, zc, a_tau, k1, k2, k3, *, lateral = None, feedback = None, variant = None,
        beta = None, u0 = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = arg)] ax: f64,
        #[pyo3(from_py_with = arg)] ay: f64,
        #[pyo3(from_py_with = arg)] az: f64,
        #[pyo3(from_py_with = arg)] zc: f64,
        #[pyo3(from_py_with = arg)] a_tau: f64,
        #[pyo3(from_py_with = arg)] k1: f64,
        #[pyo3(from_py_with = arg)] k2: f64,
        #[pyo3(from_py_with = arg)] k3: f64,
        #[pyo3(from_py_with = arg)] lateral: Option<bool>,
        #[pyo3(from_py_with = arg)] feedback: Option<bool>,
        #[pyo3(from_py_with = arg)] variant: Option<String>,
        #[pyo3(from_py_with = arg)] beta: Option<f64>,
        #[pyo3(from_py_with = arg)] u0: Option<f64>,
    ) -> PyResult<Self> {
        let d = WalkParams::default();
        let base = PyWalkParams {
            inner: WalkParams {
                pattern: PatternParams {
                    ax_cm: ax,
                    ay_cm: ay,
                    az_cm: az,
                    zc_cm: zc,
                    lateral: lateral.unwrap_or(d.pattern.lateral),
                },
                a_tau,
                gains: FeedbackGains { k1, k2, k3 },
                feedback: feedback.unwrap_or(d.feedback),
                beta: beta.unwrap_or(d.beta),
                u0: u0.unwrap_or(d.u0),
                ..d
            },
        };
        let changes = PyDict::new(py);
        if let Some(v) = variant {
            changes.set_item("variant", v)?;
        }
        base.with(&changes)
    }

    /// A named parameter set: "walk" (a gait that walks this robot 15 steps), "sec3.1", "sec3.2",
    /// "sec3.4" (the paper's sections; see docs/model/robot.md, "Presets", for what was assumed).
    #[staticmethod]
    fn preset(#[pyo3(from_py_with = arg)] name: String) -> PyResult<Self> {
        // The core names the preset `preset`; this argument is `name`.
        let p = WalkParams::preset(&name).map_err(|e| sim_err(sim_renamed(e, &[("preset", "name")])))?;
        Ok(p.into())
    }

    /// The preset names.
    #[staticmethod]
    fn preset_names() -> Vec<&'static str> {
        PRESET_NAMES.to_vec()
    }

    /// Parameters from a dict of fields (e.g. the `params` of `best.json`); missing keyword fields take
    /// the core's defaults.
    #[staticmethod]
    fn from_dict(py: Python<'_>, #[pyo3(from_py_with = arg)] d: Bound<'_, PyDict>) -> PyResult<Self> {
        let base = PyWalkParams {
            inner: WalkParams::default(),
        };
        // The paper's eight are required; the rest default.
        for key in DEFAULT_PARAMS.map(|n| n.as_str()) {
            if !d.contains(key)? {
                return Err(wrong_type(format!("walking parameters lack the field `{key}`")));
            }
        }
        let _ = py;
        base.with(&d)
    }

    /// A copy with some fields changed (checked again).
    #[pyo3(signature = (**changes))]
    fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        self.with(changes.unwrap_or(&PyDict::new(py)))
    }

    /// The fields as a dict, in order.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in FIELDS.iter().zip(self.inner.values()) {
            d.set_item(*k, crate::conv::json_to_py(py, &v)?)?;
        }
        Ok(d)
    }

    /// Returns `self` (the fields were checked when the parameters were made).
    fn validate(slf: Py<Self>) -> Py<Self> {
        slf
    }

    /// The open-loop gait the pattern commands: `period` (s), `stride` (peak-to-peak sagittal ankle
    /// excursion, m) and `speed` = 2 stride / period (m/s), from the network alone at step
    /// `control_period` (s, default 8 ms, `CONTROL_PERIOD`).
    #[pyo3(signature = (control_period = hsr_sim::sim::CONTROL_PERIOD))]
    fn commanded_gait<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = arg)] control_period: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let g = self.inner.commanded_gait(control_period).map_err(sim_err)?;
        let d = PyDict::new(py);
        d.set_item("period", g.period)?;
        d.set_item("stride", g.stride)?;
        d.set_item("speed", g.speed)?;
        Ok(d)
    }

    /// Zc in metres: the standing height an episode starts at.
    #[getter]
    fn zc_m(&self) -> f64 {
        self.inner.pattern.zc_m()
    }

    #[getter]
    fn ax(&self) -> f64 {
        self.inner.pattern.ax_cm
    }
    #[getter]
    fn ay(&self) -> f64 {
        self.inner.pattern.ay_cm
    }
    #[getter]
    fn az(&self) -> f64 {
        self.inner.pattern.az_cm
    }
    #[getter]
    fn zc(&self) -> f64 {
        self.inner.pattern.zc_cm
    }
    #[getter]
    fn a_tau(&self) -> f64 {
        self.inner.a_tau
    }
    #[getter]
    fn k1(&self) -> f64 {
        self.inner.gains.k1
    }
    #[getter]
    fn k2(&self) -> f64 {
        self.inner.gains.k2
    }
    #[getter]
    fn k3(&self) -> f64 {
        self.inner.gains.k3
    }
    #[getter]
    fn lateral(&self) -> bool {
        self.inner.pattern.lateral
    }
    #[getter]
    fn feedback(&self) -> bool {
        self.inner.feedback
    }
    #[getter]
    fn variant(&self) -> &'static str {
        self.inner.variant.name()
    }
    #[getter]
    fn beta(&self) -> f64 {
        self.inner.beta
    }
    #[getter]
    fn u0(&self) -> f64 {
        self.inner.u0
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        format!("{:?}", self.inner).hash(&mut h);
        h.finish()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let ctor = slf.get_type().getattr("from_dict")?;
        let d = slf.get().to_dict(py)?;
        Ok((ctor, PyTuple::new(py, [d])?))
    }

    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!(
            "WalkParams(ax={:?}, ay={:?}, az={:?}, zc={:?}, a_tau={:?}, k1={:?}, k2={:?}, k3={:?}, lateral={}, \
             feedback={}, variant={:?}, beta={:?}, u0={:?})",
            p.pattern.ax_cm,
            p.pattern.ay_cm,
            p.pattern.az_cm,
            p.pattern.zc_cm,
            p.a_tau,
            p.gains.k1,
            p.gains.k2,
            p.gains.k3,
            if p.pattern.lateral { "True" } else { "False" },
            if p.feedback { "True" } else { "False" },
            p.variant.name(),
            p.beta,
            p.u0
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWalkParams>()?;
    m.add("WALK_PARAM_NAMES", PyTuple::new(m.py(), WalkParams::FIELD_NAMES)?)?;
    Ok(())
}
