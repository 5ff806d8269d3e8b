//! The 8×8 joint-space inertia matrix M(q), two ways, and the fast solve M a = b.
//!
//! **Composite rigid body (fast path).** The tree is hull → wing₁, hull → wing₂, so M has an
//! arrow shape: M = [[I_c, F₁, F₂], [F₁ᵀ, d₁, 0], [F₂ᵀ, 0, d₂]] with I_c = M_RB + M_A + Σ I_iᴮ
//! (each wing's inertia moved to the body origin), F_i = X_iᵀ I_i S (the wing's inertia along
//! its joint axis seen at the hull), d_i = Sᵀ I_i S. The wings never couple to each other.
//!
//! I_c itself has structure: its linear block D = (m + Σ m_i) 1 + diag(X_u̇, Y_v̇, Z_ẇ) is
//! diagonal and constant, its off-diagonal blocks are ∓S(h) with h the vehicle's first moment
//! of mass, and only h and the rotational block J change with the joint angles.
//!
//! **Solve (fast path).** [`solve`] eliminates the three linear accelerations first (D is
//! diagonal, so D⁻¹ is three constants): what remains is a 5×5 system in the angular and joint
//! accelerations, K = [[J − Sᵀ D⁻¹ S, G], [Gᵀ, diag(d) − F_linᵀ D⁻¹ F_lin]] with
//! G_i = F_ang,i − h × D⁻¹ F_lin,i, solved by a written-out LDLᵀ; the linear accelerations
//! follow by back-substitution. M is never formed.
//!
//! **Wings with added mass.** Their added inertia I_a acts normal to the plate only, so the
//! linear block of I_c is no longer a constant diagonal: M is then formed densely and solved
//! by a general LDLᵀ (a slower path, taken only when `wing.added_mass_factor` > 0).
//!
//! **Algorithm 1 (the paper's reference path).** Column i is the inverse dynamics at zero
//! velocity with unit acceleration e_i, minus the same at zero acceleration, with gravity off:
//! only the acceleration-dependent terms remain. Eight RNEA calls and one more.

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

use crate::dynamics::ldlt::{Vector5, solve_spd5_lanes};
use crate::dynamics::rnea::inverse_dynamics;
use crate::kinematics::Kinematics;
use crate::loads::{self, Actuation, Generalized, GeneralizedOf};
use crate::model::{JOINT_AXIS, Model, Physics};
use crate::sea::Sea;
use crate::simd::{Lane, cross, dot};
use crate::spatial::{ang, join, lin, skew};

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

/// The parts of M(q) that depend on the joint angles.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WingTerms<T: Lane> {
    /// Σ m_i c_i, the wings' first moment of mass at the body origin (kg m).
    first_moment: Vector3<T>,
    /// Σ (I_c,i − m_i S(c_i) S(c_i)), their rotational inertia about the body origin.
    rotational: Matrix3<T>,
    /// F_i.
    coupling: [Vector6<T>; 2],
    /// d_i.
    joint: [T; 2],
}

/// Each wing's inertia in the hull frame at its joint angle, from the polynomials in
/// (cos q, sin q) of [`crate::model::WingInertiaInBody`].
#[inline(always)]
fn wing_terms<T: Lane>(model: &Physics<T>, kin: &Kinematics<T>) -> WingTerms<T> {
    let mut first_moment = crate::simd::zeros();
    let mut rotational = crate::simd::zeros();
    let mut coupling = [crate::simd::zeros(); 2];
    let mut joint = [T::zero(); 2];
    for i in 0..2 {
        let wing = &model.wings[i];
        let frame = &kin.wings[i];
        let (moment, inertia, column) = wing.inertia_in_body.at(frame.sin, frame.cos);
        first_moment += moment;
        rotational += inertia;
        coupling[i] = column;
        joint[i] = wing.inertia[(JOINT_AXIS, JOINT_AXIS)];
    }
    WingTerms {
        first_moment,
        rotational,
        coupling,
        joint,
    }
}

