//! Each sample's weight and orientation, drawn from a hash of the seed and the sample's own
//! position: a sample keeps its attributes when other samples change.

use super::grid::GridSample;
use crate::noise::prng::fmix32;

/// Weight uniform in [-1, 1] and orientation uniform in [0, 2π) for the sample at `p`.
pub fn attributes(p: [f32; 3], seed: u32) -> (f32, f32) {
    let h = fmix32(seed ^ fmix32(p[0].to_bits() ^ fmix32(p[1].to_bits() ^ fmix32(p[2].to_bits()))));
    let u1 = (h >> 8) as f32 * (1.0 / 16_777_216.0);
    let u2 = (fmix32(h ^ 0x68e3_1da4) >> 8) as f32 * (1.0 / 16_777_216.0);
    (u1 * 2.0 - 1.0, u2 * std::f32::consts::TAU)
}

/// The sampler's points as GPU samples with their attributes.
pub fn with_attributes(points: &[[f64; 3]], seed: u32) -> Vec<GridSample> {
    points
        .iter()
        .enumerate()
        .map(|(id, p)| {
            let position = [p[0] as f32, p[1] as f32, p[2] as f32];
            let (weight, orientation) = attributes(position, seed);
            GridSample {
                position,
                weight,
                orientation,
                id: id as u32,
                _pad: [0; 2],
            }
        })
        .collect()
}
