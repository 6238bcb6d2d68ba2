//! A table of several lobes (noise/lobes.rs) on a surface, for the setup-free noise and the
//! texture-coordinate one; `shaders/surface_lobes.wgsl` is the twin, under the same names.
//!
//! Setup-free. Each 3D sample draws its lobe i from the alias table with a uniform hashed from
//! its weight and orientation (so a sample keeps its lobe in every fragment, and when other
//! samples change, as it keeps its attributes: sampling/attributes.rs), and adds
//! c_i w f_i(d) g_i(u, v), with f_i and g_i lobe i's falloff and kernel. The marks (w, i) are
//! independent of the positions and E[w] = 0, so, as in setup_free.rs's derivation,
//!   E[n²] = λ3 E[w²] Σ_i p_i c_i² (∫ f_i² dd) (∫∫ g_i²),
//! and the autocovariance on a flat tangent plane at lag τ is λ3 E[w²] Σ_i p_i c_i² (∫ f_i²)
//! (g_i ⋆ g_i)(τ), whose transform, the power spectrum, is λ3 E[w²] Σ_i p_i c_i² (∫ f_i²)
//! |G_i(f)|². The gain c_i = √(E_1 / E_i), E_i = ∫ f_i² dd, makes it the plane's mixture
//! spectrum Σ_i p_i |G_i|² up to one factor, λ3 E[w²] E_1 (a lobe of small a has a wide falloff
//! slab and would otherwise weigh more on a surface than in the plane), and
//!   σ² = λ3 E[w²] E_1 Σ_i p_i ∫∫ g_i²   ([`lobes_variance`]).
//! The samples are the sliders' lobe's (its density λ3); lobe i then has λ3 ∫ f_i times π r_i²
//! aspect_i impulses per its own support.
//!
//! The region a fragment reads: the slab |d| < max r_i along the normal and the circle of
//! R = max r_i max(1, aspect_i) on the tangent plane, a round cylinder that holds every lobe's
//! support; each sample is then tested against its own lobe's slab and support.
//!
//! Texture coordinates: the plane's noise with several lobes (plane_lobes.rs) at uv_scale × uv,
//! each lobe's kernel filtered by the fragment's footprint in texture space.

use super::frame::dot;
use super::lookup::{Region, quadratic_span, slab_span, sum_terms};
use super::setup_free::{Falloff, MAX_VISITS, TangentSum, falloff_energy, tangent_kernel};
use super::uv::{texture_cell, texture_gradient};
use super::{Fragment, SumGradient, SurfaceGradient, SurfaceNoise, SurfaceValue, tangent_jacobian};
use crate::noise::kernel::{FilteredKernel, Sym2};
use crate::noise::lobes::{MAX_LOBES, Mixture};
use crate::noise::params::Params;
use crate::noise::plane::PlaneNoise;
use crate::noise::plane_lobes::PlaneLobes;
use crate::noise::prng::fmix32;
use crate::noise::stats;
use crate::sampling::{Grid, GridSample};

/// The table as the surface methods read it. `table.count` 1: the one-lobe noise, which never
/// reads the rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceLobes {
    /// The lobes' kernels (radii in object units), the alias table and the variance shares.
    pub table: PlaneLobes,
    /// c_i = √(E_1 / E_i), E_i = ∫ f_i² dd (the module doc).
    pub gain: [f32; MAX_LOBES],
    /// max r_i: the slab's half-width.
    pub slab: f32,
    /// R = max r_i max(1, aspect_i): the region's circle, and the texture method's cells.
    pub circle: f32,
    /// exp(-λ R²): Knuth's threshold for the texture method's cells (the plane's).
    pub exp_neg_mean: f32,
}

impl SurfaceLobes {
    /// The table of `params` for the setup-free noise's `falloff`.
    pub fn new(params: &Params, falloff: Falloff) -> Self {
        let mixture = Mixture::new(params);
        let table = PlaneLobes::new(params, &mixture);
        let mut gain = [1.0; MAX_LOBES];
        let mut slab = 0.0f32;
        if table.count > 1 {
            let first = falloff_energy(&mixture.lobes[0].1, falloff);
            for (i, (_, lobe)) in mixture.lobes.iter().enumerate() {
                gain[i] = (first / falloff_energy(lobe, falloff)).sqrt() as f32;
                slab = slab.max(table.shapes[i].radius);
            }
        }
        Self {
            table,
            gain,
            slab,
            circle: mixture.cell as f32,
            exp_neg_mean: libm::exp(-mixture.mean_per_cell) as f32,
        }
    }

