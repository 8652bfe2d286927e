//! The robot as the simulation needs it: rigid bodies (URDF links merged across fixed joints), the 12
//! actuated leg joints with their servo parameters, the colliders with their contact class, and the
//! eight sole sensors; and, for viewers, each link's visual elements.
//!
//! [`RobotModel::hsr9`] is the built-in HSR-IX-like humanoid (`assets/hsr9/hsr9.urdf` with
//! `assets/hsr9/servo.json`, embedded in the binary); [`RobotModel::from_urdf_file`] loads a user's URDF
//! with the same joint and sensor names (see [`urdf`] for what is checked).

mod fingerprint;
mod names;
pub mod servo;
pub mod urdf;

use std::path::PathBuf;

use nalgebra::{Isometry3, Matrix3, Unit, UnitQuaternion, Vector3};

pub use fingerprint::fingerprint;
pub use names::{LEG_JOINT_NAMES, SENSOR_NAMES};
pub use servo::{ServoConfig, ServoParams, TorqueModel};

/// The built-in model's URDF text (`assets/hsr9/hsr9.urdf`).
pub const HSR9_URDF: &str = include_str!("../../../../assets/hsr9/hsr9.urdf");
/// The built-in model's servo config (`assets/hsr9/servo.json`).
pub const HSR9_SERVO: &str = include_str!("../../../../assets/hsr9/servo.json");

/// A collision shape, in the collider's own frame (cylinders and capsules along z, as in URDF).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box with the given half extents, m.
    Cuboid {
        /// Half extents along x, y, z, m.
        half_extents: Vector3<f64>,
    },
    /// A sphere, m.
    Ball {
        /// Radius, m.
        radius: f64,
    },
    /// A cylinder along z, m.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half length, m.
        half_length: f64,
    },
    /// A capsule along z (cylinder part of length 2 half_length), m.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Half length of the cylinder part, m.
        half_length: f64,
    },
}

/// Which contacts a collider takes part in (the world turns this into collision groups).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactClass {
    /// A sole force sensor: touches the ground only; `foot` 0 left 1 right, `corner` in
    /// front-left, front-right, back-left, back-right order.
    Sensor {
        /// 0 left, 1 right.
        foot: usize,
        /// 0 FL, 1 FR, 2 BL, 3 BR.
        corner: usize,
    },
    /// A part of one leg (0 left, 1 right): touches the ground and the other leg.
    Leg(usize),
    /// Torso, head, arms: touch the ground only.
    Body,
}

/// A collider attached to a body.
#[derive(Debug, Clone, PartialEq)]
pub struct ColliderSpec {
    /// The URDF collision element's name (or `<link>_collision<i>` if it has none).
    pub name: String,
    /// The shape.
    pub shape: Shape,
    /// The collider's pose in its body's frame.
    pub pose: Isometry3<f64>,
    /// Its contact class.
    pub class: ContactClass,
}

/// One rigid body of the simulation: a URDF link with every link attached to it by fixed (or locked)
/// joints.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec {
    /// The name of the URDF link whose frame is the body frame.
    pub name: String,
    /// The parent body (`None` for the root, the torso/pelvis).
    pub parent: Option<usize>,
    /// The actuated joint that moves this body relative to its parent (index into
    /// [`RobotModel::joints`]).
    pub joint: Option<usize>,
    /// Total mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body-frame axes, kg m^2.
    pub inertia: Matrix3<f64>,
    /// Colliders.
    pub colliders: Vec<ColliderSpec>,
}

/// One actuated revolute joint and its servo.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Name (one of [`LEG_JOINT_NAMES`]).
    pub name: String,
    /// Parent body index.
    pub parent: usize,
    /// Child body index.
    pub child: usize,
    /// The joint frame in the parent body's frame; the child body frame is `origin * rotation(axis, q)`.
    pub origin: Isometry3<f64>,
    /// The rotation axis in the joint frame (unit).
    pub axis: Unit<Vector3<f64>>,
    /// Lower angle limit, rad.
    pub lower: f64,
    /// Upper angle limit, rad.
    pub upper: f64,
    /// Servo stall torque (URDF `effort`), N m.
    pub effort: f64,
    /// Servo no-load speed (URDF `velocity`), rad/s.
    pub velocity: f64,
    /// Servo parameters (gains, armature, damping, friction, torque model).
    pub servo: ServoParams,
}

