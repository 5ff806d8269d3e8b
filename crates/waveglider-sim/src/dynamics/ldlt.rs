//! Solving a 6×6 symmetric positive-definite system by an unrolled LDLᵀ factorisation.
//!
//! A = L D Lᵀ with L unit lower triangular and D diagonal; no square roots. Only the lower
//! triangle of A is read. Cost: about 100 multiply–adds and 6 divisions, all in registers.
//! Used for the Schur complement of the arrow mass matrix, where it replaces a generic
//! Cholesky that copied its matrix twice.

use nalgebra::{Matrix6, Vector6};

/// x with A x = b, or None if a pivot is not positive (A not positive definite, or not finite).
///
/// The textbook loops (kept in the tests as `solve_spd6_loops`, which this matches bit for
/// bit) written out with every index constant: the optimiser does not unroll the triangular
/// loops itself, and the rolled form cost about 590 instructions against about 200 here.
/// l_ij (i > j) are the multipliers, d_j the pivots, w_jk = l_jk d_k.
#[inline]
#[rustfmt::skip]
pub fn solve_spd6(a: &Matrix6<f64>, b: &Vector6<f64>) -> Option<Vector6<f64>> {
    let d0 = a[(0, 0)];
    if !(d0 > 0.0 && d0.is_finite()) { return None; }
    let inv0 = 1.0 / d0;
    let l10 = (a[(1, 0)]) * inv0;
    let l20 = (a[(2, 0)]) * inv0;
    let l30 = (a[(3, 0)]) * inv0;
    let l40 = (a[(4, 0)]) * inv0;
    let l50 = (a[(5, 0)]) * inv0;
    let w10 = l10 * d0;
    let d1 = a[(1, 1)] - w10 * l10;
    if !(d1 > 0.0 && d1.is_finite()) { return None; }
    let inv1 = 1.0 / d1;
    let l21 = (a[(2, 1)] - l20 * w10) * inv1;
    let l31 = (a[(3, 1)] - l30 * w10) * inv1;
    let l41 = (a[(4, 1)] - l40 * w10) * inv1;
    let l51 = (a[(5, 1)] - l50 * w10) * inv1;
    let w20 = l20 * d0;
    let w21 = l21 * d1;
    let d2 = a[(2, 2)] - w20 * l20 - w21 * l21;
    if !(d2 > 0.0 && d2.is_finite()) { return None; }
    let inv2 = 1.0 / d2;
    let l32 = (a[(3, 2)] - l30 * w20 - l31 * w21) * inv2;
    let l42 = (a[(4, 2)] - l40 * w20 - l41 * w21) * inv2;
    let l52 = (a[(5, 2)] - l50 * w20 - l51 * w21) * inv2;
    let w30 = l30 * d0;
    let w31 = l31 * d1;
    let w32 = l32 * d2;
    let d3 = a[(3, 3)] - w30 * l30 - w31 * l31 - w32 * l32;
    if !(d3 > 0.0 && d3.is_finite()) { return None; }
    let inv3 = 1.0 / d3;
    let l43 = (a[(4, 3)] - l40 * w30 - l41 * w31 - l42 * w32) * inv3;
    let l53 = (a[(5, 3)] - l50 * w30 - l51 * w31 - l52 * w32) * inv3;
    let w40 = l40 * d0;
    let w41 = l41 * d1;
    let w42 = l42 * d2;
    let w43 = l43 * d3;
    let d4 = a[(4, 4)] - w40 * l40 - w41 * l41 - w42 * l42 - w43 * l43;
    if !(d4 > 0.0 && d4.is_finite()) { return None; }
    let inv4 = 1.0 / d4;
    let l54 = (a[(5, 4)] - l50 * w40 - l51 * w41 - l52 * w42 - l53 * w43) * inv4;
    let w50 = l50 * d0;
    let w51 = l51 * d1;
    let w52 = l52 * d2;
    let w53 = l53 * d3;
    let w54 = l54 * d4;
    let d5 = a[(5, 5)] - w50 * l50 - w51 * l51 - w52 * l52 - w53 * l53 - w54 * l54;
    if !(d5 > 0.0 && d5.is_finite()) { return None; }
    let inv5 = 1.0 / d5;
    let y0 = b[0];
    let y1 = b[1] - l10 * y0;
    let y2 = b[2] - l20 * y0 - l21 * y1;
    let y3 = b[3] - l30 * y0 - l31 * y1 - l32 * y2;
    let y4 = b[4] - l40 * y0 - l41 * y1 - l42 * y2 - l43 * y3;
    let y5 = b[5] - l50 * y0 - l51 * y1 - l52 * y2 - l53 * y3 - l54 * y4;
    let z0 = y0 * inv0;
    let z1 = y1 * inv1;
    let z2 = y2 * inv2;
    let z3 = y3 * inv3;
    let z4 = y4 * inv4;
    let z5 = y5 * inv5;
    let x5 = z5;
    let x4 = z4 - l54 * x5;
    let x3 = z3 - l43 * x4 - l53 * x5;
    let x2 = z2 - l32 * x3 - l42 * x4 - l52 * x5;
    let x1 = z1 - l21 * x2 - l31 * x3 - l41 * x4 - l51 * x5;
    let x0 = z0 - l10 * x1 - l20 * x2 - l30 * x3 - l40 * x4 - l50 * x5;
    let x = Vector6::new(x0, x1, x2, x3, x4, x5);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Cholesky;

    /// The LDLᵀ loops that [`solve_spd6`] writes out.
    fn solve_spd6_loops(a: &Matrix6<f64>, b: &Vector6<f64>) -> Option<Vector6<f64>> {
        let mut l = [[0.0f64; 6]; 6];
        let mut d = [0.0f64; 6];
        let mut inv_d = [0.0f64; 6];
        for j in 0..6 {
            let mut w = [0.0f64; 6];
            let mut pivot = a[(j, j)];
            for k in 0..j {
                w[k] = l[j][k] * d[k];
                pivot -= w[k] * l[j][k];
            }
            if !(pivot > 0.0 && pivot.is_finite()) {
                return None;
            }
            d[j] = pivot;
            inv_d[j] = 1.0 / pivot;
            for i in j + 1..6 {
                let mut s = a[(i, j)];
                for k in 0..j {
                    s -= l[i][k] * w[k];
                }
                l[i][j] = s * inv_d[j];
            }
        }
        let mut x = [0.0f64; 6];
        for i in 0..6 {
            let mut s = b[i];
            for k in 0..i {
                s -= l[i][k] * x[k];
            }
            x[i] = s;
        }
        for i in 0..6 {
            x[i] *= inv_d[i];
        }
        for i in (0..6).rev() {
            let mut s = x[i];
            for k in i + 1..6 {
                s -= l[k][i] * x[k];
            }
            x[i] = s;
        }
        x.iter().all(|v| v.is_finite()).then(|| Vector6::from(x))
    }

    #[test]
    fn written_out_form_is_the_loops_bit_for_bit() {
        for seed in 1..50 {
            let a = spd(seed);
            let b = Vector6::new(0.3, -1.0, 2.5, 0.125, -0.75, 1.5);
            assert_eq!(solve_spd6(&a, &b), solve_spd6_loops(&a, &b), "{seed}");
        }
    }

    fn spd(seed: u64) -> Matrix6<f64> {
        // A deterministic, well-conditioned SPD matrix: Bᵀ B + 0.5 I.
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let b = Matrix6::from_fn(|_, _| next());
        b.transpose() * b + Matrix6::identity() * 0.5
    }

    #[test]
    fn matches_cholesky_on_spd_matrices() {
        for seed in 1..20 {
            let a = spd(seed);
            let b = Vector6::new(1.0, -2.0, 0.5, 3.0, -0.25, 0.75);
            let x = solve_spd6(&a, &b).expect("SPD");
            let reference = Cholesky::new(a).unwrap().solve(&b);
            assert!((x - reference).norm() < 1e-12 * reference.norm(), "{seed}");
            assert!((a * x - b).norm() < 1e-12 * b.norm());
        }
    }

    #[test]
    fn reads_only_the_lower_triangle() {
        let a = spd(7);
        let mut lower = a;
        for j in 0..6 {
            for i in 0..j {
                lower[(i, j)] = f64::NAN;
            }
        }
        let b = Vector6::repeat(1.0);
        assert_eq!(solve_spd6(&a, &b), solve_spd6(&lower, &b));
    }

    #[test]
    fn rejects_indefinite_and_non_finite_matrices() {
        let b = Vector6::repeat(1.0);
        let mut indefinite = Matrix6::identity();
        indefinite[(3, 3)] = -1.0;
        assert_eq!(solve_spd6(&indefinite, &b), None);
        assert_eq!(solve_spd6(&Matrix6::zeros(), &b), None);
        let mut nan = Matrix6::identity();
        nan[(2, 0)] = f64::NAN;
        assert_eq!(solve_spd6(&nan, &b), None);
    }
}
