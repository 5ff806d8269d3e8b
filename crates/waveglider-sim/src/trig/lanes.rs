//! [`sin_cos`](super::sin_cos) and [`exp_neg`](super::exp_neg) on four lanes at once
//! (`wide::f64x4`: two SSE2 registers on a baseline x86-64 build, one AVX register where the
//! build enables it), for the spectral sea's sum over its components; and [`sin_cos_lanes`],
//! [`atan2_lanes`] for any lane type of the lane kernel (`crate::simd`), from its arithmetic
//! and selects alone.
//!
//! The same reductions, kernels and operation order as the scalar functions, with no fused
//! multiply–add: every lane has the same bits as the scalar function of that lane's
//! argument (tested), on every machine and for any lane width.

use bytemuck::cast;

use crate::simd::Lane;
use wide::{f64x4, u64x4};

use super::sin_cos::{
    C1, C2, C3, C4, C5, C6, PIO2_HI, PIO2_LO, ROUND_SHIFT, S1, S2, S3, S4, S5, S6,
};

#[inline(always)]
fn splat(v: f64) -> f64x4 {
    f64x4::splat(v)
}

/// (sin x, cos x) per lane, for |x| < [`super::BRANCHLESS_LIMIT`] (beyond it, meaningless:
/// the caller checks).
#[inline(always)]
pub fn sin_cos4(x: f64x4) -> (f64x4, f64x4) {
    let shift = splat(ROUND_SHIFT);
    let shifted = x * splat(std::f64::consts::FRAC_2_PI) + shift;
    let k = shifted - shift;
    let quadrant: u64x4 = cast::<f64x4, u64x4>(shifted) - u64x4::splat(ROUND_SHIFT.to_bits());
    let r = (x - k * splat(PIO2_HI)) - k * splat(PIO2_LO);
    let z = r * r;
    let tail = splat(S2) + z * (splat(S3) + z * (splat(S4) + z * (splat(S5) + z * splat(S6))));
    let s = r + z * r * (splat(S1) + z * tail);
    let tail = z
        * (splat(C1)
            + z * (splat(C2)
                + z * (splat(C3) + z * (splat(C4) + z * (splat(C5) + z * splat(C6))))));
    let half = splat(0.5) * z;
    let w = splat(1.0) - half;
    let c = w + (((splat(1.0) - w) - half) + z * tail);
    let one = u64x4::splat(1);
    let two = u64x4::splat(2);
    // All ones where the quadrant is odd (0 − 1 wraps), by integer arithmetic alone: a
    // 64-bit lane comparison needs SSE4.1, which a baseline build does not have.
    let swap = u64x4::splat(0) - (quadrant & one);
    let (s_bits, c_bits) = (cast::<f64x4, u64x4>(s), cast::<f64x4, u64x4>(c));
    let (s, c) = (
        (c_bits & swap) | (s_bits & !swap),
        (s_bits & swap) | (c_bits & !swap),
    );
    let sin_sign: u64x4 = (quadrant & two) << 62u32;
    let cos_sign: u64x4 = ((quadrant + one) & two) << 62u32;
    (cast(s ^ sin_sign), cast(c ^ cos_sign))
}

/// e^x per lane for x ≤ 0, as [`super::exp_neg`].
#[inline(always)]
pub fn exp_neg4(x: f64x4) -> f64x4 {
    let floor = splat(super::exp::UNDERFLOW);
    // NaN and x < −700 give 0 (the comparison is false for NaN).
    let valid: f64x4 = x.simd_ge(floor);
    let x = x.max(floor);
    let shift = splat(ROUND_SHIFT);
    let shifted = x * splat(std::f64::consts::LOG2_E) + shift;
    let n = shifted - shift;
    let n_bits: u64x4 = cast::<f64x4, u64x4>(shifted) - u64x4::splat(ROUND_SHIFT.to_bits());
    let r = (x - n * splat(super::exp::LN2_HI)) - n * splat(super::exp::LN2_LO);
    let f = &super::exp::INV_FACT;
    let mut p = splat(f[11]);
    for c in f[..11].iter().rev() {
        p = p * r + splat(*c);
    }
    let poly = splat(1.0) + r + (r * r) * p;
    let scale: f64x4 = cast((n_bits + u64x4::splat(1023)) << 52u32);
    valid.select(poly * scale, splat(0.0))
}

