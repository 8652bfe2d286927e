//! The physics world: the only module that speaks rapier.
//!
//! The robot is one rapier multibody (reduced coordinates, a free 6-DOF root, or a fixed root for the
//! torso-held-in-the-air test mode) with one revolute joint per actuated leg joint. Each servo is the
//! joint's motor in `MotorModel::ForceBased` (stiffness kp in N m/rad and damping kd in N m s/rad, solved
//! implicitly), its max force the torque limit of the [`TorqueModel`] (updated every physics step from
//! the joint speed), plus the multibody's per-DOF armature, viscous damping and dry friction. The ground
//! is a half-space at z = 0. Collision groups: the sole sensors touch the ground only; leg parts touch
//! the ground and the other leg; the torso, head and arms touch the ground only; links of one leg never
//! touch each other or the torso. A sole sensor's force is the sum of the normal impulses of its
//! contact manifolds divided by dt, in newtons.
//!
//! The rest of the crate uses nalgebra types; the glam types of rapier stay in this file.

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

use crate::error::{Error, Result, ensure_non_negative, ensure_positive};
use crate::model::{ContactClass, RobotModel, Shape, TorqueModel};
use crate::terrain::Terrain;

/// How the servos' position loops are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ServoSolver {
    /// Every servo is a rapier joint motor (`ForceBased`): one constraint row per joint and step, its
    /// impulse bounded by the torque limit. Exact for the servo model at any load.
    #[default]
    Motor,
    /// A servo whose torque limit cannot bind during the step (|kp (q* - q) - kd qdot| at the start of the
    /// step, below [`IMPLICIT_TORQUE_MARGIN`] times the limit) is an implicit joint spring in the
    /// multibody's mass matrix (stiffness kp, rest q*, kd added to the joint damping: backward Euler, no
    /// constraint row); the others stay motors with the torque limit. [`World::torque_limited_steps`]
    /// counts the joint-steps that needed the limit.
    Implicit,
}

impl ServoSolver {
    /// `"motor"` or `"implicit"`.
    pub fn as_str(self) -> &'static str {
        match self {
            ServoSolver::Motor => "motor",
            ServoSolver::Implicit => "implicit",
        }
    }
}

impl std::str::FromStr for ServoSolver {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        match s {
            "motor" => Ok(ServoSolver::Motor),
            "implicit" => Ok(ServoSolver::Implicit),
            _ => Err(Error::invalid(
                "servo_solver",
                format!("{s:?}"),
                "must be \"motor\" or \"implicit\"",
            )),
        }
    }
}

/// Share of the torque limit below which [`ServoSolver::Implicit`] solves a servo as a spring: the torque
/// can grow during a step (the spring pulls harder as the joint lags), so the limit is left some room.
pub const IMPLICIT_TORQUE_MARGIN: f64 = 0.9;

/// Which colliders take part in contacts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Collisions {
    /// Every collider of the model (torso, arms and every leg link against the ground, the legs
    /// against each other).
    #[default]
    All,
    /// Only the feet: the sole sensors and the foot boxes against the ground, the two feet against each
    /// other. The rest of the body can only reach the ground in a fall, which ends an episode first.
    Feet,
}

impl Collisions {
    /// `"all"` or `"feet"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Collisions::All => "all",
            Collisions::Feet => "feet",
        }
    }
}

impl std::str::FromStr for Collisions {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        match s {
            "all" => Ok(Collisions::All),
            "feet" => Ok(Collisions::Feet),
            _ => Err(Error::invalid(
                "collisions",
                format!("{s:?}"),
                "must be \"all\" or \"feet\"",
            )),
        }
    }
}

