//! Solid noise, for comparison (Lagae and Drettakis 2011, "Filtering Solid Gabor Noise"; what
//! OSL's `gabornoise` and Blender's 3D Gabor texture evaluate on a surface): 3D Gabor noise at the
//! fragment's point, from the same Poisson-disk samples and weights as the setup-free noise,
//!
//!   n(x) = Σ_k w_k g(x - x_k),   g(x) = K exp(-π a² |A x|²) cos(2π F0 ω·x),
//!
//! with ω the unit `direction` (`gabor`: planes of constant phase perpendicular to it), drawn
//! per sample uniformly on the sphere (`isotropic`), A = I but for the 3D form of eq. 13
//! (`anisotropic`: A = ω ωᵀ + (I - ω ωᵀ) / aspect, an envelope `aspect` times longer across ω in
//! both directions), or Lewis' radial kernel of eq. 1 (`cosine`, h(|x| / r)). The surface only
//! cuts this texture, so what it shows depends on how it cuts each kernel: where the surface's
//! normal is ω the stripes vanish, and the isotropic kernel's ring of radius F0 fills in toward
//! a disk (the 2D spectrum of a slice is the 3D spectrum projected on the plane).
//!
//! Filtering: the pixel's footprint in 3D is the Gaussian of covariance S = s² J Jᵀ, J = [dp/dx,
//! dp/dy] the 3 × 2 screen derivative of the surface point (a flat ellipse in the tangent plane).
//! The filtered kernel keeps its form in any dimension (filtering-facts.md): C' = C + S,
//! μ' = C'⁻¹ C μ, K' = K √(|C| / |C'|) exp(-2π² μᵀ C C'⁻¹ S μ), with C = (A²)⁻¹ / (2π a²).
//!
//! Variance (the sum is over independent zero-mean weights, so any point process of density λ3
//! gives it): σ² = λ3 E[w²] ∫ g² d³x. In y = A x the envelope is round (d³x = aspect² d³y) and
//! ω·x = ω·y, so ∫ g² = aspect² K² ∫_0^r 4π ρ² e^{-2π a² ρ²} W(ρ²)² ½ (1 + sinc(4π F0 ρ)) dρ
//! (the cos² averaged over the sphere of directions; W the truncation window), which untruncated
//! is K² aspect² (1 + exp(-2π F0² / a²)) / (4 √2 a³): OSL's 1 / (4 √2 a³) per unit density.
//! For the cosine kernel ∫ h² = K² ∫_0^r 4π ρ² h(ρ / r)² dρ.

use super::frame::dot;
use super::lookup::{FAR, Region, quadratic_span, visit_region};
use super::solid_gradient::{SolidTerm, Wave, cosine_gradient};
use super::sym3::Sym3;
use super::{Fragment, SurfaceNoise, SurfaceValue};
use crate::noise::kernel::{FADED_FOOTPRINT, KernelShape, cosine_kernel, truncation_window};
use crate::noise::params::{Filtering, Kernel, Params, Truncation};
use crate::noise::prng::fmix32;
use crate::noise::stats::WEIGHT_SECOND_MOMENT;
use crate::sampling::{Grid, GridSample};
use std::f32::consts::PI;

/// At most this many samples inside the solid kernel's support are visited per point. Its support
/// holds about 1.32 N · aspect samples for N impulses per (surface) kernel (the 3D eq. 13 kernel is
/// an ellipsoid `aspect` times longer across ω in two directions, while λ3 falls only as 1 /
/// aspect): 3380 at 256 impulses and aspect 10. A packing bound proves no setting that the sampler
/// accepts reaches this cap (at most 8827 can contribute; measured at most 3389: tests/it/surface/visit_cap.rs).
pub const MAX_SOLID_VISITS: u32 = 16384;

/// The solid kernel filtered by one 3D footprint: what a fragment needs per sample (the 3D twin
/// of `kernel::FilteredKernel`; shaders/surface_solid.wgsl `SolidKernel`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolidKernel {
    /// P = ½ C'⁻¹: the envelope's exponent (the widened cosine kernel's E⁻¹).
    pub envelope: Sym3,
    /// M = C'⁻¹ C (rows): maps a frequency to the filtered one.
    pub frequency_map: [[f32; 3]; 3],
    /// D = 2π² (C - C C'⁻¹ C): K' = amplitude · exp(-μᵀ D μ).
    pub damping: Sym3,
    /// K √(|C| / |C'|).
    pub amplitude: f32,
    /// μ' and K' for the direction's own frequency F0 ω.
    pub frequency: [f32; 3],
    pub magnitude: f32,
    pub f0: f32,
    /// σ' / σ in closed form.
    pub contrast: f32,
}

