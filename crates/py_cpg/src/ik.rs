//! Bindings of `cpg_core::ik`: closed-form leg IK and FK, one target `(3,)` or a batch `(n, 3)` per call;
//! batches loop in Rust with the GIL released.

use cpg_core::ik::{self, FootPoint, JOINT_NAMES, LegGeometry, LegLimits, Rotation3, Side, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::conv::{self, arg};
use crate::errors::core_err;

/// Batches at least this long run with the GIL released; shorter ones finish in microseconds anyway.
const DETACH_ROWS: usize = 64;

/// Link lengths of one leg, metres (both legs are the same). Defaults: the HSR-IX-like (OP3) leg
/// (hip_offset_y 0.035, thigh 0.110, shank 0.110, ankle_height 0.0305).
///
/// Validated on construction: lengths must be finite, `thigh` and `shank` > 0, the others >= 0.
///
/// Attributes:
///     hip_offset_y: lateral distance of each hip joint centre from the pelvis origin, m.
///     thigh: hip joint centre to knee axis, m.
///     shank: knee axis to ankle joint centre, m.
///     ankle_height: ankle joint centre to sole, m.
#[pyclass(name = "LegGeometry", module = "cpgwalk._core", frozen, eq)]
#[derive(PartialEq)]
pub struct PyLegGeometry(LegGeometry);

#[pymethods]
impl PyLegGeometry {
    #[new]
    #[pyo3(signature = (hip_offset_y = LegGeometry::default().hip_offset_y, thigh = LegGeometry::default().thigh,
        shank = LegGeometry::default().shank, ankle_height = LegGeometry::default().ankle_height))]
    fn new(
        #[pyo3(from_py_with = arg)] hip_offset_y: f64,
        #[pyo3(from_py_with = arg)] thigh: f64,
        #[pyo3(from_py_with = arg)] shank: f64,
        #[pyo3(from_py_with = arg)] ankle_height: f64,
    ) -> PyResult<Self> {
        let g = LegGeometry {
            hip_offset_y,
            thigh,
            shank,
            ankle_height,
        };
        g.validate().map_err(core_err)?;
        Ok(PyLegGeometry(g))
    }

    /// Lateral distance of each hip joint centre from the pelvis origin, m.
    #[getter]
    fn hip_offset_y(&self) -> f64 {
        self.0.hip_offset_y
    }

    /// Hip joint centre to knee axis, m.
    #[getter]
    fn thigh(&self) -> f64 {
        self.0.thigh
    }

    /// Knee axis to ankle joint centre, m.
    #[getter]
    fn shank(&self) -> f64 {
        self.0.shank
    }

    /// Ankle joint centre to sole, m.
    #[getter]
    fn ankle_height(&self) -> f64 {
        self.0.ankle_height
    }

    fn __repr__(&self) -> String {
        let g = &self.0;
        format!(
            "LegGeometry(hip_offset_y={:?}, thigh={:?}, shank={:?}, ankle_height={:?})",
            g.hip_offset_y, g.thigh, g.shank, g.ankle_height
        )
    }
}

/// The leg of a `geometry` argument: a `LegGeometry` (validated when built), or the default leg for `None`.
fn geometry(obj: Option<&Bound<'_, PyAny>>) -> PyResult<LegGeometry> {
    match obj {
        None => Ok(LegGeometry::default()),
        Some(obj) => obj.cast::<PyLegGeometry>().map(|g| g.get().0).map_err(|_| {
            crate::errors::wrong_type(format!(
                "`geometry` must be a cpgwalk.LegGeometry or None, got {}",
                type_name(obj)
            ))
        }),
    }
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

/// Joint angles that place the ankle joint centre at `ankle_pos` with the foot at `foot_rotation`: the
/// knee-forward solution, whatever the servo limits (compare with `leg_joint_limits()`); batches release
/// the GIL.
///
/// Args:
///     ankle_pos: (3,) or (n, 3) ankle joint centre in the pelvis frame, m.
///     side: "left" or "right" ("l"/"r", any case).
///     foot_rotation: foot (sole) orientation in the pelvis frame, (3, 3) for every target or (n, 3, 3) one
///         per target; None = level, toes forward. Must be a rotation matrix within 1e-6; it is projected
///         onto the nearest rotation.
///     geometry: a `LegGeometry`; None = `LegGeometry()`.
///
/// Returns:
///     (6,) or (n, 6) joint angles, rad, in `LEG_JOINT_NAMES` order.
///
/// Raises:
///     UnreachableError: a target farther from the hip joint centre than thigh + shank or closer than
///         |thigh - shank|; the message names the side and, for (n, 3) input, the row.
///     InvalidParameterError: wrong shapes, NaN/inf, a non-rotation `foot_rotation`, an unknown `side`.
///     ParameterTypeError: arguments that are not numeric arrays, strings or a `LegGeometry`.
#[pyfunction]
#[pyo3(signature = (ankle_pos, side, *, foot_rotation = None, geometry = None))]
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

/// Forward kinematics: where the ankle joint centre (or the sole point) is for the given joint angles.
///
/// Args:
///     joints: (6,) or (n, 6) joint angles, rad, in `LEG_JOINT_NAMES` order.
///     side: "left" or "right" ("l"/"r", any case).
///     geometry: a `LegGeometry`; None = `LegGeometry()`.
///     point: "ankle" [default] for the ankle joint centre (what `leg_ik` places), "sole" for the point
///         `ankle_height` below it along the foot's -z axis.
///     return_rotation: also return the foot orientation.
///
/// Returns:
///     (3,) or (n, 3) positions in the pelvis frame, m; with `return_rotation` a tuple (positions,
///     rotations) with rotations (3, 3) or (n, 3, 3), the foot frame's axes as columns.
///
/// Raises:
///     InvalidParameterError: wrong shapes, NaN/inf, an unknown `side` or `point`.
///     ParameterTypeError: arguments that are not numeric arrays, strings or a `LegGeometry`.
#[pyfunction]
#[pyo3(signature = (joints, side, *, geometry = None, point = None, return_rotation = false))]
fn leg_fk<'py>(
    py: Python<'py>,
    joints: &Bound<'py, PyAny>,
    side: &Bound<'py, PyAny>,
    geometry: Option<&Bound<'py, PyAny>>,
    point: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = arg)] return_rotation: bool,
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

/// The ROBOTIS OP3 joint limits used for the HSR-IX-like model, the same for both legs: hip yaw ±81°,
/// hip roll ±54°, hip pitch ±72°, knee 0..126°, ankle pitch ±81°, ankle roll ±81°.
///
/// Returns:
///     (6, 2) lower and upper bound per joint, rad, in `LEG_JOINT_NAMES` order.
#[pyfunction]
fn leg_joint_limits(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let l = LegLimits::default();
    let data = (0..6).flat_map(|i| [l.lower[i], l.upper[i]]).collect();
    Ok(conv::pyarray2(py, data, 6, 2)?.into_any())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(leg_ik, m)?)?;
    m.add_function(wrap_pyfunction!(leg_fk, m)?)?;
    m.add_class::<PyLegGeometry>()?;
    m.add_function(wrap_pyfunction!(leg_joint_limits, m)?)?;
    m.add("LEG_JOINT_NAMES", PyTuple::new(m.py(), JOINT_NAMES)?)?;
    Ok(())
}
