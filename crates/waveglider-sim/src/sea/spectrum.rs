//! Irregular seas: a wave spectrum synthesised as a sum of N linear (Airy) components.
//!
//! Spectra, in angular frequency ω with ω_p = 2π / T_p (DNV-RP-C205 §3.5.5, IEC TS 62600-2):
//! - Pierson–Moskowitz: S(ω) = (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴), whose m₀ = H_s²/16;
//! - JONSWAP: S_PM(ω) · C(γ) · γ^r, r = exp(−(ω − ω_p)² / (2 σ² ω_p²)), σ = 0.07 for ω ≤ ω_p and
//!   0.09 above, with the usual normalisation C(γ) = 1 − 0.287 ln γ.
//!
//! Synthesis (docs/model.md §2):
//! - frequencies: the spectrum between 0.5 ω_p and 4 ω_p (over 99.5 % of its energy for every
//!   accepted γ) is cut into N bins of equal energy; each component sits at a seeded, uniformly
//!   drawn energy quantile inside its bin (jitter), so no two seeds share frequencies and the
//!   frequencies are incommensurate: the sea does not repeat (an equal-Δω comb would repeat
//!   every 2π/Δω);
//! - amplitudes: deterministic, a = √(2 S Δω) with S Δω the bin's energy, m₀/N, where m₀ is
//!   H_s²/16: the components carry exactly the variance of the requested H_s (the truncated
//!   tails' fraction of a percent is given back to the bins; C(γ) is then only a shape factor);
//! - phases: seeded, uniform in [0, 2π);
//! - directions: long-crested (all along the mean direction θ_m) or cos-2s,
//!   D(θ) ∝ cos^{2s}((θ − θ_m)/2) on |θ − θ_m| < π, each component at a stratified quantile
//!   of D (a seeded permutation of N strata, jittered inside each), so that the components'
//!   mean direction and spread match D closely even for small N;
//! - wavenumbers: deep-water dispersion k = ω²/g per component.
//!
//! The random draws come from PCG-64 seeded by `sea.seed`, in a fixed order (frequency jitter,
//! phase, per component; then the direction permutation and jitter), converted to floats by a
//! fixed rule: the same seed gives the same components, bit for bit, on every machine.

use std::f64::consts::PI;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use crate::params::{SeaKind, SeaParams};

/// Lower end of the synthesised band, as a multiple of ω_p.
pub const BAND_LOW: f64 = 0.5;
/// Upper end of the synthesised band, as a multiple of ω_p.
pub const BAND_HIGH: f64 = 4.0;
/// Intervals of the tables used to invert the spectrum's and the spreading's distributions.
const TABLE: usize = 2048;

/// The components of a spectral sea, as parallel arrays (structure of arrays, the layout
/// the sampling loop reads). Empty for a regular sea.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Components {
    /// ω, angular frequency (rad/s), increasing.
    pub frequency: Vec<f64>,
    /// k = ω²/g (rad/m).
    pub wavenumber: Vec<f64>,
    /// θ, direction of travel, clockwise from +x (rad).
    pub direction: Vec<f64>,
    /// a, amplitude (m).
    pub amplitude: Vec<f64>,
    /// φ, phase at the origin at t = 0 (rad).
    pub phase: Vec<f64>,
    /// The same components packed four at a time for the sampling loop (the last pack padded
    /// with silent components of zero amplitude).
    pub(crate) packs: Vec<Pack>,
    /// The largest k (rad/m) and ω (rad/s), which bound the phase for the fast path.
    pub(crate) max_wavenumber: f64,
    pub(crate) max_frequency: f64,
}

/// Components per pack: the lanes of the lane type the sum runs in.
pub const LANES: usize = crate::simd::WIDTH;

/// [`LANES`] components, column by column, in the form the sampling loop reads.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Pack {
    /// k cos θ (rad/m), for the phase k (x cos θ + y sin θ) − ω t + φ.
    pub kx: [f64; LANES],
    /// k sin θ (rad/m).
    pub ky: [f64; LANES],
    /// ω (rad/s).
    pub omega: [f64; LANES],
    /// φ (rad).
    pub phase: [f64; LANES],
    /// a (m).
    pub amplitude: [f64; LANES],
    /// a ω (m/s): the orbital speed at the mean level.
    pub speed: [f64; LANES],
    /// k (rad/m).
    pub k: [f64; LANES],
    /// cos θ.
    pub cos_dir: [f64; LANES],
    /// sin θ.
    pub sin_dir: [f64; LANES],
}

impl Components {
    /// Number of components.
    pub fn len(&self) -> usize {
        self.frequency.len()
    }

    /// True for no components.
    pub fn is_empty(&self) -> bool {
        self.frequency.is_empty()
    }