impl SolidKernel {
    /// μ' = M μ and K' = amplitude · exp(-μᵀ D μ) for an unfiltered frequency μ.
    pub fn oriented(&self, mu: [f32; 3]) -> ([f32; 3], f32) {
        let m = &self.frequency_map;
        let filtered = [dot(m[0], mu), dot(m[1], mu), dot(m[2], mu)];
        (filtered, self.amplitude * (-self.damping.quad(mu)).exp())
    }
}

/// The per-axis second moment of the unit 3D cosine kernel as a density over the ball,
/// (1/3) ∫ρ⁴h / ∫ρ²h = (1/3) (1/10 - 2/π² + 12/π⁴) / (1/6 - 1/π²) = 0.104824: its covariance is
/// this times r² I, to which a footprint is added when the kernel is widened.
pub fn solid_cosine_second_moment() -> f32 {
    let pi2 = std::f64::consts::PI.powi(2);
    ((0.1 - 2.0 / pi2 + 12.0 / (pi2 * pi2)) / (3.0 * (1.0 / 6.0 - 1.0 / pi2))) as f32
}

/// The 13 directions of a cube's neighbours over half the sphere: the isotropic kernel's
/// contrast is averaged over them (as the 2D one over eight orientations).
const HALF_SPHERE: [[f32; 3]; 13] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.707_106_77, 0.707_106_77, 0.0],
    [0.707_106_77, -0.707_106_77, 0.0],
    [0.707_106_77, 0.0, 0.707_106_77],
    [0.707_106_77, 0.0, -0.707_106_77],
    [0.0, 0.707_106_77, 0.707_106_77],
    [0.0, 0.707_106_77, -0.707_106_77],
    [0.577_350_26, 0.577_350_26, 0.577_350_26],
    [0.577_350_26, 0.577_350_26, -0.577_350_26],
    [0.577_350_26, -0.577_350_26, 0.577_350_26],
    [-0.577_350_26, 0.577_350_26, 0.577_350_26],
];

impl SurfaceNoise {
    /// The solid kernel's envelope covariance C in x: I / (2π a²), or for the 3D eq. 13
    /// c (aspect² I + (1 - aspect²) ω ωᵀ) (c along ω, c aspect² across it).
    fn solid_covariance(&self) -> Sym3 {
        let c = 0.5 / self.shape.pi_a2;
        if self.shape.kernel == Kernel::Anisotropic {
            let a2 = self.shape.aspect * self.shape.aspect;
            Sym3::scalar_plus_outer(c * a2, c * (1.0 - a2), self.direction)
        } else {
            Sym3::scalar(c)
        }
    }

