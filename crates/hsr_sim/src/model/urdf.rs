//! URDF -> [`RobotModel`], with the checks that make a model simulable by this crate.
//!
//! Read with urdf-rs; unlike `rapier3d-urdf`, effort and velocity limits and `<dynamics>` are honoured
//! and sensors are found by name. What is required:
//! - a tree of links with one root (the torso/pelvis, whose frame is at the hip-centre height);
//! - the 12 revolute leg joints of [`LEG_JOINT_NAMES`] with finite limits (lower < upper), effort > 0 and
//!   velocity > 0, in the chain the leg IK assumes: per leg hip yaw (+z), hip roll (+x), hip pitch (+y),
//!   knee (+y), ankle pitch (+y), ankle roll (+x) (axes in the pelvis frame at the zero pose), the three
//!   hip axes meeting at (0, +-hip_offset_y, 0), the knee straight below at `thigh`, the ankle axes
//!   meeting straight below the knee at `shank`, both legs alike;
//! - the eight sole sensors of [`SENSOR_NAMES`]: sphere collision elements on the foot (the link moved
//!   by the ankle roll joint), lowest points level with each other, at the corners they are named for;
//! - finite numbers everywhere, masses >= 0, inertias symmetric positive semi-definite with the triangle
//!   inequality, and every moving body with a positive mass and a positive-definite inertia.
//!
//! Every other joint (fixed or not) is held rigid at its zero position: its child link is merged into
//! its parent's body. Mesh collision geometry is refused (primitives only). Visual elements are kept for
//! viewers and checked like the rest: primitive sizes finite and > 0, mesh scales and colours finite.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use urdf_rs::{Geometry, JointType, Robot};

use super::{
    BodySpec, ColliderSpec, ContactClass, HSR9_SERVO, HSR9_URDF, JointSpec, LEG_JOINT_NAMES, LegDims, LinkSpec,
    RobotModel, SENSOR_NAMES, ServoConfig, Shape, VisualGeometry, VisualSpec,
};
use crate::error::{Error, Result};

/// One link's mass properties in its body's frame: mass (kg), centre of mass (m), inertia about it.
type LinkMass = (f64, Vector3<f64>, Matrix3<f64>);

/// Geometric tolerance of the chain checks, m or rad.
const TOL: f64 = 1e-6;

/// Parses and validates URDF text; `source` names it in errors and in [`RobotModel::source`]. Relative
/// mesh paths are looked up in `mesh_dir` (the URDF's folder), not at all if it is `None`.
pub fn from_urdf_str(text: &str, source: &str, mesh_dir: Option<&Path>, servo: &ServoConfig) -> Result<RobotModel> {
    check_nesting(text, MAX_NESTING).map_err(|reason| Error::Read {
        path: source.to_string(),
        reason,
    })?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| Error::Read {
        path: source.to_string(),
        reason: e.to_string(),
    })?;
    let mut model = from_robot(&robot, source, mesh_dir, servo)?;
    model.fingerprint = super::fingerprint::fingerprint(text, servo);
    Ok(model)
}

/// The deepest element nesting a model file may have. A URDF nests 3 levels (robot, link, visual,
/// geometry, box: 5); the XML parser recurses once per level, so a crafted file nested a million deep
/// would overflow the stack: it is refused first.
pub const MAX_NESTING: usize = 64;

