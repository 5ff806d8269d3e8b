//! [`F64x4`]: four f64 lanes, the portable build's lane type (of the lane kernel and of the
//! spectral sea's sum over its components): +, −, ×, ÷, √, |x|, negation, the comparisons and
//! the selects are `wide`'s vector instructions for the build's baseline target (on x86-64,
//! SSE2: two lanes per instruction), each the IEEE operation per lane; the rest goes lane by
//! lane through the scalar functions. No fused multiply–add. The AVX2 build has its own lane
//! type on the AVX instructions ([`super::kernel`]). Also the [`Pack`]
//! trait, which packs four scalar models, waves or matrices into any four-lane type.

use std::fmt::Debug;
use std::ops::{
    Add, AddAssign, BitAnd, BitOr, Div, DivAssign, Mul, MulAssign, Neg, Not, Sub, SubAssign,
};

use nalgebra::SMatrix;
use num_traits::{One, Zero};
use wide::f64x4;

use super::lane::{Lane, Lane4, WIDTH};

/// Four f64 lanes: lane *l* belongs to env *l* of a pack.
#[derive(Clone, Copy, PartialEq, Debug, Default)]
#[repr(C, align(32))]
pub struct F64x4(pub [f64; WIDTH]);

/// A truth value per lane of an [`F64x4`]: all ones or all zeros, as a vector comparison
/// gives it, so that comparisons, mask logic and selects compile to vector instructions.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub struct Mask4(pub [u64; WIDTH]);

/// All ones for true, zero for false.
#[inline(always)]
fn mask_bits(b: bool) -> u64 {
    0u64.wrapping_sub(u64::from(b))
}

/// `[f(0), f(1), f(2), f(3)]`, written out: the optimiser keeps it in registers (an
/// iterator or `array::from_fn` goes through memory one lane at a time).
macro_rules! each {
    (|$i:ident| $e:expr) => {
        [
            {
                let $i = 0;
                $e
            },
            {
                let $i = 1;
                $e
            },
            {
                let $i = 2;
                $e
            },
            {
                let $i = 3;
                $e
            },
        ]
    };
}

macro_rules! lanewise {
    ($a:expr, $b:expr, $op:tt) => {
        F64x4::of($a.wide() $op $b.wide())
    };
}

macro_rules! binary {
    ($trait:ident, $f:ident, $assign:ident, $af:ident, $op:tt) => {
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: F64x4) -> F64x4 {
                lanewise!(self, o, $op)
            }
        }
        impl $assign for F64x4 {
            #[inline(always)]
            fn $af(&mut self, o: F64x4) {
                *self = lanewise!(*self, o, $op);
            }
        }
    };
}

binary!(Add, add, AddAssign, add_assign, +);
binary!(Sub, sub, SubAssign, sub_assign, -);
binary!(Mul, mul, MulAssign, mul_assign, *);
binary!(Div, div, DivAssign, div_assign, /);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        // Flips the sign bit of each lane, as f64's negation does.
        F64x4::of(-self.wide())
    }
}

impl Zero for F64x4 {
    #[inline(always)]
    fn zero() -> Self {
        F64x4([0.0; WIDTH])
    }
    #[inline(always)]
    fn is_zero(&self) -> bool {
        self.0.iter().all(|v| *v == 0.0)
    }
}

impl One for F64x4 {
    #[inline(always)]
    fn one() -> Self {
        F64x4([1.0; WIDTH])
    }
}

impl BitAnd for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn bitand(self, o: Mask4) -> Mask4 {
        Mask4([
            self.0[0] & o.0[0],
            self.0[1] & o.0[1],
            self.0[2] & o.0[2],
            self.0[3] & o.0[3],
        ])
    }
}

impl BitOr for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn bitor(self, o: Mask4) -> Mask4 {
        Mask4([
            self.0[0] | o.0[0],
            self.0[1] | o.0[1],
            self.0[2] | o.0[2],
            self.0[3] | o.0[3],
        ])
    }
}

impl Not for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn not(self) -> Mask4 {
        Mask4(each!(|i| !self.0[i]))
    }
}

impl F64x4 {
    /// The same lanes as `wide`'s four-lane type (whose operations are the SSE2 or AVX
    /// instructions of the build's target: the IEEE operation per lane).
    #[inline(always)]
    fn wide(self) -> f64x4 {
        f64x4::from(self.0)
    }
    #[inline(always)]
    fn of(v: f64x4) -> Self {
        F64x4(v.to_array())
    }
    /// A comparison's all-ones-or-zeros lanes as a mask.
    #[inline(always)]
    fn mask(v: f64x4) -> Mask4 {
        Mask4(v.to_array().map(f64::to_bits))
    }
}

