//! e^x for x ≤ 0, the depth attenuation e^{−k z} of the spectral sea's components: reduction
//! x = n ln 2 + r with ln 2 split in two parts (|r| ≤ ln 2 / 2), a degree-13 Taylor polynomial
//! for e^r (truncation below 4 × 10⁻¹⁸ relative), and 2ⁿ by its bits. Within 2 ulp of the
//! platform's `exp` (asserted in the tests), the same bits on every machine, no branch but the
//! underflow guard, so the component loop that calls it stays straight-line code.

use super::sin_cos::ROUND_SHIFT;

/// ln 2 to 32 bits (n · `LN2_HI` is exact for |n| < 2²⁰).
pub(super) const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
/// ln 2 − `LN2_HI`.
pub(super) const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
/// Below this the result is taken as 0 (e^−700 ≈ 10⁻³⁰⁴, near the smallest normal).
pub(super) const UNDERFLOW: f64 = -700.0;

/// 1/n! for n = 2 … 13.
pub(super) const INV_FACT: [f64; 12] = [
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

/// e^x for x ≤ 0; 0 below −700 (e^−700 ≈ 10⁻³⁰⁴) and for NaN. For x > 0 the result is
/// still e^x up to x ≈ 700.
#[inline(always)]
pub fn exp_neg(x: f64) -> f64 {
    let tiny = x < UNDERFLOW || x.is_nan();
    let x = x.max(UNDERFLOW);
    let shifted = x * std::f64::consts::LOG2_E + ROUND_SHIFT;
    let n = shifted - ROUND_SHIFT;
    // n as an integer from the rounding's bits (no float-to-integer conversion, which the
    // vector units lack); 2ⁿ is then (n + 1023) in the exponent field.
    let n_bits = shifted.to_bits().wrapping_sub(ROUND_SHIFT.to_bits());
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let mut p = INV_FACT[11];
    for c in INV_FACT[..11].iter().rev() {
        p = p * r + c;
    }
    let poly = 1.0 + r + (r * r) * p;
    let scale = f64::from_bits(n_bits.wrapping_add(1023) << 52);
    if tiny { 0.0 } else { poly * scale }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn within_two_ulp_of_the_platform() {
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
}