    pub fn is_mixture(&self) -> bool {
        self.table.count > 1
    }

    /// The kernels at a fragment whose footprint is `footprint` (`unfiltered`: the left half of
    /// a compare view), and the mixture's contrast.
    fn kernels(&self, footprint: Sym2, unfiltered: bool) -> ([FilteredKernel; MAX_LOBES], f32) {
        if unfiltered {
            (self.table.unfiltered(), 1.0)
        } else {
            self.table.filter(footprint)
        }
    }
}

/// The uniform in [0, 1) a sample draws its lobe with: a hash of its weight's and orientation's
/// bits (shaders/surface_lobes.wgsl `sample_lobe_uniform`).
pub fn sample_lobe_uniform(weight: f32, orientation: f32) -> f32 {
    let h = fmix32(weight.to_bits() ^ fmix32(orientation.to_bits() ^ 0x3c6e_f372));
    (h >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// σ² of the setup-free noise with several lobes for samples of density λ3 (the module doc).
pub fn lobes_variance(params: &Params, falloff: Falloff, density: f64) -> f64 {
    let mixture = Mixture::new(params);
    let first = falloff_energy(&mixture.lobes[0].1, falloff);
    let energy: f64 = (mixture.lobes.iter())
        .map(|(p, lobe)| p * stats::kernel_energy(lobe))
        .sum();
    density * stats::WEIGHT_SECOND_MOMENT * first * energy
}

impl SurfaceNoise {
    /// The setup-free noise with several lobes (shaders/surface_lobes.wgsl
    /// `setup_free_lobes_value`).
    pub(super) fn setup_free_lobes_value(
        &self,
        grid: &Grid,
        f: &Fragment,
        unfiltered: bool,
    ) -> SurfaceValue {
        let (sum, value) = self.setup_free_lobes_sum::<[f32; 2]>(grid, f, unfiltered);
        SurfaceValue { sum, ..value }
    }

    /// The setup-free noise with several lobes and its gradient: the same loop, summing
    /// [`SumGradient`]s (each lobe's term as setup_free.rs `TangentSum` has it).
    pub(super) fn setup_free_lobes_gradient(
        &self,
        grid: &Grid,
        f: &Fragment,
        unfiltered: bool,
    ) -> SurfaceGradient {
        let (s, value) = self.setup_free_lobes_sum::<SumGradient>(grid, f, unfiltered);
        SurfaceGradient {
            value: SurfaceValue {
                sum: s.sum,
                ..value
            },
            gradient: s.gradient,
        }
    }

    /// The setup-free lobes' sum of either kind, and the value's other fields.
    fn setup_free_lobes_sum<S: TangentSum>(
        &self,
        grid: &Grid,
        f: &Fragment,
        unfiltered: bool,
    ) -> (S, SurfaceValue) {
        let (p, n) = (f.position, f.normal);
        let (t, b) = self.frame(n, &f.guide);
        let footprint = Sym2::footprint(tangent_jacobian(f.dp, t, b), self.shape.filter_width);
        let (kernels, contrast) = self.lobes.kernels(footprint, unfiltered);
        let region = LobeCylinder {
            noise: self,
            p,
            n,
            t,
            b,
            kernels,
        };
        let term = |s: &GridSample| region.term::<S>(s);
        let (sum, visits) = sum_terms(grid, self.lookup, p, MAX_VISITS, &region, term);
        let value = SurfaceValue {
            sum: [0.0; 2],
            visits,
            contrast,
            distortion: 1.0,
        };
        (sum, value)
    }

    /// The texture-coordinate noise with several lobes (shaders/surface_lobes.wgsl
    /// `uv_lobes_value`): the plane's lobes, on cells of R in the plane's own frame.
    pub(super) fn uv_lobes_value(&self, f: &Fragment, unfiltered: bool) -> SurfaceValue {
        let l = self.texture_lobes(f, unfiltered);
        let sum = l.plane.plane_noise_lobes(l.cell, l.frac, &l.kernels);
        self.texture_value(f, sum, l.contrast, l.texture)
    }

    /// The same value, bit for bit (the lobes' gradient sums in the value's loop), and its
    /// gradient on the surface by the chain rule (uv.rs `texture_gradient`;
    /// shaders/surface_lobes.wgsl `uv_lobes_value` with `want_gradient`).
    pub(super) fn uv_lobes_gradient(&self, f: &Fragment, unfiltered: bool) -> SurfaceGradient {
        let l = self.texture_lobes(f, unfiltered);
        let g = l
            .plane
            .plane_noise_lobes_gradient(l.cell, l.frac, &l.kernels);
        SurfaceGradient {
            value: self.texture_value(f, g.value, l.contrast, l.texture),
            gradient: texture_gradient(l.texture, f.dp, g.re),
        }
    }

    /// What the texture method with several lobes reads at a fragment.
    fn texture_lobes(&self, f: &Fragment, unfiltered: bool) -> TextureLobes {
        let scale = self.uv_scale;
        let x = [scale * f.uv[0], scale * f.uv[1]];
        let texture = [
            [scale * f.duv[0][0], scale * f.duv[1][0]],
            [scale * f.duv[0][1], scale * f.duv[1][1]],
        ];
        let footprint = Sym2::footprint(texture, self.shape.filter_width);
        let (kernels, contrast) = self.lobes.kernels(footprint, unfiltered);
        let plane = self.plane_lobes();
        let (cell, frac) = texture_cell(&plane.shape, x);
        TextureLobes {
            plane,
            cell,
            frac,
            kernels,
            contrast,
            texture,
        }
    }

    /// The plane noise with the table's lobes (PlaneNoise::new's for several lobes).
    fn plane_lobes(&self) -> PlaneNoise {
        let shape = crate::noise::kernel::KernelShape {
            radius: self.lobes.circle,
            aspect: 1.0,
            ..self.shape
        };
        PlaneNoise {
            shape,
            exp_neg_mean: self.lobes.exp_neg_mean,
            seed: self.seed,
            output: self.output,
            lobes: self.lobes.table,
            light: crate::noise::plane_light::PlaneLight::NONE,
        }
    }
}

/// The texture method's lobes at a fragment: the plane noise, the point's place in its cells,
/// each lobe's kernel filtered by the footprint in texture space and the mixture's contrast, and
/// the texture Jacobian (screen to noise pixels, columns x and y).
struct TextureLobes {
    plane: PlaneNoise,
    cell: [i32; 2],
    frac: [f32; 2],
    kernels: [FilteredKernel; MAX_LOBES],
    contrast: f32,
    texture: [[f32; 2]; 2],
}

/// The setup-free region with several lobes at p: the round cylinder of the module doc.
struct LobeCylinder<'a> {
    noise: &'a SurfaceNoise,
    p: [f32; 3],
    n: [f32; 3],
    t: [f32; 3],
    b: [f32; 3],
    kernels: [FilteredKernel; MAX_LOBES],
}

impl LobeCylinder<'_> {
    fn margin(&self) -> f32 {
        1e-3 * self.noise.lobes.circle
    }
}

