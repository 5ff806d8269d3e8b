//! One physics for one env or for a pack of envs: the lane type.
//!
//! Every function of the hot path (kinematics, loads, the sea, the foils, hydrostatics, the
//! bias force, the structured solve, RK4) is written once, generic over a [`Lane`]: `f64` for
//! one env, [`F64x4`] for four envs side by side (structure of arrays: lane *l* of every
//! number is env *l*). There is no second copy of the physics.
//!
//! Why a lane is bitwise its scalar env:
//! - every arithmetic operation of [`F64x4`] is the same IEEE operation per lane (+, −, ×, ÷,
//!   √ are correctly rounded; `max`, `min`, `clamp`, `abs` call the scalar functions lane by
//!   lane), and no fused multiply–add is used anywhere (Rust never contracts a × b + c);
//! - the generic code runs the same operations in the same order for both types;
//! - a branch on a value becomes [`if_else`]: for `f64` it is the branch itself; for a pack it
//!   runs only the taken side when every lane agrees, and otherwise both sides and a per-lane
//!   select, so each lane gets exactly the side its own scalar run would have taken;
//! - sin/cos and atan2 have lane forms built from the lane type's own arithmetic and selects
//!   (`trig::lanes`, tested bitwise against the scalar functions);
//! - what has no lane form (the platform's `exp`, the foils' table lookup, the irregular
//!   sea's sum, the strip buoyancy) is evaluated lane by lane by the scalar function itself
//!   ([`Lane::map`], [`Lane::from_lanes`]).
//!
//! [`kernel`] steps packs of simulators on the best instruction set of the CPU; it holds the
//! crate's only `unsafe` (the AVX2 lane type and the AVX2 builds, used after the CPU check).

pub mod kernel;
mod pack;

use std::fmt::Debug;
use std::ops::{
    Add, AddAssign, BitAnd, BitOr, Div, DivAssign, Mul, MulAssign, Neg, Not, Sub, SubAssign,
};

use nalgebra::{Matrix3, SMatrix, Scalar, Vector3};
use num_traits::{One, Zero};

pub(crate) use pack::pack_fields;
pub use pack::{F64x4, Mask4, Pack, WIDTH, lane_of};

/// A lane type of [`WIDTH`] lanes, convertible to and from arrays (one value per env).
pub trait Lane4: Lane {
    /// The value whose lanes are `a`.
    fn from_array(a: [f64; WIDTH]) -> Self;
    /// Its lanes.
    fn to_array(self) -> [f64; WIDTH];
    /// The mask whose lanes are `a`.
    fn mask_from_array(a: [bool; WIDTH]) -> Self::Mask;
    /// Its lanes.
    fn mask_to_array(m: Self::Mask) -> [bool; WIDTH];
}

/// A number of the physics: one env's (`f64`) or one per lane of a pack ([`F64x4`]).
pub trait Lane:
    Scalar
    + Copy
    + Zero
    + One
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Send
    + Sync
{
    /// A truth value per lane.
    type Mask: Copy
        + Debug
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// The same value in every lane.
    fn splat(v: f64) -> Self;
    /// Lane `i`'s value.
    fn lane(self, i: usize) -> f64;
    /// The value whose lane `i` is `f(i)`.
    fn from_lanes(f: impl FnMut(usize) -> f64) -> Self;
    /// The two values whose lanes `i` are `f(i)` (one call per lane, for two results that
    /// share their work).
    fn from_lane_pairs(f: impl FnMut(usize) -> (f64, f64)) -> (Self, Self);
    /// The mask whose lane `i` is `f(i)`.
    fn mask_from_lanes(f: impl FnMut(usize) -> bool) -> Self::Mask;
    /// The scalar function `f` applied lane by lane.
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self::from_lanes(|i| f(self.lane(i)))
    }
    /// The scalar function `f` of two arguments applied lane by lane.
    #[inline(always)]
    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Self::from_lanes(|i| f(self.lane(i), other.lane(i)))
    }
    /// √x.
    fn sqrt(self) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// `f64::max` per lane.
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.zip(other, f64::max)
    }
    /// `f64::min` per lane.
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        self.zip(other, f64::min)
    }
    /// `f64::clamp` per lane.
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        Self::from_lanes(|i| self.lane(i).clamp(lo.lane(i), hi.lane(i)))
    }
    /// `f64::signum` per lane.
    #[inline(always)]
    fn signum(self) -> Self {
        self.map(f64::signum)
    }
    /// x < y.
    fn lt(self, other: Self) -> Self::Mask;
    /// x ≤ y.
    fn le(self, other: Self) -> Self::Mask;
    /// x > y.
    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        other.lt(self)
    }
    /// x ≥ y.
    fn ge(self, other: Self) -> Self::Mask;
    /// x == y.
    fn eq_mask(self, other: Self) -> Self::Mask;
    /// `a` where the mask is set, `b` elsewhere.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
    /// Every lane set.
    fn all(mask: Self::Mask) -> bool;
    /// Some lane set.
    fn any(mask: Self::Mask) -> bool;
    /// (sin x, cos x) with the bits of [`crate::trig::sin_cos`]: the branch-free lane form
    /// ([`crate::trig::lanes::sin_cos_lanes`]) when every lane is inside its range, else the
    /// scalar function lane by lane.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        if Self::all(self.abs().lt(Self::splat(crate::trig::BRANCHLESS_LIMIT))) {
            crate::trig::lanes::sin_cos_lanes(self)
        } else {
            Self::from_lane_pairs(|i| crate::trig::sin_cos(self.lane(i)))
        }
    }
    /// atan2(self, x) with the bits of [`crate::trig::atan2`]
    /// ([`crate::trig::lanes::atan2_lanes`]).
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        crate::trig::lanes::atan2_lanes(self, x)
    }
    /// The platform's eˣ, lane by lane.
    #[inline(always)]
    fn exp(self) -> Self {
        self.map(f64::exp)
    }
    /// Radians to degrees, as `f64::to_degrees`.
    #[inline(always)]
    fn to_degrees(self) -> Self {
        self.map(f64::to_degrees)
    }
}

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

impl Lane for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn from_lanes(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn from_lane_pairs(mut f: impl FnMut(usize) -> (f64, f64)) -> (f64, f64) {
        f(0)
    }
    #[inline(always)]
    fn mask_from_lanes(mut f: impl FnMut(usize) -> bool) -> bool {
        f(0)
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        f(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn signum(self) -> Self {
        f64::signum(self)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn ge(self, other: Self) -> bool {
        self >= other
    }
    #[inline(always)]
    fn eq_mask(self, other: Self) -> bool {
        self == other
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask { a } else { b }
    }
    #[inline(always)]
    fn all(mask: bool) -> bool {
        mask
    }
    #[inline(always)]
    fn any(mask: bool) -> bool {
        mask
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        crate::trig::sin_cos(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        crate::trig::atan2(self, x)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline(always)]
    fn to_degrees(self) -> Self {
        f64::to_degrees(self)
    }
}
