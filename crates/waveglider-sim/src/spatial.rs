//! Spatial (6-D) vector algebra in Fossen's order: a motion vector is [v; ω] (linear, then
//! angular), a force vector is [f; n] (force, then moment about the frame's origin).
//!
//! Only the few operations the dynamics needs; all fixed-size, no allocation. Generic over
//! the [`Lane`] type (one env or a pack of envs).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::simd::{Lane, cross, pack_fields};

/// Linear part of a spatial vector.
#[inline(always)]
pub fn lin<T: Lane>(x: &Vector6<T>) -> Vector3<T> {
    Vector3::new(x[0], x[1], x[2])
}

/// Angular part of a spatial vector.
#[inline(always)]
pub fn ang<T: Lane>(x: &Vector6<T>) -> Vector3<T> {
    Vector3::new(x[3], x[4], x[5])
}

/// Builds a spatial vector from its linear and angular parts.
#[inline(always)]
pub fn join<T: Lane>(l: &Vector3<T>, a: &Vector3<T>) -> Vector6<T> {
    Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
}

/// Motion cross product v ×ₘ m = [ω × m_v + v × m_ω; ω × m_ω].
#[inline(always)]
pub fn cross_motion<T: Lane>(v: &Vector6<T>, m: &Vector6<T>) -> Vector6<T> {
    let (vl, va) = (lin(v), ang(v));
    let (ml, ma) = (lin(m), ang(m));
    join(&(cross(&va, &ml) + cross(&vl, &ma)), &cross(&va, &ma))
}

/// Force cross product v ×* f = [ω × f; ω × n + v × f]. For a body of spatial inertia I,
/// v ×* (I v) is Fossen's C(ν)ν.
#[inline(always)]
pub fn cross_force<T: Lane>(v: &Vector6<T>, f: &Vector6<T>) -> Vector6<T> {
    let (vl, va) = (lin(v), ang(v));
    let (fl, fa) = (lin(f), ang(f));
    join(&cross(&va, &fl), &(cross(&va, &fa) + cross(&vl, &fl)))
}

/// Skew-symmetric matrix S(r) with S(r) x = r × x.
#[inline(always)]
pub fn skew<T: Lane>(r: &Vector3<T>) -> Matrix3<T> {
    let zero = T::zero();
    Matrix3::new(zero, -r.z, r.y, r.z, zero, -r.x, -r.y, r.x, zero)
}

/// A child frame in its parent, turned about the y axis they share (every joint of this tree
/// is a hinge about y): E = [[c, 0, s], [0, 1, 0], [−s, 0, c]] maps child axes to parent axes,
/// `origin` is the child's origin in parent coordinates. Kept as (sin, cos) so that each
/// rotation of a vector costs 4 multiplications instead of a 3×3 product's 9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform<T: Lane = f64> {
    /// sin of the angle about y.
    pub sin: T,
    /// cos of the angle about y.
    pub cos: T,
    /// r, child origin in the parent frame (m).
    pub origin: Vector3<T>,
}

impl Transform {
    /// The frame turned by `angle` (rad) about y, at `origin`.
    pub fn about_y(angle: f64, origin: Vector3<f64>) -> Self {
        let (sin, cos) = angle.sin_cos();
        Transform { sin, cos, origin }
    }

    /// E as a matrix.
    #[inline(always)]
    pub fn rotation(&self) -> Matrix3<f64> {
        let (s, c) = (self.sin, self.cos);
        Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
    }
}

impl<T: Lane> Transform<T> {
    /// E v: a child vector in parent axes.
    #[inline(always)]
    pub fn to_parent_axes(&self, v: &Vector3<T>) -> Vector3<T> {
        let (s, c) = (self.sin, self.cos);
        Vector3::new(c * v.x + s * v.z, v.y, c * v.z - s * v.x)
    }

