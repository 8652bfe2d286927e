//! The robot model class `Model`: a URDF validated by `hsr_sim::model`.

use std::path::Path;
use std::sync::Arc;

use hsr_sim::model::{LEG_JOINT_NAMES, RobotModel, SENSOR_NAMES, ServoConfig, Shape, SoleSensor, VisualGeometry};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::conv::{self, arg};
use crate::errors::sim_err_for;

/// A robot model: a URDF with the 12 leg joints and 8 sole sensors of the built-in HSR-IX-like robot,
/// and its servo config, validated when loaded.
///
/// Args:
///     urdf: a URDF path; `None` is the built-in model (`assets/hsr9/hsr9.urdf`).
///     servo: a servo config, a path or a JSON string; `None` uses `servo.json` next to the URDF if there
///         is one, else the built-in config.
///
/// Raises:
///     MissingFileError: a file that does not exist (a `FileNotFoundError`).
///     ModelError: a model that cannot be simulated (missing joint or sensor, invalid numbers, parse error).
#[pyclass(name = "Model", module = "cpgwalk._core", frozen)]
pub struct PyModel {
    pub(crate) inner: Arc<RobotModel>,
}

type Xyz = (f64, f64, f64);
type Quat = (f64, f64, f64, f64);

fn xyz([x, y, z]: [f64; 3]) -> Xyz {
    (x, y, z)
}

/// `(qx, qy, qz, qw)` from nalgebra's quaternion coordinates, the order Rerun and the rollout arrays use.
fn quat([x, y, z, w]: [f64; 4]) -> Quat {
    (x, y, z, w)
}

/// One `<visual>` element of a link, as the model loader read it (SI units, link frame).
#[pyclass(name = "Visual", module = "cpgwalk._core", frozen)]
pub struct PyVisual {
    #[pyo3(get)]
    link: String,
    /// 0 left, 1 right for a leg's links, `None` for the torso's.
    #[pyo3(get)]
    leg: Option<usize>,
    #[pyo3(get)]
    kind: &'static str,
    size: Vec<f64>,
    #[pyo3(get)]
    xyz: Xyz,
    /// `(qx, qy, qz, qw)`.
    #[pyo3(get)]
    quat: Quat,
    /// Material colour in [0, 1] as written, `None` if the visual names none.
    #[pyo3(get)]
    rgba: Option<Quat>,
    /// The mesh `filename` as written.
    #[pyo3(get)]
    mesh_filename: Option<String>,
    /// The mesh file, absolute, if found (relative paths in the URDF's folder; not `package://`).
    #[pyo3(get)]
    mesh_path: Option<String>,
}

#[pymethods]
impl PyVisual {
    /// Box: full edge lengths; cylinder, capsule: (radius, length); sphere: (radius,); mesh: its scale.
    #[getter]
    fn size<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, &self.size)
    }

    fn __repr__(&self) -> String {
        format!(
            "Visual(link={:?}, kind={:?}, size={:?}, xyz={:?})",
            self.link, self.kind, self.size, self.xyz
        )
    }
}

/// One sole sensor sphere, in its foot link's frame (m).
#[pyclass(name = "SoleSensor", module = "cpgwalk._core", frozen)]
pub struct PySoleSensor {
    #[pyo3(get)]
    name: String,
    /// 0 left, 1 right.
    #[pyo3(get)]
    foot: usize,
    /// 0 FL, 1 FR, 2 BL, 3 BR.
    #[pyo3(get)]
    corner: usize,
    #[pyo3(get)]
    link: String,
    /// The sphere's centre.
    #[pyo3(get)]
    position: Xyz,
    #[pyo3(get)]
    radius: f64,
    /// The lowest point with the sole level: the centre minus the radius along the link's z.
    #[pyo3(get)]
    contact_point: Xyz,
}

#[pymethods]
impl PySoleSensor {
    fn __repr__(&self) -> String {
        format!(
            "SoleSensor(name={:?}, link={:?}, position={:?}, radius={})",
            self.name, self.link, self.position, self.radius
        )
    }
}

impl From<SoleSensor> for PySoleSensor {
    fn from(s: SoleSensor) -> Self {
        PySoleSensor {
            contact_point: xyz(s.contact_point().into()),
            name: s.name,
            foot: s.foot,
            corner: s.corner,
            link: s.link,
            position: xyz(s.position.into()),
            radius: s.radius,
        }
    }
}

fn servo_arg(servo: Option<std::path::PathBuf>) -> PyResult<Option<ServoConfig>> {
    servo
        .map(|p| {
            let s = p.to_string_lossy();
            if s.trim_start().starts_with('{') {
                ServoConfig::from_json(&s, "<servo>")
            } else {
                ServoConfig::from_file(Path::new(&p))
            }
        })
        .transpose()
        .map_err(|e| sim_err_for("servo", e))
}

#[pymethods]
impl PyModel {
    #[new]
    #[pyo3(signature = (urdf = None, servo = None))]
    fn new(
        #[pyo3(from_py_with = arg)] urdf: Option<std::path::PathBuf>,
        #[pyo3(from_py_with = arg)] servo: Option<std::path::PathBuf>,
    ) -> PyResult<Self> {
        let servo = servo_arg(servo)?;
        let inner = match urdf {
            None => match servo {
                None => RobotModel::hsr9(),
                Some(s) => RobotModel::from_urdf_str(hsr_sim::model::HSR9_URDF, "builtin:hsr9", Some(&s))
                    .map_err(|e| sim_err_for("servo", e))?,
            },
            Some(p) => RobotModel::from_urdf_file(&p, servo.as_ref()).map_err(|e| sim_err_for("urdf", e))?,
        };
        Ok(PyModel { inner: Arc::new(inner) })
    }