/// A URDF link: where its frame sits in its body.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSpec {
    /// The URDF link name.
    pub name: String,
    /// The body it belongs to.
    pub body: usize,
    /// The link frame in the body frame.
    pub offset: Isometry3<f64>,
    /// Its `<visual>` elements, in URDF order.
    pub visuals: Vec<VisualSpec>,
}

/// A `<visual>` element: not simulated, kept so a viewer draws what the simulation loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct VisualSpec {
    /// The element's name, if it has one.
    pub name: Option<String>,
    /// The geometry, in the visual's own frame.
    pub geometry: VisualGeometry,
    /// The visual's frame in the link frame.
    pub origin: Isometry3<f64>,
    /// Colour, RGBA in [0, 1] as written: the element's material colour, else that of the top-level
    /// material it names; `None` if neither gives one.
    pub rgba: Option<[f64; 4]>,
}

/// A visual's geometry.
#[derive(Debug, Clone, PartialEq)]
pub enum VisualGeometry {
    /// A box, sphere, cylinder or capsule.
    Primitive(Shape),
    /// A mesh file.
    Mesh {
        /// The `filename` attribute as written.
        filename: String,
        /// The file it names, absolute, if it is a plain or `file://` path that exists (relative paths
        /// are relative to the URDF's folder); `None` for `package://` URLs and missing files.
        path: Option<PathBuf>,
        /// The `scale` attribute (1 1 1 if absent).
        scale: Vector3<f64>,
    },
}

/// A sole sensor as a viewer draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct SoleSensor {
    /// Its collision element's name (see [`SENSOR_NAMES`]).
    pub name: String,
    /// 0 left, 1 right.
    pub foot: usize,
    /// 0 FL, 1 FR, 2 BL, 3 BR.
    pub corner: usize,
    /// The foot link (the link whose frame is the foot body's).
    pub link: String,
    /// The sphere's centre in the foot link frame, m.
    pub position: Vector3<f64>,
    /// The sphere's radius, m.
    pub radius: f64,
}

impl SoleSensor {
    /// Where the sphere touches level ground with the sole flat: its centre minus the radius along the
    /// foot link's z, in the foot link frame, m.
    pub fn contact_point(&self) -> Vector3<f64> {
        self.position - Vector3::z() * self.radius
    }
}

/// The leg dimensions the IK needs, read from the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegDims {
    /// Lateral offset of each hip-axes intersection from the pelvis origin, m.
    pub hip_offset_y: f64,
    /// Hip pitch axis to knee axis, m.
    pub thigh: f64,
    /// Knee axis to ankle pitch axis, m.
    pub shank: f64,
    /// Ankle axes to the sole plane (the sensors' lowest points), m.
    pub ankle_height: f64,
}

impl LegDims {
    /// Joint angles (rad, [`LEG_JOINT_NAMES`] order) of the symmetric crouch with each ankle straight
    /// below its hip at depth `zc` (m) and the feet level: the nominal standing posture.
    /// `name` is the caller's name of the height, for the error.
    pub fn crouch(&self, zc: f64, name: &str) -> crate::Result<[f64; 12]> {
        let (t, s) = (self.thigh, self.shank);
        if !(zc.is_finite() && zc > (t - s).abs() && zc <= t + s) {
            return Err(crate::Error::invalid(
                name,
                zc,
                format!("must be in ({:.4}, {:.4}] m (the leg's reach)", (t - s).abs(), t + s),
            ));
        }
        let knee = std::f64::consts::PI - ((t * t + s * s - zc * zc) / (2.0 * t * s)).clamp(-1.0, 1.0).acos();
        let alpha = ((t * t + zc * zc - s * s) / (2.0 * t * zc)).clamp(-1.0, 1.0).acos();
        let leg = [0.0, 0.0, -alpha, knee, alpha - knee, 0.0];
        Ok(std::array::from_fn(|k| leg[k % 6]))
    }
}

