//! The paper's method (section 3, with Lagae & Drettakis 2011's slicing): for a point p with
//! normal n, the 3D Poisson-disk samples near p are projected onto the tangent plane of (p, n)
//! and filtered there with the kernels of section 2, in the fragment's tangent frame. The noise
//! depends only on (p, n) and the samples, never on a parameterization, and keeps F0 and the
//! bandwidth on the surface everywhere. `shaders/surface_setup_free.wgsl` is its twin.
//!
//! Variance, for the normalization (the sum is over independent zero-mean weights, so positions
//! of any point process of density λ3 give the same second moment):
//!   n(p) = Σ_k w_k f(d_k) g(u_k, v_k),  E[n²] = λ3 E[w²] ∫∫∫ f(d)² g(u, v)² du dv dd
//!        = λ3 E[w²] (∫ f² dd) (∫∫ g² du dv),
//! with ∫∫ g² the 2D kernel energy (stats::kernel_energy) and ∫ f² dd = 1/(a√2) for the Gaussian
//! falloff exp(-π a² d²) (truncated at |d| = r: erf(√(2π) a r) = 0.9995 of it), 2r/3 for the
//! linear one. For the anisotropic kernel ∫∫ g² grows with the aspect and λ3 falls with it (the
//! impulses per support stay N), so σ does not change.
//!
//! Filtering (section 3.3): the pixel footprint on the tangent plane is J Σ Jᵀ with J's columns
//! the screen derivatives of p projected on the frame (t, b): `dpdx`/`dpdy` on the GPU, ray
//! differentials of the camera on the CPU ([`super::ray_footprint`]).

use super::frame::dot;
use super::lookup::{Region, quadratic_span, samples_read, slab_span, sum_terms, visit_region};
use super::{Fragment, SumGradient, SurfaceGradient, SurfaceNoise, SurfaceValue, tangent_jacobian};
use crate::noise::kernel::{FilteredKernel, KernelShape, Sym2, support_radius, truncation_window};
use crate::noise::kernel_gradient::NoiseSum;
use crate::noise::params::{Filtering, Params, Truncation};
use crate::noise::stats;
use crate::sampling::{Grid, GridSample};
use serde::{Deserialize, Serialize};

/// How a sample's weight falls with its distance d to the tangent plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Falloff {
    /// exp(-π a² d²): the kernel's own Gaussian along the normal (Lagae & Drettakis 2011).
    Gaussian,
    /// 1 - |d| / r: the paper's weight "inversely proportional to its distance to the plane".
    Linear,
}

impl Falloff {
    pub const ALL: [Falloff; 2] = [Falloff::Gaussian, Falloff::Linear];
    pub fn name(self) -> &'static str {
        match self {
            Falloff::Gaussian => "gaussian",
            Falloff::Linear => "linear",
        }
    }
    pub fn id(self) -> u32 {
        self as u32
    }
}

/// At most this many samples that can contribute (inside the kernel's support and the falloff's
/// slab) are visited per point, so the work per fragment is bounded. A packing bound proves no
/// setting that the sampler accepts reaches it (at most 1681 can contribute: 256 impulses, the
/// anisotropic kernel at aspect 0.1; measured at most 533: tests/it/surface/visit_cap.rs).
pub const MAX_VISITS: u32 = 2048;

impl SurfaceNoise {
    /// The grid query radius: a sample counts when |d| < r and its projection lies in the
    /// support, an ellipse of semi-axes r and r · aspect (the circle r of the kernel's frame).
    pub fn reach(&self) -> f32 {
        let longest = self.shape.aspect.max(1.0);
        self.shape.radius * (longest * longest + 1.0).sqrt()
    }

    /// Whether a lookup cell (centre, half its side) can hold a sample inside the slab |d| < r
    /// and the support's circumscribed circle at p with normal n: the cell's extent along n is
    /// half (|nx| + |ny| + |nz|), its bounding sphere's radius half √3; the margin keeps the test
    /// conservative under rounding (shaders/surface_setup_free.wgsl `setup_free_cell_in_reach`, the same
    /// arithmetic).
    pub fn setup_free_cell_in_reach(
        &self,
        centre: [f32; 3],
        half: f32,
        p: [f32; 3],
        n: [f32; 3],
    ) -> bool {
        let k = &self.shape;
        let margin = 1e-3 * k.radius;
        let x = [centre[0] - p[0], centre[1] - p[1], centre[2] - p[2]];
        let d = dot(x, n);
        if d.abs() > k.radius + half * (n[0].abs() + n[1].abs() + n[2].abs()) + margin {
            return false;
        }
        let q = [x[0] - d * n[0], x[1] - d * n[1], x[2] - d * n[2]];
        let reach = k.radius * k.aspect.max(1.0) + half * 1.732_050_8 + margin;
        dot(q, q) <= reach * reach
    }