    /// The solid kernel filtered by the footprint of screen derivatives `dp` as `filtering`
    /// asks (`unfiltered`: the left half of a compare view): see the module doc.
    pub fn solid_kernel(&self, dp: [[f32; 3]; 2], unfiltered: bool) -> SolidKernel {
        let k = &self.shape;
        let filtering = if unfiltered {
            Filtering::None
        } else {
            k.filtering
        };
        let s = match filtering {
            Filtering::None => Sym3::ZERO,
            // The sphere of the footprint's largest axis: the largest eigenvalue of s² JᵀJ.
            Filtering::Isotropic => {
                let (gxx, gxy, gyy) = (dot(dp[0], dp[0]), dot(dp[0], dp[1]), dot(dp[1], dp[1]));
                let half_diff = 0.5 * (gxx - gyy);
                let largest = 0.5 * (gxx + gyy) + (half_diff * half_diff + gxy * gxy).sqrt();
                Sym3::scalar(k.filter_width * k.filter_width * largest)
            }
            Filtering::Anisotropic => Sym3::footprint(dp, k.filter_width),
        };
        let r2 = k.radius * k.radius;
        let cov = self.solid_covariance();
        let own_spread = if k.kernel == Kernel::Cosine {
            3.0 * solid_cosine_second_moment() * r2
        } else {
            cov.trace()
        };
        // Not finite (NaN fails every comparison, inf the bound) or huge: fully faded.
        let trace = s.trace();
        let within = trace <= FADED_FOOTPRINT * own_spread;
        if !within {
            return SolidKernel::default();
        }
        if k.kernel == Kernel::Cosine {
            // Widened: E = r² I + S / m2, amplitude K r³ / √|E| keeps ∫h; ∫h'² / ∫h² = r³ / √|E|.
            let e = Sym3::scalar(r2).plus(&s.scaled(1.0 / solid_cosine_second_moment()));
            let (det, inverse) = e.det_inverse();
            let scale = r2 * k.radius / det.sqrt();
            return SolidKernel {
                envelope: inverse,
                amplitude: k.magnitude * scale,
                magnitude: k.magnitude * scale,
                contrast: scale.sqrt(),
                ..SolidKernel::default()
            };
        }
        let filtered_cov = cov.plus(&s);
        let (det_filtered, inverse) = filtered_cov.det_inverse();
        let (det_own, _) = cov.det_inverse();
        let frequency_map = inverse.product(&cov);
        // C C'⁻¹ C, symmetric: C times M.
        let ccc = cov.product_sym(&frequency_map);
        let two_pi2 = 2.0 * PI * PI;
        let damping = Sym3 {
            xx: two_pi2 * (cov.xx - ccc.xx),
            yy: two_pi2 * (cov.yy - ccc.yy),
            zz: two_pi2 * (cov.zz - ccc.zz),
            xy: two_pi2 * (cov.xy - ccc.xy),
            xz: two_pi2 * (cov.xz - ccc.xz),
            yz: two_pi2 * (cov.yz - ccc.yz),
        };
        let mut kernel = SolidKernel {
            envelope: inverse.scaled(0.5),
            frequency_map,
            damping,
            amplitude: k.magnitude * (det_own / det_filtered).sqrt(),
            f0: k.f0,
            ..SolidKernel::default()
        };
        let d = self.direction;
        let (frequency, magnitude) = kernel.oriented([k.f0 * d[0], k.f0 * d[1], k.f0 * d[2]]);
        kernel.frequency = frequency;
        kernel.magnitude = magnitude;
        kernel.contrast = self.solid_contrast(&kernel, &filtered_cov, &cov, det_filtered, det_own);
        kernel
    }

    /// σ'/σ: ∫g'² / ∫g² with ∫g² ∝ K² √|C| (1 + exp(-4π² μᵀ C μ)), averaged over
    /// [`HALF_SPHERE`] for the isotropic kernel.
    fn solid_contrast(
        &self,
        kernel: &SolidKernel,
        filtered_cov: &Sym3,
        cov: &Sym3,
        det_filtered: f32,
        det_own: f32,
    ) -> f32 {
        let energy = |k: f32, mu: [f32; 3], c: &Sym3, det: f32| {
            k * k * det.sqrt() * (1.0 + (-4.0 * PI * PI * c.quad(mu)).exp())
        };
        let f0 = self.shape.f0;
        let directions: &[[f32; 3]] = if self.shape.kernel == Kernel::Isotropic {
            &HALF_SPHERE
        } else {
            std::slice::from_ref(&self.direction)
        };
        let (mut filtered, mut unfiltered) = (0.0, 0.0);
        for w in directions {
            let mu = [f0 * w[0], f0 * w[1], f0 * w[2]];
            let (mu_filtered, k_filtered) = kernel.oriented(mu);
            filtered += energy(k_filtered, mu_filtered, filtered_cov, det_filtered);
            unfiltered += energy(self.shape.magnitude, mu, cov, det_own);
        }
        (filtered / unfiltered).sqrt()
    }

    /// |A x|², the squared distance in the kernel's frame (the support is |A x| < r).
    pub(super) fn solid_frame_distance2(&self, x: [f32; 3]) -> f32 {
        let x2 = dot(x, x);
        if self.shape.kernel != Kernel::Anisotropic {
            return x2;
        }
        let along = dot(x, self.direction);
        let across2 = (x2 - along * along).max(0.0);
        along * along + across2 / (self.shape.aspect * self.shape.aspect)
    }

    /// The ball the solid kernel's support fits in: r times the longest axis.
    pub fn solid_reach(&self) -> f32 {
        self.shape.radius * self.shape.aspect.max(1.0)
    }

    /// Whether a lookup cell (centre, half its side) can hold a sample within the solid reach
    /// of p (shaders/surface_solid.wgsl `solid_cell_in_reach`).
    pub fn solid_cell_in_reach(&self, centre: [f32; 3], half: f32, p: [f32; 3]) -> bool {
        let x = [centre[0] - p[0], centre[1] - p[1], centre[2] - p[2]];
        let reach = self.solid_reach() + half * 1.732_050_8 + 1e-3 * self.shape.radius;
        dot(x, x) <= reach * reach
    }