impl Mask4 {
    #[inline(always)]
    fn wide(self) -> f64x4 {
        f64x4::from(self.0.map(f64::from_bits))
    }
}

impl Lane for F64x4 {
    type Mask = Mask4;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F64x4([v; WIDTH])
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn from_lanes(mut f: impl FnMut(usize) -> f64) -> Self {
        F64x4(each!(|i| f(i)))
    }
    #[inline(always)]
    fn from_lane_pairs(mut f: impl FnMut(usize) -> (f64, f64)) -> (Self, Self) {
        let p = each!(|i| f(i));
        (F64x4(each!(|i| p[i].0)), F64x4(each!(|i| p[i].1)))
    }
    #[inline(always)]
    fn mask_from_lanes(mut f: impl FnMut(usize) -> bool) -> Mask4 {
        Mask4(each!(|i| mask_bits(f(i))))
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        F64x4(each!(|i| f(self.0[i])))
    }
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        F64x4(each!(|i| f(self.0[i], o.0[i])))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // Correctly rounded, as f64::sqrt.
        F64x4::of(self.wide().sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // Clears the sign bit, as f64::abs.
        F64x4::of(self.wide().abs())
    }
    #[inline(always)]
    fn lt(self, other: Self) -> Mask4 {
        // Ordered: false for NaN, as the scalar comparison.
        F64x4::mask(self.wide().simd_lt(other.wide()))
    }
    #[inline(always)]
    fn le(self, other: Self) -> Mask4 {
        // Ordered: false for NaN, as the scalar comparison.
        F64x4::mask(self.wide().simd_le(other.wide()))
    }
    #[inline(always)]
    fn ge(self, other: Self) -> Mask4 {
        // Ordered: false for NaN, as the scalar comparison.
        F64x4::mask(self.wide().simd_ge(other.wide()))
    }
    #[inline(always)]
    fn eq_mask(self, other: Self) -> Mask4 {
        // Ordered: false for NaN, as the scalar comparison.
        F64x4::mask(self.wide().simd_eq(other.wide()))
    }
    #[inline(always)]
    fn select(mask: Mask4, a: Self, b: Self) -> Self {
        // Bit for bit `a` where the mask is all ones, `b` where it is zero.
        F64x4::of(mask.wide().bitselect(a.wide(), b.wide()))
    }
    #[inline(always)]
    fn all(mask: Mask4) -> bool {
        mask.0[0] & mask.0[1] & mask.0[2] & mask.0[3] != 0
    }
    #[inline(always)]
    fn any(mask: Mask4) -> bool {
        mask.0[0] | mask.0[1] | mask.0[2] | mask.0[3] != 0
    }
}

impl Lane4 for F64x4 {
    #[inline(always)]
    fn from_array(a: [f64; WIDTH]) -> Self {
        F64x4(a)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; WIDTH] {
        self.0
    }
    #[inline(always)]
    fn mask_from_array(a: [bool; WIDTH]) -> Mask4 {
        Mask4(a.map(mask_bits))
    }
    #[inline(always)]
    fn mask_to_array(m: Mask4) -> [bool; WIDTH] {
        m.0.map(|b| b != 0)
    }
}

/// Scalar data packed into lanes: lane *l* of the result is `lanes[l]`.
pub trait Pack {
    /// The packed form, for the lane type `L`.
    type Packed<L: Lane4>;
    /// Packs four values.
    fn pack<L: Lane4>(lanes: [&Self; WIDTH]) -> Self::Packed<L>;
    /// Whether `self` and `other` can share a pack: they make the same structural choices
    /// (the plain values a pack takes from its first lane). Always, for numbers.
    #[inline(always)]
    fn packable(&self, _other: &Self) -> bool {
        true
    }
}

/// [`Pack`] for a struct generic over its lane type (`T: Lane = f64`), from one list of its
/// fields: the lane fields, each packed lane by lane, then (after `keep`) the structural
/// fields, plain values that a pack takes from its first lane and that [`Pack::packable`]
/// compares. Every field is named once.
macro_rules! pack_fields {
    ($ty:ident { $($f:ident),* $(,)? } $(keep { $($k:ident),* $(,)? })?) => {
        impl $crate::simd::pack::Pack for $ty {
            type Packed<L: $crate::simd::lane::Lane4> = $ty<L>;
            #[inline(always)]
            fn pack<L: $crate::simd::lane::Lane4>(l: [&Self; $crate::simd::lane::WIDTH]) -> $ty<L> {
                $ty {
                    $($f: $crate::simd::pack::Pack::pack(l.map(|x| &x.$f)),)*
                    $($($k: l[0].$k,)*)?
                }
            }
            fn packable(&self, other: &Self) -> bool {
                true $(&& $crate::simd::pack::Pack::packable(&self.$f, &other.$f))*
                    $($(&& self.$k == other.$k)*)?
            }
        }
    };
}
pub(crate) use pack_fields;