/// Physics settings of a [`World`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldParams {
    /// Physics time step, s.
    pub dt: f64,
    /// rapier solver iterations (substeps) per step.
    pub solver_iterations: usize,
    /// rapier's internal stabilization (position-correction) iterations per solver iteration (its
    /// default is 1; 0 skips the pass).
    pub stabilization_iterations: usize,
    /// Ground friction coefficient (the sensors' and feet's coefficient is set equal; the pair uses it).
    pub ground_friction: f64,
    /// Gravity, m/s^2 (pointing -z).
    pub gravity: f64,
    /// Hold the torso fixed where it is placed (a test mode: the legs swing in the air).
    pub fixed_base: bool,
    /// How the servos are solved.
    pub servo_solver: ServoSolver,
    /// Which colliders take part in contacts.
    pub collisions: Collisions,
    /// Ground slope, rad: `[pitch, roll]`, pitch > 0 uphill along +x, roll > 0 rising towards +y. The world
    /// frame stays the ground's (z is the ground normal) and gravity tilts instead: on an infinite plane
    /// the two are the same physics, and every position the episode measures stays along the ground.
    pub slope: [f64; 2],
    /// A payload on the torso, kg: a point mass at the torso's centre of mass.
    pub payload: f64,
    /// Natural frequency of the ground contact's position correction, Hz: rapier's softness of a contact
    /// with a fixed body (`static_contact_softness`, damping ratio 10), which sets how fast a sole that
    /// sinks into the ground is pushed back out. rapier's default is 60 Hz; lower is softer.
    pub ground_contact_frequency: f64,
}

impl Default for WorldParams {
    fn default() -> Self {
        WorldParams {
            dt: 0.001,
            solver_iterations: 1,
            stabilization_iterations: 1,
            ground_friction: 1.0,
            gravity: 9.81,
            fixed_base: false,
            servo_solver: ServoSolver::Motor,
            collisions: Collisions::All,
            slope: [0.0, 0.0],
            payload: 0.0,
            ground_contact_frequency: DEFAULT_GROUND_CONTACT_FREQUENCY,
        }
    }
}

/// rapier's natural frequency of a contact with a fixed body, Hz (`SpringCoefficients::contact_static_defaults`).
pub const DEFAULT_GROUND_CONTACT_FREQUENCY: f64 = 60.0;

/// The range of [`WorldParams::ground_contact_frequency`], Hz: from a sole that sinks centimetres to one
/// corrected within a few physics steps at 1 ms.
pub const GROUND_CONTACT_FREQUENCY_RANGE: (f64, f64) = (5.0, 500.0);

/// The steepest ground slope, rad (30 degrees: far beyond what a small humanoid walks up).
pub const MAX_SLOPE: f64 = std::f64::consts::FRAC_PI_6;

/// The heaviest payload, kg (twice the robot's 3.9 kg).
pub const MAX_PAYLOAD: f64 = 8.0;

impl WorldParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        ensure_positive("dt", self.dt)?;
        if !(MIN_DT..=0.05).contains(&self.dt) {
            return Err(crate::Error::invalid(
                "dt",
                self.dt,
                format!("must be in [{MIN_DT}, 0.05] s"),
            ));
        }
        if !(1..=64).contains(&self.solver_iterations) {
            return Err(crate::Error::invalid(
                "solver_iterations",
                self.solver_iterations,
                "must be in 1..=64",
            ));
        }
        if self.stabilization_iterations > 16 {
            return Err(crate::Error::invalid(
                "stabilization_iterations",
                self.stabilization_iterations,
                "must be in 0..=16",
            ));
        }
        ensure_non_negative("ground_friction", self.ground_friction)?;
        ensure_non_negative("gravity", self.gravity)?;
        for (name, a) in ["slope_pitch", "slope_roll"].into_iter().zip(self.slope) {
            if a.is_nan() || a.abs() > MAX_SLOPE {
                return Err(crate::Error::invalid(
                    name,
                    a,
                    format!("must be within +-{MAX_SLOPE} rad"),
                ));
            }
        }
        if !(0.0..=MAX_PAYLOAD).contains(&self.payload) {
            return Err(crate::Error::invalid(
                "payload",
                self.payload,
                format!("must be in [0, {MAX_PAYLOAD}] kg"),
            ));
        }
        let (lo, hi) = GROUND_CONTACT_FREQUENCY_RANGE;
        if !(lo..=hi).contains(&self.ground_contact_frequency) {
            return Err(crate::Error::invalid(
                "contact_frequency",
                self.ground_contact_frequency,
                format!("must be in [{lo}, {hi}] Hz"),
            ));
        }
        Ok(())
    }

    /// The direction "up" against gravity, in the world (ground) frame: z tilted by the slope.
    pub fn up(&self) -> Vector3<f64> {
        self.ground_rotation().inverse() * Vector3::z()
    }

    /// The rotation from the ground frame to a level frame (pitch about -y, then roll about x).
    pub fn ground_rotation(&self) -> UnitQuaternion<f64> {
        let [pitch, roll] = self.slope;
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -pitch)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll)
    }
}