/// M(q) by composite rigid bodies, as a matrix (for diagnostics, energy and momentum; the
/// integrator uses [`solve`]).
pub fn composite(model: &Model, kin: &Kinematics) -> ArrowMassMatrix {
    let w = wing_terms(&model.physics, kin);
    let mut hull = model.physics.hull.fixed_vehicle_inertia;
    let s = skew(&w.first_moment);
    let mut upper = hull.fixed_view_mut::<3, 3>(0, 3);
    upper -= s;
    let mut lower = hull.fixed_view_mut::<3, 3>(3, 0);
    lower += s;
    let mut angular = hull.fixed_view_mut::<3, 3>(3, 3);
    angular += w.rotational;
    let mut out = ArrowMassMatrix {
        hull,
        coupling: w.coupling,
        joint: w.joint,
    };
    for i in 0..2 {
        if model.physics.wings[i].added_mass {
            let (h, f, d) = added_terms(&model.physics.wings[i].added_inertia, &kin.wings[i]);
            out.hull += h;
            out.coupling[i] += f;
            out.joint[i] += d;
        }
    }
    out
}

/// A wing's added inertia I_a (wing axes, at the hinge) seen in M: X_iᵀ I_a X_i in the hull
/// block, X_iᵀ I_a S in the coupling column, Sᵀ I_a S on the joint's diagonal.
#[inline(always)]
pub fn added_terms<T: Lane>(
    added: &Matrix6<T>,
    frame: &crate::spatial::Transform<T>,
) -> (Matrix6<T>, Vector6<T>, T) {
    let mut hull = crate::simd::zeros::<T, 6, 6>();
    for k in 0..6 {
        let mut e = crate::simd::zeros::<T, 6, 1>();
        e[k] = T::one();
        let column =
            frame.force_to_parent(&crate::simd::mat_vec(added, &frame.motion_to_child(&e)));
        for r in 0..6 {
            hull[(r, k)] = column[r];
        }
    }
    let mut axis = crate::simd::zeros::<T, 6, 1>();
    axis[JOINT_AXIS] = T::one();
    let coupling = frame.force_to_parent(&crate::simd::mat_vec(added, &axis));
    (hull, coupling, added[(JOINT_AXIS, JOINT_AXIS)])
}

/// M a = b for wings with added mass: M (composite rigid bodies plus each wing's
/// [`added_terms`]) formed densely in lanes and solved by an 8×8 LDLᵀ. The added mass is
/// anisotropic (normal to the plate only), so the linear block is no longer the constant
/// diagonal the structured [`solve_lanes`] eliminates first.
#[inline(never)]
fn solve_general_lanes<T: Lane>(
    model: &Physics<T>,
    kin: &Kinematics<T>,
    b: &GeneralizedOf<T>,
) -> (GeneralizedOf<T>, T::Mask) {
    let hull = &model.hull;
    let w = wing_terms(model, kin);
    let mut m = crate::simd::zeros::<T, 8, 8>();
    let s = skew(&w.first_moment);
    for r in 0..6 {
        for c in 0..6 {
            m[(r, c)] = hull.fixed_vehicle_inertia[(r, c)];
        }
    }
    for r in 0..3 {
        for c in 0..3 {
            m[(r, 3 + c)] -= s[(r, c)];
            m[(3 + r, c)] += s[(r, c)];
            m[(3 + r, 3 + c)] += w.rotational[(r, c)];
        }
    }
    let mut coupling = w.coupling;
    let mut joint = w.joint;
    for i in 0..2 {
        let wing = &model.wings[i];
        if wing.added_mass {
            let (h, f, d) = added_terms(&wing.added_inertia, &kin.wings[i]);
            for r in 0..6 {
                for c in 0..6 {
                    m[(r, c)] += h[(r, c)];
                }
            }
            coupling[i] += f;
            joint[i] += d;
        }
        for r in 0..6 {
            m[(r, 6 + i)] = coupling[i][r];
            m[(6 + i, r)] = coupling[i][r];
        }
        m[(6 + i, 6 + i)] = joint[i];
    }
    crate::dynamics::ldlt::solve_spd_lanes(&m, b)
}