impl Region for LobeCylinder<'_> {
    fn reach(&self) -> f32 {
        let l = &self.noise.lobes;
        (l.slab * l.slab + l.circle * l.circle).sqrt()
    }

    /// The cell's extent along n is half (|nx| + |ny| + |nz|), its bounding sphere's radius half
    /// √3 (shaders/surface_lobes.wgsl `setup_free_lobes_cell_in_reach`).
    fn cell_in_reach(&self, centre: [f32; 3], half: f32) -> bool {
        let l = &self.noise.lobes;
        let (p, n) = (self.p, self.n);
        let x = [centre[0] - p[0], centre[1] - p[1], centre[2] - p[2]];
        let d = dot(x, n);
        if d.abs() > l.slab + half * (n[0].abs() + n[1].abs() + n[2].abs()) + self.margin() {
            return false;
        }
        let q = [x[0] - d * n[0], x[1] - d * n[1], x[2] - d * n[2]];
        let reach = l.circle + half * 1.732_050_8 + self.margin();
        dot(q, q) <= reach * reach
    }

    /// Along each axis e: slab |n·e| + R √(1 - (n·e)²), and a margin
    /// (`setup_free_lobes_extent`).
    fn extent(&self) -> [f32; 3] {
        let l = &self.noise.lobes;
        let n = self.n;
        std::array::from_fn(|i| {
            l.slab * n[i].abs() + l.circle * (1.0 - n[i] * n[i]).max(0.0).sqrt() + self.margin()
        })
    }

    /// The line (x, y, z) for all x, relative to p: (s, dy, dz), s = x - p.x. Within the slab
    /// grown by `spread` where |n.x s + D| ≤ slab + spread (D = n.y dy + n.z dz); within the
    /// cylinder grown likewise where |q|² = s² + dy² + dz² - (n.x s + D)² ≤ (R + spread)²:
    /// (1 - n.x²) s² - 2 n.x D s + dy² + dz² - D² - (R + spread)² ≤ 0
    /// (`setup_free_lobes_row_span`, the same arithmetic).
    fn row_span(&self, yz: [f32; 2], spread: f32) -> Option<[f32; 2]> {
        let l = &self.noise.lobes;
        let spread = spread + self.margin();
        let (p, n) = (self.p, self.n);
        let (dy, dz) = (yz[0] - p[1], yz[1] - p[2]);
        let h = l.slab + spread;
        let offset = n[1] * dy + n[2] * dz;
        let [lo, hi] = slab_span(n[0], offset, h)?;
        let big = l.circle + spread;
        let alpha = 1.0 - n[0] * n[0];
        let beta = -n[0] * offset;
        let gamma = dy * dy + dz * dz - offset * offset - big * big;
        let [s0, s1] = quadratic_span(alpha, beta, gamma, lo, hi)?;
        Some([p[0] + s0, p[0] + s1])
    }

    /// The sample's lobe's contribution, or None outside that lobe's slab and support
    /// (`setup_free_lobes_contribution`).
    fn contribution(&self, s: &GridSample) -> Option<[f32; 2]> {
        self.term(s)
    }
}