impl Pack for f64 {
    type Packed<L: Lane4> = L;
    #[inline(always)]
    fn pack<L: Lane4>(l: [&f64; WIDTH]) -> L {
        L::from_array([*l[0], *l[1], *l[2], *l[3]])
    }
}

impl<const R: usize, const C: usize> Pack for SMatrix<f64, R, C> {
    type Packed<L: Lane4> = SMatrix<L, R, C>;
    #[inline(always)]
    fn pack<L: Lane4>(l: [&Self; WIDTH]) -> SMatrix<L, R, C> {
        SMatrix::from_fn(|i, j| {
            L::from_array([l[0][(i, j)], l[1][(i, j)], l[2][(i, j)], l[3][(i, j)]])
        })
    }
}

impl<X: Pack, const N: usize> Pack for [X; N] {
    type Packed<L: Lane4> = [X::Packed<L>; N];
    #[inline(always)]
    fn pack<L: Lane4>(l: [&Self; WIDTH]) -> Self::Packed<L> {
        std::array::from_fn(|k| X::pack([&l[0][k], &l[1][k], &l[2][k], &l[3][k]]))
    }
    fn packable(&self, other: &Self) -> bool {
        self.iter().zip(other).all(|(a, b)| a.packable(b))
    }
}

/// Lane `l` of a packed matrix.
#[inline(always)]
pub fn lane_of<L: Lane4, const R: usize, const C: usize>(
    m: &SMatrix<L, R, C>,
    l: usize,
) -> SMatrix<f64, R, C> {
    m.map(|v| v.to_array()[l])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_operation_is_the_scalar_one_per_lane() {
        let a = F64x4([1.5, -0.0, f64::NAN, 3e300]);
        let b = F64x4([0.25, 0.0, 2.0, -1e-300]);
        for (r, f) in [
            (a + b, (|x: f64, y: f64| x + y) as fn(f64, f64) -> f64),
            (a - b, |x, y| x - y),
            (a * b, |x, y| x * y),
            (a / b, |x, y| x / y),
            (a.max(b), f64::max),
            (a.min(b), f64::min),
        ] {
            for l in 0..WIDTH {
                assert_eq!(r.0[l].to_bits(), f(a.0[l], b.0[l]).to_bits(), "lane {l}");
            }
        }
        // The vector forms of the unary operations, comparisons and selects, against the
        // scalar ones, over signed zeros, NaN, infinities and subnormals.
        let values = [
            0.0,
            -0.0,
            1.5,
            -2.25,
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            5e-324,
            -3e300,
            2.0,
            0.25,
        ];
        for x in values.chunks_exact(WIDTH) {
            for y in values.chunks_exact(WIDTH) {
                let (x, y) = (
                    F64x4([x[0], x[1], x[2], x[3]]),
                    F64x4([y[0], y[1], y[2], y[3]]),
                );
                let (sqrt, abs, neg) = (x.sqrt(), x.abs(), -x);
                let picked = F64x4::select(x.lt(y), x, y);
                let masks = [x.lt(y), x.le(y), x.ge(y), x.eq_mask(y), x.gt(y)];
                for l in 0..WIDTH {
                    let (a, b) = (x.0[l], y.0[l]);
                    assert_eq!(sqrt.0[l].to_bits(), a.sqrt().to_bits(), "sqrt {a}");
                    assert_eq!(abs.0[l].to_bits(), a.abs().to_bits(), "abs {a}");
                    assert_eq!(neg.0[l].to_bits(), (-a).to_bits(), "neg {a}");
                    let expected = if a < b { a } else { b };
                    assert_eq!(picked.0[l].to_bits(), expected.to_bits(), "{a} {b}");
                    let truth = [a < b, a <= b, a >= b, a == b, a > b];
                    for (m, t) in masks.iter().zip(truth) {
                        assert_eq!(F64x4::mask_to_array(*m)[l], t, "{a} {b}");
                    }
                }
            }
        }
        let (s, c) = F64x4([0.3, -2.0, 1e7, 5.5]).sin_cos();
        for (l, x) in [0.3, -2.0, 1e7, 5.5].into_iter().enumerate() {
            let (ss, cc) = crate::trig::sin_cos(x);
            assert_eq!(
                (s.0[l].to_bits(), c.0[l].to_bits()),
                (ss.to_bits(), cc.to_bits())
            );
        }
    }
}