    /// Removes every component, keeping the memory.
    pub fn clear(&mut self) {
        for v in [
            &mut self.frequency,
            &mut self.wavenumber,
            &mut self.direction,
            &mut self.amplitude,
            &mut self.phase,
        ] {
            v.clear();
        }
        self.packs.clear();
        self.max_wavenumber = 0.0;
        self.max_frequency = 0.0;
    }

    fn push(&mut self, frequency: f64, direction: f64, amplitude: f64, phase: f64, gravity: f64) {
        self.frequency.push(frequency);
        self.wavenumber.push(frequency * frequency / gravity);
        self.direction.push(direction);
        self.amplitude.push(amplitude);
        self.phase.push(phase);
    }

    /// Builds the packs from the columns (no allocation once the packs have held as many).
    fn pack(&mut self) {
        self.packs.clear();
        let n = self.len();
        for start in (0..n).step_by(LANES) {
            let mut pack = Pack::default();
            for lane in 0..LANES.min(n - start) {
                let j = start + lane;
                let (k, omega, a) = (self.wavenumber[j], self.frequency[j], self.amplitude[j]);
                let (sin_dir, cos_dir) = self.direction[j].sin_cos();
                pack.kx[lane] = k * cos_dir;
                pack.ky[lane] = k * sin_dir;
                pack.omega[lane] = omega;
                pack.phase[lane] = self.phase[j];
                pack.amplitude[lane] = a;
                pack.speed[lane] = a * omega;
                pack.k[lane] = k;
                pack.cos_dir[lane] = cos_dir;
                pack.sin_dir[lane] = sin_dir;
            }
            self.packs.push(pack);
        }
        self.max_wavenumber = self.wavenumber.iter().fold(0.0, |m, &k| f64::max(m, k));
        self.max_frequency = self.frequency.iter().fold(0.0, |m, &w| f64::max(m, w));
    }

    /// Σ a²/2, the variance of the surface elevation (m²).
    pub fn variance(&self) -> f64 {
        self.amplitude.iter().map(|a| 0.5 * a * a).sum()
    }
}

/// The one-sided spectral density S(ω) (m² s/rad) of a `kind` sea with significant height `hs`
/// (m), peak period `tp` (s) and (JONSWAP) peak enhancement `gamma`; 0 for a regular sea.
pub fn density(kind: SeaKind, hs: f64, tp: f64, gamma: f64, omega: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let wp = 2.0 * PI / tp;
    let ratio4 = (wp / omega).powi(4);
    let pm = 5.0 / 16.0 * hs * hs * wp.powi(4) / omega.powi(5) * (-1.25 * ratio4).exp();
    match kind {
        SeaKind::Regular => 0.0,
        SeaKind::PiersonMoskowitz => pm,
        SeaKind::Jonswap => {
            let sigma = if omega <= wp { 0.07 } else { 0.09 };
            let r = (-(omega - wp) * (omega - wp) / (2.0 * sigma * sigma * wp * wp)).exp();
            pm * (1.0 - 0.287 * gamma.ln()) * gamma.powf(r)
        }
    }
}

/// A uniform draw in [0, 1) from 53 random bits.
#[inline]
fn unit(rng: &mut Pcg64) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The cumulative distribution of `f` on [lo, hi] by the trapezoid rule on `TABLE` intervals,
/// normalised to end at 1, written into `cdf` (length `TABLE + 1`). Returns the total.
fn cumulative(lo: f64, hi: f64, f: impl Fn(f64) -> f64, cdf: &mut [f64; TABLE + 1]) -> f64 {
    let h = (hi - lo) / TABLE as f64;
    cdf[0] = 0.0;
    let mut previous = f(lo);
    for i in 1..=TABLE {
        let next = f(lo + h * i as f64);
        cdf[i] = cdf[i - 1] + 0.5 * h * (previous + next);
        previous = next;
    }
    let total = cdf[TABLE];
    if total > 0.0 {
        for v in cdf.iter_mut() {
            *v /= total;
        }
    }
    total
}

/// The x in [lo, hi] where the tabulated distribution reaches `q` (linear inside an interval).
fn quantile(lo: f64, hi: f64, cdf: &[f64; TABLE + 1], q: f64) -> f64 {
    let h = (hi - lo) / TABLE as f64;
    // The first index with cdf[i] >= q.
    let i = cdf.partition_point(|&v| v < q).clamp(1, TABLE);
    let (a, b) = (cdf[i - 1], cdf[i]);
    let fraction = if b > a {
        ((q - a) / (b - a)).clamp(0.0, 1.0)
    } else {
        0.5
    };
    lo + h * ((i - 1) as f64 + fraction)
}

