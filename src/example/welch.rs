//! Welch's estimate of a power spectrum: the periodograms of 64 × 64 tiles, half overlapping,
//! each with its mean removed and a Hann window (noise::spectrum::Periodogram), averaged; the DC
//! bin set to 0 and the whole normalized to sum 1, so two images compare by shape alone.

use crate::noise::spectrum::Periodogram;

/// The tile's side, pixels: bins of 1/64 cycle per pixel.
pub const TILE: usize = 64;

/// A centred spectrum of `TILE` × `TILE` bins: `power[(ky + 32) * 64 + kx + 32]` at frequency
/// (kx, ky) / 64 cycles per pixel; sums to 1, 0 at DC.
#[derive(Clone, Debug, PartialEq)]
pub struct WelchSpectrum {
    pub power: Vec<f64>,
    /// The tiles averaged.
    pub tiles: usize,
}

impl WelchSpectrum {
    /// The spectrum of a row-major `width` × `height` image (at least one tile a side).
    pub fn of_image(values: &[f32], width: usize, height: usize) -> Option<Self> {
        if width < TILE || height < TILE || values.len() < width * height {
            return None;
        }
        let hop = TILE / 2;
        let mut power = vec![0.0f64; TILE * TILE];
        let mut tiles = 0;
        let mut tile = vec![0.0f32; TILE * TILE];
        for y0 in (0..=height - TILE).step_by(hop) {
            for x0 in (0..=width - TILE).step_by(hop) {
                for (k, v) in tile.iter_mut().enumerate() {
                    *v = values[(y0 + k / TILE) * width + x0 + k % TILE];
                }
                let p = Periodogram::of_image(&tile, TILE, TILE)?;
                power.iter_mut().zip(&p.power).for_each(|(a, b)| *a += b);
                tiles += 1;
            }
        }
        power[Self::index(0, 0)] = 0.0;
        let total: f64 = power.iter().sum();
        if total.is_nan() || total <= 0.0 {
            // A flat image has no spectrum to fit.
            return None;
        }
        power.iter_mut().for_each(|v| *v /= total);
        Some(WelchSpectrum { power, tiles })
    }

    /// The index of the bin at (kx, ky), each in [-32, 32).
    pub fn index(kx: i32, ky: i32) -> usize {
        let half = (TILE / 2) as i32;
        ((ky + half) as usize) * TILE + (kx + half) as usize
    }

    /// The frequency of bin `index`, cycles per pixel.
    pub fn frequency(index: usize) -> (f64, f64) {
        let half = (TILE / 2) as f64;
        (
            ((index % TILE) as f64 - half) / TILE as f64,
            ((index / TILE) as f64 - half) / TILE as f64,
        )
    }

    /// The Bhattacharyya coefficient Σ √(p q): 1 for the same spectrum, 0 for disjoint ones.
    pub fn bhattacharyya(&self, other: &WelchSpectrum) -> f64 {
        self.power
            .iter()
            .zip(&other.power)
            .map(|(p, q)| (p * q).sqrt())
            .sum()
    }

    /// The Pearson correlation of ln p and ln q over the bins but DC, each floored at 1e-9 of
    /// the bins' mean (a bin with no power at all would be -∞).
    pub fn log_correlation(&self, other: &WelchSpectrum) -> f64 {
        let floor = 1e-9 / (TILE * TILE) as f64;
        let dc = Self::index(0, 0);
        let logs = |s: &WelchSpectrum| -> Vec<f64> {
            (0..s.power.len())
                .filter(|&k| k != dc)
                .map(|k| s.power[k].max(floor).ln())
                .collect()
        };
        let (x, y) = (logs(self), logs(other));
        let n = x.len() as f64;
        let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
        let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
        for (a, b) in x.iter().zip(&y) {
            sxy += (a - mx) * (b - my);
            sxx += (a - mx) * (a - mx);
            syy += (b - my) * (b - my);
        }
        sxy / (sxx * syy).sqrt()
    }
}
