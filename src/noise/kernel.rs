//! The kernels of the paper's section 2 and their filtered versions (section 3.3), in one form
//! for the CPU and its WGSL twin (`shaders/noise.wgsl`, same names):
//!
//!   g(y) = K' exp(-yᵀ P y) exp(i (2π μ'·y + φ)),   P = ½ C'⁻¹,
//!
//! whose real part is the noise and whose complex value gives the phase and intensity outputs.
//! eq. 3 (the Gabor kernel) is C = I / (2π a²), μ = F0 (cos ω0, sin ω0); eq. 13 (the anisotropic
//! Gaussian envelope, `aspect` times longer across ω0) is the same kernel seen in its own frame
//! y = A x, A = R diag(1, 1/aspect) Rᵀ (R the rotation by ω0): there its envelope is round and
//! its support the circle r, so the impulse grid lives in that frame and the work per point does
//! not depend on the aspect. In x the envelope is C_x = A⁻¹ C A⁻ᵀ = R diag(σu², aspect² σu²) Rᵀ,
//! σu = 1 / (a √(2π)), which is what `stats` integrates.
//!
//! Filtering by the pixel footprint (a Gaussian of covariance S = s² J Jᵀ, J from screen pixels
//! to x) is exact for a Gaussian envelope (filtering-facts.md; the paper's eqs. 9-11 are
//! misprinted): C' = C + S, μ' = C'⁻¹ C μ, K' = K √(|C|/|C'|) exp(-2π² μᵀ C C'⁻¹ S μ).
//! The filtered kernel is cut at the unfiltered support r (its truncation error is measured in
//! `tests/it/plane/filtering.rs`). The cosine kernel (eq. 1) is filtered by widening: its covariance plus
//! S, its integral kept.

use super::params::{Filtering, Kernel, Params, Truncation};
use std::f32::consts::PI;

/// The Gaussian is cut where it falls to 5 % of its peak, as in the 2009 reference code.
pub const TRUNCATION_LEVEL: f64 = 0.05;

/// A footprint larger than this many times the kernel's own envelope (in trace) leaves less than
/// 1e-3 of the kernel: it is taken as fully faded (no NaN or inf at the horizon).
pub const FADED_FOOTPRINT: f32 = 1e6;

/// The support radius `r = sqrt(-ln 0.05 / π) / a = 0.97651 / a` (facts file); also the grid's
/// cell size, so a point needs its own cell and the 8 around it.
pub fn support_radius(a: f32) -> f32 {
    // libm's log: the same bits in the page and natively (the surface's samples follow from r).
    ((-libm::log(TRUNCATION_LEVEL) / std::f64::consts::PI).sqrt() / f64::from(a)) as f32
}

/// A symmetric 2×2 matrix (xx, xy, yy): a covariance or a quadratic form.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sym2 {
    pub xx: f32,
    pub xy: f32,
    pub yy: f32,
}

impl Sym2 {
    pub const ZERO: Sym2 = Sym2 {
        xx: 0.0,
        xy: 0.0,
        yy: 0.0,
    };
    pub fn scalar(s: f32) -> Self {
        Sym2 {
            xx: s,
            xy: 0.0,
            yy: s,
        }
    }
    /// s² J Jᵀ for J = [[j00, j01], [j10, j11]] (columns: the screen x and y derivatives).
    pub fn footprint(j: [[f32; 2]; 2], s: f32) -> Self {
        let s2 = s * s;
        Sym2 {
            xx: s2 * (j[0][0] * j[0][0] + j[0][1] * j[0][1]),
            xy: s2 * (j[0][0] * j[1][0] + j[0][1] * j[1][1]),
            yy: s2 * (j[1][0] * j[1][0] + j[1][1] * j[1][1]),
        }
    }
    pub fn det(&self) -> f32 {
        self.xx * self.yy - self.xy * self.xy
    }
    pub fn trace(&self) -> f32 {
        self.xx + self.yy
    }
    /// vᵀ M v.
    pub fn quad(&self, x: f32, y: f32) -> f32 {
        self.xx * x * x + 2.0 * self.xy * x * y + self.yy * y * y
    }
    /// The largest eigenvalue.
    pub fn max_eigenvalue(&self) -> f32 {
        let half_trace = 0.5 * self.trace();
        let half_diff = 0.5 * (self.xx - self.yy);
        half_trace + (half_diff * half_diff + self.xy * self.xy).sqrt()
    }
    /// A M Aᵀ for the symmetric stretch A = I + k w wᵀ (w a unit vector).
    pub fn stretched(&self, w: [f32; 2], k: f32) -> Self {
        // M w, then A M A = M + k (Mw wᵀ + w (Mw)ᵀ) + k² (wᵀMw) w wᵀ.
        let mw = [
            self.xx * w[0] + self.xy * w[1],
            self.xy * w[0] + self.yy * w[1],
        ];
        let wmw = mw[0] * w[0] + mw[1] * w[1];
        let k2 = k * k * wmw;
        Sym2 {
            xx: self.xx + k * 2.0 * mw[0] * w[0] + k2 * w[0] * w[0],
            xy: self.xy + k * (mw[0] * w[1] + w[0] * mw[1]) + k2 * w[0] * w[1],
            yy: self.yy + k * 2.0 * mw[1] * w[1] + k2 * w[1] * w[1],
        }
    }
}

