//! The 2D sparse Gabor convolution noise of eq. 4, `N(x) = Σ w_i g(x - x_i)`, evaluated on a
//! grid of cells of size r with the impulses of each cell made on the fly (Lagae et al. 2009).
//! The grid lives in the kernel's frame y = A x (kernel.rs), where every kernel's support is the
//! circle r, so a point needs its cell and the 8 around it whatever the aspect.
//! This is the CPU reference that `shaders/noise.wgsl`'s `plane_noise` is tested against: the
//! same operations in the same order, in f32; only the view's origin is f64 (see [`ViewCells`]).

use super::kernel::{FilteredKernel, KernelShape, Sym2, support_radius};
use super::kernel_gradient::{KernelGradient, NoiseSum};
use super::lobes::{MAX_LOBES, Mixture};
use super::params::{Output, Params};
use super::plane_light::PlaneLight;
use super::plane_lobes::PlaneLobes;
use super::prng::{Lcg, cell_seed};
use std::f32::consts::PI;

/// Everything the evaluation needs, derived once from validated [`Params`]. The GPU uniform
/// block is filled from the same numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneNoise {
    /// The kernel; for several lobes the grid's: its radius the cell R, its frame the plane's.
    pub shape: KernelShape,
    /// exp(-λ r²): Knuth's threshold for the Poisson count of a cell of mean N / π (λ R² for
    /// several lobes).
    pub exp_neg_mean: f32,
    pub seed: u32,
    pub output: Output,
    /// Several lobes (noise/lobes.rs), or `count` 1: the one-lobe path above.
    pub lobes: PlaneLobes,
    /// The bump and the light (issue 20).
    pub light: PlaneLight,
}

/// Which point of the plane each pixel shows: pixel (i, j) is evaluated at
/// `origin + (i + 0.5, j + 0.5) * scale`. Scale 1 and origin 0 give the paper's pixel units.
/// The origin is f64 so that a view far from 0 (pan 10⁶) is as exact as one at 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub origin: [f64; 2],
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

/// The view in the kernel frame's cells: pixel (i, j) is at cell coordinates
/// `base + frac + step · (i + 0.5, j + 0.5)`. `base` and `frac` come from the f64 origin, so the
/// f32 part stays small wherever the view is (facts file, pitfall 4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewCells {
    pub base: [i32; 2],
    pub frac: [f32; 2],
    /// A · scale / r, row-major (xx, xy, yx, yy).
    pub step: [f32; 4],
}

/// λ = N / (π r² aspect), the impulse density per square pixel: N per elliptical support.
pub fn impulse_density(params: &Params) -> f32 {
    let r = support_radius(params.a);
    params.impulses / (PI * r * r * params.effective_aspect())
}

/// The value an output shows from the complex sum (re, im) (the CPU twin of `output_value`).
pub fn output_value(sum: [f32; 2], output: Output, contrast: f32) -> f32 {
    match output {
        Output::Noise => sum[0],
        Output::Phase => sum[1].atan2(sum[0]),
        Output::Intensity => (sum[0] * sum[0] + sum[1] * sum[1]).sqrt(),
        Output::Phasor => contrast * sum[1].atan2(sum[0]).sin(),
        // The plane is its own texture: the noise has F0 everywhere.
        Output::Distortion => 1.0,
        // Lambert's term needs the gradient (PlaneNoise::render_lit); flat: the light's z.
        Output::Shading => f32::NAN,
    }
}

/// What one plane image needs beyond the noise: its cells, and the kernel filtered by the
/// view's footprint (and unfiltered, for the left half in `compare`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneSetup {
    pub cells: ViewCells,
    /// The kernel filtered (for several lobes: only its `contrast`, the mixture's).
    pub filtered: FilteredKernel,
    pub unfiltered: FilteredKernel,
    /// Each lobe's kernel filtered and not (several lobes only).
    pub lobes_filtered: [FilteredKernel; MAX_LOBES],
    pub lobes_unfiltered: [FilteredKernel; MAX_LOBES],
    /// Pixels with i below this column show `unfiltered` (0: none).
    pub split: u32,
}

/// The next impulse of a cell's stream: its x and y in the cell's units, its weight in [-1, 1)
/// and its orientation ω in [-π, π), drawn in that order (the WGSL twin of the same name).
pub fn next_impulse(rng: &mut Lcg) -> [f32; 4] {
    let ux = rng.next_uniform();
    let uy = rng.next_uniform();
    let weight = rng.next_range(-1.0, 1.0);
    let omega = rng.next_uniform() * (2.0 * PI) - PI;
    [ux, uy, weight, omega]
}