    /// One sample's contribution at p with normal n and frame (t, b), or None where it lies
    /// outside the support (it is not counted toward the cap).
    pub fn sample_contribution(
        &self,
        s: &GridSample,
        p: [f32; 3],
        n: [f32; 3],
        t: [f32; 3],
        b: [f32; 3],
        fk: &FilteredKernel,
    ) -> Option<[f32; 2]> {
        self.sample_term(s, p, n, [t, b], fk)
    }

    /// [`Self::sample_contribution`] as a term of either sum (the value, or with its gradient).
    fn sample_term<S: TangentSum>(
        &self,
        s: &GridSample,
        p: [f32; 3],
        n: [f32; 3],
        [t, b]: [[f32; 3]; 2],
        fk: &FilteredKernel,
    ) -> Option<S> {
        let x = [
            s.position[0] - p[0],
            s.position[1] - p[1],
            s.position[2] - p[2],
        ];
        let (falloff, g) =
            tangent_kernel::<S>(&self.shape, fk, self.falloff, x, [n, t, b], s.orientation)?;
        Some(g.weighted(s.weight * falloff))
    }

    /// The kernel filtered at a point with frame (t, b) whose screen derivatives are `dp`
    /// (`unfiltered`: the left half of a compare view).
    pub fn filtered_kernel(
        &self,
        dp: [[f32; 3]; 2],
        t: [f32; 3],
        b: [f32; 3],
        unfiltered: bool,
    ) -> FilteredKernel {
        if unfiltered {
            let shape = KernelShape {
                filtering: Filtering::None,
                ..self.shape
            };
            return shape.filter(Sym2::ZERO);
        }
        let j = tangent_jacobian(dp, t, b);
        self.shape
            .filter(Sym2::footprint(j, self.shape.filter_width))
    }

    /// The setup-free noise at a fragment (shaders/surface_setup_free.wgsl `setup_free_value`):
    /// the samples of its slab and support, projected on its tangent plane, in its frame.
    pub(super) fn setup_free_value(
        &self,
        grid: &Grid,
        f: &Fragment,
        unfiltered: bool,
    ) -> SurfaceValue {
        let (sum, value) = self.setup_free_sum::<[f32; 2]>(grid, f, unfiltered);
        SurfaceValue { sum, ..value }
    }

    /// The setup-free noise and its gradient (shaders/surface_setup_free.wgsl, `want_gradient`):
    /// the same loop as [`Self::setup_free_value`], summing [`SumGradient`]s.
    pub(super) fn setup_free_gradient(
        &self,
        grid: &Grid,
        f: &Fragment,
        unfiltered: bool,
    ) -> SurfaceGradient {
        let (s, value) = self.setup_free_sum::<SumGradient>(grid, f, unfiltered);
        SurfaceGradient {
            value: SurfaceValue {
                sum: s.sum,
                ..value
            },
            gradient: s.gradient,
        }
    }

    /// The setup-free sum of either kind, and the value's other fields.
    fn setup_free_sum<S: TangentSum>(
        &self,
        grid: &Grid,
        f: &Fragment,
        unfiltered: bool,
    ) -> (S, SurfaceValue) {
        let (p, n) = (f.position, f.normal);
        let (t, b) = self.frame(n, &f.guide);
        let kernel = self.filtered_kernel(f.dp, t, b, unfiltered);
        let region = self.slab_support(p, n, t, b, kernel);
        let term = |s: &GridSample| self.sample_term::<S>(s, p, n, [t, b], &region.kernel);
        let (sum, visits) = sum_terms(grid, self.lookup, p, MAX_VISITS, &region, term);
        let value = SurfaceValue {
            sum: [0.0; 2],
            visits,
            contrast: kernel.contrast,
            distortion: 1.0,
        };
        (sum, value)
    }
}

