//! The per-cell pseudo-random numbers of the sparse convolution (Lagae et al. 2009, section 3.3).
//!
//! The draws are the 2009 reference's: a multiplicative LCG `x <- x * 3039177861 (mod 2^32)`,
//! uniforms from its top 24 bits (so they never round to 1.0), and Knuth's Poisson counter.
//! The cell seed is a hash of the cell and the user's seed instead of the reference's Morton
//! code, which overflows for large cell indices (facts file, pitfall 2).
//! `shaders/noise.wgsl` holds the same functions under the same names; the GPU tests hold them
//! to each other bit for bit.

/// Multiplier of the reference LCG.
pub const LCG_MULTIPLIER: u32 = 3_039_177_861;

/// At most this many impulses are drawn in one cell, whatever the Poisson draw says, so the work
/// per pixel is bounded (pitfall 5). With the largest allowed density (256 impulses per kernel,
/// a mean of 81.5 per cell) a count above it is 12 standard deviations away.
pub const MAX_IMPULSES_PER_CELL: u32 = 192;

/// The murmur3 finaliser: a bijective 32-bit mix.
pub fn fmix32(mut h: u32) -> u32 {
    h ^= h >> 16;
    h = h.wrapping_mul(0x85eb_ca6b);
    h ^= h >> 13;
    h = h.wrapping_mul(0xc2b2_ae35);
    h ^= h >> 16;
    h
}

/// The seed of cell (i, j) for the user's `seed`. Never 0, which the LCG would keep at 0.
pub fn cell_seed(i: i32, j: i32, seed: u32) -> u32 {
    let h = fmix32(seed ^ fmix32((i as u32) ^ fmix32(j as u32 ^ 0x9e37_79b9)));
    if h == 0 { 1 } else { h }
}

/// The reference's LCG stream.
#[derive(Clone, Copy, Debug)]
pub struct Lcg {
    pub state: u32,
}

impl Lcg {
    pub fn new(seed: u32) -> Self {
        Self { state: seed }
    }

    /// Next raw 32-bit state.
    pub fn next_u32(&mut self) -> u32 {
        self.state = self.state.wrapping_mul(LCG_MULTIPLIER);
        self.state
    }

    /// Uniform in [0, 1) from the top 24 bits: exact in f32 (pitfall 3).
    pub fn next_uniform(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }

    /// Uniform in [a, b).
    pub fn next_range(&mut self, a: f32, b: f32) -> f32 {
        a + (b - a) * self.next_uniform()
    }

    /// Knuth's Poisson draw, given `exp_neg_mean = exp(-mean)`, capped at
    /// [`MAX_IMPULSES_PER_CELL`]. Only products of uniforms are compared, so the CPU and the GPU
    /// take the same decisions.
    pub fn next_poisson(&mut self, exp_neg_mean: f32) -> u32 {
        let mut count = 0;
        let mut product = self.next_uniform();
        while product > exp_neg_mean && count < MAX_IMPULSES_PER_CELL {
            count += 1;
            product *= self.next_uniform();
        }
        count
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lcg_matches_the_reference_recurrence() {
        let mut lcg = Lcg::new(1);
        assert_eq!(lcg.next_u32(), 3_039_177_861);
        assert_eq!(lcg.next_u32(), 3_039_177_861u32.wrapping_mul(3_039_177_861));
    }

    #[test]
    fn uniforms_stay_below_one() {
        let mut lcg = Lcg::new(u32::MAX);
        for _ in 0..100_000 {
            let u = lcg.next_uniform();
            assert!((0.0..1.0).contains(&u));
        }
    }

    #[test]
    fn poisson_mean_matches() {
        let mean = 64.0 / std::f32::consts::PI;
        let mut total = 0u64;
        let n = 20_000;
        for cell in 0..n {
            let mut lcg = Lcg::new(cell_seed(cell, 7, 3));
            total += u64::from(lcg.next_poisson((-mean).exp()));
        }
        let measured = total as f64 / f64::from(n);
        assert!(
            (measured - f64::from(mean)).abs() < 0.15,
            "mean {measured} vs {mean}"
        );
    }

    #[test]
    fn cell_seeds_differ_and_are_never_zero() {
        let mut seen = std::collections::HashSet::new();
        for i in -50..50 {
            for j in -50..50 {
                let s = cell_seed(i, j, 0);
                assert_ne!(s, 0);
                seen.insert(s);
            }
        }
        assert_eq!(seen.len(), 10_000);
    }
}