    /// A model from URDF text (`servo`: a JSON string or a path).
    #[staticmethod]
    #[pyo3(signature = (text, servo = None))]
    fn from_string(
        #[pyo3(from_py_with = arg)] text: String,
        #[pyo3(from_py_with = arg)] servo: Option<std::path::PathBuf>,
    ) -> PyResult<Self> {
        let servo = servo_arg(servo)?;
        let inner = RobotModel::from_urdf_str(&text, "<string>", servo.as_ref()).map_err(|e| sim_err_for("text", e))?;
        Ok(PyModel { inner: Arc::new(inner) })
    }

    /// URDF robot name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The URDF path, `builtin:hsr9` or `<string>`.
    #[getter]
    fn source(&self) -> String {
        self.inner.source.clone()
    }

    /// SHA-256 of what the model was loaded from, 64 lowercase hex digits: the same for the same URDF text and
    /// servo settings on every machine, build and toolchain (the optimizer's workers check it against the driver's).
    ///
    /// Recipe: SHA-256 of the UTF-8 bytes of the compact JSON ``{"urdf":URDF,"servo":SERVO}`` as serde_json writes
    /// it, with URDF the URDF text as loaded (the file's text or the built-in URDF) and SERVO the servo config's
    /// parsed values, keys in the order ``kp``, ``kd``, ``armature``, ``damping``, ``friction``, ``torque_model``
    /// (``{"type":"constant"}`` or ``{"type":"dc_motor","min_fraction":x}``), ``joints`` (by joint name, each with
    /// the same six keys, ``null`` where not overridden); every number is written as the shortest decimal that
    /// reads back to the same f64, with a fraction or an exponent (``10`` is ``10.0``). The config's ``_doc`` text
    /// and the model's ``source`` are left out, so a copy of the file elsewhere, or a servo JSON spaced or ordered
    /// differently, gives the same fingerprint.
    #[getter]
    fn fingerprint(&self) -> String {
        self.inner.fingerprint.clone()
    }

    /// Total mass, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    /// The 12 leg joints, in the column order of every joint array.
    #[getter]
    fn joint_names(&self) -> Vec<&'static str> {
        LEG_JOINT_NAMES.to_vec()
    }

    /// Sole sensor names, `[foot][corner]` (feet left, right; corners FL, FR, BL, BR).
    #[getter]
    fn sensor_names(&self) -> Vec<Vec<&'static str>> {
        SENSOR_NAMES.iter().map(|f| f.to_vec()).collect()
    }

    /// Every URDF link, in the order of the link-pose arrays.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.inner.links.iter().map(|l| l.name.clone()).collect()
    }

    /// Every link's visual elements, links in URDF order.
    #[getter]
    fn visuals(&self) -> Vec<PyVisual> {
        let m = &self.inner;
        let mut out = Vec::new();
        for link in &m.links {
            for v in &link.visuals {
                let (kind, size, mesh_filename, mesh_path) = match &v.geometry {
                    VisualGeometry::Primitive(s) => {
                        let (kind, size) = match s {
                            Shape::Cuboid { half_extents } => ("box", (half_extents * 2.0).iter().copied().collect()),
                            Shape::Ball { radius } => ("sphere", vec![*radius]),
                            Shape::Cylinder { radius, half_length } => ("cylinder", vec![*radius, 2.0 * half_length]),
                            Shape::Capsule { radius, half_length } => ("capsule", vec![*radius, 2.0 * half_length]),
                        };
                        (kind, size, None, None)
                    }
                    VisualGeometry::Mesh { filename, path, scale } => (
                        "mesh",
                        scale.iter().copied().collect(),
                        Some(filename.clone()),
                        path.as_ref().map(|p| p.display().to_string()),
                    ),
                };
                out.push(PyVisual {
                    link: link.name.clone(),
                    leg: m.body_leg(link.body),
                    kind,
                    size,
                    xyz: xyz(v.origin.translation.vector.into()),
                    quat: quat(v.origin.rotation.coords.into()),
                    rgba: v.rgba.map(|[r, g, b, a]| (r, g, b, a)),
                    mesh_filename,
                    mesh_path,
                });
            }
        }
        out
    }

    /// The eight sole sensors, left FL, FR, BL, BR then right.
    #[getter]
    fn sole_sensors(&self) -> Vec<PySoleSensor> {
        self.inner.sole_sensors().into_iter().map(PySoleSensor::from).collect()
    }

    /// Leg dimensions read from the model, m: `hip_offset_y`, `thigh`, `shank`, `ankle_height`.
    #[getter]
    fn legs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let l = &self.inner.legs;
        let d = PyDict::new(py);
        d.set_item("hip_offset_y", l.hip_offset_y)?;
        d.set_item("thigh", l.thigh)?;
        d.set_item("shank", l.shank)?;
        d.set_item("ankle_height", l.ankle_height)?;
        Ok(d)
    }

    /// (12, 2) lower and upper joint limits, rad.
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let v: Vec<f64> = self.inner.joints.iter().flat_map(|j| [j.lower, j.upper]).collect();
        conv::pyarray2(py, v, 12, 2)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, source={:?}, total_mass={:.4})",
            self.inner.name,
            self.inner.source,
            self.inner.total_mass()
        )
    }
}

pub(crate) fn model_arg(model: Option<&Bound<'_, PyModel>>) -> Arc<RobotModel> {
    model.map_or_else(|| Arc::new(RobotModel::hsr9()), |m| m.get().inner.clone())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyModel>()?;
    m.add_class::<PyVisual>()?;
    m.add_class::<PySoleSensor>()?;
    Ok(())
}
