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
    fn draws_are_in_range_and_seeds_differ() {
        let mut a = Stream::new(1);
        let mut b = Stream::new(2);
        let (x, y) = (a.uniform(3.0, 4.0), b.uniform(3.0, 4.0));
        assert!((3.0..4.0).contains(&x) && x != y);
    }
}