/// The truncation window at squared distance `d2` < r²: 1 for the hard 5 % cut, or
/// `1/2 + 1/2 cos(π d²/r²)`, which reaches 0 at r with zero slope (C1, so bump maps show no
/// ring) yet stays near 1 over the Gaussian's core: it keeps 83 % of the kernel's energy and its
/// bandwidth (a Hann window in |d|, `1/2 + 1/2 cos(π |d|/r)`, kept 53 % and widened the spectral
/// lobe from 0.36a to 0.49a).
pub fn truncation_window(d2: f32, radius: f32, smooth: bool) -> f32 {
    if d2 >= radius * radius {
        0.0
    } else if smooth {
        0.5 + 0.5 * (PI * d2 / (radius * radius)).cos()
    } else {
        1.0
    }
}

/// Lewis' smooth cosine kernel, eq. 1, `h(s) = 1/2 + 1/2 cos(π s)` for s < 1.
pub fn cosine_kernel(s2: f32, magnitude: f32) -> f32 {
    if s2 >= 1.0 {
        return 0.0;
    }
    magnitude * (0.5 + 0.5 * (PI * s2.sqrt()).cos())
}

/// The per-axis second moment of the unit cosine kernel as a density,
/// ∫x² h / ∫h = (1/8 - 3/(2π²) + 6/π⁴) / (2 (1/4 - 1/π²)) = 0.116406: its covariance is this
/// times r² I, which the footprint's covariance is added to when the kernel is widened.
pub fn cosine_second_moment() -> f32 {
    let pi2 = std::f64::consts::PI.powi(2);
    ((0.125 - 1.5 / pi2 + 6.0 / (pi2 * pi2)) / (2.0 * (0.25 - 1.0 / pi2))) as f32
}

/// The kernel as the noise evaluates it, derived once from validated [`Params`]; shared by the
/// plane and the surface noise (and their GPU uniforms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelShape {
    pub kernel: Kernel,
    pub truncation: Truncation,
    pub filtering: Filtering,
    pub magnitude: f32,
    /// π a², the Gaussian's exponent factor (the falloff along surface normals uses it).
    pub pi_a2: f32,
    pub f0: f32,
    pub cos_omega0: f32,
    pub sin_omega0: f32,
    /// r, the support radius in the kernel's frame (the plane's cell size), pixels or units.
    pub radius: f32,
    /// The envelope's length across ω0 over along it (1 but for the anisotropic kernel).
    pub aspect: f32,
    /// s, the footprint's standard deviation in screen pixels.
    pub filter_width: f32,
}