    /// Eᵀ v: a parent vector in child axes.
    #[inline(always)]
    pub fn to_child_axes(&self, v: &Vector3<T>) -> Vector3<T> {
        let (s, c) = (self.sin, self.cos);
        Vector3::new(c * v.x - s * v.z, v.y, c * v.z + s * v.x)
    }

    /// A parent motion vector expressed in the child frame: [Eᵀ(v + ω × r); Eᵀ ω].
    #[inline(always)]
    pub fn motion_to_child(&self, m: &Vector6<T>) -> Vector6<T> {
        let w = ang(m);
        let v = lin(m) + cross(&w, &self.origin);
        join(&self.to_child_axes(&v), &self.to_child_axes(&w))
    }

    /// A child force vector expressed in the parent frame: [E f; E n + r × E f].
    #[inline(always)]
    pub fn force_to_parent(&self, f: &Vector6<T>) -> Vector6<T> {
        let fp = self.to_parent_axes(&lin(f));
        let np = self.to_parent_axes(&ang(f)) + cross(&self.origin, &fp);
        join(&fp, &np)
    }

    /// A child point in parent coordinates.
    #[inline(always)]
    pub fn point_to_parent(&self, p: &Vector3<T>) -> Vector3<T> {
        self.origin + self.to_parent_axes(p)
    }
}

/// A rigid body's inertia by mass, centre of mass and rotational inertia about the centre of
/// mass, all in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidInertia<T: Lane = f64> {
    /// m (kg).
    pub mass: T,
    /// c, centre of mass (m).
    pub com: Vector3<T>,
    /// I_c, rotational inertia about the centre of mass (kg m²).
    pub inertia_com: Matrix3<T>,
}

pack_fields!(RigidInertia {
    mass,
    com,
    inertia_com
});

impl<T: Lane> RigidInertia<T> {
    /// I v for a motion vector v = [v; ω], without forming the 6×6 matrix:
    /// [p; I_c ω + c × p] with p = m (v + ω × c). About 40 flops instead of 66.
    #[inline(always)]
    pub fn apply(&self, v: &Vector6<T>) -> Vector6<T> {
        let w = ang(v);
        let p = (lin(v) + cross(&w, &self.com)) * self.mass;
        join(
            &p,
            &(crate::simd::mat_vec(&self.inertia_com, &w) + cross(&self.com, &p)),
        )
    }
}