/// A term of the setup-free sums: kernel k's value at the kernel-frame point y of a sample on
/// the tangent plane, or it with its gradient in object space. The frame (n, t, b) held fixed
/// (the tangent-frame chain rule), moving p by δ on the plane moves q by -δ and leaves d, so
/// ∂y/∂δ = A [t b]ᵀ and ∇ Re g = t gx + b gy with (gx, gy) = A ∇_y Re g (`to_plane`).
pub(super) trait TangentSum: NoiseSum {
    fn tangent_term(
        k: &KernelShape,
        fk: &FilteredKernel,
        y: [f32; 2],
        d2: f32,
        orientation: f32,
        axes: [[f32; 3]; 2],
    ) -> Self;
}

impl TangentSum for [f32; 2] {
    fn tangent_term(
        k: &KernelShape,
        fk: &FilteredKernel,
        y: [f32; 2],
        d2: f32,
        orientation: f32,
        _: [[f32; 3]; 2],
    ) -> Self {
        k.kernel_value(fk, y[0], y[1], d2, orientation)
    }
}

impl TangentSum for SumGradient {
    fn tangent_term(
        k: &KernelShape,
        fk: &FilteredKernel,
        y: [f32; 2],
        d2: f32,
        orientation: f32,
        [t, b]: [[f32; 3]; 2],
    ) -> Self {
        let g = k
            .kernel_gradient(fk, y[0], y[1], d2, orientation)
            .to_plane(k);
        SumGradient {
            sum: g.value,
            gradient: std::array::from_fn(|i| t[i] * g.re[0] + b[i] * g.re[1]),
        }
    }
}

/// The setup-free noise's region at p: the slab |d| < r along n, and the support on the tangent
/// plane, an ellipse of semi-axes r along ω0 and r·aspect across it (the circle r of the kernel's
/// frame); an elliptic cylinder.
pub(super) struct SlabSupport<'a> {
    noise: &'a SurfaceNoise,
    p: [f32; 3],
    n: [f32; 3],
    t: [f32; 3],
    b: [f32; 3],
    /// The ellipse's axes in space: along ω0 and across it.
    along: [f32; 3],
    across: [f32; 3],
    kernel: FilteredKernel,
}

impl SurfaceNoise {
    fn slab_support(
        &self,
        p: [f32; 3],
        n: [f32; 3],
        t: [f32; 3],
        b: [f32; 3],
        kernel: FilteredKernel,
    ) -> SlabSupport<'_> {
        let (c, s) = (self.shape.cos_omega0, self.shape.sin_omega0);
        SlabSupport {
            noise: self,
            p,
            n,
            t,
            b,
            along: [0, 1, 2].map(|i| c * t[i] + s * b[i]),
            across: [0, 1, 2].map(|i| c * b[i] - s * t[i]),
            kernel,
        }
    }
}

impl Region for SlabSupport<'_> {
    fn reach(&self) -> f32 {
        self.noise.reach()
    }

    fn cell_in_reach(&self, centre: [f32; 3], half: f32) -> bool {
        self.noise
            .setup_free_cell_in_reach(centre, half, self.p, self.n)
    }

    /// Along each axis e: r |n·e| + √((r along·e)² + (r aspect across·e)²), and a margin
    /// (shaders/surface_setup_free.wgsl `setup_free_extent`).
    fn extent(&self) -> [f32; 3] {
        let k = &self.noise.shape;
        let (r, wide) = (k.radius, k.radius * k.aspect);
        std::array::from_fn(|i| {
            let (u, v) = (r * self.along[i], wide * self.across[i]);
            r * self.n[i].abs() + (u * u + v * v).sqrt() + 1e-3 * r
        })
    }

    /// The line (x, y, z) for all x, relative to p: (s, dy, dz) with s = x - p.x. Within the
    /// slab grown by `spread` where |n.x s + D| ≤ r + spread; within the elliptic cylinder grown
    /// likewise (its semi-axes plus `spread`, which holds the grown ellipse) where
    /// (u(s) / A)² + (v(s) / B)² ≤ 1, u and v linear in s: a quadratic (shaders/
    /// surface_setup_free.wgsl `setup_free_row_span`, the same arithmetic).
    fn row_span(&self, yz: [f32; 2], spread: f32) -> Option<[f32; 2]> {
        let k = &self.noise.shape;
        let spread = spread + 1e-3 * k.radius;
        let (p, n) = (self.p, self.n);
        let (dy, dz) = (yz[0] - p[1], yz[1] - p[2]);
        let h = k.radius + spread;
        let offset = n[1] * dy + n[2] * dz;
        let [lo, hi] = slab_span(n[0], offset, h)?;
        let (big_a, big_b) = (k.radius + spread, k.radius * k.aspect + spread);
        let (ia, ib) = (1.0 / (big_a * big_a), 1.0 / (big_b * big_b));
        let (au, bu) = (self.along[0], self.along[1] * dy + self.along[2] * dz);
        let (av, bv) = (self.across[0], self.across[1] * dy + self.across[2] * dz);
        let alpha = au * au * ia + av * av * ib;
        let beta = au * bu * ia + av * bv * ib;
        let gamma = bu * bu * ia + bv * bv * ib - 1.0;
        let [s0, s1] = quadratic_span(alpha, beta, gamma, lo, hi)?;
        Some([p[0] + s0, p[0] + s1])
    }

    fn contribution(&self, s: &GridSample) -> Option<[f32; 2]> {
        self.noise
            .sample_term(s, self.p, self.n, [self.t, self.b], &self.kernel)
    }
}

