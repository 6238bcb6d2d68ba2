//! The measured power spectrum of a noise image (the paper's Figure 1): a windowed periodogram
//! computed with rustfft, centred, with the statistics the app overlays and the tests assert.

use rustfft::algorithm::Radix4;
use rustfft::{Fft, FftDirection, num_complex::Complex};

/// The largest periodogram computed: a centred crop of at most this many pixels a side.
pub const MAX_SIZE: usize = 512;

/// A centred periodogram of an n × n crop: `power[(ky + n/2) * n + (kx + n/2)]` is the power at
/// frequency (kx, ky) / n cycles per pixel, kx and ky in [-n/2, n/2).
#[derive(Clone, Debug)]
pub struct Periodogram {
    pub size: usize,
    pub power: Vec<f64>,
}

/// Mean and variance of the finite values (NaN marks "no surface" and is skipped).
pub fn mean_and_variance(values: &[f32]) -> (f64, f64) {
    let (mut n, mut sum, mut sum2) = (0usize, 0.0f64, 0.0f64);
    for &v in values.iter().filter(|v| v.is_finite()) {
        n += 1;
        sum += f64::from(v);
        sum2 += f64::from(v) * f64::from(v);
    }
    if n == 0 {
        return (0.0, 0.0);
    }
    let mean = sum / n as f64;
    (mean, (sum2 / n as f64 - mean * mean).max(0.0))
}