impl RigidInertia {
    /// The 6×6 spatial inertia at the frame's origin:
    /// [[m 1, −m S(c)], [m S(c), I_c − m S(c) S(c)]].
    pub fn matrix(&self) -> Matrix6<f64> {
        let s = skew(&self.com);
        let m = self.mass;
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * s));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * s));
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.inertia_com - m * s * s));
        out
    }

    /// The rotational block of the spatial inertia at the frame's origin,
    /// I_c − m S(c) S(c) = I_c + m (|c|² 1 − c cᵀ).
    #[inline(always)]
    pub fn rotational_at_origin(&self) -> Matrix3<f64> {
        let c = &self.com;
        let mut out = self.inertia_com - c * c.transpose() * self.mass;
        let trace_part = self.mass * c.norm_squared();
        for k in 0..3 {
            out[(k, k)] += trace_part;
        }
        out
    }

    /// The same body seen from the parent of `x`: its centre of mass moved, its rotational
    /// inertia turned, E I_c Eᵀ, with the zeros of the rotation about y skipped (about 40
    /// flops instead of a 3×3 product's 120).
    #[inline(always)]
    pub fn to_parent(&self, x: &Transform) -> RigidInertia {
        let (s, c) = (x.sin, x.cos);
        let j = &self.inertia_com;
        // Rows of E J, E = [[c, 0, s], [0, 1, 0], [−s, 0, c]].
        let r0 = j.row(0) * c + j.row(2) * s;
        let r2 = j.row(2) * c - j.row(0) * s;
        let m00 = c * r0[0] + s * r0[2];
        let m01 = r0[1];
        let m02 = c * r0[2] - s * r0[0];
        let m11 = j[(1, 1)];
        let m12 = c * j[(1, 2)] - s * j[(1, 0)];
        let m22 = c * r2[2] - s * r2[0];
        RigidInertia {
            mass: self.mass,
            com: x.point_to_parent(&self.com),
            inertia_com: Matrix3::new(m00, m01, m02, m01, m11, m12, m02, m12, m22),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_transform() -> Transform {
        Transform::about_y(0.4, Vector3::new(0.1, 0.3, 0.25))
    }

    #[test]
    fn axis_rotations_are_the_matrix_and_its_transpose() {
        let x = sample_transform();
        let v = Vector3::new(0.3, -1.1, 0.7);
        assert!((x.to_parent_axes(&v) - x.rotation() * v).norm() < 1e-16);
        assert!((x.to_child_axes(&v) - x.rotation().transpose() * v).norm() < 1e-16);
    }

    #[test]
    fn power_is_frame_invariant() {
        // fᵀ v is the same in both frames when f and v are transformed consistently.
        let x = sample_transform();
        let v_parent = Vector6::new(0.3, -0.1, 0.2, 0.5, -0.7, 0.9);
        let f_child = Vector6::new(1.0, 2.0, -3.0, 0.4, 0.5, -0.6);
        let v_child = x.motion_to_child(&v_parent);
        let f_parent = x.force_to_parent(&f_child);
        assert!((f_child.dot(&v_child) - f_parent.dot(&v_parent)).abs() < 1e-12);
    }

    #[test]
    fn inertia_transform_matches_congruence() {
        let x = sample_transform();
        let body = RigidInertia {
            mass: 3.0,
            com: Vector3::new(-0.1, 0.0, 0.0),
            inertia_com: Matrix3::from_diagonal(&Vector3::new(0.05, 0.01, 0.06)),
        };
        let v = Vector6::new(0.3, -0.1, 0.2, 0.5, -0.7, 0.9);
        let direct = body.to_parent(&x).matrix() * v;
        let via = x.force_to_parent(&(body.matrix() * x.motion_to_child(&v)));
        assert!((direct - via).norm() < 1e-12);
    }

    /// A body with a general (non-diagonal) rotational inertia off its frame's origin.
    fn sample_body() -> RigidInertia {
        RigidInertia {
            mass: 3.0,
            com: Vector3::new(-0.1, 0.02, 0.03),
            inertia_com: Matrix3::new(0.05, 0.001, -0.002, 0.001, 0.01, 0.003, -0.002, 0.003, 0.06),
        }
    }

    #[test]
    fn structured_products_match_the_matrix() {
        let body = sample_body();
        let v = Vector6::new(0.3, -0.1, 0.2, 0.5, -0.7, 0.9);
        assert!((body.apply(&v) - body.matrix() * v).norm() < 1e-15);
        let block = body.matrix().fixed_view::<3, 3>(3, 3).into_owned();
        assert!((body.rotational_at_origin() - block).norm() < 1e-15);
    }

    #[test]
    fn moving_to_the_parent_is_the_rotation_matrix_congruence() {
        let body = sample_body();
        let x = sample_transform();
        let moved = body.to_parent(&x);
        let e = x.rotation();
        assert!((moved.com - (x.origin + e * body.com)).norm() < 1e-15);
        assert!((moved.inertia_com - e * body.inertia_com * e.transpose()).norm() < 1e-15);
    }

    #[test]
    fn bias_force_does_no_work() {
        let body = RigidInertia {
            mass: 3.0,
            com: Vector3::new(-0.1, 0.02, 0.03),
            inertia_com: Matrix3::from_diagonal(&Vector3::new(0.05, 0.01, 0.06)),
        };
        let v = Vector6::new(0.3, -0.1, 0.2, 0.5, -0.7, 0.9);
        let bias = cross_force(&v, &(body.matrix() * v));
        assert!(bias.dot(&v).abs() < 1e-12);
        assert!(cross_motion(&v, &v).norm() < 1e-15);
    }
}