/// Solves M(q) a = b (M by composite rigid bodies) by eliminating the linear accelerations
/// and a 5×5 LDLᵀ (see the module notes); None if M is not positive definite.
#[inline(always)]
pub fn solve(model: &Model, kin: &Kinematics, b: &Generalized) -> Option<Generalized> {
    let (a, ok) = solve_lanes(&model.physics, kin, b);
    ok.then_some(a)
}

/// [`solve`] per lane: the accelerations and whether each lane's M was positive definite.
#[inline(always)]
pub fn solve_lanes<T: Lane>(
    model: &Physics<T>,
    kin: &Kinematics<T>,
    b: &GeneralizedOf<T>,
) -> (GeneralizedOf<T>, T::Mask) {
    if model.wings[0].added_mass || model.wings[1].added_mass {
        return solve_general_lanes(model, kin, b);
    }
    let hull = &model.hull;
    let w = wing_terms(model, kin);
    let h = hull.fixed_first_moment + w.first_moment;
    let j = hull.fixed_rotational + w.rotational;
    let d_inv = &hull.linear_inertia_inverse;
    let (f_lin, f_ang) = (
        [lin(&w.coupling[0]), lin(&w.coupling[1])],
        [ang(&w.coupling[0]), ang(&w.coupling[1])],
    );
    let b_lin = Vector3::new(b[0], b[1], b[2]);
    let b_ang = Vector3::new(b[3], b[4], b[5]);
    let u = d_inv.component_mul(&b_lin);
    let v = [
        d_inv.component_mul(&f_lin[0]),
        d_inv.component_mul(&f_lin[1]),
    ];

    let mut k = crate::simd::zeros::<T, 5, 5>();
    // J − Sᵀ D⁻¹ S, S = S(h), lower triangle.
    let (hx, hy, hz) = (h.x, h.y, h.z);
    k[(0, 0)] = j[(0, 0)] - (d_inv.y * hz * hz + d_inv.z * hy * hy);
    k[(1, 1)] = j[(1, 1)] - (d_inv.x * hz * hz + d_inv.z * hx * hx);
    k[(2, 2)] = j[(2, 2)] - (d_inv.x * hy * hy + d_inv.y * hx * hx);
    k[(1, 0)] = j[(1, 0)] + d_inv.z * hx * hy;
    k[(2, 0)] = j[(2, 0)] + d_inv.y * hx * hz;
    k[(2, 1)] = j[(2, 1)] + d_inv.x * hy * hz;
    for i in 0..2 {
        let g = f_ang[i] - cross(&h, &v[i]);
        k[(3 + i, 0)] = g.x;
        k[(3 + i, 1)] = g.y;
        k[(3 + i, 2)] = g.z;
    }
    k[(3, 3)] = w.joint[0] - dot(&f_lin[0], &v[0]);
    k[(4, 3)] = -dot(&f_lin[1], &v[0]);
    k[(4, 4)] = w.joint[1] - dot(&f_lin[1], &v[1]);
    let rhs_ang = b_ang - cross(&h, &u);
    let rhs = Vector5::new(
        rhs_ang.x,
        rhs_ang.y,
        rhs_ang.z,
        b[6] - dot(&f_lin[0], &u),
        b[7] - dot(&f_lin[1], &u),
    );
    let (y, ok) = solve_spd5_lanes(&k, &rhs);
    let angular = Vector3::new(y[0], y[1], y[2]);
    let linear =
        d_inv.component_mul(&(b_lin + cross(&h, &angular) - f_lin[0] * y[3] - f_lin[1] * y[4]));
    let mut a = crate::simd::zeros::<T, 8, 1>();
    a.fixed_rows_mut::<6>(0).copy_from(&join(&linear, &angular));
    a[6] = y[3];
    a[7] = y[4];
    (a, ok)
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
}

/// M(q) by the paper's Algorithm 1: columns from inverse dynamics with the full load model,
/// zero velocity, unit accelerations and gravity off, minus the zero-acceleration call.
pub fn algorithm1(
    model: &Model,
    sea: &Sea,
    kin: &Kinematics,
    actuation: &Actuation,
    time: f64,
) -> Matrix8 {
    let zero = Generalized::zeros();
    let loads = loads::compute(&model.physics, sea, kin, &zero, actuation, time, false);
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
