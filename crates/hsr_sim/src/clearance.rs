//! Foot clearance: how far apart the two feet are, so that a gait whose feet rub or press against each
//! other shows it in its metrics (in the `all` and `feet` collision profiles the feet are solid to each
//! other, and contact forces between them push the legs apart and the robot sideways).
//!
//! The clearance is the signed distance between the left and the right foot's solids, in metres: the
//! shortest distance between them when they are apart, minus the penetration depth (the shortest
//! translation that separates them) when they overlap; 0 is touching. A foot's solid is its foot
//! body's box and sphere colliders (the built-in model's foot box and its four sole-sensor spheres);
//! cylinders and capsules on a foot are not measured.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::model::{RobotModel, Shape};

/// A box: its pose (centre and axes) and half extents along its own x, y, z, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientedBox {
    /// Centre and axes, world frame.
    pub pose: Isometry3<f64>,
    /// Half extents, m (>= 0).
    pub half_extents: Vector3<f64>,
}

impl OrientedBox {
    fn axes(&self) -> [Vector3<f64>; 3] {
        let r = self.pose.rotation;
        [r * Vector3::x(), r * Vector3::y(), r * Vector3::z()]
    }

    fn centre(&self) -> Vector3<f64> {
        self.pose.translation.vector
    }

    /// Half the box's extent along the unit direction `n`.
    fn radius_along(&self, n: &Vector3<f64>) -> f64 {
        self.axes()
            .iter()
            .zip(self.half_extents.iter())
            .map(|(a, h)| h * a.dot(n).abs())
            .sum()
    }

    fn corners(&self) -> [Vector3<f64>; 8] {
        let h = self.half_extents;
        std::array::from_fn(|k| {
            let s = |bit: usize| if k & (1 << bit) != 0 { 1.0 } else { -1.0 };
            self.pose
                .transform_point(&Point3::new(s(0) * h.x, s(1) * h.y, s(2) * h.z))
                .coords
        })
    }

    fn edges(&self) -> [(Vector3<f64>, Vector3<f64>); 12] {
        let c = self.corners();
        // Corner k has bit i set when it is on the + side of axis i; an edge joins corners differing in
        // one bit.
        let mut out = [(Vector3::zeros(), Vector3::zeros()); 12];
        let mut n = 0;
        for k in 0..8 {
            for bit in 0..3 {
                if k & (1 << bit) == 0 {
                    out[n] = (c[k], c[k | (1 << bit)]);
                    n += 1;
                }
            }
        }
        out
    }

    /// Signed distance from the point `p` to the box: positive outside, minus the depth inside, m.
    pub fn point_distance(&self, p: &Vector3<f64>) -> f64 {
        let local = self.pose.inverse_transform_point(&Point3::from(*p)).coords;
        let q = local.abs() - self.half_extents;
        let outside = q.map(|x| x.max(0.0)).norm();
        outside + q.max().min(0.0)
    }
}