/// A kernel filtered by one footprint: everything a point needs, evaluated per impulse by
/// [`FilteredKernel::kernel_value`]. `shaders/noise.wgsl` `FilteredKernel`, field for field.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FilteredKernel {
    /// P = ½ C'⁻¹ (xx, xy, yy): the envelope's exponent, in the kernel's frame. For the cosine
    /// kernel the widened ellipse's E⁻¹ (s² = yᵀ E⁻¹ y).
    pub envelope: [f32; 3],
    /// K' for the kernel's own orientation ω0 (the amplitude for the cosine kernel).
    pub magnitude: f32,
    /// M = C'⁻¹ C (m00, m01, m10, m11): maps an impulse's frequency to the filtered one.
    pub frequency_map: [f32; 4],
    /// D = 2π² C C'⁻¹ S (xx, xy, yy): K' = amplitude · exp(-μᵀ D μ) per orientation.
    pub damping: [f32; 3],
    /// K √(|C| / |C'|).
    pub amplitude: f32,
    /// μ' for ω0, cycles per unit in the kernel's frame.
    pub frequency: [f32; 2],
    /// F0, for the isotropic kernel's per-impulse frequencies.
    pub f0: f32,
    /// σ' / σ in closed form: how much of the noise's deviation the filter keeps.
    pub contrast: f32,
}

impl KernelShape {
    pub fn new(params: &Params) -> Self {
        Self {
            kernel: params.kernel,
            truncation: params.truncation,
            filtering: params.filtering,
            magnitude: params.magnitude,
            pi_a2: PI * params.a * params.a,
            f0: params.f0,
            cos_omega0: params.omega0.cos(),
            sin_omega0: params.omega0.sin(),
            radius: support_radius(params.a),
            aspect: params.effective_aspect(),
            filter_width: params.filter_width,
        }
    }

    pub fn is_smooth(&self) -> bool {
        self.truncation == Truncation::Smooth
    }

    /// The unit vector across ω0 and the stretch k of A = I + k w wᵀ (k = 1/aspect - 1).
    pub fn frame_stretch(&self) -> ([f32; 2], f32) {
        ([-self.sin_omega0, self.cos_omega0], 1.0 / self.aspect - 1.0)
    }

    /// x (plane or tangent coordinates) into the kernel's frame y = A x.
    pub fn to_kernel_frame(&self, x: f32, y: f32) -> (f32, f32) {
        let (w, k) = self.frame_stretch();
        let across = k * (w[0] * x + w[1] * y);
        (x + across * w[0], y + across * w[1])
    }

    /// The envelope's covariance in the kernel's frame: C = I / (2π a²) (exp(-π a² y²)).
    fn envelope_variance(&self) -> f32 {
        0.5 / self.pi_a2
    }

    /// The trace of the kernel's own covariance, which the footprint is measured against.
    fn own_spread(&self) -> f32 {
        if self.kernel == Kernel::Cosine {
            2.0 * cosine_second_moment() * self.radius * self.radius
        } else {
            2.0 * self.envelope_variance()
        }
    }

    /// The kernel filtered by the footprint `footprint` (S, in x), as `filtering` asks; S = 0 or
    /// `filtering = none` gives the kernel itself.
    pub fn filter(&self, footprint: Sym2) -> FilteredKernel {
        let s = match self.filtering {
            Filtering::None => Sym2::ZERO,
            Filtering::Isotropic => Sym2::scalar(footprint.max_eigenvalue()),
            Filtering::Anisotropic => footprint,
        };
        let (w, k) = self.frame_stretch();
        let s = s.stretched(w, k);
        let c = self.envelope_variance();
        let finite = s.xx.is_finite() && s.xy.is_finite() && s.yy.is_finite();
        if !finite || s.trace() > FADED_FOOTPRINT * self.own_spread() {
            return FilteredKernel::default();
        }
        if self.kernel == Kernel::Cosine {
            return self.widened_cosine(s);
        }
        // C' = c I + S and its inverse.
        let cp = Sym2 {
            xx: c + s.xx,
            xy: s.xy,
            yy: c + s.yy,
        };
        let det = cp.det();
        let inv = Sym2 {
            xx: cp.yy / det,
            xy: -cp.xy / det,
            yy: cp.xx / det,
        };
        // M = C'⁻¹ C; D = 2π² (C - C C'⁻¹ C), the form of C C'⁻¹ S that stays bounded.
        let frequency_map = [c * inv.xx, c * inv.xy, c * inv.xy, c * inv.yy];
        let two_pi2 = 2.0 * PI * PI;
        let damping = [
            two_pi2 * (c - c * c * inv.xx),
            two_pi2 * (-c * c * inv.xy),
            two_pi2 * (c - c * c * inv.yy),
        ];
        let amplitude = self.magnitude * c / det.sqrt();
        let mu0 = [self.f0 * self.cos_omega0, self.f0 * self.sin_omega0];
        let mut fk = FilteredKernel {
            envelope: [0.5 * inv.xx, 0.5 * inv.xy, 0.5 * inv.yy],
            magnitude: 0.0,
            frequency_map,
            damping,
            amplitude,
            frequency: [0.0; 2],
            f0: self.f0,
            contrast: 0.0,
        };
        let (frequency, magnitude) = fk.oriented(mu0[0], mu0[1]);
        fk.frequency = frequency;
        fk.magnitude = magnitude;
        fk.contrast = self.contrast(&fk, cp);
        fk
    }