/// The smallest physics step, s: a hundred times finer than the `accurate` profile's, and a bound on the
/// steps a simulated second can take.
pub const MIN_DT: f64 = 1e-5;

/// Index of a revolute joint's angle in rapier's spatial DOF layout (3 linear, then 3 angular).
const ANG_X_DOF: usize = 3;

const G_GROUND: Group = Group::GROUP_1;
const G_SENSOR: Group = Group::GROUP_2;
const G_BODY: Group = Group::GROUP_3;
const G_LEG: [Group; 2] = [Group::GROUP_4, Group::GROUP_5];

fn groups(class: ContactClass) -> InteractionGroups {
    let (member, filter) = match class {
        ContactClass::Sensor { .. } => (G_SENSOR, G_GROUND),
        ContactClass::Body => (G_BODY, G_GROUND),
        ContactClass::Leg(s) => (G_LEG[s], G_GROUND | G_LEG[1 - s]),
    };
    InteractionGroups::new(member, filter, InteractionTestMode::And)
}

fn to_pose(p: &Isometry3<f64>) -> Pose {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    Pose::from_parts(Vector::new(t.x, t.y, t.z), Rotation::from_xyzw(q.i, q.j, q.k, q.w))
}

fn from_pose(p: &Pose) -> Isometry3<f64> {
    let t = p.translation;
    let q = p.rotation;
    Isometry3::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::new_unchecked(Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

fn to_vec(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn from_vec(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn to_mat(m: &Matrix3<f64>) -> Matrix {
    Matrix::from_cols(
        Vector::new(m[(0, 0)], m[(1, 0)], m[(2, 0)]),
        Vector::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
        Vector::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
    )
}

/// One servo's constants, copied from the model.
#[derive(Debug, Clone, Copy)]
struct Servo {
    kp: f64,
    kd: f64,
    effort: f64,
    velocity: f64,
    model: TorqueModel,
    /// Joint limits, rad.
    lower: f64,
    upper: f64,
    /// The joint's viscous damping (the multibody's per-DOF damping), N m s/rad.
    damping: f64,
}

/// A rapier world holding one robot and the ground.
pub struct World {
    pw: PhysicsWorld,
    bodies: Vec<RigidBodyHandle>,
    multibody: MultibodyIndex,
    /// Multibody link id of each model body.
    link_of_body: Vec<usize>,
    /// Multibody link id moved by each actuated joint.
    link_of_joint: [usize; 12],
    servos: [Servo; 12],
    sensors: [[ColliderHandle; 4]; 2],
    ground: ColliderHandle,
    /// Multibody DOF (assembly id) of each actuated joint.
    dof_of_joint: [usize; 12],
    servo_solver: ServoSolver,
    targets: [f64; 12],
    steps: u64,
    limited_steps: u64,
    /// Positive and absolute mechanical work of the servos so far, J ([`World::servo_work`]).
    servo_work: [f64; 2],
}

impl World {
    /// Builds the world with the robot's root (pelvis) at `root_pose` and joint angles `q0` (rad); the
    /// servo targets start at `q0`.
    pub fn new(model: &RobotModel, params: &WorldParams, root_pose: &Isometry3<f64>, q0: &[f64; 12]) -> Result<Self> {
        Self::with_terrain(model, params, root_pose, q0, None)
    }

    /// [`Self::new`] on `terrain` instead of the flat ground (`None`: flat).
    pub fn with_terrain(
        model: &RobotModel,
        params: &WorldParams,
        root_pose: &Isometry3<f64>,
        q0: &[f64; 12],
        terrain: Option<&Terrain>,
    ) -> Result<Self> {
        params.validate()?;
        cpg_core::error::ensure_all_finite("q0", q0)?;
        let mut pw = PhysicsWorld::new();
        pw.gravity = to_vec(&(-params.gravity * params.up()));
        let ip = &mut pw.integration_parameters;
        ip.dt = params.dt;
        ip.num_solver_iterations = params.solver_iterations;
        ip.num_internal_stabilization_iterations = params.stabilization_iterations;
        // A sensor ball is 4 mm: contact reuse across steps within 5 cm of drift would keep stale points.
        ip.contact_recycling = false;
        // Speculative contacts within this distance: 2 mm plus 0.5 m/s of approach in one step. rapier's
        // default (2 cm) made the foot boxes (4 mm above the ground) and the two feet (5 mm apart) generate contact constraints
        // every step, at 12 % of the step cost.
        ip.normalized_prediction_distance = 0.002 + params.dt * 0.5;
        ip.static_contact_softness.natural_frequency = params.ground_contact_frequency;

        let ground_body = pw.bodies.insert(RigidBodyBuilder::fixed());
        let ground_shape = match terrain {
            None => ColliderBuilder::halfspace(nalgebra::Unit::new_unchecked(Vector::Z)),
            Some(t) => {
                // parry's height field is y-up over its x-z plane, centred on its origin, rows along z:
                // the cyclic rotation (x, y, z) -> (y, z, x) puts its rows along world x, its columns
                // along world y and its heights along world z, so its vertex (i, j) is terrain (ix, iy).
                let (sx, sy) = ((t.nx - 1) as f64 * t.cell, (t.ny - 1) as f64 * t.cell);
                let heights = rapier3d_f64::geometry::Array2::new(t.nx, t.ny, t.heights.clone());
                let r = UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
                    Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
                ));
                let centre = Translation3::new(t.origin[0] + 0.5 * sx, t.origin[1] + 0.5 * sy, 0.0);
                ColliderBuilder::heightfield(heights, Vector::new(sy, 1.0, sx))
                    .position(to_pose(&Isometry3::from_parts(centre, r)))
            }
        };
        let ground = pw.colliders.insert_with_parent(
            ground_shape
                .friction(params.ground_friction)
                .restitution(0.0)
                .collision_groups(InteractionGroups::new(
                    G_GROUND,
                    G_SENSOR | G_BODY | G_LEG[0] | G_LEG[1],
                    InteractionTestMode::And,
                )),
            ground_body,
            &mut pw.bodies,
        );

        let poses = model.body_poses(q0);
        let mut bodies = Vec::with_capacity(model.bodies.len());
        let mut sensors = [[ground; 4]; 2];
        for (i, b) in model.bodies.iter().enumerate() {
            let collides = match params.collisions {
                Collisions::All => true,
                Collisions::Feet => model.feet.contains(&i),
            };
            let builder = if i == 0 && params.fixed_base {
                RigidBodyBuilder::fixed()
            } else {
                RigidBodyBuilder::dynamic()
            };
            // The payload is a point mass at the torso's centre of mass: mass only, no inertia about it.
            let mass = b.mass + if i == 0 { params.payload } else { 0.0 };
            let mprops = MassProperties::with_inertia_matrix(to_vec(&b.com), mass, to_mat(&b.inertia));
            let rb = builder
                .pose(to_pose(&(root_pose * poses[i])))
                .additional_mass_properties(mprops)
                .can_sleep(false)
                .build();
            let h = pw.bodies.insert(rb);
            for c in b.colliders.iter().filter(|_| collides) {
                let shape = match c.shape {
                    Shape::Cuboid { half_extents: e } => ColliderBuilder::cuboid(e.x, e.y, e.z),
                    Shape::Ball { radius } => ColliderBuilder::ball(radius),
                    // rapier's cylinder is along y, URDF's along z.
                    Shape::Cylinder { radius, half_length } => ColliderBuilder::cylinder(half_length, radius).position(
                        to_pose(&(c.pose * UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0))),
                    ),
                    Shape::Capsule { radius, half_length } => ColliderBuilder::capsule_z(half_length, radius),
                };
                let builder = if matches!(c.shape, Shape::Cylinder { .. }) {
                    shape
                } else {
                    shape.position(to_pose(&c.pose))
                };
                let ch = pw.colliders.insert_with_parent(
                    builder
                        .density(0.0)
                        .friction(params.ground_friction)
                        .restitution(0.0)
                        .collision_groups(groups(c.class)),
                    h,
                    &mut pw.bodies,
                );
                if let ContactClass::Sensor { foot, corner } = c.class {
                    sensors[foot][corner] = ch;
                }
            }
            bodies.push(h);
        }

        let mut servos = [Servo {
            kp: 0.0,
            kd: 0.0,
            effort: 0.0,
            velocity: 1.0,
            model: TorqueModel::Constant,
            lower: 0.0,
            upper: 0.0,
            damping: 0.0,
        }; 12];
        for (k, j) in model.joints.iter().enumerate() {
            let basis = GenericJoint::complete_ang_frame(to_vec(&j.axis.into_inner()));
            let frame1 = to_pose(&j.origin) * Pose::from_rotation(basis);
            let frame2 = Pose::from_rotation(basis);
            let s = &j.servo;
            let data = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(frame1)
                .local_frame2(frame2)
                .contacts_enabled(false)
                .limits(JointAxis::AngX, [j.lower, j.upper])
                .motor_model(JointAxis::AngX, MotorModel::ForceBased)
                .motor_position(JointAxis::AngX, q0[k], s.kp, s.kd)
                .motor_max_force(JointAxis::AngX, s.torque_model.max_torque(j.effort, j.velocity, 0.0))
                .build();
            pw.multibody_joints
                .insert(bodies[j.parent], bodies[j.child], data, true)
                .ok_or_else(|| {
                    crate::Error::model(format!("joint `{}`", j.name), "cannot be inserted in the multibody")
                })?;
            servos[k] = Servo {
                kp: s.kp,
                kd: s.kd,
                effort: j.effort,
                velocity: j.velocity,
                model: s.torque_model,
                lower: j.lower,
                upper: j.upper,
                damping: s.damping,
            };
        }
        let root_link = *pw
            .multibody_joints
            .rigid_body_link(bodies[0])
            .ok_or_else(|| crate::Error::model("robot", "has no multibody root"))?;
        let link_of_body: Vec<usize> = bodies
            .iter()
            .map(|h| pw.multibody_joints.rigid_body_link(*h).map(|l| l.id).unwrap_or(0))
            .collect();
        let mut link_of_joint = [0; 12];
        for (k, j) in model.joints.iter().enumerate() {
            link_of_joint[k] = link_of_body[j.child];
        }
        let mb = pw
            .multibody_joints
            .get_multibody_mut(root_link.multibody)
            .ok_or_else(|| crate::Error::model("robot", "multibody missing"))?;
        // Place the root, then the joints at q0.
        mb.forward_kinematics(&pw.bodies, true);
        let mut disp = vec![0.0; mb.ndofs()];
        let mut dof_of_joint = [0; 12];
        for (k, j) in model.joints.iter().enumerate() {
            let link = mb.link(link_of_joint[k]).expect("link exists");
            let a = link.assembly_id();
            dof_of_joint[k] = a;
            disp[a] = q0[k];
            let s = &j.servo;
            mb.damping_mut()[a] = s.damping;
            mb.armature_mut()[a] = s.armature;
            mb.frictions_mut()[a] = s.friction;
        }
        if !params.fixed_base {
            // rapier gives a free root 0.1 of angular damping by default: the robot flies in vacuum.
            for a in 0..6 {
                mb.damping_mut()[a] = 0.0;
            }
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&pw.bodies, true);
        mb.update_rigid_bodies(&mut pw.bodies, true);
        Ok(World {
            pw,
            bodies,
            multibody: root_link.multibody,
            link_of_body,
            link_of_joint,
            servos,
            sensors,
            ground,
            dof_of_joint,
            servo_solver: params.servo_solver,
            targets: *q0,
            steps: 0,
            limited_steps: 0,
            servo_work: [0.0; 2],
        })
    }

    fn mb(&self) -> &Multibody {
        self.pw
            .multibody_joints
            .get_multibody(self.multibody)
            .expect("robot multibody")
    }

    /// Sets the 12 servo targets, rad (applied from the next physics step on).
    pub fn set_targets(&mut self, q: &[f64; 12]) {
        self.targets = *q;
        let (links, servos) = (self.link_of_joint, self.servos);
        let mb = self
            .pw
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .expect("robot multibody");
        for k in 0..12 {
            let link = mb.link_mut(links[k]).expect("link exists");
            link.joint
                .data
                .set_motor_position(JointAxis::AngX, q[k], servos[k].kp, servos[k].kd);
        }
    }

    /// Scales servo k's gain kp by `kp[k]` and its torque limit by `strength[k]` (the spread between
    /// servos of one robot); kd is unchanged. Factors must be positive and finite.
    pub fn scale_servos(&mut self, kp: &[f64; 12], strength: &[f64; 12]) -> Result<()> {
        for (name, f) in [("kp_scale", kp), ("strength_scale", strength)] {
            for (k, x) in f.iter().enumerate() {
                ensure_positive(&format!("{name}[{k}]"), *x)?;
            }
        }
        for k in 0..12 {
            self.servos[k].kp *= kp[k];
            self.servos[k].effort *= strength[k];
        }
        // The motors take the new gains the way they take targets; the new torque limits below.
        let targets = self.targets;
        self.set_targets(&targets);
        let (links, servos) = (self.link_of_joint, self.servos);
        let qd = self.joint_velocities();
        let mb = self
            .pw
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .expect("robot multibody");
        for k in 0..12 {
            let s = &servos[k];
            let link = mb.link_mut(links[k]).expect("link exists");
            link.joint
                .data
                .set_motor_max_force(JointAxis::AngX, s.model.max_torque(s.effort, s.velocity, qd[k]));
        }
        Ok(())
    }

    /// The current servo targets, rad.
    pub fn targets(&self) -> [f64; 12] {
        self.targets
    }

    /// Advances the physics by one time step.
    ///
    /// Before rapier steps, each joint's constraint rows are chosen from its state at the start of the
    /// step:
    /// - the limit row only while the joint is beyond a limit: inside its limits rapier's limit row has
    ///   zero impulse bounds (`unit_joint_limit_constraint`) and changes nothing, so leaving it out gives
    ///   the same dynamics, bit for bit, without 12 idle rows, each a solve with the mass matrix;
    /// - with [`ServoSolver::Implicit`], the motor row only where the torque limit may bind (see there).
    pub fn step(&mut self) {
        let q = self.joint_angles();
        let qd = self.joint_velocities();
        let (links, dofs, servos, targets) = (self.link_of_joint, self.dof_of_joint, self.servos, self.targets);
        let solver = self.servo_solver;
        let mut limited = 0;
        let mut power = [0.0; 2];
        let mb = self
            .pw
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .expect("robot multibody");
        for k in 0..12 {
            let s = &servos[k];
            let limit = s.model.max_torque(s.effort, s.velocity, qd[k]);
            let torque = s.kp * (targets[k] - q[k]) - s.kd * qd[k];
            let binds = torque.abs() > IMPLICIT_TORQUE_MARGIN * limit;
            limited += u64::from(binds);
            // The servo's mechanical power at the start of the step, held over it.
            let p = torque.clamp(-limit, limit) * qd[k];
            power[0] += p.max(0.0);
            power[1] += p.abs();
            let link = mb.link_mut(links[k]).expect("link exists");
            let beyond = q[k] < s.lower || q[k] > s.upper;
            link.joint.data.limit_axes.set(JointAxesMask::ANG_X, beyond);
            let spring = solver == ServoSolver::Implicit && !binds;
            if spring {
                link.joint.data.motor_axes.remove(JointAxesMask::ANG_X);
                link.joint.set_spring(ANG_X_DOF, s.kp, targets[k]);
            } else {
                if solver == ServoSolver::Implicit {
                    link.joint.data.motor_axes.insert(JointAxesMask::ANG_X);
                    link.joint.set_spring(ANG_X_DOF, 0.0, 0.0);
                }
                if s.model != TorqueModel::Constant {
                    link.joint.data.set_motor_max_force(JointAxis::AngX, limit);
                }
            }
            if solver == ServoSolver::Implicit {
                mb.damping_mut()[dofs[k]] = s.damping + if spring { s.kd } else { 0.0 };
            }
        }
        self.limited_steps += limited;
        let dt = self.pw.integration_parameters.dt;
        self.servo_work[0] += power[0] * dt;
        self.servo_work[1] += power[1] * dt;
        self.pw.step();
        self.steps += 1;
    }

    /// Joint-steps so far in which a servo's position-loop torque at the start of the step exceeded
    /// [`IMPLICIT_TORQUE_MARGIN`] times its torque limit (the limit may bind; with
    /// [`ServoSolver::Implicit`] those joints were solved as motors with the limit).
    pub fn torque_limited_steps(&self) -> u64 {
        self.limited_steps
    }

    /// The servos' mechanical work since construction, J: `[positive, absolute]`, the sums over joints and
    /// physics steps of max(P, 0) dt and |P| dt, with P = tau qdot from each servo's torque
    /// clamp(kp (q* - q) - kd qdot, +-tau_max) and speed at the start of the step. The positive parts are taken
    /// joint by joint: a servo does not get back the work another absorbs.
    pub fn servo_work(&self) -> [f64; 2] {
        self.servo_work
    }

    /// Simulated time since construction, s.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.pw.integration_parameters.dt
    }

    /// Physics time step, s.
    pub fn dt(&self) -> f64 {
        self.pw.integration_parameters.dt
    }

    /// Measured joint angles, rad.
    pub fn joint_angles(&self) -> [f64; 12] {
        let mb = self.mb();
        std::array::from_fn(|k| mb.link(self.link_of_joint[k]).expect("link exists").joint().coords()[3])
    }

    /// Measured joint speeds, rad/s.
    pub fn joint_velocities(&self) -> [f64; 12] {
        let mb = self.mb();
        let v = mb.generalized_velocity();
        std::array::from_fn(|k| v[mb.link(self.link_of_joint[k]).expect("link exists").assembly_id()])
    }

    /// The servo torques the position loops ask for, clamp(kp (q* - q) - kd qdot, +-tau_max), N m
    /// (rapier does not report multibody joint forces; this is the servo model's torque).
    pub fn servo_torques(&self) -> [f64; 12] {
        let (q, qd) = (self.joint_angles(), self.joint_velocities());
        std::array::from_fn(|k| {
            let s = &self.servos[k];
            let lim = s.model.max_torque(s.effort, s.velocity, qd[k]);
            (s.kp * (self.targets[k] - q[k]) - s.kd * qd[k]).clamp(-lim, lim)
        })
    }

    fn normal_force(&self, collider: ColliderHandle) -> f64 {
        let impulse: f64 = self
            .pw
            .narrow_phase
            .contact_pairs_with(collider)
            .flat_map(|pair| pair.solver_manifolds())
            .flat_map(|m| m.points.iter())
            .map(|p| p.data.impulse)
            .sum();
        impulse / self.pw.integration_parameters.dt
    }

    /// Normal force of each sole sensor during the last step, N, `[foot][corner]`.
    pub fn sensor_forces(&self) -> [[f64; 4]; 2] {
        std::array::from_fn(|f| std::array::from_fn(|c| self.normal_force(self.sensors[f][c])))
    }

    /// The ground's normal force on the robot through anything but the sensors, N (foot soles, knees,
    /// torso... touching the ground; zero while only the sensors touch it).
    pub fn unsensed_ground_force(&self) -> f64 {
        let all = self.normal_force(self.ground);
        let sensed: f64 = self.sensor_forces().iter().flatten().sum();
        all - sensed
    }

    /// World pose of each model body (same order as [`RobotModel::bodies`]).
    pub fn body_poses(&self) -> Vec<Isometry3<f64>> {
        let mb = self.mb();
        self.link_of_body
            .iter()
            .map(|&l| from_pose(mb.link(l).expect("link exists").local_to_world()))
            .collect()
    }

    /// World pose of the root (pelvis/torso).
    pub fn root_pose(&self) -> Isometry3<f64> {
        from_pose(self.pw.bodies[self.bodies[0]].position())
    }

    /// Linear and angular velocity of the root, world frame, m/s and rad/s.
    pub fn root_velocity(&self) -> (Vector3<f64>, Vector3<f64>) {
        let rb = &self.pw.bodies[self.bodies[0]];
        (from_vec(rb.linvel()), from_vec(rb.angvel()))
    }

    /// Adds an external force (N, world frame) at the root's centre of mass, kept until
    /// [`Self::clear_forces`].
    pub fn add_root_force(&mut self, f: &Vector3<f64>) {
        self.pw.bodies[self.bodies[0]].add_force(to_vec(f), true);
    }

    /// Removes external forces.
    pub fn clear_forces(&mut self) {
        self.pw.bodies[self.bodies[0]].reset_forces(true);
    }

    /// The ground's height at (x, y), m, from a ray cast down on the ground collider (what the contacts see;
    /// `None` off a height field's edge).
    pub fn ground_height(&self, x: f64, y: f64) -> Option<f64> {
        let c = &self.pw.colliders[self.ground];
        let top = 1.0;
        let cast = |x: f64, y: f64| {
            let ray = Ray::new(Vector::new(x, y, top), Vector::new(0.0, 0.0, -1.0));
            c.shape().cast_ray(c.position(), &ray, 2.0, true).map(|t| top - t)
        };
        // parry's height-field ray cast misses a vertical ray exactly on a cell's edge line (it walks the
        // cells the ray crosses, and a vertical ray crosses none): 1 nm off the line it hits.
        cast(x, y).or_else(|| cast(x + 1e-9, y + 1e-9))
    }

    /// The largest absolute generalized velocity (m/s or rad/s), and whether every coordinate and
    /// velocity is finite and nothing was quarantined by rapier.
    pub fn health(&self) -> (f64, bool) {
        let mb = self.mb();
        let v = mb.generalized_velocity();
        let vmax = v.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        let finite = v.iter().all(|x| x.is_finite())
            && mb.links().all(|l| l.joint().coords().iter().all(|c| c.is_finite()))
            && self.root_pose().translation.vector.iter().all(|c| c.is_finite())
            && self.pw.quarantine().is_empty();
        (vmax, finite)
    }
}