impl PlaneNoise {
    pub fn new(params: &Params) -> Self {
        let mut shape = KernelShape::new(params);
        let mut mean_per_cell = f64::from(params.impulses) / std::f64::consts::PI;
        let mixture = Mixture::new(params);
        let lobes = PlaneLobes::new(params, &mixture);
        if lobes.count > 1 {
            // The grid in the plane's own frame, cells of R = the widest lobe's support.
            shape.radius = mixture.cell as f32;
            shape.aspect = 1.0;
            mean_per_cell = mixture.mean_per_cell;
        }
        Self {
            exp_neg_mean: libm::exp(-mean_per_cell) as f32,
            seed: params.seed,
            output: params.output,
            shape,
            lobes,
            light: PlaneLight::new(params),
        }
    }

    /// Where `view`'s pixels fall in the kernel frame's cells (the origin's part in f64).
    pub fn view_cells(&self, view: &View) -> ViewCells {
        let (w, k) = self.shape.frame_stretch();
        let (w, k) = ([f64::from(w[0]), f64::from(w[1])], f64::from(k));
        let r = f64::from(self.shape.radius);
        let [ox, oy] = view.origin;
        let across = k * (w[0] * ox + w[1] * oy);
        let cell = [(ox + across * w[0]) / r, (oy + across * w[1]) / r];
        let base = cell.map(|c| c.floor());
        let s = f64::from(view.scale) / r;
        let step = [
            (1.0 + k * w[0] * w[0]) * s,
            k * w[0] * w[1] * s,
            k * w[1] * w[0] * s,
            (1.0 + k * w[1] * w[1]) * s,
        ];
        ViewCells {
            base: base.map(|b| b as i32),
            frac: [(cell[0] - base[0]) as f32, (cell[1] - base[1]) as f32],
            step: step.map(|x| x as f32),
        }
    }

    /// The pixel footprint of a view of the plane: J = scale · I, S = (s · scale)² I.
    pub fn footprint(&self, view: &View) -> Sym2 {
        let s = self.shape.filter_width * view.scale;
        Sym2::scalar(s * s)
    }

    /// The cells, the filtered kernels and the compare split of a `width`-wide image of `view`.
    pub fn setup(&self, view: &View, width: u32, compare: bool) -> PlaneSetup {
        let unfiltered = KernelShape {
            filtering: super::params::Filtering::None,
            ..self.shape
        };
        let footprint = self.footprint(view);
        let mut setup = PlaneSetup {
            cells: self.view_cells(view),
            filtered: self.shape.filter(footprint),
            unfiltered: unfiltered.filter(Sym2::ZERO),
            lobes_filtered: [FilteredKernel::default(); MAX_LOBES],
            lobes_unfiltered: [FilteredKernel::default(); MAX_LOBES],
            split: if compare { width / 2 } else { 0 },
        };
        if self.lobes.count > 1 {
            self.lobes.setup(&mut setup, footprint);
        }
        setup
    }

    /// The complex noise at cell coordinates `cell + frac` of the kernel frame (eq. 4 over the
    /// point's cell and its 8 neighbours), the kernel filtered as `fk`.
    pub fn plane_noise(&self, cell: [i32; 2], frac: [f32; 2], fk: &FilteredKernel) -> [f32; 2] {
        if fk.amplitude == 0.0 {
            return [0.0, 0.0];
        }
        self.sum_neighbour_cells(cell, frac, |seed, px, py| {
            self.cell_contribution(seed, px, py, fk)
        })
    }

    /// Σ over the cell of `cell + frac` and its 8 neighbours of `cell_sum(seed, px, py)`, (px,
    /// py) the point in that cell's units (the one- and several-lobe paths share it).
    pub fn sum_neighbour_cells<T: NoiseSum>(
        &self,
        cell: [i32; 2],
        frac: [f32; 2],
        cell_sum: impl Fn(u32, f32, f32) -> T,
    ) -> T {
        let (ix, iy) = (frac[0].floor(), frac[1].floor());
        let (fx, fy) = (frac[0] - ix, frac[1] - iy);
        let (cx, cy) = (
            cell[0].wrapping_add(ix as i32),
            cell[1].wrapping_add(iy as i32),
        );
        let mut sum = T::default();
        for dj in -1..=1 {
            for di in -1..=1 {
                let seed = cell_seed(cx.wrapping_add(di), cy.wrapping_add(dj), self.seed);
                sum = sum.plus(cell_sum(seed, fx - di as f32, fy - dj as f32));
            }
        }
        sum
    }