    /// σ'/σ: ∫g'² / ∫g² with ∫g² = K² π √|C| / 2 · (1 + exp(-4π² μᵀ C μ)) (filtering-facts.md),
    /// averaged over eight orientations for the isotropic kernel.
    fn contrast(&self, fk: &FilteredKernel, cp: Sym2) -> f32 {
        let c = self.envelope_variance();
        let energy = |k: f32, mu: [f32; 2], cov: Sym2| {
            k * k * cov.det().sqrt() * (1.0 + (-4.0 * PI * PI * cov.quad(mu[0], mu[1])).exp())
        };
        // The frequencies to average over: ω0's, or eight orientations over half a turn (the
        // energy is the same for μ and -μ).
        let frequencies: Vec<[f32; 2]> = if self.kernel == Kernel::Isotropic {
            (0..8)
                .map(|i| {
                    let w = PI * i as f32 * 0.125;
                    [self.f0 * w.cos(), self.f0 * w.sin()]
                })
                .collect()
        } else {
            vec![[self.f0 * self.cos_omega0, self.f0 * self.sin_omega0]]
        };
        let (mut filtered, mut unfiltered) = (0.0, 0.0);
        for m in frequencies {
            let (mu, k) = fk.oriented(m[0], m[1]);
            filtered += energy(k, mu, cp);
            unfiltered += energy(self.magnitude, m, Sym2::scalar(c));
        }
        (filtered / unfiltered).sqrt()
    }

    /// The cosine kernel widened by S: E = r² I + S / m2 (m2 = [`cosine_second_moment`]), so the
    /// widened kernel's covariance is the kernel's plus S, and its amplitude K r² / √|E| keeps ∫h.
    fn widened_cosine(&self, s: Sym2) -> FilteredKernel {
        let r2 = self.radius * self.radius;
        let m2 = cosine_second_moment();
        let e = Sym2 {
            xx: r2 + s.xx / m2,
            xy: s.xy / m2,
            yy: r2 + s.yy / m2,
        };
        let det = e.det();
        let scale = r2 / det.sqrt();
        FilteredKernel {
            envelope: [e.yy / det, -e.xy / det, e.xx / det],
            magnitude: self.magnitude * scale,
            amplitude: self.magnitude * scale,
            // ∫h'² / ∫h² = r² / √|E|.
            contrast: scale.sqrt(),
            ..FilteredKernel::default()
        }
    }

    /// One impulse's complex kernel value at y (in the kernel's frame) with d2 = |y|² < r²:
    /// the filtered eq. 3 / eq. 13 kernel oriented by ω0 (Gabor, anisotropic) or by the impulse's
    /// own `orientation` (isotropic), times the truncation window; or the filtered eq. 1.
    pub fn kernel_value(
        &self,
        fk: &FilteredKernel,
        dx: f32,
        dy: f32,
        d2: f32,
        orientation: f32,
    ) -> [f32; 2] {
        let q = envelope_exponent(fk, dx, dy);
        if self.kernel == Kernel::Cosine {
            return [cosine_kernel(q, fk.magnitude), 0.0];
        }
        let (frequency, magnitude) = self.impulse_wave(fk, orientation);
        let envelope =
            magnitude * (-q).exp() * truncation_window(d2, self.radius, self.is_smooth());
        let angle = reduced_phase(frequency, dx, dy);
        [envelope * angle.cos(), envelope * angle.sin()]
    }