    /// One sample's contribution at p, or None outside the support (not counted toward the cap).
    pub fn solid_contribution(
        &self,
        s: &GridSample,
        p: [f32; 3],
        kernel: &SolidKernel,
    ) -> Option<[f32; 2]> {
        self.solid_term(s, p, kernel)
    }

    /// One sample's term at p: its value, by the same operations whatever `T`, and where `T`
    /// asks for it the gradient in p of its real part (solid_gradient.rs).
    pub(super) fn solid_term<T: SolidTerm>(
        &self,
        s: &GridSample,
        p: [f32; 3],
        kernel: &SolidKernel,
    ) -> Option<T> {
        // The kernel at p - x_k.
        let x = [
            p[0] - s.position[0],
            p[1] - s.position[1],
            p[2] - s.position[2],
        ];
        let d2 = self.solid_frame_distance2(x);
        let k = &self.shape;
        if d2 >= k.radius * k.radius {
            return None;
        }
        let q = kernel.envelope.quad(x);
        if k.kernel == Kernel::Cosine {
            let value = [s.weight * cosine_kernel(q, kernel.magnitude), 0.0];
            return Some(T::term(value, || {
                cosine_gradient(kernel, x, q).map(|g| s.weight * g)
            }));
        }
        let (frequency, magnitude) = if k.kernel == Kernel::Isotropic {
            let w = sample_direction(s);
            kernel.oriented([k.f0 * w[0], k.f0 * w[1], k.f0 * w[2]])
        } else {
            (kernel.frequency, kernel.magnitude)
        };
        let gaussian = magnitude * (-q).exp();
        let envelope = gaussian * truncation_window(d2, k.radius, k.is_smooth());
        // Reduced to [-1/2, 1/2] cycles: WGSL's cos and sin are exact only on [-π, π].
        let cycles = dot(frequency, x);
        let angle = 2.0 * PI * (cycles - cycles.round());
        let w = s.weight * envelope;
        let (cos, sin) = (angle.cos(), angle.sin());
        let value = [w * cos, w * sin];
        Some(T::term(value, || {
            let wave = Wave {
                frequency,
                gaussian,
                envelope,
                cos,
                im: value[1],
            };
            self.wave_gradient(kernel, x, d2, s.weight, &wave)
        }))
    }

    /// Σ of the terms of the samples in the support at p (`T`: the value, or with the gradient:
    /// one loop for both), and how many counted (at most [`MAX_SOLID_VISITS`]).
    pub(super) fn solid_sum<T: SolidTerm>(
        &self,
        grid: &Grid,
        p: [f32; 3],
        kernel: &SolidKernel,
    ) -> (T, u32) {
        let region = SolidSupport {
            noise: self,
            p,
            kernel: *kernel,
        };
        let mut sum = T::default();
        let visits = visit_region(grid, self.lookup, p, MAX_SOLID_VISITS, &region, |s| {
            let Some(term) = self.solid_term::<T>(s, p, kernel) else {
                return false;
            };
            sum = sum.plus(term);
            true
        });
        (sum, visits)
    }

    /// The solid noise at a fragment (shaders/surface_solid.wgsl `solid_value`).
    pub(super) fn solid_value(&self, grid: &Grid, f: &Fragment, unfiltered: bool) -> SurfaceValue {
        self.solid_evaluate::<[f32; 2]>(grid, f, unfiltered).0
    }

    /// The solid noise at a fragment and the sum of `T` it came from.
    pub(super) fn solid_evaluate<T: SolidTerm>(
        &self,
        grid: &Grid,
        f: &Fragment,
        unfiltered: bool,
    ) -> (SurfaceValue, T) {
        let kernel = self.solid_kernel(f.dp, unfiltered);
        let (sum, visits) = self.solid_sum::<T>(grid, f.position, &kernel);
        let value = SurfaceValue {
            sum: sum.value(),
            visits,
            contrast: kernel.contrast,
            distortion: self.solid_distortion(f.normal),
        };
        (value, sum)
    }