impl Periodogram {
    /// The periodogram of the centred square crop of a row-major width × height image, of the
    /// largest power-of-two side that fits (at most [`MAX_SIZE`]). The mean is removed and a Hann
    /// window applied, so the image's borders do not leak a cross through the spectrum; the power
    /// is normalized by the window's energy. None when the image is smaller than 8 × 8.
    pub fn of_image(values: &[f32], width: usize, height: usize) -> Option<Self> {
        let side = width.min(height).min(MAX_SIZE);
        if side < 8 || values.len() < width * height {
            return None;
        }
        let n = 1usize << (usize::BITS - 1 - side.leading_zeros());
        let (x0, y0) = ((width - n) / 2, (height - n) / 2);
        let crop: Vec<f64> = (0..n * n)
            .map(|k| {
                let v = values[(y0 + k / n) * width + x0 + k % n];
                if v.is_finite() { f64::from(v) } else { 0.0 }
            })
            .collect();
        let mean = crop.iter().sum::<f64>() / (n * n) as f64;
        let hann: Vec<f64> = (0..n)
            .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * (i as f64 + 0.5) / n as f64).cos())
            .collect();
        let mut data: Vec<Complex<f64>> = crop
            .iter()
            .enumerate()
            .map(|(k, v)| Complex::new((v - mean) * hann[k % n] * hann[k / n], 0.0))
            .collect();
        // Radix-4 itself rather than the planner: n is a power of two, and the planner would
        // bring every other algorithm into the browser's download (about 150 kB of code).
        let fft = Radix4::new(n, FftDirection::Forward);
        for row in data.chunks_mut(n) {
            fft.process(row);
        }
        let mut column = vec![Complex::new(0.0, 0.0); n];
        for x in 0..n {
            for y in 0..n {
                column[y] = data[y * n + x];
            }
            fft.process(&mut column);
            for y in 0..n {
                data[y * n + x] = column[y];
            }
        }
        let window_energy: f64 = hann.iter().map(|w| w * w).sum::<f64>().powi(2);
        let mut power = vec![0.0; n * n];
        for ky in 0..n {
            for kx in 0..n {
                let (cx, cy) = ((kx + n / 2) % n, (ky + n / 2) % n);
                power[cy * n + cx] = data[ky * n + kx].norm_sqr() / window_energy;
            }
        }
        Some(Self { size: n, power })
    }

    /// The frequency (cycles per pixel) of the bin at centred index (x, y).
    pub fn frequency(&self, x: usize, y: usize) -> (f64, f64) {
        let half = (self.size / 2) as f64;
        (
            (x as f64 - half) / self.size as f64,
            (y as f64 - half) / self.size as f64,
        )
    }

    /// The width of one bin in cycles per pixel.
    pub fn bin(&self) -> f64 {
        1.0 / self.size as f64
    }

    fn bins(&self) -> impl Iterator<Item = ((f64, f64), f64)> + '_ {
        (0..self.size * self.size)
            .map(move |k| (self.frequency(k % self.size, k / self.size), self.power[k]))
    }

    /// The power-weighted centroid of the half-plane { f : f · dir > 0 }.
    pub fn centroid_in_half_plane(&self, dir: (f64, f64)) -> (f64, f64) {
        let (mut sx, mut sy, mut total) = (0.0, 0.0, 0.0);
        for ((fx, fy), p) in self.bins() {
            if fx * dir.0 + fy * dir.1 > 0.0 {
                sx += fx * p;
                sy += fy * p;
                total += p;
            }
        }
        if total > 0.0 {
            (sx / total, sy / total)
        } else {
            (0.0, 0.0)
        }
    }

    /// Mean power in rings one bin wide: entry k is the ring of radius k bins.
    pub fn radial_profile(&self) -> Vec<f64> {
        let rings = self.size / 2;
        let (mut sum, mut count) = (vec![0.0; rings], vec![0usize; rings]);
        for ((fx, fy), p) in self.bins() {
            let k = ((fx * fx + fy * fy).sqrt() * self.size as f64).round() as usize;
            if k < rings {
                sum[k] += p;
                count[k] += 1;
            }
        }
        sum.iter()
            .zip(&count)
            .map(|(s, &c)| if c > 0 { s / c as f64 } else { 0.0 })
            .collect()
    }

    /// Total power in `sectors` equal angular sectors of [0, π) (the spectrum of a real image is
    /// symmetric), counting bins with radius in [r_min, r_max) cycles per pixel.
    pub fn sector_power(&self, sectors: usize, r_min: f64, r_max: f64) -> Vec<f64> {
        let mut out = vec![0.0; sectors];
        for ((fx, fy), p) in self.bins() {
            let r = (fx * fx + fy * fy).sqrt();
            if r >= r_min && r < r_max {
                let angle = fy.atan2(fx).rem_euclid(std::f64::consts::PI);
                let s = ((angle / std::f64::consts::PI * sectors as f64) as usize).min(sectors - 1);
                out[s] += p;
            }
        }
        out
    }

    /// The frequency of the largest bin.
    pub fn peak(&self) -> (f64, f64) {
        let k = (0..self.power.len())
            .max_by(|&a, &b| self.power[a].total_cmp(&self.power[b]))
            .unwrap_or(0);
        self.frequency(k % self.size, k / self.size)
    }

    /// Log-scaled grey levels for display: the top 5 decades of power, brightest at the peak.
    pub fn to_log_image(&self) -> Vec<u8> {
        let max = self
            .power
            .iter()
            .cloned()
            .fold(0.0f64, f64::max)
            .max(1e-300);
        self.power
            .iter()
            .map(|&p| {
                let decades = (p.max(1e-300) / max).log10();
                ((1.0 + decades / 5.0).clamp(0.0, 1.0) * 255.0).round() as u8
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_wave_peaks_at_its_frequency() {
        let n = 64;
        let values: Vec<f32> = (0..n * n)
            .map(|k| {
                let (x, y) = ((k % n) as f32, (k / n) as f32);
                (2.0 * std::f32::consts::PI * (8.0 * x + 4.0 * y) / n as f32).cos()
            })
            .collect();
        let p = Periodogram::of_image(&values, n, n).unwrap();
        let (fx, fy) = p.peak();
        assert!(((fx.abs() - 8.0 / 64.0).abs() < 1e-9) && ((fy.abs() - 4.0 / 64.0).abs() < 1e-9));
        let (cx, cy) = p.centroid_in_half_plane((1.0, 0.0));
        assert!(
            (cx - 0.125).abs() < 0.5 / 64.0 && (cy - 0.0625).abs() < 0.5 / 64.0,
            "{cx} {cy}"
        );
    }
}
