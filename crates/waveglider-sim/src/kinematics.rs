//! Position-level kinematics: the rotation of the hull and the frames of the wings.
//!
//! Computed once per derivative evaluation and shared by the loads, the inverse dynamics and
//! the mass matrix. Cost: one quaternion-to-matrix (one division), two sin/cos pairs.

use nalgebra::{Matrix3, Quaternion, Vector3};

use crate::model::Model;
use crate::spatial::Transform;
use crate::trig::sin_cos;

/// Configuration-dependent frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Hull position, inertial (m).
    pub position: Vector3<f64>,
    /// R, body-to-inertial rotation.
    pub rotation: Matrix3<f64>,
    /// Each wing frame in the body frame.
    pub wings: [Transform; 2],
    /// (q₁, q₂), joint angles (rad).
    pub joints: [f64; 2],
}

/// Rotation about +y by `angle` (rad): positive moves an aft point (−x) down (+z).
#[inline]
pub fn rotation_about_y(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// The rotation of the unit quaternion q/|q|, without forming it: with s = 2/|q|², R has
/// entries 1 − s(y² + z²), s(xy − wz), … (one division, no square root).
#[inline]
pub fn rotation_of(q: &Quaternion<f64>) -> Matrix3<f64> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let s = 2.0 / (w * w + x * x + y * y + z * z);
    let (xs, ys, zs) = (x * s, y * s, z * s);
    let (wx, wy, wz) = (w * xs, w * ys, w * zs);
    let (xx, xy, xz) = (x * xs, x * ys, x * zs);
    let (yy, yz, zz) = (y * ys, y * zs, z * zs);
    Matrix3::new(
        1.0 - (yy + zz),
        xy - wz,
        xz + wy,
        xy + wz,
        1.0 - (xx + zz),
        yz - wx,
        xz - wy,
        yz + wx,
        1.0 - (xx + yy),
    )
}

impl Kinematics {
    /// Frames for hull pose (`position`, `attitude`) and joint angles `joints`. The quaternion
    /// need not be exactly unit (RK4 stages drift slightly); it is normalised here.
    #[inline]
    pub fn new(
        model: &Model,
        position: &Vector3<f64>,
        attitude: &Quaternion<f64>,
        joints: &[f64; 2],
    ) -> Self {
        let rotation = rotation_of(attitude);
        // Each joint's (sin, cos), computed once here and used by everything that turns
        // about that joint (loads, inverse dynamics, mass matrix).
        let wing = |i: usize| {
            let (sin, cos) = sin_cos(joints[i]);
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
    #[inline]
    pub fn wing_point_inertial(&self, i: usize, p: &Vector3<f64>) -> Vector3<f64> {
        self.position + self.rotation * self.wings[i].point_to_parent(p)
    }

    /// Inertial "down" expressed in body axes, Rᵀ e_z.
    #[inline]
    pub fn down_in_body(&self) -> Vector3<f64> {
        self.rotation.row(2).transpose()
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