/// (sin x, cos x) for any lane type, from its arithmetic and selects alone: the same
/// reduction and kernels as [`super::sin_cos`], the quadrant k mod 4 found with float
/// operations (exact for these small integers) instead of bits. The same bits as the scalar
/// function per lane for |x| < [`super::BRANCHLESS_LIMIT`] (the caller checks).
#[inline(always)]
pub fn sin_cos_lanes<T: Lane>(x: T) -> (T, T) {
    let c = T::splat;
    let shift = c(ROUND_SHIFT);
    let k = (x * c(std::f64::consts::FRAC_2_PI) + shift) - shift;
    let r = (x - k * c(PIO2_HI)) - k * c(PIO2_LO);
    let z = r * r;
    let tail = c(S2) + z * (c(S3) + z * (c(S4) + z * (c(S5) + z * c(S6))));
    let s = r + z * r * (c(S1) + z * tail);
    let tail = z * (c(C1) + z * (c(C2) + z * (c(C3) + z * (c(C4) + z * (c(C5) + z * c(C6))))));
    let half = c(0.5) * z;
    let w = c(1.0) - half;
    let cs = w + (((c(1.0) - w) - half) + z * tail);
    // q = k − 4 round(k/4) ∈ {−2, −1, 0, 1, 2}, k mod 4 ≡ q.
    let m = (k * c(0.25) + shift) - shift;
    let q = k - c(4.0) * m;
    let (one, two) = (q.eq_mask(c(1.0)), q.eq_mask(c(2.0)) | q.eq_mask(c(-2.0)));
    let three = q.eq_mask(c(-1.0));
    let swap = one | three;
    let (sin, cos) = (T::select(swap, cs, s), T::select(swap, s, cs));
    (
        T::select(two | three, -sin, sin),
        T::select(one | two, -cos, cos),
    )
}

/// atan2(y, x) for any lane type: every reduction interval computed and each lane's chosen
/// by selects (no data-dependent branch); lanes whose |y/x| lies outside (2⁻⁶⁰, 2⁶⁰)
/// (zeros, infinities, NaN) take the scalar function. The same bits as [`super::atan2`] in every lane.
#[inline(always)]
pub fn atan2_lanes<T: Lane>(y: T, x: T) -> T {
    use super::atan2::{AT, ATAN_HI, ATAN_LO, PI_HI, PI_LO, RATIO_LIMIT};
    let c = T::splat;
    let t = y.abs() / x.abs();
    let inside = t.gt(c(1.0 / RATIO_LIMIT)) & t.lt(c(RATIO_LIMIT));
    if !T::all(inside) {
        return T::from_lanes(|l| super::atan2(y.lane(l), x.lane(l)));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trig::{BRANCHLESS_LIMIT, exp_neg, sin_cos};

    #[test]
    fn every_lane_has_the_bits_of_the_scalar_functions() {
        let xs: Vec<f64> = (0..200_000)
            .map(|i| -3.0e4 + i as f64 * 0.300_001_7)
            .chain((-16..=16).map(|k| f64::from(k) * std::f64::consts::FRAC_PI_4))
            .chain([0.0, -0.0, 1e-300, BRANCHLESS_LIMIT * 0.999])
            .collect();
        for chunk in xs.chunks_exact(4) {
            let v = f64x4::from([chunk[0], chunk[1], chunk[2], chunk[3]]);
            let (s, c) = sin_cos4(v);
            let e = exp_neg4(-v.abs() * splat(0.02));
            let (s, c, e) = (s.to_array(), c.to_array(), e.to_array());
            for l in 0..4 {
                let (s_ref, c_ref) = sin_cos(chunk[l]);
                assert_eq!(s[l].to_bits(), s_ref.to_bits(), "sin {}", chunk[l]);
                assert_eq!(c[l].to_bits(), c_ref.to_bits(), "cos {}", chunk[l]);
                let e_ref = exp_neg(-chunk[l].abs() * 0.02);
                assert_eq!(e[l].to_bits(), e_ref.to_bits(), "exp {}", chunk[l]);
            }
        }
        let e = exp_neg4(f64x4::from([f64::NAN, -1e9, -700.0, 0.0])).to_array();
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
            let (s, c) = sin_cos_lanes(crate::simd::F64x4(a));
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
            let a = atan2_lanes(crate::simd::F64x4(y), crate::simd::F64x4(x)).0;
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
