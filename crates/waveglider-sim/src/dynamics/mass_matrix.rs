//! The 8×8 joint-space inertia matrix M(q), two ways.
//!
//! **Composite rigid body (fast path).** The tree is hull → wing₁, hull → wing₂, so M has an
//! arrow shape: M = [[I_c, F₁, F₂], [F₁ᵀ, d₁, 0], [F₂ᵀ, 0, d₂]] with I_c = M_RB + M_A + Σ I_iᴮ
//! (each wing's inertia moved to the body origin), F_i = X_iᵀ I_i S (the wing's inertia along
//! its joint axis seen at the hull), d_i = Sᵀ I_i S. The wings never couple to each other.
//! Solving M a = b by the Schur complement on the 2×2 diagonal block costs one 6×6 Cholesky.
//!
//! **Algorithm 1 (the paper's reference path).** Column i is the inverse dynamics at zero
//! velocity with unit acceleration e_i, minus the same at zero acceleration, with gravity off:
//! only the acceleration-dependent terms remain. Eight RNEA calls and one more.

use nalgebra::{Cholesky, Matrix6, SMatrix, Vector6};

use crate::dynamics::rnea::inverse_dynamics;
use crate::kinematics::Kinematics;
use crate::loads::{self, Actuation, Generalized};
use crate::model::{JOINT_AXIS, Model};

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

/// M(q) by composite rigid bodies.
pub fn composite(model: &Model, kin: &Kinematics) -> ArrowMassMatrix {
    let mut hull = model.hull.total_inertia;
    let mut coupling = [Vector6::zeros(); 2];
    let mut joint = [0.0; 2];
    for i in 0..2 {
        let wing = &model.wings[i];
        hull += wing.body.to_parent(&kin.wings[i]).matrix();
        let along_axis = wing.inertia.column(JOINT_AXIS).into_owned();
        coupling[i] = kin.wings[i].force_to_parent(&along_axis);
        joint[i] = wing.inertia[(JOINT_AXIS, JOINT_AXIS)];
    }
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
            let inv = 1.0 / self.joint[i];
            schur -= f * f.transpose() * inv;
            rhs -= f * (b[6 + i] * inv);
        }
        let hull_acc = Cholesky::new_unchecked(schur).solve(&rhs);
        if !hull_acc.iter().all(|v| v.is_finite()) {
            return None;
        }
        let mut x = Generalized::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&hull_acc);
        for i in 0..2 {
            x[6 + i] = (b[6 + i] - self.coupling[i].dot(&hull_acc)) / self.joint[i];
        }
        Some(x)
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
