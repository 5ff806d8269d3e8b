//! The 8×8 joint-space inertia matrix M(q), two ways.
//!
//! **Composite rigid body (fast path).** The tree is hull → wing₁, hull → wing₂, so M has an
//! arrow shape: M = [[I_c, F₁, F₂], [F₁ᵀ, d₁, 0], [F₂ᵀ, 0, d₂]] with I_c = M_RB + M_A + Σ I_iᴮ
//! (each wing's inertia moved to the body origin), F_i = X_iᵀ I_i S (the wing's inertia along
//! its joint axis seen at the hull), d_i = Sᵀ I_i S. The wings never couple to each other.
//! Solving M a = b by the Schur complement on the 2×2 diagonal block costs one 6×6 LDLᵀ.
//!
//! **Algorithm 1 (the paper's reference path).** Column i is the inverse dynamics at zero
//! velocity with unit acceleration e_i, minus the same at zero acceleration, with gravity off:
//! only the acceleration-dependent terms remain. Eight RNEA calls and one more.

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

use crate::dynamics::ldlt::solve_spd6;
use crate::dynamics::rnea::inverse_dynamics;
use crate::kinematics::Kinematics;
use crate::loads::{self, Actuation, Generalized};
use crate::model::{JOINT_AXIS, Model};
use crate::spatial::skew;

/// The dense 8×8 mass matrix.
pub type Matrix8 = SMatrix<f64, 8, 8>;

/// M(q) in its arrow form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArrowMassMatrix {
    /// I_c, the composite inertia of the whole vehicle at the body origin (6×6).
    pub hull: Matrix6<f64>,
    /// F_i, hull–joint coupling columns.
    pub coupling: [Vector6<f64>; 2],
    /// d_i, the joints' own inertia (kg m²).
    pub joint: [f64; 2],
}

/// M(q) by composite rigid bodies. The configuration-independent part of I_c (the hull's
/// M_RB + M_A and the wings' masses) is precomputed; per call only each wing's first moment
/// m c and rotational inertia about the body origin are moved into the hull frame.
#[inline]
pub fn composite(model: &Model, kin: &Kinematics) -> ArrowMassMatrix {
    let mut first_moment = Vector3::zeros();
    let mut rotational = Matrix3::zeros();
    let mut coupling = [Vector6::zeros(); 2];
    let mut joint = [0.0; 2];
    for i in 0..2 {
        let wing = &model.wings[i];
        let (sin, cos) = kin.joint_sin_cos[i];
        let body = wing.body.rotated_about_y(sin, cos, &wing.hinge);
        first_moment += body.com * body.mass;
        rotational += body.rotational_at_origin();
        coupling[i] = kin.wings[i].force_to_parent(&wing.joint_axis_inertia);
        joint[i] = wing.joint_axis_inertia[JOINT_AXIS];
    }
    let mut hull = model.hull.fixed_vehicle_inertia;
    let s = skew(&first_moment);
    let mut upper = hull.fixed_view_mut::<3, 3>(0, 3);
    upper -= s;
    let mut lower = hull.fixed_view_mut::<3, 3>(3, 0);
    lower += s;
    let mut angular = hull.fixed_view_mut::<3, 3>(3, 3);
    angular += rotational;
    ArrowMassMatrix {
        hull,
        coupling,
        joint,
    }
}

impl ArrowMassMatrix {
    /// The dense matrix.
    pub fn to_dense(&self) -> Matrix8 {
        let mut m = Matrix8::zeros();
        m.fixed_view_mut::<6, 6>(0, 0).copy_from(&self.hull);
        for i in 0..2 {
            m.fixed_view_mut::<6, 1>(0, 6 + i)
                .copy_from(&self.coupling[i]);
            m.fixed_view_mut::<1, 6>(6 + i, 0)
                .copy_from(&self.coupling[i].transpose());
            m[(6 + i, 6 + i)] = self.joint[i];
        }
        m
    }

    /// Solves M x = b by the Schur complement of the joint block; None if M is not positive
    /// definite.
    #[inline]
    pub fn solve(&self, b: &Generalized) -> Option<Generalized> {
        let mut schur = self.hull;
        let mut rhs = b.fixed_rows::<6>(0).into_owned();
        for i in 0..2 {
            let f = &self.coupling[i];
            let scaled = f / self.joint[i];
            subtract_lower_outer_product(&mut schur, &scaled, f);
            rhs.axpy(-b[6 + i], &scaled, 1.0);
        }
        let hull_acc = solve_spd6(&schur, &rhs)?;
        let mut x = Generalized::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&hull_acc);
        for i in 0..2 {
            x[6 + i] = (b[6 + i] - self.coupling[i].dot(&hull_acc)) / self.joint[i];
        }
        Some(x)
    }
}

/// a ← a − u vᵀ on the lower triangle only (all the LDLᵀ solve reads).
#[inline]
fn subtract_lower_outer_product(a: &mut Matrix6<f64>, u: &Vector6<f64>, v: &Vector6<f64>) {
    for col in 0..6 {
        for row in col..6 {
            a[(row, col)] -= u[row] * v[col];
        }
    }
}

/// M(q) by the paper's Algorithm 1: columns from inverse dynamics with the full load model,
/// zero velocity, unit accelerations and gravity off, minus the zero-acceleration call.
pub fn algorithm1(model: &Model, kin: &Kinematics, actuation: &Actuation, time: f64) -> Matrix8 {
    let zero = Generalized::zeros();
    let loads = loads::compute(model, kin, &zero, actuation, time, false);
    let offset = inverse_dynamics(model, kin, &zero, &zero, Some(&loads));
    let mut m = Matrix8::zeros();
    for i in 0..8 {
        let mut e = Generalized::zeros();
        e[i] = 1.0;
        let column = inverse_dynamics(model, kin, &zero, &e, Some(&loads)) - offset;
        m.set_column(i, &column);
    }
    m
}
