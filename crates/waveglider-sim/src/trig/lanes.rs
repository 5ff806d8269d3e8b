//! [`sin_cos`](super::sin_cos) and [`exp_neg`](super::exp_neg) on four lanes at once
//! (`wide::f64x4`: two SSE2 registers on a baseline x86-64 build, one AVX register where the
//! build enables it), for the spectral sea's sum over its components; and [`sin_cos_x4`],
//! [`atan2_x4`] on plain arrays for the lane kernel (`crate::simd`), written lane by lane so
//! that the AVX2 build packs each line into one instruction.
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

/// `[f(0), f(1), f(2), f(3)]`, written out.
macro_rules! x4 {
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

/// [`sin_cos4`] on arrays: the same bits as [`super::sin_cos`] per lane for
/// |x| < [`super::BRANCHLESS_LIMIT`] (the caller checks).
#[inline(always)]
pub fn sin_cos_x4(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    let shifted = x4!(|i| x[i] * std::f64::consts::FRAC_2_PI + ROUND_SHIFT);
    let k = x4!(|i| shifted[i] - ROUND_SHIFT);
    let quadrant = x4!(|i| shifted[i].to_bits().wrapping_sub(ROUND_SHIFT.to_bits()));
    let r = x4!(|i| (x[i] - k[i] * PIO2_HI) - k[i] * PIO2_LO);
    let z = x4!(|i| r[i] * r[i]);
    let s = x4!(|i| {
        let z = z[i];
        let tail = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
        r[i] + z * r[i] * (S1 + z * tail)
    });
    let c = x4!(|i| {
        let z = z[i];
        let tail = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
        let half = 0.5 * z;
        let w = 1.0 - half;
        w + (((1.0 - w) - half) + z * tail)
    });
    // Odd quadrants swap sin and cos; quadrants 2, 3 negate sin, 1, 2 negate cos.
    let swap = x4!(|i| 0u64.wrapping_sub(quadrant[i] & 1));
    let (sb, cb) = (x4!(|i| s[i].to_bits()), x4!(|i| c[i].to_bits()));
    let sin = x4!(|i| {
        let v = (cb[i] & swap[i]) | (sb[i] & !swap[i]);
        f64::from_bits(v ^ ((quadrant[i] & 2) << 62))
    });
    let cos = x4!(|i| {
        let v = (sb[i] & swap[i]) | (cb[i] & !swap[i]);
        f64::from_bits(v ^ ((quadrant[i].wrapping_add(1) & 2) << 62))
    });
    (sin, cos)
}

/// [`super::atan2`] on arrays, every reduction interval computed and the lane's chosen by
/// selects (no data-dependent branch); lanes whose |y/x| lies outside (2⁻⁶⁰, 2⁶⁰) (zeros,
/// infinities, NaN) take the scalar function. The same bits as it in every lane.
#[inline(always)]
pub fn atan2_x4(y: [f64; 4], x: [f64; 4]) -> [f64; 4] {
    use super::atan2::{AT, ATAN_HI, ATAN_LO, PI_HI, PI_LO, RATIO_LIMIT};
    let t = x4!(|i| y[i].abs() / x[i].abs());
    let inside = x4!(|i| t[i] > 1.0 / RATIO_LIMIT && t[i] < RATIO_LIMIT);
    if !(inside[0] & inside[1] & inside[2] & inside[3]) {
        return x4!(|i| super::atan2(y[i], x[i]));
    }
    let reduced = x4!(|i| {
        let t = t[i];
        let x1 = (2.0 * t - 1.0) / (2.0 + t);
        let x2 = (t - 1.0) / (t + 1.0);
        let x3 = (t - 1.5) / (1.0 + 1.5 * t);
        let x4 = -1.0 / t;
        let (c0, c1, c2, c3) = (t < 0.4375, t < 0.6875, t < 1.1875, t < 2.4375);
        let v = if c3 { x3 } else { x4 };
        let v = if c2 { x2 } else { v };
        let v = if c1 { x1 } else { v };
        if c0 { t } else { v }
    });
    let z = x4!(|i| {
        let xr = reduced[i];
        let z = xr * xr;
        let w = z * z;
        let odd = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
        let even = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
        let p = xr * (odd + even);
        let t = t[i];
        let (c1, c2, c3) = (t < 0.6875, t < 1.1875, t < 2.4375);
        let hi = if c1 {
            ATAN_HI[0]
        } else if c2 {
            ATAN_HI[1]
        } else if c3 {
            ATAN_HI[2]
        } else {
            ATAN_HI[3]
        };
        let lo = if c1 {
            ATAN_LO[0]
        } else if c2 {
            ATAN_LO[1]
        } else if c3 {
            ATAN_LO[2]
        } else {
            ATAN_LO[3]
        };
        let near = xr - p;
        let far = hi - ((p - lo) - xr);
        if t < 0.4375 { near } else { far }
    });
    x4!(|i| {
        let z = z[i];
        let (left, below) = (x[i] < 0.0, y[i] < 0.0);
        let right_half = if below { -z } else { z };
        let left_half = if below {
            (z - PI_LO) - PI_HI
        } else {
            PI_HI - (z - PI_LO)
        };
        if left { left_half } else { right_half }
    })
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
    fn the_array_forms_have_the_bits_of_the_scalar_functions() {
        use crate::trig::atan2;
        let xs: Vec<f64> = (0..400_000)
            .map(|i| -3.0e4 + i as f64 * 0.150_000_7)
            .chain((-16..=16).map(|k| f64::from(k) * std::f64::consts::FRAC_PI_4))
            .chain([0.0, -0.0, 1e-300, BRANCHLESS_LIMIT * 0.999])
            .collect();
        for chunk in xs.chunks_exact(4) {
            let a = [chunk[0], chunk[1], chunk[2], chunk[3]];
            let (s, c) = sin_cos_x4(a);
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
            let a = atan2_x4(y, x);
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
