//! The 2D sparse Gabor convolution noise of eq. 4, `N(x) = Σ w_i g(x - x_i)`, evaluated on a
//! grid of cells of size r with the impulses of each cell made on the fly (Lagae et al. 2009).
//! This is the CPU reference that `shaders/noise.wgsl`'s `plane_noise` is tested against: the
//! same operations in the same order, in f32.

use super::kernel::{KernelShape, support_radius};
use super::params::Params;
use super::prng::{Lcg, cell_seed};
use std::f32::consts::PI;

/// Everything the evaluation needs, derived once from validated [`Params`]. The GPU uniform
/// block is filled from the same numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneNoise {
    pub shape: KernelShape,
    /// 1 / r: the cell size is the kernel radius.
    pub inv_radius: f32,
    /// exp(-λ r²): Knuth's threshold for the Poisson count of a cell of mean λ r² = N / π.
    pub exp_neg_mean: f32,
    pub seed: u32,
}

/// Which point of the plane each pixel shows: pixel (i, j) is evaluated at
/// `origin + (i + 0.5, j + 0.5) * scale`. Scale 1 and origin 0 give the paper's pixel units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub origin: [f32; 2],
    /// Noise pixels per screen pixel (1 / zoom).
    pub scale: f32,
}

impl Default for View {
    fn default() -> Self {
        Self {
            origin: [0.0, 0.0],
            scale: 1.0,
        }
    }
}

impl View {
    pub fn point(&self, i: u32, j: u32) -> (f32, f32) {
        (
            self.origin[0] + (i as f32 + 0.5) * self.scale,
            self.origin[1] + (j as f32 + 0.5) * self.scale,
        )
    }
}

/// λ = N / (π r²), the impulse density per square pixel.
pub fn impulse_density(params: &Params) -> f32 {
    let r = support_radius(params.a);
    params.impulses / (PI * r * r)
}

impl PlaneNoise {
    pub fn new(params: &Params) -> Self {
        let shape = KernelShape::new(params);
        let mean_per_cell = f64::from(params.impulses) / std::f64::consts::PI;
        Self {
            inv_radius: 1.0 / shape.radius,
            exp_neg_mean: (-mean_per_cell).exp() as f32,
            seed: params.seed,
            shape,
        }
    }

    /// The noise at (x, y) in pixels (eq. 4 over the point's cell and its 8 neighbours).
    pub fn plane_noise(&self, x: f32, y: f32) -> f32 {
        // Work in cell units relative to the point's cell, so offsets stay small (pitfall 4).
        let cx = x * self.inv_radius;
        let cy = y * self.inv_radius;
        let (ix, iy) = (cx.floor(), cy.floor());
        let (fx, fy) = (cx - ix, cy - iy);
        let mut sum = 0.0;
        for dj in -1..=1 {
            for di in -1..=1 {
                let seed = cell_seed(ix as i32 + di, iy as i32 + dj, self.seed);
                sum += self.cell_contribution(seed, fx - di as f32, fy - dj as f32);
            }
        }
        sum
    }

    /// The impulses of one cell seen from a point at (px, py) in that cell's units.
    /// Per impulse the draws are, in order: x, y, weight, orientation (the orientation is drawn
    /// for every kernel so all kernels see the same positions and weights).
    fn cell_contribution(&self, seed: u32, px: f32, py: f32) -> f32 {
        let mut rng = Lcg::new(seed);
        let count = rng.next_poisson(self.exp_neg_mean);
        let r = self.shape.radius;
        let mut sum = 0.0;
        for _ in 0..count {
            let ux = rng.next_uniform();
            let uy = rng.next_uniform();
            let weight = rng.next_range(-1.0, 1.0);
            let omega = rng.next_uniform() * (2.0 * PI);
            let dx = (px - ux) * r;
            let dy = (py - uy) * r;
            let d2 = dx * dx + dy * dy;
            if d2 < r * r {
                sum += weight * self.shape.kernel_value(dx, dy, d2, omega);
            }
        }
        sum
    }

    /// A width × height image of raw noise values, row-major, pixel (i, j) at `view.point(i, j)`.
    /// Rows are shared out over the machine's cores.
    pub fn render(&self, width: u32, height: u32, view: &View) -> Vec<f32> {
        let mut values = vec![0.0f32; width as usize * height as usize];
        if values.is_empty() {
            return values;
        }
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let rows_per_chunk = (height as usize).div_ceil(threads).max(1);
        std::thread::scope(|scope| {
            for (chunk_index, chunk) in values
                .chunks_mut(rows_per_chunk * width as usize)
                .enumerate()
            {
                scope.spawn(move || {
                    for (k, value) in chunk.iter_mut().enumerate() {
                        let j = (chunk_index * rows_per_chunk + k / width as usize) as u32;
                        let i = (k % width as usize) as u32;
                        let (x, y) = view.point(i, j);
                        *value = self.plane_noise(x, y);
                    }
                });
            }
        });
        values
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::Truncation;

    #[test]
    fn density_of_the_reference_demo() {
        let lambda = impulse_density(&Params::default());
        assert!((lambda - 0.053409).abs() < 1e-5, "{lambda}");
    }

    #[test]
    fn noise_is_continuous_across_cell_borders() {
        let noise = PlaneNoise::new(&Params {
            truncation: Truncation::Smooth,
            ..Params::default()
        });
        let r = noise.shape.radius;
        let below = noise.plane_noise(3.0 * r - 1e-3, 10.0);
        let above = noise.plane_noise(3.0 * r + 1e-3, 10.0);
        assert!((below - above).abs() < 1e-2, "{below} {above}");
    }
}
