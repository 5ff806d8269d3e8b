//! Solving a 5×5 symmetric positive-definite system by a written-out LDLᵀ factorisation.
//!
//! A = L D Lᵀ with L unit lower triangular and D diagonal; no square roots. Only the lower
//! triangle of A is read. Cost: about 70 multiply–adds and 5 divisions, all in registers.
//! Used for the reduced mass-matrix system of the fast path (see
//! [`crate::dynamics::mass_matrix::solve`]), where it replaces a generic Cholesky that
//! copied its matrix twice.

use nalgebra::{SMatrix, SVector};

use crate::simd::Lane;

/// A 5×5 matrix.
pub type Matrix5<T = f64> = SMatrix<T, 5, 5>;

/// A 5-vector.
pub type Vector5<T = f64> = SVector<T, 5>;

/// x with A x = b, or None if a pivot is not positive: [`solve_spd5_lanes`] for one env.
#[inline(always)]
pub fn solve_spd5(a: &Matrix5, b: &Vector5) -> Option<Vector5> {
    let (x, ok) = solve_spd5_lanes(a, b);
    ok.then_some(x)
}

/// x with A x = b, or None if a pivot is not positive (A not positive definite, or not finite).
///
/// The textbook loops ([`solve_spd_lanes`], which this matches bit for
/// bit) written out with every index constant: the optimiser does not unroll the triangular
/// loops itself, and the rolled form cost about three times the instructions.
/// l_ij (i > j) are the multipliers, d_j the pivots, w_jk = l_jk d_k. The pivots are tested
/// once, at the end (with `is_finite` per pivot the optimiser classified each by integer bit
/// tests, about 30 instructions apiece).
///
/// Per lane: the solution and whether it is valid (for a pack, each lane's own test).
#[inline(always)]
#[rustfmt::skip]
pub fn solve_spd5_lanes<T: Lane>(a: &Matrix5<T>, b: &Vector5<T>) -> (Vector5<T>, T::Mask) {
    let one = T::one();
    let d0 = a[(0, 0)];
    let inv0 = one / d0;
    let l10 = (a[(1, 0)]) * inv0;
    let l20 = (a[(2, 0)]) * inv0;
    let l30 = (a[(3, 0)]) * inv0;
    let l40 = (a[(4, 0)]) * inv0;
    let w10 = l10 * d0;
    let d1 = a[(1, 1)] - w10 * l10;
    let inv1 = one / d1;
    let l21 = (a[(2, 1)] - l20 * w10) * inv1;
    let l31 = (a[(3, 1)] - l30 * w10) * inv1;
    let l41 = (a[(4, 1)] - l40 * w10) * inv1;
    let w20 = l20 * d0;
    let w21 = l21 * d1;
    let d2 = a[(2, 2)] - w20 * l20 - w21 * l21;
    let inv2 = one / d2;
    let l32 = (a[(3, 2)] - l30 * w20 - l31 * w21) * inv2;
    let l42 = (a[(4, 2)] - l40 * w20 - l41 * w21) * inv2;
    let w30 = l30 * d0;
    let w31 = l31 * d1;
    let w32 = l32 * d2;
    let d3 = a[(3, 3)] - w30 * l30 - w31 * l31 - w32 * l32;
    let inv3 = one / d3;
    let l43 = (a[(4, 3)] - l40 * w30 - l41 * w31 - l42 * w32) * inv3;
    let w40 = l40 * d0;
    let w41 = l41 * d1;
    let w42 = l42 * d2;
    let w43 = l43 * d3;
    let d4 = a[(4, 4)] - w40 * l40 - w41 * l41 - w42 * l42 - w43 * l43;
    let inv4 = one / d4;
    let y0 = b[0];
    let y1 = b[1] - l10 * y0;
    let y2 = b[2] - l20 * y0 - l21 * y1;
    let y3 = b[3] - l30 * y0 - l31 * y1 - l32 * y2;
    let y4 = b[4] - l40 * y0 - l41 * y1 - l42 * y2 - l43 * y3;
    let z0 = y0 * inv0;
    let z1 = y1 * inv1;
    let z2 = y2 * inv2;
    let z3 = y3 * inv3;
    let z4 = y4 * inv4;
    let x4 = z4;
    let x3 = z3 - l43 * x4;
    let x2 = z2 - l32 * x3 - l42 * x4;
    let x1 = z1 - l21 * x2 - l31 * x3 - l41 * x4;
    let x0 = z0 - l10 * x1 - l20 * x2 - l30 * x3 - l40 * x4;
    let x = SVector::<T, 5>::new(x0, x1, x2, x3, x4);
    // One test at the end instead of one per pivot (which cost about 15 instructions each):
    // no pivot has its sign bit set, their sum is finite (so each is), and the solution is
    // finite (a zero or NaN pivot, or an inf or NaN anywhere, reaches it: its sum is then inf
    // or NaN).
    let total = x0 + x1 + x2 + x3 + x4;
    let pivot_sum = d0 + d1 + d2 + d3 + d4;
    let ok = T::mask_from_lanes(#[inline(always)] |l| {
        let signs = d0.lane(l).to_bits()
            | d1.lane(l).to_bits()
            | d2.lane(l).to_bits()
            | d3.lane(l).to_bits()
            | d4.lane(l).to_bits();
        let finite = pivot_sum.lane(l) < f64::INFINITY && total.lane(l).abs() < f64::INFINITY;
        signs >> 63 == 0 && finite
    });
    (x, ok)
}