    /// μ' and K' of one impulse: ω0's (Gabor, anisotropic) or its own `orientation`'s (isotropic).
    pub(super) fn impulse_wave(&self, fk: &FilteredKernel, orientation: f32) -> ([f32; 2], f32) {
        if self.kernel == Kernel::Isotropic {
            fk.oriented(fk.f0 * orientation.cos(), fk.f0 * orientation.sin())
        } else {
            (fk.frequency, fk.magnitude)
        }
    }
}

/// yᵀ P y, the envelope's exponent (s² of the widened cosine kernel).
pub(super) fn envelope_exponent(fk: &FilteredKernel, dx: f32, dy: f32) -> f32 {
    let [pxx, pxy, pyy] = fk.envelope;
    pxx * dx * dx + 2.0 * pxy * dx * dy + pyy * dy * dy
}

/// 2π μ'·y with the phase reduced to [-1/2, 1/2] cycles: WGSL's cos and sin are exact only on
/// [-π, π].
pub(super) fn reduced_phase(frequency: [f32; 2], dx: f32, dy: f32) -> f32 {
    let cycles = frequency[0] * dx + frequency[1] * dy;
    2.0 * PI * (cycles - cycles.round())
}

impl FilteredKernel {
    /// μ' = M μ and K' = amplitude · exp(-μᵀ D μ) for an unfiltered frequency μ.
    pub fn oriented(&self, mx: f32, my: f32) -> ([f32; 2], f32) {
        let m = self.frequency_map;
        let [dxx, dxy, dyy] = self.damping;
        let mu = [m[0] * mx + m[1] * my, m[2] * mx + m[3] * my];
        let damping = dxx * mx * mx + 2.0 * dxy * mx * my + dyy * my * my;
        (mu, self.amplitude * (-damping).exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(params: &Params) -> KernelShape {
        KernelShape::new(params)
    }

    #[test]
    fn radius_is_the_reference_value() {
        assert!((support_radius(0.05) - 19.530).abs() < 1e-3);
        assert!((support_radius(1.0) - 0.97651).abs() < 1e-5);
    }

    #[test]
    fn unfiltered_kernel_is_eq_3() {
        let p = Params {
            filtering: Filtering::None,
            ..Params::default()
        };
        let k = shape(&p);
        let fk = k.filter(Sym2::scalar(100.0));
        let r = k.radius;
        // 5 % of the peak at r, along the wave's zero-phase direction (ω0 ⊥ offset).
        let (c, s) = (k.cos_omega0, k.sin_omega0);
        let g = k.kernel_value(&fk, -s * r * 0.999, c * r * 0.999, (r * 0.999).powi(2), 0.0);
        assert!((g[0] - 0.05).abs() < 1e-3, "{g:?}");
        // One period along ω0 is 1/F0: a zero crossing at a quarter, -1 at a half.
        let quarter = 0.25 / p.f0;
        let g = k.kernel_value(&fk, c * quarter, s * quarter, quarter * quarter, 0.0);
        let expected = (-k.pi_a2 * quarter * quarter).exp();
        assert!(g[0].abs() < 1e-5 && (g[1] - expected).abs() < 1e-5, "{g:?}");
    }

    #[test]
    fn filtering_matches_the_closed_form() {
        let p = Params::default();
        let k = shape(&p);
        let c = 1.0 / (2.0 * PI * p.a * p.a);
        let sd = 4.0f32;
        let fk = k.filter(Sym2::scalar(sd * sd));
        // Isotropic S: μ' = μ c/(c + s²), K' = K c/(c + s²) exp(-2π² F0² c s²/(c + s²)).
        let ratio = c / (c + sd * sd);
        assert!((fk.frequency[0] - p.f0 * p.omega0.cos() * ratio).abs() < 1e-6);
        let expected = ratio * (-2.0 * PI * PI * p.f0 * p.f0 * c * sd * sd / (c + sd * sd)).exp();
        assert!((fk.magnitude / expected - 1.0).abs() < 1e-4, "{fk:?}");
        assert!((fk.envelope[0] - 0.5 / (c + sd * sd)).abs() < 1e-7);
        assert!(fk.contrast < 1.0 && fk.contrast > 0.0);
    }

    #[test]
    fn a_tiny_footprint_filters_nothing_and_a_huge_one_fades() {
        let k = shape(&Params::default());
        let unfiltered = KernelShape {
            filtering: Filtering::None,
            ..k
        }
        .filter(Sym2::ZERO);
        let tiny = k.filter(Sym2::scalar(1e-12));
        assert!((tiny.magnitude - unfiltered.magnitude).abs() < 1e-6);
        assert!((tiny.contrast - 1.0).abs() < 1e-5);
        for s in [1e9, 1e30, f32::INFINITY, f32::NAN] {
            let fk = k.filter(Sym2::scalar(s));
            let v = k.kernel_value(&fk, 1.0, 2.0, 5.0, 0.3);
            assert!(
                v[0].is_finite() && v[1].is_finite() && v[0].abs() < 1e-3,
                "{s}: {v:?}"
            );
        }
        // Just below the fading threshold the kernel is already almost gone.
        let c = 1.0 / (2.0 * PI * 0.05 * 0.05);
        let fk = k.filter(Sym2::scalar(0.9 * FADED_FOOTPRINT * c));
        assert!(fk.amplitude < 2e-6 && fk.magnitude.is_finite(), "{fk:?}");
    }

    #[test]
    fn isotropic_filtering_uses_the_major_axis() {
        let k = KernelShape {
            filtering: Filtering::Isotropic,
            ..shape(&Params::default())
        };
        let a = k.filter(Sym2 {
            xx: 9.0,
            xy: 0.0,
            yy: 1.0,
        });
        let b = k.filter(Sym2::scalar(9.0));
        assert_eq!(a, b);
    }

    #[test]
    fn the_anisotropic_frame_stretches_across_omega() {
        let p = Params {
            kernel: Kernel::Anisotropic,
            aspect: 4.0,
            omega0: 0.0,
            ..Params::default()
        };
        let k = shape(&p);
        assert_eq!(k.to_kernel_frame(2.0, 0.0), (2.0, 0.0));
        let (x, y) = k.to_kernel_frame(0.0, 8.0);
        assert!(x.abs() < 1e-6 && (y - 2.0).abs() < 1e-6);
        // A footprint along y shrinks by 1/aspect² in the kernel's frame.
        let s = Sym2 {
            xx: 0.0,
            xy: 0.0,
            yy: 16.0,
        }
        .stretched(k.frame_stretch().0, k.frame_stretch().1);
        assert!((s.yy - 1.0).abs() < 1e-5 && s.xx.abs() < 1e-6, "{s:?}");
    }

    #[test]
    fn cosine_second_moment_is_the_quadrature() {
        let n = 20000;
        let (mut num, mut den) = (0.0f64, 0.0f64);
        for i in 0..n {
            let rho = (i as f64 + 0.5) / n as f64;
            let h = 0.5 + 0.5 * (std::f64::consts::PI * rho).cos();
            num += rho * rho * rho * h;
            den += rho * h;
        }
        // ∫x² h dA / ∫h dA = (π ∫ρ³h) / (2π ∫ρh).
        let m2 = num / (2.0 * den);
        assert!(
            (m2 - f64::from(cosine_second_moment())).abs() < 1e-6,
            "{m2}"
        );
        assert!((m2 - 0.11641).abs() < 1e-4);
    }

    #[test]
    fn smooth_window_is_continuous_and_keeps_the_core() {
        let r = 10.0f32;
        assert!(truncation_window((r * 0.9999).powi(2), r, true) < 1e-6);
        assert_eq!(truncation_window(r * r, r, true), 0.0);
        assert_eq!(truncation_window(0.0, r, true), 1.0);
        assert!(truncation_window(0.25 * r * r, r, true) > 0.85);
        assert_eq!(truncation_window(r * r * 0.999, r, false), 1.0);
    }
}
