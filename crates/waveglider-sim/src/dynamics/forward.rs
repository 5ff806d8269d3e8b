//! Forward dynamics ζ̇ = M(q)⁻¹ (τ − τ_n) (paper eq. 11), with τ = 0: every force is a load.
//!
//! τ_n is one RNEA call at the actual velocity, zero acceleration, with all loads (the bias
//! force). The fast path takes M from composite rigid bodies and solves by its arrow and
//! block structure without forming it; the reference path is the paper's Algorithm 1 with a dense 8×8 Cholesky.

use nalgebra::Cholesky;

use crate::dynamics::mass_matrix::{self, Matrix8};
use crate::dynamics::rnea::{self, inverse_dynamics};
use crate::kinematics::Kinematics;
use crate::loads::{Actuation, Generalized, GeneralizedOf, Loads};
use crate::model::{Model, Physics};
use crate::sea::Sea;
use crate::simd::Lane;

/// The bias force τ_n: what the motion needs at zero acceleration (`loads` computed at
/// `velocity`).
#[inline(always)]
pub fn bias(model: &Model, kin: &Kinematics, velocity: &Generalized, loads: &Loads) -> Generalized {
    rnea::bias(&model.physics, kin, velocity, loads)
}

/// τ_n by the general inverse dynamics, as the paper's Algorithm 1 computes it.
pub fn bias_reference(
    model: &Model,
    kin: &Kinematics,
    velocity: &Generalized,
    loads: &Loads,
) -> Generalized {
    inverse_dynamics(model, kin, velocity, &Generalized::zeros(), Some(loads))
}

/// Accelerations by composite rigid bodies and the structured solve. None if M is singular.
#[inline(always)]
pub fn accelerations(
    model: &Model,
    kin: &Kinematics,
    velocity: &Generalized,
    loads: &Loads,
) -> Option<Generalized> {
    let (a, ok) = accelerations_lanes(&model.physics, kin, velocity, loads);
    ok.then_some(a)
}

/// [`accelerations`] per lane, with whether each lane's mass matrix was positive definite.
#[inline(always)]
pub fn accelerations_lanes<T: Lane>(
    model: &Physics<T>,
    kin: &Kinematics<T>,
    velocity: &GeneralizedOf<T>,
    loads: &Loads<T>,
) -> (GeneralizedOf<T>, T::Mask) {
    let tau_n = rnea::bias(model, kin, velocity, loads);
    mass_matrix::solve_lanes(model, kin, &(-tau_n))
}

/// Accelerations by the paper's Algorithm 1 (reference path). None if M is not positive
/// definite.
pub fn accelerations_algorithm1(
    model: &Model,
    sea: &Sea,
    kin: &Kinematics,
    velocity: &Generalized,
    loads: &Loads,
    actuation: &Actuation,
    time: f64,
) -> Option<Generalized> {
    let tau_n = bias_reference(model, kin, velocity, loads);
    let m: Matrix8 = mass_matrix::algorithm1(model, sea, kin, actuation, time);
    Cholesky::new(m).map(|c| c.solve(&(-tau_n)))
}
