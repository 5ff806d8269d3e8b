//! The lane type: a number of the physics, `f64` for one env or four side by side for a pack
//! ([`Lane`], [`Lane4`]), with its functions written once for every lane type: sin/cos,
//! atan2 and e^x (x ≤ 0) from the lane type's own arithmetic and selects. Each has the bits of
//! the scalar function ([`trig::sin_cos`], [`trig::atan2`]; [`exp_neg`] is its own scalar form
//! at one lane) in every lane, on every machine and for any lane width (tested): the same
//! reductions, kernels and operation order, and no fused multiply–add.

use std::fmt::Debug;
use std::ops::{
    Add, AddAssign, BitAnd, BitOr, Div, DivAssign, Mul, MulAssign, Neg, Not, Sub, SubAssign,
};

use nalgebra::Scalar;
use num_traits::{One, Zero};

use crate::trig;

/// Lanes per pack.
pub const WIDTH: usize = 4;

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

/// A number of the physics: one env's (`f64`) or one per lane of a pack (`F64x4`, the AVX2
/// kernel's `Avx4`).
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
    /// (sin x, cos x) with the bits of [`trig::sin_cos`]: the branch-free lane form
    /// ([`sin_cos_lanes`]) when every lane is inside its range, else the scalar function lane
    /// by lane.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        if Self::all(self.abs().lt(Self::splat(trig::BRANCHLESS_LIMIT))) {
            sin_cos_lanes(self)
        } else {
            Self::from_lane_pairs(|i| trig::sin_cos(self.lane(i)))
        }
    }
    /// atan2(self, x) with the bits of [`trig::atan2`] ([`atan2_lanes`]).
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        atan2_lanes(self, x)
    }
    /// The platform's eˣ, lane by lane (the regular wave's depth attenuation; the spectral
    /// sea's is [`exp_neg`]).
    #[inline(always)]
    fn exp(self) -> Self {
        self.map(f64::exp)
    }
    /// Radians to degrees, as `f64::to_degrees`.
    #[inline(always)]
    fn to_degrees(self) -> Self {
        self.map(f64::to_degrees)
    }
    /// Where bit `B` of the value's bits is set (an integer operation on the bits).
    #[inline(always)]
    fn bit_set<const B: u32>(self) -> Self::Mask {
        Self::mask_from_lanes(|i| (self.lane(i).to_bits() >> B) & 1 == 1)
    }
    /// 2ⁿ by its bits, for the n held by `self` = n + [`trig::sin_cos::ROUND_SHIFT`] (the
    /// rounding's bits): (n + 1023) in the exponent field, as integer operations on the bits.
    #[inline(always)]
    fn pow2_of_shifted(self) -> Self {
        self.map(pow2_of_shifted)
    }
}

