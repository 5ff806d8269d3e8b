//! Recursive Newton–Euler inverse dynamics for the floating hull and its two hinged wings.
//!
//! Forward pass (wing frames): v_i = X_i ν + S q̇_i, a_i = X_i ν̇ + S q̈_i + v_i ×ₘ S q̇_i.
//! Backward pass: f_i = I_i a_i + v_i ×* I_i v_i − f_ext,i; τ_i = Sᵀ f_i − τ_joint,i;
//! hull: f₀ = (M_RB + M_A) ν̇ + ν ×* M_RB ν − f_ext,0 + Σ X_iᵀ f_i.
//! The hull's added mass resists acceleration here; its Coriolis term C_A(ν_r)ν_r uses the
//! velocity relative to the water and is an external load (see [`crate::loads`]). The same
//! holds for the wings' added mass I_a when `wing.added_mass_factor` > 0.
//! Returns the generalised force [f₀ (6); τ₁; τ₂] the motion would need; the vehicle has no
//! actuators on these coordinates, so forward dynamics solves for the motion that makes it 0.
//! Cost: about 300 flops; [`bias`], the zero-acceleration case every derivative evaluation
//! needs, skips the acceleration terms and reuses the wing velocities of the loads.

use nalgebra::Vector6;

use crate::kinematics::Kinematics;
use crate::loads::{Generalized, GeneralizedOf, Loads, wing_velocity};
use crate::model::{JOINT_AXIS, Model, Physics};
use crate::simd::Lane;
use crate::spatial::{cross_force, cross_motion};

/// The generalised force needed for `acceleration` at `velocity`, given the external `loads`
/// (None: no external loads at all).
pub fn inverse_dynamics(
    model: &Model,
    kin: &Kinematics,
    velocity: &Generalized,
    acceleration: &Generalized,
    loads: Option<&Loads>,
) -> Generalized {
    let twist = velocity.fixed_rows::<6>(0).into_owned();
    let twist_rate = acceleration.fixed_rows::<6>(0).into_owned();
    let hull = &model.physics.hull;
    let mut hull_force =
        hull.total_inertia * twist_rate + cross_force(&twist, &(hull.rigid_inertia * twist));
    if let Some(l) = loads {
        hull_force -= l.hull;
    }
    let mut out = Generalized::zeros();
    for i in 0..2 {
        let x = &kin.wings[i];
        let v = wing_velocity(kin, velocity, i);
        let mut joint_rate = Vector6::zeros();
        joint_rate[JOINT_AXIS] = velocity[6 + i];
        let mut a = x.motion_to_child(&twist_rate) + cross_motion(&v, &joint_rate);
        a[JOINT_AXIS] += acceleration[6 + i];
        let wing = &model.physics.wings[i];
        let inertia = &wing.inertia;
        let mut f = inertia * a + cross_force(&v, &(inertia * v));
        if wing.added_mass {
            // The added mass resists the acceleration; its velocity terms are loads
            // (relative to the water, crate::loads).
            f += wing.added_inertia * a;
        }
        let mut tau = 0.0;
        if let Some(l) = loads {
            f -= l.wings[i];
            tau = l.joints[i];
        }
        out[6 + i] = f[JOINT_AXIS] - tau;
        hull_force += x.force_to_parent(&f);
    }
    out.fixed_rows_mut::<6>(0).copy_from(&hull_force);
    out
}

/// τ_n: the inverse dynamics at zero acceleration, with `loads` computed at the same
/// `velocity` (their wing velocities are reused). Equal to
/// `inverse_dynamics(model, kin, velocity, &0, Some(loads))` without its multiplications by
/// the zero acceleration; the wing inertias are applied in their structured form
/// ([`crate::spatial::RigidInertia::apply`]) where the reference uses the 6×6 matrices.
#[inline(always)]
pub fn bias<T: Lane>(
    model: &Physics<T>,
    kin: &Kinematics<T>,
    velocity: &GeneralizedOf<T>,
    loads: &Loads<T>,
) -> GeneralizedOf<T> {
    let twist = crate::loads::twist_of(velocity);
    let hull = &model.hull;
    let mut hull_force =
        cross_force(&twist, &crate::simd::mat_vec(&hull.rigid_inertia, &twist)) - loads.hull;
    let mut out = crate::simd::zeros::<T, 8, 1>();
    for i in 0..2 {
        let v = &loads.wing_velocities[i];
        let mut joint_rate = crate::simd::zeros::<T, 6, 1>();
        joint_rate[JOINT_AXIS] = velocity[6 + i];
        let a = cross_motion(v, &joint_rate);
        let wing = &model.wings[i];
        let body = &wing.body;
        let mut f = body.apply(&a) + cross_force(v, &body.apply(v)) - loads.wings[i];
        if wing.added_mass {
            // The added mass against the velocity part of the wing's acceleration, v ×ₘ S q̇.
            f += crate::simd::mat_vec(&wing.added_inertia, &a);
        }
        out[6 + i] = f[JOINT_AXIS] - loads.joints[i];
        hull_force += kin.wings[i].force_to_parent(&f);
    }
    out.fixed_rows_mut::<6>(0).copy_from(&hull_force);
    out
}
