//! Position-level kinematics: the rotation of the hull and the frames of the wings.
//!
//! Computed once per derivative evaluation and shared by the loads, the inverse dynamics and
//! the mass matrix. Cost: one quaternion-to-matrix (one division), two sin/cos pairs.

use nalgebra::{Matrix3, Quaternion, Vector3};

use crate::model::Physics;
use crate::simd::Lane;
use crate::spatial::Transform;

/// Configuration-dependent frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics<T: Lane = f64> {
    /// Hull position, inertial (m).
    pub position: Vector3<T>,
    /// R, body-to-inertial rotation.
    pub rotation: Matrix3<T>,
    /// Each wing frame in the body frame.
    pub wings: [Transform<T>; 2],
    /// (q₁, q₂), joint angles (rad).
    pub joints: [T; 2],
}

/// Rotation about +y by `angle` (rad): positive moves an aft point (−x) down (+z).
#[inline(always)]
pub fn rotation_about_y(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// The rotation of the unit quaternion q/|q|, without forming it: with s = 2/|q|², R has
/// entries 1 − s(y² + z²), s(xy − wz), … (one division, no square root).
#[inline(always)]
pub fn rotation_of<T: Lane>(q: &Quaternion<T>) -> Matrix3<T> {
    let c = &q.coords;
    let (w, x, y, z) = (c[3], c[0], c[1], c[2]);
    let s = T::splat(2.0) / (w * w + x * x + y * y + z * z);
    let (xs, ys, zs) = (x * s, y * s, z * s);
    let (wx, wy, wz) = (w * xs, w * ys, w * zs);
    let (xx, xy, xz) = (x * xs, x * ys, x * zs);
    let (yy, yz, zz) = (y * ys, y * zs, z * zs);
    let one = T::one();
    Matrix3::new(
        one - (yy + zz),
        xy - wz,
        xz + wy,
        xy + wz,
        one - (xx + zz),
        yz - wx,
        xz - wy,
        yz + wx,
        one - (xx + yy),
    )
}

impl<T: Lane> Kinematics<T> {
    /// Frames for hull pose (`position`, `attitude`) and joint angles `joints`. The quaternion
    /// need not be exactly unit (RK4 stages drift slightly); it is normalised here.
    #[inline(always)]
    pub fn new(
        model: &Physics<T>,
        position: &Vector3<T>,
        attitude: &Quaternion<T>,
        joints: &[T; 2],
    ) -> Self {
        let rotation = rotation_of(attitude);
        // Each joint's (sin, cos), computed once here and used by everything that turns
        // about that joint (loads, inverse dynamics, mass matrix).
        let wing = |i: usize| {
            let (sin, cos) = joints[i].sin_cos();
            Transform {
                sin,
                cos,
                origin: model.wings[i].hinge,
            }
        };
        Kinematics {
            position: *position,
            rotation,
            wings: [wing(0), wing(1)],
            joints: *joints,
        }
    }

    /// A point given in wing `i`'s axes, in inertial coordinates.
    #[inline(always)]
    pub fn wing_point_inertial(&self, i: usize, p: &Vector3<T>) -> Vector3<T> {
        self.position + crate::simd::mat_vec(&self.rotation, &self.wings[i].point_to_parent(p))
    }

    /// Inertial "down" expressed in body axes, Rᵀ e_z.
    #[inline(always)]
    pub fn down_in_body(&self) -> Vector3<T> {
        let r = &self.rotation;
        Vector3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn rotation_of_a_scaled_quaternion_is_that_of_the_unit_one() {
        let q = Quaternion::new(0.3, -0.5, 0.7, 0.2);
        for scale in [1.0, 0.999_999, 1.000_002, 3.0] {
            let expected = UnitQuaternion::new_normalize(q)
                .to_rotation_matrix()
                .into_inner();
            let r = rotation_of(&(q * scale));
            assert!((r - expected).norm() < 1e-15, "{scale}");
        }
    }

    #[test]
    fn positive_joint_angle_moves_the_trailing_edge_down() {
        let r = rotation_about_y(0.3);
        let trailing_edge = r * Vector3::new(-0.2, 0.0, 0.0);
        assert!(trailing_edge.z > 0.0);
    }
}