    /// The local frequency the solid noise shows on a surface of normal n, over F0: the length
    /// of ω projected on the tangent plane, √(1 - (ω·n)²) (a slice's spectrum is the 3D
    /// spectrum projected on it); for the isotropic kernel its RMS over the sphere, √(2/3); the
    /// cosine kernel has no F0 (1).
    pub fn solid_distortion(&self, n: [f32; 3]) -> f32 {
        match self.shape.kernel {
            Kernel::Gabor | Kernel::Anisotropic => {
                let along = dot(self.direction, n);
                (1.0 - along * along).max(0.0).sqrt()
            }
            Kernel::Isotropic => 0.816_496_6,
            Kernel::Cosine => 1.0,
        }
    }
}

/// The solid kernel's support at p: the ball of r, or the 3D eq. 13 ellipsoid of semi-axes r
/// along the direction and r·aspect across it.
struct SolidSupport<'a> {
    noise: &'a SurfaceNoise,
    p: [f32; 3],
    kernel: SolidKernel,
}

impl Region for SolidSupport<'_> {
    fn reach(&self) -> f32 {
        self.noise.solid_reach()
    }

    fn cell_in_reach(&self, centre: [f32; 3], half: f32) -> bool {
        self.noise.solid_cell_in_reach(centre, half, self.p)
    }

    /// The ellipsoid's bounding box: along e, √((r d·e)² + (r aspect)² (1 - (d·e)²)), and a
    /// margin (shaders/surface_solid.wgsl `solid_extent`).
    fn extent(&self) -> [f32; 3] {
        let k = &self.noise.shape;
        let (r, wide) = (k.radius, k.radius * k.aspect);
        let d = self.noise.direction;
        std::array::from_fn(|i| {
            let along = d[i] * d[i];
            (r * r * along + wide * wide * (1.0 - along))
                .max(0.0)
                .sqrt()
                + 1e-3 * r
        })
    }

    /// The line (s, dy, dz) relative to p within the ellipsoid grown by `spread` (its semi-axes
    /// plus `spread`): (d·x)² / P² + (|x|² - (d·x)²) / Q² ≤ 1, a quadratic in s (the ball where
    /// the kernel is not anisotropic: P = Q) (shaders/surface_solid.wgsl `solid_row_span`).
    fn row_span(&self, yz: [f32; 2], spread: f32) -> Option<[f32; 2]> {
        let k = &self.noise.shape;
        let spread = spread + 1e-3 * k.radius;
        let p = self.p;
        let (dy, dz) = (yz[0] - p[1], yz[1] - p[2]);
        let d = self.noise.direction;
        let (big_p, big_q) = (k.radius + spread, k.radius * k.aspect + spread);
        let (ip, iq) = (1.0 / (big_p * big_p), 1.0 / (big_q * big_q));
        // d·x = a s + b, |x|² = s² + e.
        let (a, b, e) = (d[0], d[1] * dy + d[2] * dz, dy * dy + dz * dz);
        let alpha = a * a * ip + (1.0 - a * a) * iq;
        let beta = a * b * ip - a * b * iq;
        let gamma = b * b * ip + (e - b * b) * iq - 1.0;
        let [s0, s1] = quadratic_span(alpha, beta, gamma, -FAR, FAR)?;
        Some([p[0] + s0, p[0] + s1])
    }

    fn contribution(&self, s: &GridSample) -> Option<[f32; 2]> {
        self.noise.solid_contribution(s, self.p, &self.kernel)
    }
}

/// A sample's own direction for the isotropic solid kernel, uniform on the sphere (Archimedes:
/// z uniform in [-1, 1), the azimuth its orientation), from a hash of its weight's and
/// orientation's bits, themselves hashes of its position: it keeps its direction when the other
/// samples change (shaders/surface_solid.wgsl `sample_direction`).
pub fn sample_direction(s: &GridSample) -> [f32; 3] {
    let h = fmix32(s.orientation.to_bits() ^ fmix32(s.weight.to_bits()));
    let z = (h >> 8) as f32 * (2.0 / 16_777_216.0) - 1.0;
    let ring = (1.0 - z * z).max(0.0).sqrt();
    [ring * s.orientation.cos(), ring * s.orientation.sin(), z]
}

