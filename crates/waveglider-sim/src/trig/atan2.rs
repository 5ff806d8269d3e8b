//! atan2(y, x): fdlibm's algorithm. atan(|y/x|) by argument reduction to |t| < 7/16 around
//! one of the breakpoints 0, ½, 1, 3/2, ∞ (whose arctangents are stored as a head and a tail)
//! and an odd minimax polynomial of degree 23 split into two interleaved halves; the
//! quadrant then follows from the signs, with π carried as a head and a tail. Special cases
//! (zeros, infinities, NaN, |y/x| beyond 2⁶⁰ or below 2⁻⁶⁰) go to the platform's `atan2`.
//! Accuracy: within 1 ulp of the platform's, asserted over all four quadrants in the tests.

/// atan(½), atan(1), atan(3/2), atan(∞) = π/2: heads.
pub(crate) const ATAN_HI: [f64; 4] = [
    f64::from_bits(0x3FDD_AC67_0561_BB4F),
    f64::from_bits(0x3FE9_21FB_5444_2D18),
    f64::from_bits(0x3FEF_730B_D281_F69B),
    f64::from_bits(0x3FF9_21FB_5444_2D18),
];
/// … and tails.
pub(crate) const ATAN_LO: [f64; 4] = [
    f64::from_bits(0x3C7A_2B7F_222F_65E2),
    f64::from_bits(0x3C81_A626_3314_5C07),
    f64::from_bits(0x3C70_0788_7AF0_CBBD),
    f64::from_bits(0x3C91_A626_3314_5C07),
];
/// The polynomial's coefficients (≈ 1/3, −1/5, 1/7, …), by their bits.
pub(crate) const AT: [f64; 11] = [
    f64::from_bits(0x3FD5_5555_5555_550D),
    f64::from_bits(0xBFC9_9999_9998_EBC4),
    f64::from_bits(0x3FC2_4924_9200_83FF),
    f64::from_bits(0xBFBC_71C6_FE23_1671),
    f64::from_bits(0x3FB7_45CD_C54C_206E),
    f64::from_bits(0xBFB3_B0F2_AF74_9A6D),
    f64::from_bits(0x3FB1_0D66_A0D0_3D51),
    f64::from_bits(0xBFAD_DE2D_52DE_FD9A),
    f64::from_bits(0x3FA9_7B4B_2476_0DEB),
    f64::from_bits(0xBFA2_B444_2C6A_6C2F),
    f64::from_bits(0x3F90_AD3A_E322_DA11),
];
/// Beyond this ratio of |y| and |x| (2⁶⁰) the platform's handles the near-axis cases.
pub(crate) const RATIO_LIMIT: f64 = (1u64 << 60) as f64;
/// π = `PI_HI` + `PI_LO`.
pub(crate) const PI_HI: f64 = std::f64::consts::PI;
pub(crate) const PI_LO: f64 = f64::from_bits(0x3CA1_A626_3314_5C07);

/// The angle of the point (x, y) from the +x axis, in [−π, π].
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    // A ratio strictly inside (2⁻⁶⁰, 2⁶⁰) rules out zeros, infinities and NaN as well: they
    // make it 0, ∞ or NaN.
    let t = y.abs() / x.abs();
    if !(t > 1.0 / RATIO_LIMIT && t < RATIO_LIMIT) {
        return y.atan2(x);
    }
    let z = atan_of_positive(t);
    match (x < 0.0, y < 0.0) {
        (false, false) => z,
        (false, true) => -z,
        (true, false) => PI_HI - (z - PI_LO),
        (true, true) => (z - PI_LO) - PI_HI,
    }
}

/// atan t for 0 < t < ∞.
#[inline]
fn atan_of_positive(t: f64) -> f64 {
    let (id, x) = if t < 0.4375 {
        (None, t)
    } else if t < 0.6875 {
        (Some(0), (2.0 * t - 1.0) / (2.0 + t))
    } else if t < 1.1875 {
        (Some(1), (t - 1.0) / (t + 1.0))
    } else if t < 2.4375 {
        (Some(2), (t - 1.5) / (1.0 + 1.5 * t))
    } else {
        (Some(3), -1.0 / t)
    };
    let z = x * x;
    let w = z * z;
    let odd = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let even = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    match id {
        None => x - x * (odd + even),
        Some(i) => ATAN_HI[i] - ((x * (odd + even) - ATAN_LO[i]) - x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        (a - b).abs() / (a.abs().max(b.abs()) * f64::EPSILON)
    }

    #[test]
    fn within_an_ulp_of_the_platform_in_every_quadrant() {
        let mut worst: f64 = 0.0;
        for i in 0..2000 {
            // Angles all round the circle, radii over twelve decades.
            let angle = -std::f64::consts::PI + (i as f64 + 0.37) * std::f64::consts::TAU / 2000.0;
            for r in [1e-6, 0.013, 0.7, 1.0, 42.0, 3e5] {
                let (y, x) = (r * angle.sin(), r * angle.cos());
                worst = worst.max(ulps(atan2(y, x), y.atan2(x)));
            }
        }
        for i in 0..200_000 {
            // Ratios through every reduction interval and across their breakpoints.
            let t = 1e-3 * 1.000_05f64.powi(i);
            if t > 1e6 {
                break;
            }
            for (y, x) in [(t, 1.0), (-t, 1.0), (t, -1.0), (-t, -1.0)] {
                worst = worst.max(ulps(atan2(y, x), y.atan2(x)));
            }
        }
        assert!(worst <= 1.0, "{worst} ulp");
    }

    #[test]
    fn special_cases_are_the_platforms() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-300,
            1e300,
            f64::INFINITY,
            -f64::INFINITY,
        ];
        for y in values {
            for x in values {
                let (ours, platform) = (atan2(y, x), y.atan2(x));
                let special = y == 0.0 || x == 0.0 || y.is_infinite() || x.is_infinite();
                if special || (y.abs() / x.abs()).log2().abs() > 60.0 {
                    assert_eq!(ours.to_bits(), platform.to_bits(), "atan2({y}, {x})");
                } else {
                    assert!(ulps(ours, platform) <= 1.0, "atan2({y}, {x})");
                }
            }
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
        assert_eq!(atan2(1.0, -1.0), 3.0 * std::f64::consts::FRAC_PI_4);
    }
}