/// A validated robot model.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    /// The URDF robot name.
    pub name: String,
    /// Where it came from: a file path, or `builtin:hsr9`.
    pub source: String,
    /// The [`fingerprint`] of the URDF text and servo config it was loaded from.
    pub fingerprint: String,
    /// Rigid bodies, parents before children; body 0 is the root (torso/pelvis).
    pub bodies: Vec<BodySpec>,
    /// The 12 actuated leg joints, in [`LEG_JOINT_NAMES`] order.
    pub joints: Vec<JointSpec>,
    /// Every URDF link, in URDF order.
    pub links: Vec<LinkSpec>,
    /// `(body, collider index)` of each sole sensor, `[foot][corner]`.
    pub sensors: [[(usize, usize); 4]; 2],
    /// The foot bodies (children of the ankle roll joints), left and right.
    pub feet: [usize; 2],
    /// Leg dimensions.
    pub legs: LegDims,
}

impl RobotModel {
    /// The leg a body belongs to (0 left, 1 right: the bodies below a hip yaw joint); `None` for the
    /// torso's.
    pub fn body_leg(&self, body: usize) -> Option<usize> {
        let mut b = body;
        loop {
            match (self.bodies[b].parent, self.bodies[b].joint) {
                (Some(_), Some(j)) if j % 6 == 0 => return Some(j / 6),
                (Some(p), _) => b = p,
                _ => return None,
            }
        }
    }

    /// The eight sole sensors, `[foot][corner]` order flattened (left FL, FR, BL, BR, then right).
    pub fn sole_sensors(&self) -> Vec<SoleSensor> {
        (0..2)
            .flat_map(|foot| (0..4).map(move |corner| (foot, corner)))
            .map(|(foot, corner)| {
                let (b, c) = self.sensors[foot][corner];
                let col = &self.bodies[b].colliders[c];
                SoleSensor {
                    name: col.name.clone(),
                    foot,
                    corner,
                    link: self.bodies[b].name.clone(),
                    position: col.pose.translation.vector,
                    radius: match col.shape {
                        Shape::Ball { radius } => radius,
                        _ => 0.0,
                    },
                }
            })
            .collect()
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// Body poses in the root frame for joint angles `q` (rad, [`LEG_JOINT_NAMES`] order).
    pub fn body_poses(&self, q: &[f64; 12]) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.bodies.len()];
        for (i, b) in self.bodies.iter().enumerate() {
            if let (Some(p), Some(j)) = (b.parent, b.joint) {
                let js = &self.joints[j];
                poses[i] = poses[p] * js.origin * UnitQuaternion::from_axis_angle(&js.axis, q[j]);
            }
        }
        poses
    }

    /// Every URDF link's pose given the body poses.
    pub fn link_poses(&self, body_poses: &[Isometry3<f64>]) -> Vec<Isometry3<f64>> {
        self.links.iter().map(|l| body_poses[l.body] * l.offset).collect()
    }

    /// The world position of a sole sensor's lowest point (its contact point on level ground), given
    /// the body poses.
    pub fn sensor_point(&self, body_poses: &[Isometry3<f64>], foot: usize, corner: usize) -> Vector3<f64> {
        let (b, c) = self.sensors[foot][corner];
        let col = &self.bodies[b].colliders[c];
        let r = match col.shape {
            Shape::Ball { radius } => radius,
            _ => 0.0,
        };
        (body_poses[b] * col.pose).translation.vector - Vector3::z() * r
    }

    /// Centre of mass of the whole robot in the frame of `body_poses`, m.
    pub fn com(&self, body_poses: &[Isometry3<f64>]) -> Vector3<f64> {
        let m = self.total_mass();
        self.bodies
            .iter()
            .zip(body_poses)
            .map(|(b, p)| (p * nalgebra::Point3::from(b.com)).coords * b.mass)
            .sum::<Vector3<f64>>()
            / m
    }
}