/// Checks that no element of the XML `text` is nested deeper than `max` (comments, CDATA, processing
/// instructions and declarations skipped; quoted attribute values may hold `>`).
fn check_nesting(text: &str, max: usize) -> std::result::Result<(), String> {
    let b = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    let skip_to = |from: usize, end: &str| text[from..].find(end).map_or(b.len(), |k| from + k + end.len());
    while let Some(k) = text[i..].find('<') {
        let at = i + k;
        let rest = &text[at..];
        if rest.starts_with("<!--") {
            i = skip_to(at, "-->");
        } else if rest.starts_with("<![CDATA[") {
            i = skip_to(at, "]]>");
        } else if rest.starts_with("<?") {
            i = skip_to(at, "?>");
        } else if rest.starts_with("<!") {
            i = skip_to(at, ">");
        } else {
            // A start, end or empty tag: find its `>` outside quotes.
            let mut j = at + 1;
            let mut quote: Option<u8> = None;
            while j < b.len() {
                match (quote, b[j]) {
                    (None, b'"' | b'\'') => quote = Some(b[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if rest.starts_with("</") {
                depth = depth.saturating_sub(1);
            } else if j < b.len() && b[j - 1] != b'/' {
                depth += 1;
                if depth > max {
                    return Err(format!("elements are nested deeper than {max} levels (a URDF needs 5)"));
                }
            }
            i = (j + 1).min(b.len());
        }
    }
    Ok(())
}

fn pose(p: &urdf_rs::Pose, what: &str) -> Result<Isometry3<f64>> {
    let v = p.xyz.0.iter().chain(p.rpy.0.iter());
    if v.clone().any(|x| !x.is_finite()) {
        return Err(Error::model(what, "origin has a non-finite value"));
    }
    let [r, pi, y] = p.rpy.0;
    Ok(Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(r, pi, y),
    ))
}

fn check_inertia(what: &str, m: f64, i: &Matrix3<f64>) -> Result<()> {
    if !m.is_finite() || m < 0.0 {
        return Err(Error::model(
            format!("{what} mass"),
            format!("{m} must be finite and >= 0"),
        ));
    }
    if i.iter().any(|x| !x.is_finite()) {
        return Err(Error::model(format!("{what} inertia"), "has a non-finite value"));
    }
    let e = i.symmetric_eigen().eigenvalues;
    let scale = e.amax().max(1e-12);
    if e.min() < -1e-9 * scale {
        return Err(Error::model(
            format!("{what} inertia"),
            format!(
                "is not positive semi-definite (eigenvalues {:.3e}, {:.3e}, {:.3e})",
                e[0], e[1], e[2]
            ),
        ));
    }
    let (a, b, c) = (e[0], e[1], e[2]);
    if a + b < c - 1e-9 * scale || a + c < b - 1e-9 * scale || b + c < a - 1e-9 * scale {
        return Err(Error::model(
            format!("{what} inertia"),
            format!("violates the triangle inequality (principal moments {a:.3e}, {b:.3e}, {c:.3e})"),
        ));
    }
    Ok(())
}

fn shape(g: &Geometry, what: &str) -> Result<Shape> {
    let bad = |reason: &str| Err(Error::model(what, reason.to_string()));
    let pos = |x: f64| x.is_finite() && x > 0.0;
    match g {
        Geometry::Box { size } => {
            if !size.0.iter().all(|&s| pos(s)) {
                return bad("box size must be finite and > 0");
            }
            Ok(Shape::Cuboid {
                half_extents: Vector3::new(size[0], size[1], size[2]) / 2.0,
            })
        }
        Geometry::Sphere { radius } if pos(*radius) => Ok(Shape::Ball { radius: *radius }),
        Geometry::Cylinder { radius, length } if pos(*radius) && pos(*length) => Ok(Shape::Cylinder {
            radius: *radius,
            half_length: length / 2.0,
        }),
        Geometry::Capsule { radius, length } if pos(*radius) && pos(*length) => Ok(Shape::Capsule {
            radius: *radius,
            half_length: length / 2.0,
        }),
        Geometry::Mesh { filename, .. } => bad(&format!(
            "mesh collision geometry (`{filename}`) is not supported: use box, sphere, cylinder or capsule"
        )),
        _ => bad("shape dimensions must be finite and > 0"),
    }
}

fn visual(
    v: &urdf_rs::Visual,
    index: usize,
    link: &str,
    materials: &[urdf_rs::Material],
    mesh_dir: Option<&Path>,
) -> Result<VisualSpec> {
    let what = match &v.name {
        Some(n) => format!("visual `{n}` of link `{link}`"),
        None => format!("visual {index} of link `{link}`"),
    };
    let geometry = match &v.geometry {
        Geometry::Mesh { filename, scale } => {
            let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
            if !scale.iter().all(|x| x.is_finite()) {
                return Err(Error::model(what, "mesh scale has a non-finite value"));
            }
            VisualGeometry::Mesh {
                filename: filename.clone(),
                path: find_mesh(filename, mesh_dir),
                scale: Vector3::from(scale),
            }
        }
        g => VisualGeometry::Primitive(shape(g, &what)?),
    };
    let color = v.material.as_ref().and_then(|m| {
        m.color.as_ref().or_else(|| {
            materials
                .iter()
                .find(|g| g.name == m.name)
                .and_then(|g| g.color.as_ref())
        })
    });
    let rgba = color.map(|c| c.rgba.0);
    if rgba.is_some_and(|c| !c.iter().all(|x| x.is_finite())) {
        return Err(Error::model(what, "material colour has a non-finite value"));
    }
    Ok(VisualSpec {
        name: v.name.clone(),
        origin: pose(&v.origin, &what)?,
        geometry,
        rgba,
    })
}

/// The existing file a mesh `filename` names, absolute: a plain or `file://` path, relative ones in `dir`.
/// `package://` and other URLs are not looked up (that needs a ROS package path).
fn find_mesh(filename: &str, dir: Option<&Path>) -> Option<PathBuf> {
    let f = filename.strip_prefix("file://").unwrap_or(filename);
    if f.is_empty() || f.contains("://") {
        return None;
    }
    let p = Path::new(f);
    let p = if p.is_absolute() { p.to_path_buf() } else { dir?.join(p) };
    if p.is_file() { p.canonicalize().ok() } else { None }
}

fn from_robot(robot: &Robot, source: &str, mesh_dir: Option<&Path>, servo: &ServoConfig) -> Result<RobotModel> {
    // Links and the tree.
    let mut link_id: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if link_id.insert(l.name.as_str(), i).is_some() {
            return Err(Error::model(format!("link `{}`", l.name), "is defined twice"));
        }
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    let mut joint_names = HashMap::new();
    for (j, joint) in robot.joints.iter().enumerate() {
        let what = format!("joint `{}`", joint.name);
        if joint_names.insert(joint.name.as_str(), j).is_some() {
            return Err(Error::model(what, "is defined twice"));
        }
        let p = *link_id
            .get(joint.parent.link.as_str())
            .ok_or_else(|| Error::model(&what, format!("parent link `{}` does not exist", joint.parent.link)))?;
        let c = *link_id
            .get(joint.child.link.as_str())
            .ok_or_else(|| Error::model(&what, format!("child link `{}` does not exist", joint.child.link)))?;
        if parent_joint[c].replace(j).is_some() {
            return Err(Error::model(
                what,
                format!("link `{}` has two parent joints", joint.child.link),
            ));
        }
        children[p].push(j);
    }
    let roots: Vec<usize> = (0..robot.links.len()).filter(|&i| parent_joint[i].is_none()).collect();
    if roots.len() != 1 {
        let names: Vec<&str> = roots.iter().map(|&i| robot.links[i].name.as_str()).collect();
        return Err(Error::model(
            "link tree",
            format!("must have exactly one root link, found {names:?}"),
        ));
    }
    for name in LEG_JOINT_NAMES {
        let j = *joint_names
            .get(name)
            .ok_or_else(|| Error::MissingJoint(name.to_string()))?;
        let joint = &robot.joints[j];
        let what = format!("joint `{name}`");
        if joint.joint_type != JointType::Revolute {
            return Err(Error::model(
                what,
                format!("must be revolute, is {:?}", joint.joint_type),
            ));
        }
        let l = &joint.limit;
        if !(l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper) {
            return Err(Error::model(
                what,
                format!("limits [{}, {}] must be finite with lower < upper", l.lower, l.upper),
            ));
        }
        if !(l.effort.is_finite() && l.effort > 0.0) {
            return Err(Error::model(
                what,
                format!(
                    "effort {} must be finite and > 0 (the servo stall torque, N m)",
                    l.effort
                ),
            ));
        }
        if !(l.velocity.is_finite() && l.velocity > 0.0) {
            return Err(Error::model(
                what,
                format!("velocity {} must be finite and > 0 (no-load speed, rad/s)", l.velocity),
            ));
        }
    }
    let actuated = |j: usize| LEG_JOINT_NAMES.iter().position(|&n| n == robot.joints[j].name);

    // Walk the tree from the root: a link starts a body if it is the root or moved by a leg joint,
    // else it is merged into its parent's body.
    let mut bodies: Vec<BodySpec> = Vec::new();
    let mut links: Vec<Option<LinkSpec>> = vec![None; robot.links.len()];
    let mut joints: Vec<Option<JointSpec>> = vec![None; 12];
    let mut masses: Vec<Vec<LinkMass>> = Vec::new();
    let mut stack = vec![(roots[0], None::<usize>)];
    let mut visited = 0;
    while let Some((li, via)) = stack.pop() {
        visited += 1;
        let link = &robot.links[li];
        let (body, offset) = match via {
            None => {
                bodies.push(new_body(&link.name, None, None));
                masses.push(Vec::new());
                (bodies.len() - 1, Isometry3::identity())
            }
            Some(j) => {
                let joint = &robot.joints[j];
                let origin = pose(&joint.origin, &format!("joint `{}`", joint.name))?;
                let parent = links[link_id[joint.parent.link.as_str()]]
                    .as_ref()
                    .expect("parent visited first");
                let (pbody, poffset) = (parent.body, parent.offset);
                match actuated(j) {
                    Some(k) => {
                        let axis = Vector3::new(joint.axis.xyz[0], joint.axis.xyz[1], joint.axis.xyz[2]);
                        if !axis.iter().all(|x| x.is_finite()) || axis.norm() < 1e-9 {
                            return Err(Error::model(
                                format!("joint `{}`", joint.name),
                                "axis must be finite and non-zero",
                            ));
                        }
                        let dynamics = joint.dynamics.as_ref().map(|d| (d.damping, d.friction));
                        if let Some((d, f)) = dynamics
                            && !(d.is_finite() && d >= 0.0 && f.is_finite() && f >= 0.0)
                        {
                            return Err(Error::model(
                                format!("joint `{}` dynamics", joint.name),
                                format!("damping {d} and friction {f} must be finite and >= 0"),
                            ));
                        }
                        bodies.push(new_body(&link.name, Some(pbody), Some(k)));
                        masses.push(Vec::new());
                        let child = bodies.len() - 1;
                        joints[k] = Some(JointSpec {
                            name: joint.name.clone(),
                            parent: pbody,
                            child,
                            origin: poffset * origin,
                            axis: Unit::new_normalize(axis),
                            lower: joint.limit.lower,
                            upper: joint.limit.upper,
                            effort: joint.limit.effort,
                            velocity: joint.limit.velocity,
                            servo: servo.resolve(&joint.name, dynamics),
                        });
                        (child, Isometry3::identity())
                    }
                    None => (pbody, poffset * origin),
                }
            }
        };
        let visuals = (link.visual.iter().enumerate())
            .map(|(vi, v)| visual(v, vi, &link.name, &robot.materials, mesh_dir))
            .collect::<Result<Vec<_>>>()?;
        links[li] = Some(LinkSpec {
            name: link.name.clone(),
            body,
            offset,
            visuals,
        });
        // Mass properties of the link, in its body's frame.
        let what = format!("link `{}`", link.name);
        let inertial = &link.inertial;
        let io = pose(&inertial.origin, &format!("{what} inertial"))?;
        let ii = &inertial.inertia;
        let i_local = Matrix3::new(ii.ixx, ii.ixy, ii.ixz, ii.ixy, ii.iyy, ii.iyz, ii.ixz, ii.iyz, ii.izz);
        check_inertia(&what, inertial.mass.value, &i_local)?;
        let frame = offset * io;
        let r = frame.rotation.to_rotation_matrix();
        masses[body].push((
            inertial.mass.value,
            frame.translation.vector,
            r * i_local * r.transpose(),
        ));
        // Colliders.
        for (ci, col) in link.collision.iter().enumerate() {
            let name = col
                .name
                .clone()
                .unwrap_or_else(|| format!("{}_collision{ci}", link.name));
            let cwhat = format!("collision `{name}` of link `{}`", link.name);
            let shape = shape(&col.geometry, &cwhat)?;
            let cpose = offset * pose(&col.origin, &cwhat)?;
            bodies[body].colliders.push(ColliderSpec {
                name,
                shape,
                pose: cpose,
                class: ContactClass::Body,
            });
        }
        for &j in &children[li] {
            stack.push((link_id[robot.joints[j].child.link.as_str()], Some(j)));
        }
    }
    if visited != robot.links.len() {
        return Err(Error::model(
            "link tree",
            "has a cycle or links unreachable from the root",
        ));
    }
    // Body order: the stack walk pushes parents before children, so indices already respect that.
    let joints: Vec<JointSpec> = joints
        .into_iter()
        .map(|j| j.expect("every leg joint checked above"))
        .collect();
    let links: Vec<LinkSpec> = links.into_iter().map(|l| l.expect("every link visited")).collect();
    for (b, parts) in bodies.iter_mut().zip(&masses) {
        combine_mass(b, parts)?;
    }
    let mut model = RobotModel {
        name: robot.name.clone(),
        source: source.to_string(),
        fingerprint: String::new(),
        bodies,
        joints,
        links,
        sensors: [[(0, 0); 4]; 2],
        feet: [0, 0],
        legs: LegDims {
            hip_offset_y: 0.0,
            thigh: 0.0,
            shank: 0.0,
            ankle_height: 0.0,
        },
    };
    classify_and_check(&mut model)?;
    Ok(model)
}

fn new_body(name: &str, parent: Option<usize>, joint: Option<usize>) -> BodySpec {
    BodySpec {
        name: name.to_string(),
        parent,
        joint,
        mass: 0.0,
        com: Vector3::zeros(),
        inertia: Matrix3::zeros(),
        colliders: Vec::new(),
    }
}

/// Sums link mass properties into the body's (parallel-axis theorem) and checks the result.
fn combine_mass(b: &mut BodySpec, parts: &[LinkMass]) -> Result<()> {
    let m: f64 = parts.iter().map(|p| p.0).sum();
    let what = format!("body of link `{}`", b.name);
    if m <= 0.0 || m.is_nan() {
        return Err(Error::model(what, "has zero mass (a moving body needs mass > 0)"));
    }
    let com = parts.iter().map(|p| p.1 * p.0).sum::<Vector3<f64>>() / m;
    let mut i = Matrix3::zeros();
    for (mi, ci, ii) in parts {
        let d = ci - com;
        i += ii + *mi * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    }
    let e = i.symmetric_eigen().eigenvalues;
    if e.min() <= 1e-12 {
        return Err(Error::model(
            format!("{what} inertia"),
            format!(
                "is not positive definite (principal moments {:.3e}, {:.3e}, {:.3e})",
                e[0], e[1], e[2]
            ),
        ));
    }
    b.mass = m;
    b.com = com;
    b.inertia = i;
    Ok(())
}

/// Finds the sensors and feet, sets contact classes, checks the leg chains against the IK and reads
/// the leg dimensions.
fn classify_and_check(model: &mut RobotModel) -> Result<()> {
    let side_of: Vec<Option<usize>> = (0..model.bodies.len()).map(|b| model.body_leg(b)).collect();
    model.feet = [model.joints[5].child, model.joints[11].child];
    for (b, body) in model.bodies.iter_mut().enumerate() {
        for (c, col) in body.colliders.iter_mut().enumerate() {
            col.class = match side_of[b] {
                Some(s) => ContactClass::Leg(s),
                None => ContactClass::Body,
            };
            for (foot, names) in SENSOR_NAMES.iter().enumerate() {
                if let Some(corner) = names.iter().position(|n| *n == col.name) {
                    col.class = ContactClass::Sensor { foot, corner };
                    let _ = c;
                }
            }
        }
    }
    let q0 = [0.0; 12];
    let poses = model.body_poses(&q0);
    let mut dims = [[0.0; 3]; 2];
    for side in 0..2 {
        let js = &model.joints[side * 6..side * 6 + 6];
        // Chain: each joint's parent body is the previous joint's child body.
        for k in 1..6 {
            if js[k].parent != js[k - 1].child {
                return Err(Error::model(
                    format!("joint `{}`", js[k].name),
                    format!("must be the child of `{}` (the leg chain of the IK)", js[k - 1].name),
                ));
            }
        }
        if js[0].parent != 0 {
            return Err(Error::model(
                format!("joint `{}`", js[0].name),
                "must be attached to the root link",
            ));
        }
        let frames: Vec<Isometry3<f64>> = js.iter().map(|j| poses[j.parent] * j.origin).collect();
        let expected = [
            Vector3::z(),
            Vector3::x(),
            Vector3::y(),
            Vector3::y(),
            Vector3::y(),
            Vector3::x(),
        ];
        for k in 0..6 {
            let a = frames[k].rotation * js[k].axis.into_inner();
            if (a - expected[k]).norm() > TOL {
                return Err(Error::model(
                    format!("joint `{}` axis", js[k].name),
                    format!(
                        "is ({:.4}, {:.4}, {:.4}) in the pelvis frame at the zero pose; the leg IK assumes ({}, {}, {})",
                        a.x, a.y, a.z, expected[k].x, expected[k].y, expected[k].z
                    ),
                ));
            }
        }
        let p: Vec<Vector3<f64>> = frames.iter().map(|f| f.translation.vector).collect();
        let sign = if side == 0 { 1.0 } else { -1.0 };
        let hip = p[0];
        let off = |what: &str, v: Vector3<f64>, reason: &str| -> Result<()> {
            if v.norm() > TOL {
                Err(Error::model(
                    what,
                    format!("{reason} (off by ({:.4}, {:.4}, {:.4}) m)", v.x, v.y, v.z),
                ))
            } else {
                Ok(())
            }
        };
        if sign * hip.y <= 0.0 || hip.x.abs() > TOL || hip.z.abs() > TOL {
            return Err(Error::model(
                format!("joint `{}` origin", js[0].name),
                format!(
                    "is at ({:.4}, {:.4}, {:.4}) of the pelvis frame; the IK assumes (0, {}h, 0) with h > 0",
                    hip.x,
                    hip.y,
                    hip.z,
                    if side == 0 { "+" } else { "-" }
                ),
            ));
        }
        off(
            &format!("joint `{}` origin", js[1].name),
            p[1] - hip,
            "hip axes must meet in one point",
        )?;
        off(
            &format!("joint `{}` origin", js[2].name),
            p[2] - hip,
            "hip axes must meet in one point",
        )?;
        let thigh = hip.z - p[3].z;
        off(
            &format!("joint `{}` origin", js[3].name),
            p[3] - hip + Vector3::z() * thigh,
            "knee must be straight below the hip",
        )?;
        let shank = p[3].z - p[4].z;
        off(
            &format!("joint `{}` origin", js[4].name),
            p[4] - p[3] + Vector3::z() * shank,
            "ankle must be straight below the knee",
        )?;
        off(
            &format!("joint `{}` origin", js[5].name),
            p[5] - p[4],
            "ankle axes must meet in one point",
        )?;
        if !(thigh > 0.0 && shank > 0.0) {
            return Err(Error::model(
                format!("{} leg", ["left", "right"][side]),
                "thigh and shank must point down",
            ));
        }
        dims[side] = [sign * hip.y, thigh, shank];
    }
    if (0..3).any(|k| (dims[0][k] - dims[1][k]).abs() > TOL) {
        return Err(Error::model(
            "legs",
            format!(
                "left {:?} and right {:?} dimensions differ (the IK takes one set)",
                dims[0], dims[1]
            ),
        ));
    }
    // Sensors.
    let mut ankle_heights = Vec::new();
    for (foot, names) in SENSOR_NAMES.iter().enumerate() {
        let ankle = (poses[model.joints[foot * 6 + 5].parent] * model.joints[foot * 6 + 5].origin)
            .translation
            .vector;
        for (corner, name) in names.iter().enumerate() {
            let found: Vec<(usize, usize)> = model
                .bodies
                .iter()
                .enumerate()
                .flat_map(|(b, body)| {
                    body.colliders
                        .iter()
                        .enumerate()
                        .filter(|(_, c)| c.name == *name)
                        .map(move |(c, _)| (b, c))
                })
                .collect();
            let &[(b, c)] = found.as_slice() else {
                if found.is_empty() {
                    return Err(Error::MissingSensor(name.to_string()));
                }
                return Err(Error::model(format!("sensor `{name}`"), "is defined more than once"));
            };
            if b != model.feet[foot] {
                return Err(Error::model(
                    format!("sensor `{name}`"),
                    format!(
                        "must be on the foot (the link moved by `{}`), is on body `{}`",
                        model.joints[foot * 6 + 5].name,
                        model.bodies[b].name
                    ),
                ));
            }
            if !matches!(model.bodies[b].colliders[c].shape, Shape::Ball { .. }) {
                return Err(Error::model(format!("sensor `{name}`"), "must be a sphere"));
            }
            model.sensors[foot][corner] = (b, c);
            ankle_heights.push(ankle.z - model.sensor_point(&poses, foot, corner).z);
        }
        let pt = |k: usize| model.sensor_point(&poses, foot, k);
        let (fl, fr, bl, br) = (pt(0), pt(1), pt(2), pt(3));
        if !(fl.x > bl.x && fr.x > br.x && fl.y > fr.y && bl.y > br.y) {
            return Err(Error::model(
                format!("sensors of the {} foot", ["left", "right"][foot]),
                "are not at the corners they are named for (front = +x, left = +y)",
            ));
        }
    }
    let h = ankle_heights[0];
    if ankle_heights.iter().any(|a| (a - h).abs() > 1e-4) || h <= 0.0 || h.is_nan() {
        return Err(Error::model(
            "sole sensors",
            format!("lowest points must be level and below the ankle (ankle heights {ankle_heights:?} m)"),
        ));
    }
    model.legs = LegDims {
        hip_offset_y: dims[0][0],
        thigh: dims[0][1],
        shank: dims[0][2],
        ankle_height: h,
    };
    Ok(())
}

impl RobotModel {
    /// The built-in HSR-IX-like humanoid with its servo config.
    pub fn hsr9() -> Self {
        // The embedded model is checked by the tests; failing here would be a build defect.
        let servo = ServoConfig::from_json(HSR9_SERVO, "assets/hsr9/servo.json").expect("built-in servo.json is valid");
        from_urdf_str(HSR9_URDF, "builtin:hsr9", None, &servo).expect("built-in hsr9.urdf is valid")
    }

    /// Loads a URDF file. The servo config is `servo` if given, else a `servo.json` next to the URDF
    /// if there is one, else the built-in model's.
    pub fn from_urdf_file(path: &std::path::Path, servo: Option<&ServoConfig>) -> crate::Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| crate::Error::file(path, &e))?;
        let config = match servo {
            Some(s) => s.clone(),
            None => {
                let next_to = path.with_file_name("servo.json");
                if next_to.is_file() {
                    ServoConfig::from_file(&next_to)?
                } else {
                    ServoConfig::from_json(HSR9_SERVO, "assets/hsr9/servo.json")?
                }
            }
        };
        from_urdf_str(&text, &path.display().to_string(), path.parent(), &config)
    }

    /// Parses URDF text; `source` names it in errors. The servo config is `servo` if given, else the
    /// built-in model's. Relative mesh paths are not looked up (there is no folder to look in).
    pub fn from_urdf_str(text: &str, source: &str, servo: Option<&ServoConfig>) -> crate::Result<Self> {
        match servo {
            Some(s) => from_urdf_str(text, source, None, s),
            None => from_urdf_str(
                text,
                source,
                None,
                &ServoConfig::from_json(HSR9_SERVO, "assets/hsr9/servo.json")?,
            ),
        }
    }
}