    /// The noise of [`PlaneNoise::plane_noise`] and the exact gradients of its real and
    /// imaginary parts in the plane's x (noise pixels), from the same impulses in the same
    /// loop: Σ w_i ∇g(x - x_i), each term's gradient from `KernelShape::kernel_gradient` (issue
    /// 20's bump), taken from the kernel's frame to the plane's.
    pub fn plane_noise_gradient(
        &self,
        cell: [i32; 2],
        frac: [f32; 2],
        fk: &FilteredKernel,
    ) -> KernelGradient {
        if fk.amplitude == 0.0 {
            return KernelGradient::default();
        }
        let shape = &self.shape;
        let sum = self.sum_neighbour_cells(cell, frac, |seed, px, py| {
            self.cell_sum(seed, px, py, |dx, dy, d2, omega| {
                shape.kernel_gradient(fk, dx, dy, d2, omega)
            })
        });
        sum.to_plane(shape)
    }

    /// The impulses of one cell seen from a point at (px, py) in that cell's units.
    /// Per impulse the draws are, in order: x, y, weight, orientation (the orientation is drawn
    /// for every kernel so all kernels see the same positions and weights), ω in [-π, π).
    pub fn cell_contribution(&self, seed: u32, px: f32, py: f32, fk: &FilteredKernel) -> [f32; 2] {
        self.cell_sum(seed, px, py, |dx, dy, d2, omega| {
            self.shape.kernel_value(fk, dx, dy, d2, omega)
        })
    }

    /// Σ over one cell's impulses within the support of w · `kernel(dx, dy, d2, ω)`, (dx, dy)
    /// the point's offset from the impulse in the kernel's frame: the loop of
    /// [`PlaneNoise::cell_contribution`] for the value or the value with its gradient.
    fn cell_sum<T: NoiseSum>(
        &self,
        seed: u32,
        px: f32,
        py: f32,
        kernel: impl Fn(f32, f32, f32, f32) -> T,
    ) -> T {
        let mut rng = Lcg::new(seed);
        let count = rng.next_poisson(self.exp_neg_mean);
        let mut sum = T::default();
        for _ in 0..count {
            if let Some(term) = self.impulse_term(px, py, next_impulse(&mut rng), &kernel) {
                sum = sum.plus(term);
            }
        }
        sum
    }

    /// One impulse (x, y in its cell's units, weight, orientation) seen from (px, py) in the same
    /// units: w · `kernel(dx, dy, d2, ω)` where the point is within the support r, else None.
    fn impulse_term<T: NoiseSum>(
        &self,
        px: f32,
        py: f32,
        [ux, uy, weight, omega]: [f32; 4],
        kernel: impl Fn(f32, f32, f32, f32) -> T,
    ) -> Option<T> {
        let r = self.shape.radius;
        let dx = (px - ux) * r;
        let dy = (py - uy) * r;
        let d2 = dx * dx + dy * dy;
        (d2 < r * r).then(|| kernel(dx, dy, d2, omega).weighted(weight))
    }

    /// One impulse (x, y in its cell's units, weight, orientation) seen from (px, py) in the same
    /// units: w g(x - x_i) where the point is within the support r, else None.
    pub fn impulse_contribution(
        &self,
        fk: &FilteredKernel,
        px: f32,
        py: f32,
        impulse: [f32; 4],
    ) -> Option<[f32; 2]> {
        self.impulse_term(px, py, impulse, |dx, dy, d2, omega| {
            self.shape.kernel_value(fk, dx, dy, d2, omega)
        })
    }

    /// The complex noise at the plane point (x, y), the kernel filtered as `fk`.
    pub fn value_at(&self, x: f64, y: f64, fk: &FilteredKernel) -> [f32; 2] {
        let cells = self.view_cells(&View {
            origin: [x, y],
            scale: 1.0,
        });
        self.plane_noise(cells.base, cells.frac, fk)
    }

    /// The complex noise at pixel (i, j) of an image set up as `setup`.
    pub fn pixel(&self, setup: &PlaneSetup, i: u32, j: u32) -> [f32; 2] {
        let (frac, fk, fks) = Self::pixel_kernels(setup, i, j);
        match self.lobes.count > 1 {
            true => self.plane_noise_lobes(setup.cells.base, frac, fks),
            false => self.plane_noise(setup.cells.base, frac, fk),
        }
    }

    /// [`PlaneNoise::pixel`] with the exact gradients of its parts in the plane's x (noise
    /// pixels; per screen pixel, times the view's scale).
    pub fn pixel_gradient(&self, setup: &PlaneSetup, i: u32, j: u32) -> KernelGradient {
        let (frac, fk, fks) = Self::pixel_kernels(setup, i, j);
        match self.lobes.count > 1 {
            true => self.plane_noise_lobes_gradient(setup.cells.base, frac, fks),
            false => self.plane_noise_gradient(setup.cells.base, frac, fk),
        }
    }

