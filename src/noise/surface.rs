//! Setup-free surface noise (the paper's section 3, with Lagae & Drettakis 2011's slicing): for a
//! point p with normal n, the 3D Poisson-disk samples near p are projected onto the tangent plane
//! of (p, n) and filtered there with the kernels of section 2. The noise depends only on (p, n)
//! and the samples, never on a parameterization. `shaders/surface.wgsl` has the same functions
//! under the same names; the GPU test holds them to each other.
//!
//! Variance, for the normalization (derived here, as the sum is over independent zero-mean
//! weights, positions of any point process of density λ3 give the same second moment):
//!   n(p) = Σ_k w_k f(d_k) g(u_k, v_k),  E[n²] = λ3 E[w²] ∫∫∫ f(d)² g(u, v)² du dv dd
//!        = λ3 E[w²] (∫ f² dd) (∫∫ g² du dv),
//! with ∫∫ g² the 2D kernel energy (stats::kernel_energy) and ∫ f² dd = 1/(a√2) for the Gaussian
//! falloff exp(-π a² d²) (truncated at |d| = r: erf(√(2π) a r) = 0.9995 of it), 2r/3 for the
//! linear one. For the anisotropic kernel ∫∫ g² grows with the aspect and λ3 falls with it (the
//! impulses per support stay N), so σ does not change.
//!
//! Filtering (section 3.3): the pixel footprint on the tangent plane is J Σ Jᵀ with J's columns
//! the screen derivatives of p projected on the frame (t, b): `dpdx`/`dpdy` on the GPU, ray
//! differentials of the camera on the CPU ([`ray_footprint`]).

use super::kernel::{FilteredKernel, KernelShape, Sym2, support_radius, truncation_window};
use super::params::{Filtering, Output, Params, Truncation};
use super::stats;
use crate::sampling::{Grid, GridSample};
use serde::{Deserialize, Serialize};
use std::f32::consts::PI;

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
/// slab) are visited per point, so the work per fragment is bounded.
pub const MAX_VISITS: u32 = 1024;

/// The derived constants of the surface noise; the GPU uniform is filled from the same numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceNoise {
    /// The kernel; its radius r is in object units.
    pub shape: KernelShape,
    pub falloff: Falloff,
    /// The global direction the tangent frame is built from (unit length).
    pub direction: [f32; 3],
    pub output: Output,
}

/// One point's noise: the complex sum, the samples counted toward the cap, and the filtered
/// kernel used (its contrast scales the phasor output).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceValue {
    pub sum: [f32; 2],
    pub visits: u32,
    pub kernel: FilteredKernel,
}

impl SurfaceValue {
    /// The value the output shows (`output_value`).
    pub fn output(&self, output: Output) -> f32 {
        super::plane::output_value(self.sum, output, self.kernel.contrast)
    }
}

/// The footprint's Jacobian on the tangent plane: the screen derivatives `dp` = [dp/dx, dp/dy]
/// of the surface point projected on the frame (t, b) (columns: x, y).
pub fn tangent_jacobian(dp: [[f32; 3]; 2], t: [f32; 3], b: [f32; 3]) -> [[f32; 2]; 2] {
    [
        [dot(dp[0], t), dot(dp[1], t)],
        [dot(dp[0], b), dot(dp[1], b)],
    ]
}

