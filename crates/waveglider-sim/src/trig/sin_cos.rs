//! sin and cos together: Cody–Waite reduction x = k π/2 + r with π/2 split in two parts (the
//! first with 33 significant bits, so k · part₁ is exact for |k| ≤ 2¹⁹), then fdlibm's minimax
//! kernels on |r| ≤ π/4 (degree 13 for sin, 14 for cos), picked and signed by the quadrant
//! k mod 4. Accuracy for |x| < 2¹⁹ π/2 (≈ 8.2 × 10⁵ rad): within 1 ulp of the platform's
//! `sin_cos`, or within 10⁻²⁰ absolutely right next to a zero of sin or cos (where the
//! reduction's absolute error is what is left), asserted in the tests; beyond that range, and
//! for NaN and ±∞, the platform's `sin_cos` is used.

use std::f64::consts::FRAC_2_PI;

/// |x| below which the branch-free lane form (`crate::simd::sin_cos_lanes`) has the same
/// bits as [`sin_cos`].
pub const BRANCHLESS_LIMIT: f64 = REDUCTION_LIMIT;

/// π/2 to 33 bits.
pub(crate) const PIO2_HI: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// π/2 − `PIO2_HI` (the residual is 3.5 × 10⁻²⁷).
pub(crate) const PIO2_LO: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
/// Above this |x| the two-part reduction is no longer exact enough: use the platform's.
const REDUCTION_LIMIT: f64 = 524_288.0 * std::f64::consts::FRAC_PI_2;
/// 1.5 × 2⁵²: adding and subtracting it rounds a |v| < 2⁵¹ to the nearest integer.
pub(crate) const ROUND_SHIFT: f64 = 6_755_399_441_055_744.0;

/// fdlibm's sin kernel coefficients (≈ −1/3!, 1/5!, …), by their bits.
pub(crate) const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
pub(crate) const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
pub(crate) const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
pub(crate) const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
pub(crate) const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
pub(crate) const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);

/// fdlibm's cos kernel coefficients (≈ 1/4!, −1/6!, …), by their bits.
pub(crate) const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
pub(crate) const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
pub(crate) const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
pub(crate) const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
pub(crate) const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
pub(crate) const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // NaN fails the comparison too and goes to the platform's.
    if x.abs() < REDUCTION_LIMIT {
        reduced_sin_cos(x)
    } else {
        x.sin_cos()
    }
}

/// (sin x, cos x) for |x| < `REDUCTION_LIMIT`.
#[inline]
fn reduced_sin_cos(x: f64) -> (f64, f64) {
    let k = (x * FRAC_2_PI + ROUND_SHIFT) - ROUND_SHIFT;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let (s, c) = (kernel_sin(r), kernel_cos(r));
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// sin r for |r| ≤ π/4.
#[inline(always)]
fn kernel_sin(r: f64) -> f64 {
    let z = r * r;
    let tail = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    r + z * r * (S1 + z * tail)
}

/// cos r for |r| ≤ π/4, with 1 − r²/2 split so the leading terms lose nothing.
#[inline(always)]
fn kernel_cos(r: f64) -> f64 {
    let z = r * r;
    let tail = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let half = 0.5 * z;
    let w = 1.0 - half;
    w + (((1.0 - w) - half) + z * tail)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place of the larger magnitude; 0 when within 10⁻²⁰
    /// absolutely (next to a zero of sin or cos the result is tiny and the reduction's
    /// absolute error, at most about 5 × 10⁻²¹, is what is left).
    fn ulps(a: f64, b: f64) -> f64 {
        if (a - b).abs() <= 1e-20 {
            return 0.0;
        }
        (a - b).abs() / (a.abs().max(b.abs()) * f64::EPSILON)
    }

    fn worst_over(points: impl Iterator<Item = f64>) -> f64 {
        points
            .map(|x| {
                let (s, c) = sin_cos(x);
                let (s_ref, c_ref) = x.sin_cos();
                ulps(s, s_ref).max(ulps(c, c_ref))
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn within_an_ulp_of_the_platform_over_joint_and_wave_ranges() {
        let near = worst_over((0..400_001).map(|i| -4.0 + i as f64 * 2e-5));
        assert!(near <= 1.0, "|x| ≤ 4: {near} ulp");
        let wide = worst_over((0..200_001).map(|i| -5000.0 + i as f64 * 0.050_000_3));
        assert!(wide <= 1.0, "|x| ≤ 5000: {wide} ulp");
        let far = worst_over((0..20_001).map(|i| 1.0e5 + i as f64 * 35.000_7));
        assert!(far <= 1.0, "10⁵ ≤ x ≤ 8 × 10⁵: {far} ulp");
    }

    #[test]
    fn quadrant_boundaries_and_special_values() {
        for k in -8..=8 {
            let x = f64::from(k) * std::f64::consts::FRAC_PI_4;
            for x in [x.next_down(), x, x.next_up()] {
                assert!(worst_over(std::iter::once(x)) <= 1.0, "{x}");
            }
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
        assert_eq!(sin_cos(1e7), 1e7f64.sin_cos());
    }
}