/// A solve of A x = b for a symmetric positive definite N×N matrix by LDLᵀ loops, in
/// lanes (the lower triangle read): the general path of wings with added mass. Per lane: the
/// solution and whether every pivot was positive and finite and the solution finite.
pub fn solve_spd_lanes<T: Lane, const N: usize>(
    a: &SMatrix<T, N, N>,
    b: &SVector<T, N>,
) -> (SVector<T, N>, T::Mask) {
    let mut l = [[T::zero(); N]; N];
    let mut d = [T::zero(); N];
    let mut inv_d = [T::zero(); N];
    for j in 0..N {
        let mut w = [T::zero(); N];
        let mut pivot = a[(j, j)];
        for k in 0..j {
            w[k] = l[j][k] * d[k];
            pivot -= w[k] * l[j][k];
        }
        d[j] = pivot;
        inv_d[j] = T::one() / pivot;
        for i in j + 1..N {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[i][k] * w[k];
            }
            l[i][j] = s * inv_d[j];
        }
    }
    let mut x = [T::zero(); N];
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * x[k];
        }
        x[i] = s;
    }
    for i in 0..N {
        x[i] *= inv_d[i];
    }
    for i in (0..N).rev() {
        let mut s = x[i];
        for k in i + 1..N {
            s -= l[k][i] * x[k];
        }
        x[i] = s;
    }
    let ok = T::mask_from_lanes(|lane| {
        d.iter()
            .all(|p| p.lane(lane) > 0.0 && p.lane(lane).is_finite())
            && x.iter().all(|v| v.lane(lane).is_finite())
    });
    (SVector::from(x), ok)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Cholesky;

    /// The LDLᵀ loops that [`solve_spd5`] writes out: [`solve_spd_lanes`] on one lane.
    fn solve_spd_loops<const N: usize>(
        a: &SMatrix<f64, N, N>,
        b: &SVector<f64, N>,
    ) -> Option<SVector<f64, N>> {
        let (x, ok) = solve_spd_lanes(a, b);
        ok.then_some(x)
    }

    fn spd(seed: u64) -> Matrix5 {
        // A deterministic, well-conditioned SPD matrix: Bᵀ B + 0.5 I.
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let b = Matrix5::from_fn(|_, _| next());
        b.transpose() * b + Matrix5::identity() * 0.5
    }

    #[test]
    fn written_out_form_is_the_loops_bit_for_bit() {
        for seed in 1..50 {
            let a = spd(seed);
            let b = Vector5::new(0.3, -1.0, 2.5, 0.125, -0.75);
            assert_eq!(solve_spd5(&a, &b), solve_spd_loops(&a, &b), "{seed}");
        }
    }

    #[test]
    fn matches_cholesky_on_spd_matrices() {
        for seed in 1..20 {
            let a = spd(seed);
            let b = Vector5::new(1.0, -2.0, 0.5, 3.0, -0.25);
            let x = solve_spd5(&a, &b).expect("SPD");
            let reference = Cholesky::new(a).unwrap().solve(&b);
            assert!((x - reference).norm() < 1e-12 * reference.norm(), "{seed}");
            assert!((a * x - b).norm() < 1e-12 * b.norm());
        }
    }

    #[test]
    fn reads_only_the_lower_triangle() {
        let a = spd(7);
        let mut lower = a;
        for j in 0..5 {
            for i in 0..j {
                lower[(i, j)] = f64::NAN;
            }
        }
        let b = Vector5::repeat(1.0);
        assert_eq!(solve_spd5(&a, &b), solve_spd5(&lower, &b));
    }

    #[test]
    fn rejects_indefinite_and_non_finite_matrices() {
        let b = Vector5::repeat(1.0);
        let mut indefinite = Matrix5::identity();
        indefinite[(3, 3)] = -1.0;
        assert_eq!(solve_spd5(&indefinite, &b), None);
        assert_eq!(solve_spd5(&Matrix5::zeros(), &b), None);
        let mut nan = Matrix5::identity();
        nan[(2, 0)] = f64::NAN;
        assert_eq!(solve_spd5(&nan, &b), None);
        for (i, j) in [(0, 0), (3, 1), (4, 4)] {
            let mut inf = Matrix5::identity();
            inf[(i, j)] = f64::INFINITY;
            assert_eq!(solve_spd5(&inf, &b), None, "inf at ({i}, {j})");
        }
        assert_eq!(
            solve_spd5(&Matrix5::identity(), &Vector5::repeat(f64::NAN)),
            None
        );
    }
}
