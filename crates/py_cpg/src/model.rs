//! The robot model class `Model`: a URDF validated by `hsr_sim::model`.

use std::path::Path;
use std::sync::Arc;

use hsr_sim::model::{LEG_JOINT_NAMES, RobotModel, SENSOR_NAMES, ServoConfig};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv;
use crate::errors::sim_err;

/// A validated robot model.
#[pyclass(name = "Model", module = "cpgwalk._core", frozen)]
pub struct PyModel {
    pub(crate) inner: Arc<RobotModel>,
}

fn servo_arg(servo: Option<&str>) -> PyResult<Option<ServoConfig>> {
    servo
        .map(|s| {
            if s.trim_start().starts_with('{') {
                ServoConfig::from_json(s, "<servo>")
            } else {
                ServoConfig::from_file(Path::new(s))
            }
        })
        .transpose()
        .map_err(sim_err)
}

#[pymethods]
impl PyModel {
    #[new]
    #[pyo3(signature = (urdf = None, servo = None))]
    fn new(urdf: Option<std::path::PathBuf>, servo: Option<&str>) -> PyResult<Self> {
        let servo = servo_arg(servo)?;
        let inner = match urdf {
            None => match servo {
                None => RobotModel::hsr9(),
                Some(s) => {
                    RobotModel::from_urdf_str(hsr_sim::model::HSR9_URDF, "builtin:hsr9", Some(&s)).map_err(sim_err)?
                }
            },
            Some(p) => RobotModel::from_urdf_file(&p, servo.as_ref()).map_err(sim_err)?,
        };
        Ok(PyModel { inner: Arc::new(inner) })
    }

    #[staticmethod]
    #[pyo3(signature = (text, servo = None))]
    fn from_string(text: &str, servo: Option<&str>) -> PyResult<Self> {
        let servo = servo_arg(servo)?;
        let inner = RobotModel::from_urdf_str(text, "<string>", servo.as_ref()).map_err(sim_err)?;
        Ok(PyModel { inner: Arc::new(inner) })
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    #[getter]
    fn source(&self) -> String {
        self.inner.source.clone()
    }

    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    #[getter]
    fn joint_names(&self) -> Vec<&'static str> {
        LEG_JOINT_NAMES.to_vec()
    }

    #[getter]
    fn sensor_names(&self) -> Vec<Vec<&'static str>> {
        SENSOR_NAMES.iter().map(|f| f.to_vec()).collect()
    }

    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.inner.links.iter().map(|l| l.name.clone()).collect()
    }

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
    Ok(())
}
