//! One physics for one env or for a pack of envs: the lane type.
//!
//! Every function of the hot path (kinematics, loads, the sea, the foils, hydrostatics, the
//! bias force, the structured solve, RK4) is written once, generic over a [`Lane`]: `f64` for
//! one env, [`F64x4`] for four envs side by side (structure of arrays: lane *l* of every
//! number is env *l*). There is no second copy of the physics.
//!
//! Why a lane is bitwise its scalar env:
//! - every arithmetic operation of [`F64x4`] is the same IEEE operation per lane (+, −, ×, ÷,
//!   √ are correctly rounded, negation and |x| touch only the sign bit; `max`, `min`, `clamp`
//!   call the scalar functions lane by lane), and no fused multiply–add is used anywhere (Rust
//!   never contracts a × b + c);
//! - the generic code runs the same operations in the same order for both types;
//! - a branch on a value becomes [`if_else`]: for `f64` it is the branch itself; for a pack it
//!   runs only the taken side when every lane agrees, and otherwise both sides and a per-lane
//!   select, so each lane gets exactly the side its own scalar run would have taken;
//! - sin/cos, atan2 and the spectral sea's e^x are written once for every lane type, from
//!   its own arithmetic and selects ([`sin_cos_lanes`], [`atan2_lanes`], [`exp_neg`]; tested
//!   bitwise against the scalar functions);
//! - what has no lane form (the platform's `exp` of the regular wave, the foils' table
//!   lookup, the irregular sea's sum, the strip buoyancy) is evaluated lane by lane by the
//!   scalar function itself ([`Lane::map`], [`Lane::from_lanes`]); the irregular sea's sum
//!   runs four of its components at a time in the same lane type ([`F64x4`]).
//!
//! [`kernel`] steps packs of simulators on the best instruction set of the CPU; it holds the
//! crate's only `unsafe` (the AVX2 lane type and the AVX2 builds, used after the CPU check).

pub mod kernel;
pub(crate) mod lane;
pub(crate) mod pack;

use nalgebra::{Matrix3, SMatrix, Vector3};

pub use lane::{Lane, Lane4, WIDTH, atan2_lanes, exp_neg, sin_cos_lanes};
pub(crate) use pack::pack_fields;
pub use pack::{F64x4, Mask4, Pack, lane_of};

/// The zero matrix, element by element (nalgebra's `zeros` fills through an iterator, which
/// the optimiser leaves as a loop for packed lanes).
#[inline(always)]
pub fn zeros<T: Lane, const R: usize, const C: usize>() -> SMatrix<T, R, C> {
    SMatrix::from_array_storage(nalgebra::ArrayStorage([[T::zero(); R]; C]))
}

/// a × b, as nalgebra computes it (y_a z_b − z_a y_b, …), written out so that it is inlined
/// for packed lanes.
#[inline(always)]
pub fn cross<T: Lane>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// v s, component by component (nalgebra's `v * s`), written out for any lane type.
#[inline(always)]
pub fn scaled<T: Lane>(v: &Vector3<T>, s: T) -> Vector3<T> {
    Vector3::new(v.x * s, v.y * s, v.z * s)
}

/// a · b for 3-vectors, as nalgebra computes it ((a₀b₀ + a₁b₁) + a₂b₂).
#[inline(always)]
pub fn dot<T: Lane>(a: &Vector3<T>, b: &Vector3<T>) -> T {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// mᵀ v for a 3×3 matrix, as nalgebra's `tr_mul` computes it (each column dotted with v).
#[inline(always)]
pub fn tr_mul<T: Lane>(m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        m[(0, 0)] * v.x + m[(1, 0)] * v.y + m[(2, 0)] * v.z,
        m[(0, 1)] * v.x + m[(1, 1)] * v.y + m[(2, 1)] * v.z,
        m[(0, 2)] * v.x + m[(1, 2)] * v.y + m[(2, 2)] * v.z,
    )
}

/// m v, with nalgebra's operation order for a fixed-size product (column by column:
/// y = m₀ v₀, then y += mⱼ vⱼ), written out so that the product is inlined for packed lanes.
#[inline(always)]
pub fn mat_vec<T: Lane, const R: usize, const C: usize>(
    m: &SMatrix<T, R, C>,
    v: &SMatrix<T, C, 1>,
) -> SMatrix<T, R, 1> {
    let mut y = [T::zero(); R];
    for (i, yi) in y.iter_mut().enumerate() {
        *yi = m[(i, 0)] * v[0];
    }
    for j in 1..C {
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = m[(i, j)] * v[j] + *yi;
        }
    }
    SMatrix::from_array_storage(nalgebra::ArrayStorage([y]))
}

/// Values that a per-lane mask can choose between.
pub trait Select<T: Lane>: Sized {
    /// `a` in the lanes where `mask` is set, `b` in the others.
    fn select(mask: T::Mask, a: Self, b: Self) -> Self;
}

impl<T: Lane, const R: usize, const C: usize> Select<T> for SMatrix<T, R, C> {
    #[inline(always)]
    fn select(mask: T::Mask, a: Self, b: Self) -> Self {
        a.zip_map(&b, |x, y| T::select(mask, x, y))
    }
}

impl<T: Lane, A: Select<T>, B: Select<T>> Select<T> for (A, B) {
    #[inline(always)]
    fn select(mask: T::Mask, a: Self, b: Self) -> Self {
        (A::select(mask, a.0, b.0), B::select(mask, a.1, b.1))
    }
}

/// `if mask { a() } else { b() }`, lane by lane: for `f64` exactly that branch; for a pack,
/// only the side every lane takes when they agree, else both sides and a per-lane select.
#[inline(always)]
pub fn if_else<T: Lane, X: Select<T>>(
    mask: T::Mask,
    a: impl FnOnce() -> X,
    b: impl FnOnce() -> X,
) -> X {
    // Each side has one call site, so that the optimiser inlines it.
    let (all, none) = (T::all(mask), !T::any(mask));
    let taken = (!none).then(a);
    let other = (!all).then(b);
    match (taken, other) {
        (Some(x), Some(y)) => X::select(mask, x, y),
        (Some(x), None) => x,
        (None, Some(y)) => y,
        (None, None) => unreachable!("a mask is all set, none set, or mixed"),
    }
}

impl<T: Lane> Select<T> for T {
    #[inline(always)]
    fn select(mask: T::Mask, a: Self, b: Self) -> Self {
        T::select(mask, a, b)
    }
}