/// Closest distance between the segments `p0 p1` and `q0 q1`, m (Ericson, "Real-Time Collision
/// Detection", 5.1.9).
fn segment_distance(p0: &Vector3<f64>, p1: &Vector3<f64>, q0: &Vector3<f64>, q1: &Vector3<f64>) -> f64 {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let eps = 1e-18;
    let (s, t) = if a <= eps && e <= eps {
        (0.0, 0.0)
    } else if a <= eps {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= eps {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > eps {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p0 + d1 * s) - (q0 + d2 * t)).norm()
}

/// Signed distance between two boxes, m: the distance between them if they are apart, minus the
/// penetration depth if they overlap (exact for both: the separating-axis test over the 15 candidate
/// axes gives the depth, and the closest pair of corner-to-box and edge-to-edge distances the gap).
///
/// ```
/// use hsr_sim::clearance::{OrientedBox, box_distance};
/// use nalgebra::{Isometry3, Vector3};
/// let cube = |y: f64| OrientedBox { pose: Isometry3::translation(0.0, y, 0.0), half_extents: Vector3::repeat(0.5) };
/// assert!((box_distance(&cube(0.0), &cube(1.25)) - 0.25).abs() < 1e-12);
/// assert!((box_distance(&cube(0.0), &cube(0.75)) + 0.25).abs() < 1e-12);
/// ```
pub fn box_distance(a: &OrientedBox, b: &OrientedBox) -> f64 {
    box_distance_below(a, b, f64::INFINITY)
}

/// [`box_distance`], or `bound` without the corner and edge distances when the separating-axis gap already exceeds
/// `bound`: the gap along any unit axis is a lower bound on the distance of two separated convex solids, so the
/// exact distance could not be smaller, and `min(result, bound)` is `min(box_distance(a, b), bound)` bit for bit.
fn box_distance_below(a: &OrientedBox, b: &OrientedBox, bound: f64) -> f64 {
    let d = b.centre() - a.centre();
    let (aa, ba) = (a.axes(), b.axes());
    let gap = |n: &Vector3<f64>| d.dot(n).abs() - a.radius_along(n) - b.radius_along(n);
    let mut separation = aa.iter().chain(ba.iter()).map(gap).fold(f64::NEG_INFINITY, f64::max);
    for u in &aa {
        for v in &ba {
            let n = u.cross(v);
            // Parallel edges: their axis is one of the face normals already listed.
            if n.norm() > 1e-9 {
                separation = separation.max(gap(&n.normalize()));
            }
        }
    }
    if separation <= 0.0 {
        return separation;
    }
    // The margin (1 nm) covers the rounding of the exact distance below the gap it equals for parallel faces.
    if separation >= bound + 1e-9 {
        return bound;
    }
    let corners = a
        .corners()
        .iter()
        .map(|p| b.point_distance(p))
        .chain(b.corners().iter().map(|p| a.point_distance(p)))
        .fold(f64::INFINITY, f64::min);
    let (ea, eb) = (a.edges(), b.edges());
    ea.iter()
        .flat_map(|(p0, p1)| eb.iter().map(move |(q0, q1)| segment_distance(p0, p1, q0, q1)))
        .fold(corners, f64::min)
}

/// A measured part of a foot, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Solid {
    Box(OrientedBox),
    Ball(Vector3<f64>, f64),
}

/// [`solid_distance`], or `bound` where [`box_distance_below`] may skip it.
fn solid_distance_below(a: &Solid, b: &Solid, bound: f64) -> f64 {
    match (a, b) {
        (Solid::Box(x), Solid::Box(y)) => box_distance_below(x, y, bound),
        _ => solid_distance(a, b),
    }
}

fn solid_distance(a: &Solid, b: &Solid) -> f64 {
    match (a, b) {
        (Solid::Box(x), Solid::Box(y)) => box_distance(x, y),
        (Solid::Box(x), Solid::Ball(c, r)) | (Solid::Ball(c, r), Solid::Box(x)) => x.point_distance(c) - r,
        (Solid::Ball(c1, r1), Solid::Ball(c2, r2)) => (c1 - c2).norm() - r1 - r2,
    }
}

fn foot_solids(model: &RobotModel, body_poses: &[Isometry3<f64>], foot: usize) -> Vec<Solid> {
    let b = model.feet[foot];
    model.bodies[b]
        .colliders
        .iter()
        .filter_map(|c| {
            let pose = body_poses[b] * c.pose;
            match c.shape {
                Shape::Cuboid { half_extents } => Some(Solid::Box(OrientedBox { pose, half_extents })),
                Shape::Ball { radius } => Some(Solid::Ball(pose.translation.vector, radius)),
                Shape::Cylinder { .. } | Shape::Capsule { .. } => None,
            }
        })
        .collect()
}

/// The signed distance between the two feet (see the module docs), m, given the model's body poses
/// (any one frame, e.g. [`crate::world::World::body_poses`]). Infinite if a foot has no box or sphere.
pub fn foot_clearance(model: &RobotModel, body_poses: &[Isometry3<f64>]) -> f64 {
    foot_clearance_below(model, body_poses, f64::INFINITY)
}

/// `min(foot_clearance(..), bound)`, bit for bit, skipping exact box distances that cannot be below `bound`: the
/// episode's running minimum needs no more (the exact box-box distance was 2 % of a `fast` step).
fn foot_clearance_below(model: &RobotModel, body_poses: &[Isometry3<f64>], bound: f64) -> f64 {
    let (left, right) = (foot_solids(model, body_poses, 0), foot_solids(model, body_poses, 1));
    left.iter()
        .flat_map(|a| right.iter().map(move |b| (a, b)))
        .fold(bound, |m, (a, b)| solid_distance_below(a, b, m).min(m))
}

/// The smallest foot clearance of an episode after its standing phase (the `foot_clearance_min`
/// metric), m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClearanceTracker {
    stand_time: f64,
    /// The clearance of the starting pose: the metric of an episode that ends before it walks.
    start: f64,
    min: f64,
}