    /// Pixel (i, j)'s place in the cells (relative to `setup.cells.base`), and its kernel and
    /// lobe kernels: filtered, or not in the left half of a compare view.
    fn pixel_kernels(
        setup: &PlaneSetup,
        i: u32,
        j: u32,
    ) -> ([f32; 2], &FilteredKernel, &[FilteredKernel; MAX_LOBES]) {
        let c = &setup.cells;
        let (x, y) = (i as f32 + 0.5, j as f32 + 0.5);
        let frac = [
            c.frac[0] + (c.step[0] * x + c.step[1] * y),
            c.frac[1] + (c.step[2] * x + c.step[3] * y),
        ];
        match i < setup.split {
            true => (frac, &setup.unfiltered, &setup.lobes_unfiltered),
            false => (frac, &setup.filtered, &setup.lobes_filtered),
        }
    }

    /// A width × height image of the complex noise, row-major, pixel (i, j) at
    /// `view.point(i, j)`.
    pub fn render_complex(&self, width: u32, height: u32, setup: &PlaneSetup) -> Vec<[f32; 2]> {
        self.render_pixels(width, height, |i, j| self.pixel(setup, i, j))
    }

    /// A width × height image of `pixel(i, j)`, row-major; rows are shared out over the
    /// machine's cores.
    fn render_pixels<T: Copy + Default + Send>(
        &self,
        width: u32,
        height: u32,
        pixel: impl Fn(u32, u32) -> T + Sync,
    ) -> Vec<T> {
        let mut values = vec![T::default(); width as usize * height as usize];
        if values.is_empty() {
            return values;
        }
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let rows_per_chunk = (height as usize).div_ceil(threads).max(1);
        let pixel = &pixel;
        std::thread::scope(|scope| {
            for (chunk_index, chunk) in values
                .chunks_mut(rows_per_chunk * width as usize)
                .enumerate()
            {
                scope.spawn(move || {
                    for (k, value) in chunk.iter_mut().enumerate() {
                        let j = (chunk_index * rows_per_chunk + k / width as usize) as u32;
                        let i = (k % width as usize) as u32;
                        *value = pixel(i, j);
                    }
                });
            }
        });
        values
    }

    /// The image the view shows: the output's values, the kernel filtered by the view's
    /// footprint (the left half unfiltered with `compare`).
    pub fn render(&self, width: u32, height: u32, view: &View, compare: bool) -> Vec<f32> {
        self.render_lit(width, height, view, compare).0
    }

    /// [`PlaneNoise::render`] and, where there is a bump or the shading is shown, each pixel's
    /// Lambert term (`PlaneLight::lambert`): the shading output's value, the light of the others.
    pub fn render_lit(
        &self,
        width: u32,
        height: u32,
        view: &View,
        compare: bool,
    ) -> (Vec<f32>, Option<Vec<f32>>) {
        let setup = self.setup(view, width, compare);
        let contrast = |k: usize| match (k % width as usize) < setup.split as usize {
            true => setup.unfiltered.contrast,
            false => setup.filtered.contrast,
        };
        if !self.light.wants_gradient(self.output) {
            let raw = self.render_complex(width, height, &setup);
            let values = raw.into_iter().enumerate();
            return (
                values
                    .map(|(k, z)| output_value(z, self.output, contrast(k)))
                    .collect(),
                None,
            );
        }
        let gradients = self.render_pixels(width, height, |i, j| self.pixel_gradient(&setup, i, j));
        let lambert: Vec<f32> = gradients.iter().map(|g| self.light.lambert(g.re)).collect();
        let raw = match self.output {
            Output::Shading => lambert.clone(),
            output => gradients
                .iter()
                .enumerate()
                .map(|(k, g)| output_value(g.value, output, contrast(k)))
                .collect(),
        };
        (raw, Some(lambert))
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
        let fk = noise.shape.filter(Sym2::ZERO);
        let below = noise.plane_noise([3, 0], [-1e-4, 0.5], &fk);
        let above = noise.plane_noise([3, 0], [1e-4, 0.5], &fk);
        assert!((below[0] - above[0]).abs() < 1e-2, "{below:?} {above:?}");
    }

    #[test]
    fn far_views_split_the_origin_exactly() {
        let noise = PlaneNoise::new(&Params::default());
        let view = View {
            origin: [1e6 + 0.3, -2.5e5],
            scale: 0.5,
        };
        let c = noise.view_cells(&view);
        let r = f64::from(noise.shape.radius);
        let x = (f64::from(c.base[0]) + f64::from(c.frac[0])) * r;
        assert!((x - view.origin[0]).abs() < 1e-5 * r, "{c:?}");
        assert!((0.0..1.0).contains(&c.frac[0]) && (0.0..1.0).contains(&c.frac[1]));
    }
}
