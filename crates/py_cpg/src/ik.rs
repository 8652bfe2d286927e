//! Bindings of `cpg_core::ik`: closed-form leg IK and FK, one target `(3,)` or a batch `(n, 3)` per call;
//! batches loop in Rust with the GIL released.

use cpg_core::ik::{self, FootPoint, JOINT_NAMES, LegGeometry, LegLimits, Rotation3, Side, Vector3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::conv;
use crate::errors::core_err;

/// Batches at least this long run with the GIL released; shorter ones finish in microseconds anyway.
const DETACH_ROWS: usize = 64;

/// The leg geometry from any object with the float attributes of `cpgwalk.LegGeometry` (metres), or the
/// default leg for `None`; validated.
fn geometry(obj: Option<&Bound<'_, PyAny>>) -> PyResult<LegGeometry> {
    let g = match obj {
        None => LegGeometry::default(),
        Some(obj) => {
            let field = |name: &str| -> PyResult<f64> {
                let value = obj.getattr(name).map_err(|_| {
                    crate::errors::wrong_type(format!(
                        "`geometry` must have float attributes hip_offset_y, thigh, shank, ankle_height \
                         (a cpgwalk.LegGeometry), got {} without `{name}`",
                        type_name(obj)
                    ))
                })?;
                value.extract::<f64>().map_err(|_| {
                    crate::errors::wrong_type(format!(
                        "`geometry.{name}` must be a real number, got {}",
                        type_name(&value)
                    ))
                })
            };
            LegGeometry {
                hip_offset_y: field("hip_offset_y")?,
                thigh: field("thigh")?,
                shank: field("shank")?,
                ankle_height: field("ankle_height")?,
            }
        }
    };
    g.validate().map_err(core_err)?;
    Ok(g)
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_string(), |n| n.to_string())
}

/// A `str` argument, with a `TypeError` naming it otherwise.
fn string_arg(obj: &Bound<'_, PyAny>, name: &str, expected: &str) -> PyResult<String> {
    obj.extract::<String>()
        .map_err(|_| crate::errors::wrong_type(format!("`{name}` must be a str ({expected}), got {}", type_name(obj))))
}

fn parse_side(obj: &Bound<'_, PyAny>) -> PyResult<Side> {
    string_arg(obj, "side", "\"left\" or \"right\"")?
        .parse()
        .map_err(core_err)
}

/// `f` with the GIL released when the batch is long enough to be worth it.
fn run<T: Send>(py: Python<'_>, rows: usize, f: impl FnOnce() -> T + Send) -> T {
    if rows >= DETACH_ROWS { py.detach(f) } else { f() }
}

/// Joint angles (rad) for ankle targets (m) and optional foot orientations, pelvis frame.
#[pyfunction]
#[pyo3(signature = (ankle_pos, side, foot_rotation=None, geometry=None))]
fn leg_ik<'py>(
    py: Python<'py>,
    ankle_pos: &Bound<'py, PyAny>,
    side: &Bound<'py, PyAny>,
    foot_rotation: Option<&Bound<'py, PyAny>>,
    geometry: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let geom = self::geometry(geometry)?;
    let side = parse_side(side)?;
    let (ankles, n, single) = conv::rows(ankle_pos, "ankle_pos", 3)?;
    let rotations = match foot_rotation {
        None => None,
        Some(obj) => {
            let a = conv::array(obj, "foot_rotation")?;
            match a.shape.as_slice() {
                [3, 3] => Some(a.data),
                [m, 3, 3] if !single && *m == n => Some(a.data),
                _ if single => return Err(conv::shape_err("foot_rotation", "(3, 3)", &a.shape)),
                _ => {
                    return Err(conv::shape_err(
                        "foot_rotation",
                        &format!("(3, 3) or ({n}, 3, 3)"),
                        &a.shape,
                    ));
                }
            }
        }
    };
    if single {
        let foot = match &rotations {
            None => Rotation3::identity(),
            Some(r) => {
                let rows: [f64; 9] = std::array::from_fn(|k| r[k]);
                ik::foot_rotation_from_rows("foot_rotation", &rows).map_err(core_err)?
            }
        };
        let q = ik::leg_ik(&geom, side, &Vector3::from_column_slice(&ankles), &foot).map_err(core_err)?;
        return Ok(conv::pyarray1(py, q.to_vec()).into_any());
    }
    let mut joints = vec![0.0; 6 * n];
    run(py, n, || {
        ik::leg_ik_batch(&geom, side, &ankles, rotations.as_deref(), &mut joints)
    })
    .map_err(core_err)?;
    Ok(conv::pyarray2(py, joints, n, 6)?.into_any())
}