/// ∫ g² d³x of the solid kernel as evaluated (truncated), by the radial quadrature of the module
/// doc (f64, midpoint rule).
pub fn solid_kernel_energy(params: &Params) -> f64 {
    let shape = KernelShape::new(params);
    let r = f64::from(shape.radius);
    let (a, f0, k) = (
        f64::from(params.a),
        f64::from(params.f0),
        f64::from(params.magnitude),
    );
    let smooth = params.truncation == Truncation::Smooth;
    let n = 20_000;
    let step = r / f64::from(n);
    let four_pi = 4.0 * std::f64::consts::PI;
    let mut sum = 0.0;
    for i in 0..n {
        let rho = (f64::from(i) + 0.5) * step;
        let window = if smooth {
            0.5 + 0.5 * (std::f64::consts::PI * rho * rho / (r * r)).cos()
        } else {
            1.0
        };
        let g2 = if params.kernel == Kernel::Cosine {
            let h = 0.5 + 0.5 * (std::f64::consts::PI * rho / r).cos();
            h * h
        } else {
            let z = 4.0 * std::f64::consts::PI * f0 * rho;
            let sinc = if z > 1e-12 { z.sin() / z } else { 1.0 };
            let envelope = (-2.0 * std::f64::consts::PI * a * a * rho * rho).exp();
            envelope * window * window * 0.5 * (1.0 + sinc)
        };
        sum += four_pi * rho * rho * g2;
    }
    let aspect = f64::from(shape.aspect);
    k * k * sum * step * aspect * aspect
}

/// σ² of the solid noise for samples of density λ3: λ3 E[w²] ∫ g² (module doc).
pub fn solid_variance(params: &Params, density: f64) -> f64 {
    density * WEIGHT_SECOND_MOMENT * solid_kernel_energy(params)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cosine_second_moment_is_the_quadrature() {
        let n = 100_000;
        let (mut num, mut den) = (0.0f64, 0.0f64);
        for i in 0..n {
            let rho = (f64::from(i) + 0.5) / f64::from(n);
            let h = 0.5 + 0.5 * (std::f64::consts::PI * rho).cos();
            num += rho.powi(4) * h;
            den += rho * rho * h;
        }
        let m2 = num / (3.0 * den);
        assert!(
            (m2 - f64::from(solid_cosine_second_moment())).abs() < 1e-6,
            "{m2}"
        );
    }

    #[test]
    fn the_energy_is_the_closed_form_less_what_the_cut_drops() {
        // Untruncated: K² (1 + exp(-2π F0²/a²)) / (4 √2 a³); the 5 % cut keeps ~99 %.
        let p = Params::default();
        let (a, f0) = (f64::from(p.a), f64::from(p.f0));
        let closed = (1.0 + (-2.0 * std::f64::consts::PI * f0 * f0 / (a * a)).exp())
            / (4.0 * 2f64.sqrt() * a.powi(3));
        let ratio = solid_kernel_energy(&p) / closed;
        assert!((0.985..1.0).contains(&ratio), "{ratio}");
        // The anisotropic kernel's energy grows with aspect² (its λ3 does not fall with it).
        let aniso = Params {
            kernel: Kernel::Anisotropic,
            aspect: 3.0,
            ..p.clone()
        };
        let grown = solid_kernel_energy(&aniso) / solid_kernel_energy(&p);
        assert!((grown - 9.0).abs() < 1e-9, "{grown}");
    }

    #[test]
    fn the_inverse_is_an_inverse() {
        let m = Sym3 {
            xx: 3.0,
            yy: 2.0,
            zz: 4.0,
            xy: 0.5,
            xz: -0.25,
            yz: 0.75,
        };
        let (det, inverse) = m.det_inverse();
        assert!(det > 0.0);
        let p = m.product(&inverse);
        for (i, row) in p.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let expected = if i == j { 1.0 } else { 0.0 };
                assert!((v - expected).abs() < 1e-6, "{p:?}");
            }
        }
    }

    #[test]
    fn sample_directions_cover_the_sphere_evenly() {
        let samples = crate::sampling::attributes::with_attributes(
            &(0..20_000)
                .map(|i| {
                    [
                        f64::from(i) * 0.37,
                        f64::from(i % 97) * 1.3,
                        f64::from(i % 13),
                    ]
                })
                .collect::<Vec<_>>(),
            5,
        );
        let mut mean = [0.0f64; 3];
        let mut second = [0.0f64; 3];
        for s in &samples {
            let w = sample_direction(s);
            assert!((dot(w, w) - 1.0).abs() < 1e-5);
            for i in 0..3 {
                mean[i] += f64::from(w[i]);
                second[i] += f64::from(w[i] * w[i]);
            }
        }
        let n = samples.len() as f64;
        for i in 0..3 {
            assert!((mean[i] / n).abs() < 0.02, "{mean:?}");
            assert!((second[i] / n - 1.0 / 3.0).abs() < 0.01, "{second:?}");
        }
    }
}