impl ClearanceTracker {
    /// A tracker for an episode that stands still for `stand_time` s, starting at `body_poses`.
    pub fn new(model: &RobotModel, body_poses: &[Isometry3<f64>], stand_time: f64) -> Self {
        ClearanceTracker {
            stand_time,
            start: foot_clearance(model, body_poses),
            min: f64::INFINITY,
        }
    }

    /// Takes the pose of a tick that ends at `time` s into account (ticks of the standing phase and
    /// non-finite poses are skipped).
    pub fn observe(&mut self, model: &RobotModel, time: f64, body_poses: &[Isometry3<f64>]) {
        if time > self.stand_time + 1e-12 {
            self.min = foot_clearance_below(model, body_poses, self.min);
        }
    }

    /// The smallest clearance seen after the standing phase, m; the starting pose's if no walking tick
    /// was observed; 0 if neither is finite (a model without measurable feet, or a failed start).
    pub fn min(&self) -> f64 {
        [self.min, self.start]
            .into_iter()
            .find(|c| c.is_finite())
            .unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn cuboid(pose: Isometry3<f64>, h: [f64; 3]) -> OrientedBox {
        OrientedBox {
            pose,
            half_extents: Vector3::from(h),
        }
    }

    #[test]
    fn bounded_box_distance_is_the_minimum_with_the_bound_bit_for_bit() {
        // Two foot-sized boxes in many relative poses (apart, touching, overlapping, parallel faces, tilted),
        // against bounds below, near and above their distance: the skip never changes the value.
        let a = cuboid(Isometry3::identity(), [0.05, 0.03, 0.004]);
        let mut checked = 0;
        for i in 0..40 {
            let t = f64::from(i);
            let r = UnitQuaternion::from_euler_angles(0.07 * (t % 5.0), 0.05 * (t % 3.0), 0.3 * (t % 7.0) - 0.9);
            let offset = Vector3::new(
                0.002 * (t % 9.0) - 0.008,
                0.055 + 0.001 * (t % 11.0) - 0.004,
                0.0005 * t,
            );
            let b = cuboid(Isometry3::from_parts(offset.into(), r), [0.05, 0.03, 0.004]);
            let exact = box_distance(&a, &b);
            for bound in [
                exact - 1e-3,
                exact - 1e-12,
                exact,
                exact + 1e-12,
                exact + 1e-3,
                0.0,
                f64::INFINITY,
            ] {
                let got = box_distance_below(&a, &b, bound).min(bound);
                assert_eq!(got.to_bits(), exact.min(bound).to_bits(), "pose {i}, bound {bound}");
                checked += 1;
            }
        }
        assert_eq!(checked, 280);
    }

    #[test]
    fn point_distance_outside_inside_and_on_a_corner() {
        let b = cuboid(Isometry3::identity(), [1.0, 2.0, 3.0]);
        assert!((b.point_distance(&Vector3::new(1.5, 0.0, 0.0)) - 0.5).abs() < 1e-15);
        assert!((b.point_distance(&Vector3::new(0.5, 0.0, 0.0)) + 0.5).abs() < 1e-15);
        assert!((b.point_distance(&Vector3::new(4.0, 6.0, 3.0)) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn segment_distance_crossing_parallel_and_degenerate() {
        let v = |x: f64, y: f64, z: f64| Vector3::new(x, y, z);
        let d = segment_distance(
            &v(-1.0, 0.0, 0.0),
            &v(1.0, 0.0, 0.0),
            &v(0.0, -1.0, 2.0),
            &v(0.0, 1.0, 2.0),
        );
        assert!((d - 2.0).abs() < 1e-15);
        let d = segment_distance(
            &v(0.0, 0.0, 0.0),
            &v(1.0, 0.0, 0.0),
            &v(3.0, 1.0, 0.0),
            &v(5.0, 1.0, 0.0),
        );
        assert!((d - 5f64.sqrt()).abs() < 1e-12);
        let d = segment_distance(
            &v(0.0, 0.0, 0.0),
            &v(0.0, 0.0, 0.0),
            &v(1.0, 1.0, 0.0),
            &v(1.0, 1.0, 0.0),
        );
        assert!((d - 2f64.sqrt()).abs() < 1e-15);
    }

    /// An upper bound of the distance from `a` to `b`, approaching it: the exact point distance to `a` of
    /// a fine grid on every face of `b`.
    fn sampled_distance(a: &OrientedBox, b: &OrientedBox) -> f64 {
        let n = 60;
        let h = b.half_extents;
        let mut best = f64::INFINITY;
        for axis in 0..3 {
            for side in [-1.0, 1.0] {
                for i in 0..=n {
                    for j in 0..=n {
                        let (u, v) = (
                            2.0 * f64::from(i) / f64::from(n) - 1.0,
                            2.0 * f64::from(j) / f64::from(n) - 1.0,
                        );
                        let mut local = Vector3::zeros();
                        local[axis] = side * h[axis];
                        local[(axis + 1) % 3] = u * h[(axis + 1) % 3];
                        local[(axis + 2) % 3] = v * h[(axis + 2) % 3];
                        let p = b.pose.transform_point(&Point3::from(local)).coords;
                        best = best.min(a.point_distance(&p));
                    }
                }
            }
        }
        best
    }

    #[test]
    fn separated_boxes_corner_face_and_edge_edge() {
        let a = cuboid(Isometry3::identity(), [0.5; 3]);
        // Turned 45 deg about z, 2 m along x: its vertical edge faces a's face, gap 2 - 0.5 - sqrt(0.5).
        let rot = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_4);
        let b = cuboid(Isometry3::from_parts(Vector3::new(2.0, 0.0, 0.0).into(), rot), [0.5; 3]);
        assert!((box_distance(&a, &b) - (1.5 - 0.5f64.sqrt())).abs() < 1e-12);
        assert!((box_distance(&b, &a) - (1.5 - 0.5f64.sqrt())).abs() < 1e-12);
        // Turned about two axes, off along a diagonal (crossing edges closest), and flat foot-like boxes
        // side by side with a small roll and yaw: the exact distance is the limit of the sampled one.
        let cases = [
            (
                cuboid(Isometry3::identity(), [0.5; 3]),
                cuboid(
                    Isometry3::from_parts(
                        Vector3::new(1.3, 1.3, 0.2).into(),
                        UnitQuaternion::from_euler_angles(
                            std::f64::consts::FRAC_PI_4,
                            0.0,
                            std::f64::consts::FRAC_PI_4,
                        ),
                    ),
                    [0.5; 3],
                ),
            ),
            (
                cuboid(
                    Isometry3::from_parts(
                        Vector3::new(0.024, 0.055, 0.0).into(),
                        UnitQuaternion::from_euler_angles(0.03, 0.0, 0.02),
                    ),
                    [0.0635, 0.04, 0.004],
                ),
                cuboid(
                    Isometry3::from_parts(
                        Vector3::new(0.05, -0.03, 0.01).into(),
                        UnitQuaternion::from_euler_angles(-0.05, 0.01, -0.1),
                    ),
                    [0.0635, 0.04, 0.004],
                ),
            ),
        ];
        for (a, b) in cases {
            let exact = box_distance(&a, &b);
            let sampled = sampled_distance(&a, &b);
            let scale = a.half_extents.max() + b.half_extents.max();
            assert!(exact > 0.0 && exact <= sampled + 1e-12, "{exact} {sampled}");
            assert!(sampled - exact < 2e-3 * scale, "{exact} {sampled}");
            assert!((box_distance(&b, &a) - exact).abs() < 1e-12);
        }
    }

    #[test]
    fn overlapping_boxes_give_minus_the_penetration_depth() {
        let a = cuboid(Isometry3::identity(), [0.5, 1.0, 0.1]);
        let b = cuboid(Isometry3::translation(0.2, 1.95, 0.05), [0.5, 1.0, 0.1]);
        // Overlap 0.05 along y, 0.15 along z, 0.8 along x: the depth is the smallest.
        assert!((box_distance(&a, &b) + 0.05).abs() < 1e-12);
        let touching = cuboid(Isometry3::translation(0.0, 2.0, 0.0), [0.5, 1.0, 0.1]);
        assert!(box_distance(&a, &touching).abs() < 1e-12);
        // A cube turned 45 deg about z whose vertical edge is pushed 0.1 into a cube's face.
        let c = cuboid(Isometry3::identity(), [0.5; 3]);
        let rot = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_4);
        let d = cuboid(
            Isometry3::from_parts(Vector3::new(0.4 + 0.5f64.sqrt(), 0.0, 0.0).into(), rot),
            [0.5; 3],
        );
        assert!((box_distance(&c, &d) + 0.1).abs() < 1e-12);
    }
}
