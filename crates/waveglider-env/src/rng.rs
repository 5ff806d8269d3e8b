//! The env's random stream: PCG-64 (`rand_pcg::Pcg64`), seeded by a u64, whose position is
//! (seed, number of draws). That pair is plain data: saving and restoring it reproduces the
//! stream bitwise (the generator is re-seeded and advanced, O(log draws)).

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Where a stream is: its seed and how many 64-bit values it has produced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StreamPosition {
    /// The seed.
    pub seed: u64,
    /// 64-bit draws since seeding.
    pub draws: u64,
}

/// A seeded random stream that knows its position.
#[derive(Debug, Clone)]
pub struct Stream {
    rng: Pcg64,
    position: StreamPosition,
}

impl Stream {
    /// A stream at the start of `seed`.
    pub fn new(seed: u64) -> Self {
        Stream {
            rng: Pcg64::seed_from_u64(seed),
            position: StreamPosition { seed, draws: 0 },
        }
    }

    /// The stream at `position`.
    pub fn at(position: StreamPosition) -> Self {
        let mut rng = Pcg64::seed_from_u64(position.seed);
        rng.advance(u128::from(position.draws));
        Stream { rng, position }
    }

    /// Where the stream is.
    pub fn position(&self) -> StreamPosition {
        self.position
    }

    /// A uniform draw in [lo, hi) from 53 random bits (a fixed, documented conversion).
    #[inline]
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.position.draws += 1;
        let unit = (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        lo + (hi - lo) * unit
    }

    /// A standard normal draw (Box–Muller from two uniform draws; the second variate is
    /// dropped, so every normal advances the stream by exactly two).
    #[inline]
    pub fn normal(&mut self) -> f64 {
        // 1 − u ∈ (0, 1]: the logarithm stays finite.
        let u1 = 1.0 - self.uniform(0.0, 1.0);
        let u2 = self.uniform(0.0, 1.0);
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// A raw 64-bit draw (e.g. the seed of another stream).
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.position.draws += 1;
        self.rng.next_u64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn restored_position_continues_bitwise() {
        let mut a = Stream::new(42);
        for _ in 0..17 {
            a.uniform(0.0, 1.0);
        }
        let mut b = Stream::at(a.position());
        for _ in 0..5 {
            assert_eq!(
                a.uniform(-1.0, 1.0).to_bits(),
                b.uniform(-1.0, 1.0).to_bits()
            );
        }
        assert_eq!(a.position(), b.position());
        assert_eq!(a.position().draws, 22);
    }

    #[test]
    fn normals_have_unit_moments() {
        let mut a = Stream::new(3);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| a.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        // Standard errors: 1/√n = 0.0022 for the mean, √(2/n) = 0.0032 for the variance.
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
        assert_eq!(a.position().draws, 2 * n as u64);
    }

    #[test]
    fn draws_are_in_range_and_seeds_differ() {
        let mut a = Stream::new(1);
        let mut b = Stream::new(2);
        let (x, y) = (a.uniform(3.0, 4.0), b.uniform(3.0, 4.0));
        assert!((3.0..4.0).contains(&x) && x != y);
    }
}