/// Fills `out` with the components of the spectral sea `sea` (cleared first; no allocation
/// once `out` has held as many components). `sea` must be validated and spectral.
pub fn synthesize(sea: &SeaParams, out: &mut Components) {
    out.clear();
    let n = sea.components;
    let hs = sea.significant_height_m;
    if hs == 0.0 || !sea.kind.is_spectral() {
        return;
    }
    let g = sea.gravity_m_s2;
    let wp = 2.0 * PI / sea.peak_period_s;
    let (lo, hi) = (BAND_LOW * wp, BAND_HIGH * wp);
    let mut cdf = [0.0; TABLE + 1];
    let (kind, tp, gamma) = (sea.kind, sea.peak_period_s, sea.gamma);
    cumulative(lo, hi, |w| density(kind, hs, tp, gamma, w), &mut cdf);
    let amplitude = (2.0 * hs * hs / 16.0 / n as f64).sqrt();
    let mean_direction = sea.direction_deg.to_radians();
    let mut rng = Pcg64::seed_from_u64(sea.seed);
    for j in 0..n {
        let q = (j as f64 + unit(&mut rng)) / n as f64;
        let omega = quantile(lo, hi, &cdf, q);
        let phase = 2.0 * PI * unit(&mut rng);
        out.push(omega, mean_direction, amplitude, phase, g);
    }
    if let Some(s) = sea.spreading_s.s() {
        spread(s, mean_direction, &mut rng, out);
    }
    out.pack();
}

/// Gives each component a direction from cos-2s with this `s` around `mean_direction`.
fn spread(s: f64, mean_direction: f64, rng: &mut Pcg64, out: &mut Components) {
    let n = out.len();
    let mut cdf = [0.0; TABLE + 1];
    // cos-2s on (−π, π) about θ_m; stratum j of N given to component perm[j].
    cumulative(
        -PI,
        PI,
        |d| (0.5 * d).cos().max(0.0).powf(2.0 * s),
        &mut cdf,
    );
    // A seeded permutation (Fisher–Yates) of the strata, kept in the direction column.
    for j in 0..n {
        out.direction[j] = j as f64;
    }
    for j in (1..n).rev() {
        let pick = ((unit(rng) * (j + 1) as f64) as usize).min(j);
        out.direction.swap(j, pick);
    }
    for j in 0..n {
        let stratum = out.direction[j];
        let q = (stratum + unit(rng)) / n as f64;
        out.direction[j] = mean_direction + quantile(-PI, PI, &cdf, q);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Config, Spreading};

    fn jonswap(seed: u64, n: usize) -> SeaParams {
        let mut sea = Config::calibrated().sea;
        sea.kind = SeaKind::Jonswap;
        sea.components = n;
        sea.seed = seed;
        sea
    }

    #[test]
    fn spectra_integrate_to_the_significant_height() {
        for (kind, gamma) in [
            (SeaKind::PiersonMoskowitz, 1.0),
            (SeaKind::Jonswap, 3.3),
            (SeaKind::Jonswap, 1.0),
        ] {
            let (hs, tp) = (0.8, 3.5);
            let mut cdf = [0.0; TABLE + 1];
            let wp = 2.0 * PI / tp;
            let m0 = cumulative(
                0.2 * wp,
                10.0 * wp,
                |w| density(kind, hs, tp, gamma, w),
                &mut cdf,
            );
            // C(γ) is an approximation: within 2 % for γ = 3.3 (DNV-RP-C205).
            assert!((4.0 * m0.sqrt() / hs - 1.0).abs() < 0.02, "{kind:?} {m0}");
        }
    }

    #[test]
    fn components_carry_the_variance_of_hs_and_sit_in_the_band() {
        for n in [1, 7, 32, 200] {
            let sea = jonswap(3, n);
            let mut c = Components::default();
            synthesize(&sea, &mut c);
            assert_eq!(c.len(), n);
            let hs = 4.0 * c.variance().sqrt();
            assert!((hs - sea.significant_height_m).abs() < 1e-12, "{hs}");
            let wp = 2.0 * PI / sea.peak_period_s;
            assert!(c.frequency.windows(2).all(|w| w[0] < w[1]));
            assert!(c.frequency[0] >= BAND_LOW * wp && c.frequency[n - 1] <= BAND_HIGH * wp);
        }
    }

    #[test]
    fn same_seed_same_components_other_seed_other_components() {
        let mut a = Components::default();
        let mut b = Components::default();
        let mut sea = jonswap(11, 32);
        sea.spreading_s = Spreading::CosTwoS(4.0);
        synthesize(&sea, &mut a);
        synthesize(&sea, &mut b);
        assert_eq!(a, b);
        sea.seed = 12;
        synthesize(&sea, &mut b);
        assert_ne!(a.phase, b.phase);
        assert_ne!(a.frequency, b.frequency);
        assert_ne!(a.direction, b.direction);
    }

    #[test]
    fn resynthesis_reuses_the_memory() {
        let mut c = Components::default();
        synthesize(&jonswap(1, 64), &mut c);
        let before = c.frequency.as_ptr();
        synthesize(&jonswap(2, 64), &mut c);
        assert_eq!(before, c.frequency.as_ptr());
    }
}