/// Ankle (or sole) positions (m) and optionally foot orientations for joint angles (rad).
#[pyfunction]
#[pyo3(signature = (joints, side, geometry=None, point=None, return_rotation=false))]
fn leg_fk<'py>(
    py: Python<'py>,
    joints: &Bound<'py, PyAny>,
    side: &Bound<'py, PyAny>,
    geometry: Option<&Bound<'py, PyAny>>,
    point: Option<&Bound<'py, PyAny>>,
    return_rotation: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let geom = self::geometry(geometry)?;
    let side = parse_side(side)?;
    let point: FootPoint = match point {
        None => FootPoint::Ankle,
        Some(p) => string_arg(p, "point", "\"ankle\" or \"sole\"")?
            .parse()
            .map_err(core_err)?,
    };
    let (q, n, single) = conv::rows(joints, "joints", 6)?;
    if single {
        conv::finite("joints", &q)?; // name `joints[j]`, not the batch's `joints[0, j]`
    }
    let mut positions = vec![0.0; 3 * n];
    let mut rotations = if return_rotation { vec![0.0; 9 * n] } else { Vec::new() };
    let out_rot = return_rotation.then_some(rotations.as_mut_slice());
    run(py, n, || {
        ik::leg_fk_batch(&geom, side, &q, point, &mut positions, out_rot)
    })
    .map_err(core_err)?;
    let pos = if single {
        conv::pyarray1(py, positions).into_any()
    } else {
        conv::pyarray2(py, positions, n, 3)?.into_any()
    };
    if !return_rotation {
        return Ok(pos);
    }
    let rot = if single {
        conv::pyarray2(py, rotations, 3, 3)?.into_any()
    } else {
        conv::pyarray3(py, rotations, [n, 3, 3])?.into_any()
    };
    Ok(PyTuple::new(py, [pos, rot])?.into_any())
}

/// The default (HSR-IX-like) leg geometry as a dict of metres.
#[pyfunction]
fn default_leg_geometry(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let g = LegGeometry::default();
    let d = PyDict::new(py);
    d.set_item("hip_offset_y", g.hip_offset_y)?;
    d.set_item("thigh", g.thigh)?;
    d.set_item("shank", g.shank)?;
    d.set_item("ankle_height", g.ankle_height)?;
    Ok(d)
}

/// Raises `ValueError` if the geometry's lengths are invalid.
#[pyfunction]
fn validate_leg_geometry(geometry: &Bound<'_, PyAny>) -> PyResult<()> {
    self::geometry(Some(geometry)).map(|_| ())
}

/// The OP3 joint limits, (6, 2) rad: lower and upper bound per joint.
#[pyfunction]
fn leg_joint_limits(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let l = LegLimits::default();
    let data = (0..6).flat_map(|i| [l.lower[i], l.upper[i]]).collect();
    Ok(conv::pyarray2(py, data, 6, 2)?.into_any())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(leg_ik, m)?)?;
    m.add_function(wrap_pyfunction!(leg_fk, m)?)?;
    m.add_function(wrap_pyfunction!(default_leg_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(validate_leg_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(leg_joint_limits, m)?)?;
    m.add("LEG_JOINT_NAMES", PyTuple::new(m.py(), JOINT_NAMES)?)?;
    Ok(())
}