/// The kernel `k` (filtered as `fk`) of a sample at offset x = x_k - p from the fragment, with
/// frame (n, t, b): its falloff f(d) along n and its value g at p - x_k on the tangent plane, in
/// the kernel's frame; `None` outside the slab |d| < r or the support (the samples the cap does
/// not count). The setup-free noise's one and several lobes share it (WGSL `tangent_kernel`).
pub(super) fn tangent_kernel<S: TangentSum>(
    k: &KernelShape,
    fk: &FilteredKernel,
    falloff: Falloff,
    x: [f32; 3],
    [n, t, b]: [[f32; 3]; 3],
    orientation: f32,
) -> Option<(f32, S)> {
    let d = dot(x, n);
    if d.abs() >= k.radius {
        return None;
    }
    let q = [x[0] - d * n[0], x[1] - d * n[1], x[2] - d * n[2]];
    // The kernel is evaluated at p - x_k, in tangent-plane coordinates, in its own frame.
    let (du, dv) = k.to_kernel_frame(-dot(q, t), -dot(q, b));
    let d2 = du * du + dv * dv;
    if d2 >= k.radius * k.radius {
        return None;
    }
    let weight = falloff_weight(d, falloff, k.pi_a2, k.radius, k.is_smooth());
    let term = S::tangent_term(k, fk, [du, dv], d2, orientation, [t, b]);
    Some((weight, term))
}

/// How many samples the lookup meets at a set of surface points: those whose positions it reads
/// (in the cells or the rows it walks), those it offers to the support's test (the cell walk:
/// those within the region's bounding ball; the row walk: all it reads), those that can
/// contribute (inside the support: what the cap counts), and how often the cap was hit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VisitStats {
    pub points: usize,
    /// Samples whose positions the lookup reads.
    pub mean_in_cells: f64,
    pub mean_in_reach: f64,
    pub mean_contributing: f64,
    pub max_contributing: u32,
    pub cap_hits: usize,
}

impl SurfaceNoise {
    /// [`VisitStats`] of the setup-free lookup over `points` (position, unit normal), unfiltered.
    pub fn visit_statistics(
        &self,
        grid: &Grid,
        points: impl IntoIterator<Item = ([f32; 3], [f32; 3])>,
    ) -> VisitStats {
        let mut stats = VisitStats::default();
        let (mut in_reach, mut contributing) = (0u64, 0u64);
        for (p, n) in points {
            let (t, b) = self.frame(n, &[0.0; 6]);
            let kernel = self.filtered_kernel([[0.0; 3]; 2], t, b, true);
            let region = self.slab_support(p, n, t, b, kernel);
            let mut reached = 0u64;
            let counted = visit_region(grid, self.lookup, p, MAX_VISITS, &region, |s| {
                reached += 1;
                region.contribution(s).is_some()
            });
            stats.mean_in_cells += samples_read(grid, self.lookup, p, &region) as f64;
            stats.points += 1;
            in_reach += reached;
            contributing += u64::from(counted);
            stats.max_contributing = stats.max_contributing.max(counted);
            stats.cap_hits += usize::from(counted >= MAX_VISITS);
        }
        let n = stats.points.max(1) as f64;
        stats.mean_in_reach = in_reach as f64 / n;
        stats.mean_in_cells /= n;
        stats.mean_contributing = contributing as f64 / n;
        stats
    }
}

