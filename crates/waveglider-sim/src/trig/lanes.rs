//! [`sin_cos`](super::sin_cos) and [`exp_neg`](super::exp_neg) on four lanes at once
//! (`wide::f64x4`: two SSE2 registers on a baseline x86-64 build, one AVX register where the
//! build enables it), for the spectral sea's sum over its components.
//!
//! The same reductions, kernels and operation order as the scalar functions, with no fused
//! multiply–add: every lane has the same bits as the scalar function of that lane's
//! argument (tested), on every machine and for any lane width.

use bytemuck::cast;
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
}