/// dp/dx and dp/dy of the point a ray hits on the plane (p, n), from the ray's direction `d`
/// and its derivatives per screen pixel (Igehy's ray differentials for a plane):
/// p = o + τ d, τ = (p - o)·n / (d·n), so dp = τ (dd - d (dd·n) / (d·n)).
pub fn ray_footprint(
    origin: [f32; 3],
    d: [f32; 3],
    dd: [[f32; 3]; 2],
    p: [f32; 3],
    n: [f32; 3],
) -> [[f32; 3]; 2] {
    let dn = dot(d, n);
    let tau = dot([p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]], n) / dn;
    dd.map(|e| {
        let k = dot(e, n) / dn;
        [
            tau * (e[0] - d[0] * k),
            tau * (e[1] - d[1] * k),
            tau * (e[2] - d[2] * k),
        ]
    })
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalize(a: [f32; 3]) -> [f32; 3] {
    let l = dot(a, a).sqrt();
    [a[0] / l, a[1] / l, a[2] / l]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A tangent frame (t, b) at normal n, continuous wherever n is not parallel to `direction`:
/// t is `direction` projected onto the tangent plane (a second axis takes over where they are
/// nearly parallel: no frame on a sphere is continuous everywhere).
pub fn tangent_frame(n: [f32; 3], direction: [f32; 3]) -> ([f32; 3], [f32; 3]) {
    let mut g = direction;
    if dot(g, n).abs() > 0.999 {
        g = if n[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
    }
    let k = dot(g, n);
    let t = normalize([g[0] - k * n[0], g[1] - k * n[1], g[2] - k * n[2]]);
    (t, cross(n, t))
}

impl SurfaceNoise {
    pub fn new(params: &Params, falloff: Falloff, direction: [f32; 3]) -> Self {
        Self {
            shape: KernelShape::new(params),
            falloff,
            direction: normalize(direction),
            output: params.output,
        }
    }

    /// The grid query radius: a sample counts when |d| < r and its projection lies in the
    /// support, an ellipse of semi-axes r and r · aspect (the circle r of the kernel's frame).
    pub fn reach(&self) -> f32 {
        let longest = self.shape.aspect.max(1.0);
        self.shape.radius * (longest * longest + 1.0).sqrt()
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
        let x = [
            s.position[0] - p[0],
            s.position[1] - p[1],
            s.position[2] - p[2],
        ];
        let k = &self.shape;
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
        let falloff = falloff_weight(d, self.falloff, k.pi_a2, k.radius, k.is_smooth());
        let g = k.kernel_value(fk, du, dv, d2, s.orientation);
        let w = s.weight * falloff;
        Some([w * g[0], w * g[1]])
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

    /// The noise at p with normal n (unit) and screen derivatives `dp`, and how many samples
    /// were counted (at most [`MAX_VISITS`]; reaching it means the cap cut the sum).
    pub fn surface_noise(
        &self,
        grid: &Grid,
        p: [f32; 3],
        n: [f32; 3],
        dp: [[f32; 3]; 2],
        unfiltered: bool,
    ) -> SurfaceValue {
        let (t, b) = tangent_frame(n, self.direction);
        let kernel = self.filtered_kernel(dp, t, b, unfiltered);
        let mut sum = [0.0, 0.0];
        let visits = grid.query_capped(p, self.reach(), MAX_VISITS, |s| {
            match self.sample_contribution(s, p, n, t, b, &kernel) {
                Some(g) => {
                    sum = [sum[0] + g[0], sum[1] + g[1]];
                    true
                }
                None => false,
            }
        });
        SurfaceValue {
            sum,
            visits,
            kernel,
        }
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

/// ∫ f(d)^power dd over |d| < r, by the midpoint rule on the f32 falloff the noise uses.
fn falloff_integral(params: &Params, falloff: Falloff, power: i32) -> f64 {
    let r = support_radius(params.a);
    let pi_a2 = PI * params.a * params.a;
    let smooth = params.truncation == Truncation::Smooth;
    let n = 4000;
    let step = 2.0 * f64::from(r) / f64::from(n);
    (0..n)
        .map(|i| {
            let d = (-f64::from(r) + (f64::from(i) + 0.5) * step) as f32;
            f64::from(falloff_weight(d, falloff, pi_a2, r, smooth)).powi(power)
        })
        .sum::<f64>()
        * step
}

/// ∫ f(d)² dd over |d| < r.
pub fn falloff_energy(params: &Params, falloff: Falloff) -> f64 {
    falloff_integral(params, falloff, 2)
}

/// σ² of the surface noise for samples of density λ3 (per unit volume): see the module doc.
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
    let lambda2 = f64::from(super::plane::impulse_density(params));
    lambda2 / falloff_integral(params, falloff, 1)
}

/// The Poisson-disk samples of a surface scene and their lookup grid.
pub struct SurfaceSamples {
    pub grid: Grid,
    /// λ3 as sampled, away from the box's faces.
    pub density: f64,
    /// The sampler's minimum distance.
    pub sample_radius: f64,
    pub box_min: [f32; 3],
    pub box_max: [f32; 3],
}

/// Bridson's packing fraction for the default strategy (sphere): the count is about
/// φ V / (π/6 r³), which gives the sample radius for a wanted density.
const SPHERE_PACKING: f64 = 0.365;

/// Meshes are scaled so the largest edge of their bounding box is this many units, centred on the
/// origin: the noise parameters then mean the same on every mesh (a = 0.05 gives a kernel radius
/// of 19.5 units, as 19.5 pixels in the plane view).
pub const OBJECT_SIZE: f32 = 256.0;

/// The sampler's parameters: the cube [-S/2 - r, S/2 + r]³ (S = [`OBJECT_SIZE`], r the kernel
/// radius, so every surface point has its full neighbourhood), whatever the mesh. The samples are
/// a function of the parameters and the seed alone, never of the mesh: that is what makes the
/// noise setup-free (two meshes through the same points get the same noise there). The sample
/// radius comes from the density that gives `params.impulses` impulses per kernel.
pub fn sampler_params(params: &Params, falloff: Falloff) -> crate::sampling::PoissonParams<3> {
    let half = f64::from(OBJECT_SIZE) / 2.0 + f64::from(support_radius(params.a));
    sampler_params_in_box(params, falloff, [-half; 3], [half; 3])
}

/// The same in a box of the caller's choice (the statistical tests use a wide, thin slab).
pub fn sampler_params_in_box(
    params: &Params,
    falloff: Falloff,
    min: [f64; 3],
    max: [f64; 3],
) -> crate::sampling::PoissonParams<3> {
    let density = density_for(params, falloff);
    let sample_radius = (SPHERE_PACKING / (std::f64::consts::PI / 6.0 * density)).cbrt();
    crate::sampling::PoissonParams {
        min,
        max,
        seed: u64::from(params.seed),
        ..crate::sampling::PoissonParams::new(sample_radius)
    }
}

impl SurfaceSamples {
    /// The grid (cell = the kernel radius) over the sampler's output.
    pub fn new(
        sampler: &crate::sampling::PoissonParams<3>,
        points: &[[f64; 3]],
        seed: u32,
        kernel_radius: f32,
    ) -> Result<Self, String> {
        let samples = crate::sampling::attributes::with_attributes(points, seed);
        let box_min = sampler.min.map(|x| x as f32);
        let box_max = sampler.max.map(|x| x as f32);
        let grid = Grid::build(&samples, box_min, box_max, kernel_radius)?;
        Ok(Self {
            grid,
            density: interior_density(sampler, points),
            sample_radius: sampler.radius,
            box_min,
            box_max,
        })
    }
}

/// The density away from the box's faces, where Bridson packs a denser layer against each wall:
/// samples farther than 2 sample radii from every face, over the volume of that inner box (the
/// whole box when it is too thin for one).
fn interior_density(sampler: &crate::sampling::PoissonParams<3>, points: &[[f64; 3]]) -> f64 {
    let margin = 2.0 * sampler.radius;
    let lo = sampler.min.map(|x| x + margin);
    let hi = sampler.max.map(|x| x - margin);
    if (0..3).any(|i| hi[i] <= lo[i]) {
        return points.len() as f64 / sampler.volume();
    }
    let inside = points
        .iter()
        .filter(|p| (0..3).all(|i| p[i] >= lo[i] && p[i] < hi[i]))
        .count();
    inside as f64 / (0..3).map(|i| hi[i] - lo[i]).product::<f64>()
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

    #[test]
    fn tangent_frame_is_orthonormal_and_follows_the_direction() {
        for n in [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], normalize([1.0, 2.0, 3.0])] {
            let (t, b) = tangent_frame(n, [0.0, 1.0, 0.0]);
            assert!(dot(t, n).abs() < 1e-6 && dot(b, n).abs() < 1e-6 && dot(t, b).abs() < 1e-6);
            assert!((dot(t, t) - 1.0).abs() < 1e-5 && (dot(b, b) - 1.0).abs() < 1e-5);
        }
        let (t, _) = tangent_frame([0.0, 0.0, 1.0], [0.0, 1.0, 0.0]);
        assert_eq!(t, [0.0, 1.0, 0.0]);
    }
}