/// The weight factor of a sample at distance d (|d| < r) from the tangent plane. With the smooth
/// truncation the Gaussian is windowed like the kernel, so the noise is continuous in p.
pub fn falloff_weight(d: f32, falloff: Falloff, pi_a2: f32, radius: f32, is_smooth: bool) -> f32 {
    match falloff {
        Falloff::Gaussian => (-pi_a2 * d * d).exp() * truncation_window(d * d, radius, is_smooth),
        Falloff::Linear => 1.0 - d.abs() / radius,
    }
}

/// ∫ f(d)^power dd over |d| < r, by the midpoint rule.
///
/// The density, so the sampler's radius and every sample's position and hashed weight, follows
/// from it: it must be the same bits in the page and natively, where f32 `exp` and `cos` differ
/// in the last place at a tenth of these points (WASM's libm against glibc), which moved 0.6 % of
/// the samples by an ulp and changed their kernels whole. So it takes libm's, the same everywhere,
/// in f64; the noise's own `falloff_weight` is the shaders' twin and stays as it is.
fn falloff_integral(params: &Params, falloff: Falloff, power: i32) -> f64 {
    let r = f64::from(support_radius(params.a));
    let pi_a2 = std::f64::consts::PI * f64::from(params.a).powi(2);
    let smooth = params.truncation == Truncation::Smooth;
    let n = 4000;
    let step = 2.0 * r / f64::from(n);
    (0..n)
        .map(|i| {
            let d = -r + (f64::from(i) + 0.5) * step;
            let weight = match falloff {
                Falloff::Linear => 1.0 - d.abs() / r,
                Falloff::Gaussian if smooth => {
                    libm::exp(-pi_a2 * d * d)
                        * (0.5 + 0.5 * libm::cos(std::f64::consts::PI * d * d / (r * r)))
                }
                Falloff::Gaussian => libm::exp(-pi_a2 * d * d),
            };
            weight.powi(power)
        })
        .sum::<f64>()
        * step
}

/// ∫ f(d)² dd over |d| < r.
pub fn falloff_energy(params: &Params, falloff: Falloff) -> f64 {
    falloff_integral(params, falloff, 2)
}

/// σ² of the setup-free noise for samples of density λ3 (per unit volume): see the module doc.
pub fn surface_variance(params: &Params, falloff: Falloff, density: f64) -> f64 {
    density
        * stats::WEIGHT_SECOND_MOMENT
        * falloff_energy(params, falloff)
        * stats::kernel_energy(params)
}

/// The sample density λ3 that gives `params.impulses` impulses per kernel on the tangent plane:
/// λ2 = λ3 ∫ f dd = impulses / (π r² aspect) (∫ f dd is about 1/a for the Gaussian, r for the
/// linear).
pub fn density_for(params: &Params, falloff: Falloff) -> f64 {
    let lambda2 = f64::from(crate::noise::plane::impulse_density(params));
    lambda2 / falloff_integral(params, falloff, 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_falloff_energy_is_one_over_a_root_two() {
        let p = Params::default();
        let e = falloff_energy(&p, Falloff::Gaussian);
        let expected = 1.0 / (f64::from(p.a) * 2f64.sqrt());
        assert!((e / expected - 1.0).abs() < 1e-3, "{e} vs {expected}");
        let r = f64::from(support_radius(p.a));
        assert!((falloff_energy(&p, Falloff::Linear) / (2.0 * r / 3.0) - 1.0).abs() < 1e-4);
        let lambda3 = density_for(&p, Falloff::Gaussian);
        let lambda2 = f64::from(p.impulses) / (std::f64::consts::PI * r * r);
        // ∫ f dd = erf(√π a r) / a = 0.986 / a with the 5 % cut.
        let ratio = lambda3 / (lambda2 * f64::from(p.a));
        assert!((1.005..1.02).contains(&ratio), "{ratio}");
    }
}