impl LobeCylinder<'_> {
    /// [`Region::contribution`] as a term of either sum (the value, or with its gradient).
    fn term<S: TangentSum>(&self, s: &GridSample) -> Option<S> {
        let l = &self.noise.lobes;
        let (p, n) = (self.p, self.n);
        let x = [
            s.position[0] - p[0],
            s.position[1] - p[1],
            s.position[2] - p[2],
        ];
        let i = l
            .table
            .pick
            .pick(sample_lobe_uniform(s.weight, s.orientation));
        let (falloff, g) = tangent_kernel::<S>(
            &l.table.shapes[i],
            &self.kernels[i],
            self.noise.falloff,
            x,
            [n, self.t, self.b],
            s.orientation,
        )?;
        Some(g.weighted(l.gain[i] * s.weight * falloff))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_lobes() -> Params {
        let mut params = Params::default();
        params
            .set("lobes", "1:0.0625:0.5:0.05;2:0.1:2:0.08")
            .unwrap();
        params
    }

    #[test]
    fn the_gain_evens_out_the_falloff_energies() {
        let params = two_lobes();
        for falloff in Falloff::ALL {
            let lobes = SurfaceLobes::new(&params, falloff);
            let mixture = Mixture::new(&params);
            let e: Vec<f64> = (mixture.lobes.iter())
                .map(|(_, l)| falloff_energy(l, falloff))
                .collect();
            for (i, ei) in e.iter().enumerate() {
                let g = f64::from(lobes.gain[i]);
                assert!(
                    (g * g * ei / e[0] - 1.0).abs() < 1e-6,
                    "{falloff:?} lobe {i}"
                );
            }
            // The Gaussian falloff's energy is 1/(a√2): lobe 2's gain is √(a_2/a_1).
            if falloff == Falloff::Gaussian {
                let expected = (0.08f64 / 0.05).sqrt();
                assert!((f64::from(lobes.gain[1]) / expected - 1.0).abs() < 2e-3);
            }
            assert_eq!(lobes.slab, crate::noise::kernel::support_radius(0.05));
        }
    }

    #[test]
    fn lobe_draws_follow_the_weights() {
        // Over many samples' attributes, lobe 2 (weight 2 of 3) is drawn two thirds of the time.
        let lobes = SurfaceLobes::new(&two_lobes(), Falloff::Gaussian);
        let points: Vec<[f64; 3]> = (0..30_000)
            .map(|i| [f64::from(i) * 0.37, f64::from(i % 97) * 1.3, 0.5])
            .collect();
        let samples = crate::sampling::attributes::with_attributes(&points, 7);
        let second = (samples.iter())
            .filter(|s| {
                lobes
                    .table
                    .pick
                    .pick(sample_lobe_uniform(s.weight, s.orientation))
                    == 1
            })
            .count();
        let share = second as f64 / samples.len() as f64;
        eprintln!("lobe 2 drawn by {share:.4} of the samples (2/3 expected)");
        assert!((share - 2.0 / 3.0).abs() < 0.01, "{share}");
    }
}