/// [`Lane::pow2_of_shifted`] for one value.
#[inline(always)]
pub(crate) fn pow2_of_shifted(s: f64) -> f64 {
    let n_bits = s
        .to_bits()
        .wrapping_sub(trig::sin_cos::ROUND_SHIFT.to_bits());
    f64::from_bits(n_bits.wrapping_add(1023) << 52)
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
        trig::sin_cos(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        trig::atan2(self, x)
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

/// (sin x, cos x) for any lane type, with no data-dependent branch: the same reduction and
/// kernels as [`trig::sin_cos`], the quadrant k mod 4 read from the rounding's low bits lane
/// by lane (integer operations the optimiser keeps in vector registers) and applied by a
/// select and the sign bits. The same bits as the scalar function per lane for
/// |x| < [`trig::BRANCHLESS_LIMIT`] (the caller checks).
#[inline(always)]
pub fn sin_cos_lanes<T: Lane>(x: T) -> (T, T) {
    use trig::sin_cos::{
        C1, C2, C3, C4, C5, C6, PIO2_HI, PIO2_LO, ROUND_SHIFT, S1, S2, S3, S4, S5, S6,
    };
    let c = T::splat;
    let shift = c(ROUND_SHIFT);
    let shifted = x * c(std::f64::consts::FRAC_2_PI) + shift;
    let k = shifted - shift;
    let r = (x - k * c(PIO2_HI)) - k * c(PIO2_LO);
    let z = r * r;
    let tail = c(S2) + z * (c(S3) + z * (c(S4) + z * (c(S5) + z * c(S6))));
    let s = r + z * r * (c(S1) + z * tail);
    let tail = z * (c(C1) + z * (c(C2) + z * (c(C3) + z * (c(C4) + z * (c(C5) + z * c(C6))))));
    let half = c(0.5) * z;
    let w = c(1.0) - half;
    let cs = w + (((c(1.0) - w) - half) + z * tail);
    // k mod 4 is the two low bits of `shifted` (the rounding leaves k's two's complement
    // there). The quadrant swaps sin and cos where bit 0 is set, negates sin where bit 1 is
    // and cos where bit 1 of k + 1 is (k mod 4 = 1 or 2: bit 0 xor bit 1), by the sign bit,
    // as the scalar function's negation.
    let (bit0, bit1) = (shifted.bit_set::<0>(), shifted.bit_set::<1>());
    let one_or_two = (bit0 | bit1) & !(bit0 & bit1);
    let (sin, cos) = (T::select(bit0, cs, s), T::select(bit0, s, cs));
    let sin = T::select(bit1, -sin, sin);
    let cos = T::select(one_or_two, -cos, cos);
    (sin, cos)
}

/// atan2(y, x) for any lane type: every reduction interval computed and each lane's chosen
/// by selects (no data-dependent branch); lanes whose |y/x| lies outside (2⁻⁶⁰, 2⁶⁰)
/// (zeros, infinities, NaN) take the scalar function. The same bits as [`trig::atan2`] in
/// every lane.
#[inline(always)]
pub fn atan2_lanes<T: Lane>(y: T, x: T) -> T {
    use trig::atan2::{AT, ATAN_HI, ATAN_LO, PI_HI, PI_LO, RATIO_LIMIT};
    let c = T::splat;
    let t = y.abs() / x.abs();
    let inside = t.gt(c(1.0 / RATIO_LIMIT)) & t.lt(c(RATIO_LIMIT));
    if !T::all(inside) {
        return T::from_lanes(|l| trig::atan2(y.lane(l), x.lane(l)));
    }
    let x1 = (c(2.0) * t - c(1.0)) / (c(2.0) + t);
    let x2 = (t - c(1.0)) / (t + c(1.0));
    let x3 = (t - c(1.5)) / (c(1.0) + c(1.5) * t);
    let x4 = -c(1.0) / t;
    let (c0, c1, c2, c3) = (
        t.lt(c(0.4375)),
        t.lt(c(0.6875)),
        t.lt(c(1.1875)),
        t.lt(c(2.4375)),
    );
    let xr = T::select(c3, x3, x4);
    let xr = T::select(c2, x2, xr);
    let xr = T::select(c1, x1, xr);
    let xr = T::select(c0, t, xr);
    let z = xr * xr;
    let w = z * z;
    let at = |i: usize| c(AT[i]);
    let odd = z * (at(0) + w * (at(2) + w * (at(4) + w * (at(6) + w * (at(8) + w * at(10))))));
    let even = w * (at(1) + w * (at(3) + w * (at(5) + w * (at(7) + w * at(9)))));
    let p = xr * (odd + even);
    let pick = |v: [f64; 4]| {
        let out = T::select(c3, c(v[2]), c(v[3]));
        let out = T::select(c2, c(v[1]), out);
        T::select(c1, c(v[0]), out)
    };
    let (hi, lo) = (pick(ATAN_HI), pick(ATAN_LO));
    let zr = T::select(c0, xr - p, hi - ((p - lo) - xr));
    let below = y.lt(T::zero());
    let right = T::select(below, -zr, zr);
    let left = T::select(
        below,
        (zr - c(PI_LO)) - c(PI_HI),
        c(PI_HI) - (zr - c(PI_LO)),
    );
    T::select(x.lt(T::zero()), left, right)
}

/// ln 2 to 32 bits (n · `LN2_HI` is exact for |n| < 2²⁰).
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
/// ln 2 − `LN2_HI`.
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
/// Below this the result is taken as 0 (e^−700 ≈ 10⁻³⁰⁴, near the smallest normal).
const UNDERFLOW: f64 = -700.0;

/// 1/n! for n = 2 … 13.
const INV_FACT: [f64; 12] = [
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// e^x for x ≤ 0 per lane (one env: `T = f64`), the depth attenuation e^{−k z} of the spectral
/// sea's components: reduction x = n ln 2 + r with ln 2 split in two parts (|r| ≤ ln 2 / 2), a
/// degree-13 Taylor polynomial for e^r (truncation below 4 × 10⁻¹⁸ relative), and 2ⁿ by its
/// bits. Within 2 ulp of the platform's `exp` (asserted in the tests), the same bits on every
/// machine and in every lane, no branch, so the component loop that calls it stays
/// straight-line code. 0 below −700 (e^−700 ≈ 10⁻³⁰⁴) and for NaN; for x > 0 the result is
/// still e^x up to x ≈ 700.
#[inline(always)]
pub fn exp_neg<T: Lane>(x: T) -> T {
    use trig::sin_cos::ROUND_SHIFT;
    let c = T::splat;
    // NaN and x < −700 give 0 (the comparison is false for NaN).
    let valid = x.ge(c(UNDERFLOW));
    let x = x.max(c(UNDERFLOW));
    let shifted = x * c(std::f64::consts::LOG2_E) + c(ROUND_SHIFT);
    let n = shifted - c(ROUND_SHIFT);
    let r = (x - n * c(LN2_HI)) - n * c(LN2_LO);
    let mut p = c(INV_FACT[11]);
    for k in INV_FACT[..11].iter().rev() {
        p = p * r + c(*k);
    }
    let poly = c(1.0) + r + (r * r) * p;
    // 2ⁿ by its bits: n as an integer from the rounding's bits (no float-to-integer
    // conversion, which the vector units lack), (n + 1023) in the exponent field.
    let scale = shifted.pow2_of_shifted();
    T::select(valid, poly * scale, T::zero())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::F64x4;
    use crate::trig::{BRANCHLESS_LIMIT, sin_cos};

    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn exp_neg_is_within_two_ulp_of_the_platform() {
        let mut worst = 0;
        for i in 0..200_000 {
            let x = -(i as f64) * 3.5e-3 - 1e-9 * (i % 7) as f64;
            worst = worst.max(ulps(exp_neg(x), x.exp()));
        }
        assert!(worst <= 2, "{worst} ulp");
        assert_eq!(exp_neg(0.0), 1.0);
        assert_eq!(exp_neg(-1e9), 0.0);
        assert_eq!(exp_neg(f64::NAN), 0.0);
    }

    #[test]
    fn every_lane_has_the_bits_of_one_lane() {
        let xs: Vec<f64> = (0..200_000)
            .map(|i| -3.0e4 + i as f64 * 0.300_001_7)
            .chain((-16..=16).map(|k| f64::from(k) * std::f64::consts::FRAC_PI_4))
            .chain([0.0, -0.0, 1e-300, BRANCHLESS_LIMIT * 0.999])
            .collect();
        for chunk in xs.chunks_exact(4) {
            let v = F64x4([chunk[0], chunk[1], chunk[2], chunk[3]]);
            let e = exp_neg(-v.abs() * F64x4::splat(0.02));
            let (s, c) = v.sin_cos();
            for (l, &x) in chunk.iter().enumerate() {
                let e_ref = exp_neg(-x.abs() * 0.02);
                assert_eq!(e.0[l].to_bits(), e_ref.to_bits(), "exp {x}");
                let (s_ref, c_ref) = sin_cos(x);
                assert_eq!(s.0[l].to_bits(), s_ref.to_bits(), "sin {x}");
                assert_eq!(c.0[l].to_bits(), c_ref.to_bits(), "cos {x}");
            }
        }
        let e = exp_neg(F64x4([f64::NAN, -1e9, -700.0, 0.0])).0;
        assert_eq!(e, [0.0, 0.0, exp_neg(-700.0), 1.0]);
    }

    #[test]
    fn the_generic_lane_forms_have_the_bits_of_the_scalar_functions() {
        use crate::trig::atan2;
        let xs: Vec<f64> = (0..400_000)
            .map(|i| -3.0e4 + i as f64 * 0.150_000_7)
            .chain((-16..=16).map(|k| f64::from(k) * std::f64::consts::FRAC_PI_4))
            .chain([0.0, -0.0, 1e-300, BRANCHLESS_LIMIT * 0.999])
            .collect();
        for chunk in xs.chunks_exact(4) {
            let a = [chunk[0], chunk[1], chunk[2], chunk[3]];
            let (s, c) = sin_cos_lanes(F64x4(a));
            let (s, c) = (s.0, c.0);
            for l in 0..4 {
                let (s_ref, c_ref) = sin_cos(a[l]);
                assert_eq!(
                    (s[l].to_bits(), c[l].to_bits()),
                    (s_ref.to_bits(), c_ref.to_bits())
                );
            }
        }
        // atan2 over every quadrant, every reduction interval and its breakpoints, and the
        // special values (which take the scalar path lane by lane).
        let mut pairs = Vec::new();
        for i in 0..40_000 {
            let t = 1e-4 * 1.000_5f64.powi(i);
            for (y, x) in [
                (t, 1.0),
                (-t, 1.0),
                (t, -1.0),
                (-t, -1.0),
                (1.0, t),
                (-1.0, -t),
            ] {
                pairs.push((y, x));
            }
        }
        for b in [0.4375, 0.6875, 1.1875, 2.4375] {
            for v in [f64::next_down(b), b, f64::next_up(b)] {
                pairs.push((v, 1.0));
                pairs.push((-v, -1.0));
            }
        }
        for v in [0.0, -0.0, f64::INFINITY, f64::NAN, 1e-300, 1e300] {
            pairs.push((v, 1.0));
            pairs.push((1.0, v));
        }
        while pairs.len() % 4 != 0 {
            pairs.push((0.3, 0.7));
        }
        for chunk in pairs.chunks_exact(4) {
            let y = [chunk[0].0, chunk[1].0, chunk[2].0, chunk[3].0];
            let x = [chunk[0].1, chunk[1].1, chunk[2].1, chunk[3].1];
            let a = atan2_lanes(F64x4(y), F64x4(x)).0;
            for l in 0..4 {
                assert_eq!(
                    a[l].to_bits(),
                    atan2(y[l], x[l]).to_bits(),
                    "atan2({}, {})",
                    y[l],
                    x[l]
                );
            }
        }
    }
}
