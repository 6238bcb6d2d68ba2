//! The plane noise with several lobes (noise/lobes.rs): one grid of cells of size R (the
//! widest lobe's support) in the plane's own frame, each impulse drawing its lobe after its
//! position, weight and orientation, then evaluated in that lobe's kernel frame against that
//! lobe's support. The CPU twin of `plane_noise_lobes` in shaders/lobes.wgsl.

use super::kernel::{FilteredKernel, KernelShape, Sym2};
use super::kernel_gradient::{KernelGradient, NoiseSum};
use super::lobes::{AliasTable, MAX_LOBES, Mixture};
use super::params::{Filtering, Params};
use super::plane::{PlaneNoise, PlaneSetup, next_impulse};
use super::prng::Lcg;
use super::stats;

/// Each lobe's kernel and how an impulse picks one. `count` 1: the one-lobe path, which
/// neither draws nor reads the table (today's noise, bit for bit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneLobes {
    pub count: u32,
    pub shapes: [KernelShape; MAX_LOBES],
    pub pick: AliasTable,
    /// p_i σ_i², each lobe's share of the variance (the mixture's contrast weighs by it).
    pub variance_share: [f32; MAX_LOBES],
}

impl PlaneLobes {
    /// The lobes of `mixture`, the table of `params` (`Mixture::new(params)`).
    pub fn new(params: &Params, mixture: &Mixture) -> Self {
        let own = KernelShape::new(params);
        let mut shapes = [own; MAX_LOBES];
        let mut variance_share = [0.0; MAX_LOBES];
        for (i, (p, lobe)) in mixture.lobes.iter().enumerate() {
            shapes[i] = KernelShape::new(lobe);
            variance_share[i] = (p * stats::variance_formula(lobe)) as f32;
        }
        let probabilities: Vec<f64> = mixture.lobes.iter().map(|(p, _)| *p).collect();
        PlaneLobes {
            count: mixture.lobes.len() as u32,
            shapes,
            pick: AliasTable::new(&probabilities),
            variance_share,
        }
    }

    /// One lobe, `shape`: the one-lobe path.
    pub fn single(shape: KernelShape) -> Self {
        PlaneLobes {
            count: 1,
            shapes: [shape; MAX_LOBES],
            pick: AliasTable::new(&[1.0]),
            variance_share: [0.0; MAX_LOBES],
        }
    }

    fn lobes(&self) -> impl Iterator<Item = (usize, &KernelShape)> {
        self.shapes.iter().take(self.count as usize).enumerate()
    }

    /// Fills `setup`'s lobe kernels for `footprint`, and its contrast with the mixture's.
    pub fn setup(&self, setup: &mut PlaneSetup, footprint: Sym2) {
        (setup.lobes_filtered, setup.filtered.contrast) = self.filter(footprint);
        setup.lobes_unfiltered = self.unfiltered();
        setup.unfiltered.contrast = 1.0;
    }

    /// Each lobe's kernel filtered by `footprint`, and the mixture's contrast:
    /// σ'/σ = √(Σ p_i σ_i² c_i² / Σ p_i σ_i²), c_i lobe i's (the surfaces' lobes use it too,
    /// shaders/surface_lobes.wgsl `filter_lobes`, the same arithmetic).
    pub fn filter(&self, footprint: Sym2) -> ([FilteredKernel; MAX_LOBES], f32) {
        let mut kernels = [FilteredKernel::default(); MAX_LOBES];
        let (mut kept, mut total) = (0.0f32, 0.0f32);
        for (i, shape) in self.lobes() {
            kernels[i] = shape.filter(footprint);
            let c = kernels[i].contrast;
            kept += self.variance_share[i] * c * c;
            total += self.variance_share[i];
        }
        let contrast = if total > 0.0 {
            (kept / total).sqrt()
        } else {
            0.0
        };
        (kernels, contrast)
    }

    /// Each lobe's kernel unfiltered (the left half of a compare view); the contrast is 1.
    pub fn unfiltered(&self) -> [FilteredKernel; MAX_LOBES] {
        let mut kernels = [FilteredKernel::default(); MAX_LOBES];
        for (i, shape) in self.lobes() {
            let unfiltered = KernelShape {
                filtering: Filtering::None,
                ..*shape
            };
            kernels[i] = unfiltered.filter(Sym2::ZERO);
        }
        kernels
    }
}

impl PlaneNoise {
    /// Eq. 4 with several lobes at cell coordinates `cell + frac` (cells of R), each lobe's
    /// kernel filtered as `fks[i]`.
    pub fn plane_noise_lobes(
        &self,
        cell: [i32; 2],
        frac: [f32; 2],
        fks: &[FilteredKernel; MAX_LOBES],
    ) -> [f32; 2] {
        self.sum_neighbour_cells(cell, frac, |seed, px, py| {
            self.cell_contribution_lobes(seed, px, py, fks)
        })
    }

    /// [`PlaneNoise::plane_noise_lobes`] and the exact gradients of its real and imaginary
    /// parts in the plane's x: each term's from its lobe's kernel frame to the plane's.
    pub fn plane_noise_lobes_gradient(
        &self,
        cell: [i32; 2],
        frac: [f32; 2],
        fks: &[FilteredKernel; MAX_LOBES],
    ) -> KernelGradient {
        self.sum_neighbour_cells(cell, frac, |seed, px, py| {
            self.cell_sum_lobes(seed, px, py, fks, |shape, fk, dx, dy, d2, omega| {
                shape.kernel_gradient(fk, dx, dy, d2, omega).to_plane(shape)
            })
        })
    }

    /// One cell's impulses with several lobes: per impulse x, y, weight, orientation as for one
    /// lobe, then the lobe from one more uniform.
    pub fn cell_contribution_lobes(
        &self,
        seed: u32,
        px: f32,
        py: f32,
        fks: &[FilteredKernel; MAX_LOBES],
    ) -> [f32; 2] {
        self.cell_sum_lobes(seed, px, py, fks, |shape, fk, dx, dy, d2, omega| {
            shape.kernel_value(fk, dx, dy, d2, omega)
        })
    }

    /// Σ over one cell's impulses within their lobe's support of w · `kernel(lobe's shape, its
    /// filtered kernel, dx, dy, d2, ω)`, (dx, dy) in the lobe's kernel frame.
    fn cell_sum_lobes<T: NoiseSum>(
        &self,
        seed: u32,
        px: f32,
        py: f32,
        fks: &[FilteredKernel; MAX_LOBES],
        kernel: impl Fn(&KernelShape, &FilteredKernel, f32, f32, f32, f32) -> T,
    ) -> T {
        let mut rng = Lcg::new(seed);
        let count = rng.next_poisson(self.exp_neg_mean);
        let cell = self.shape.radius;
        let mut sum = T::default();
        for _ in 0..count {
            let [ux, uy, weight, omega] = next_impulse(&mut rng);
            let lobe = self.lobes.pick.pick(rng.next_uniform());
            let (shape, fk) = (&self.lobes.shapes[lobe], &fks[lobe]);
            if fk.amplitude == 0.0 {
                continue;
            }
            let (dx, dy) = shape.to_kernel_frame((px - ux) * cell, (py - uy) * cell);
            let d2 = dx * dx + dy * dy;
            if d2 < shape.radius * shape.radius {
                sum = sum.plus(kernel(shape, fk, dx, dy, d2, omega).weighted(weight));
            }
        }
        sum
    }
}
