//! What the noise should be, analytically: its variance and its power spectrum
//! (Lagae et al. 2009, section 3.4; numbers in the facts file).

use super::kernel::{KernelShape, Sym2, support_radius};
use super::lobes::Mixture;
use super::params::{Filtering, Kernel, Params};
use super::plane::impulse_density;
use std::f64::consts::PI;

/// E[w²] for weights uniform in [-1, 1].
pub const WEIGHT_SECOND_MOMENT: f64 = 1.0 / 3.0;

/// The variance of the noise as the 2009 paper gives it, for the kernel without truncation:
/// `σ² = λ E[w²] K² / (4 a²) (1 + exp(-2π F0² / a²))` for both Gabor kernels (∫g² does not depend
/// on ω0); for the cosine kernel `λ E[w²] ∫h² = λ E[w²] K² r² (3π/8 - 2/π)`.
/// eq. 13: ∫g² = K² π √|C| / 2 (1 + exp(-4π² μᵀ C μ)) with √|C| = aspect / (2π a²) and
/// μᵀ C μ = F0² / (2π a²) (μ lies along the envelope's short axis), so ∫g² is `aspect` times
/// eq. 3's while λ = N / (π r² aspect) is `aspect` times smaller: σ does not depend on the aspect.
/// Several lobes: Σ p_i σ_i² (noise/lobes.rs derives it).
pub fn variance_formula(params: &Params) -> f64 {
    mixed(params, variance_formula_one)
}

/// Σ p_i f(lobe i) over the table's lobes (`params` itself for one lobe).
fn mixed(params: &Params, f: impl Fn(&Params) -> f64) -> f64 {
    Mixture::new(params)
        .lobes
        .iter()
        .map(|(p, lobe)| p * f(lobe))
        .sum()
}

fn variance_formula_one(params: &Params) -> f64 {
    let lambda = f64::from(impulse_density(params));
    let k = f64::from(params.magnitude);
    let a = f64::from(params.a);
    let f0 = f64::from(params.f0);
    let aspect = f64::from(params.effective_aspect());
    let energy = match params.kernel {
        Kernel::Gabor | Kernel::Isotropic | Kernel::Anisotropic => {
            let sqrt_det = aspect / (2.0 * PI * a * a);
            let mu_c_mu = f0 * f0 / (2.0 * PI * a * a);
            k * k * PI * sqrt_det / 2.0 * (1.0 + (-4.0 * PI * PI * mu_c_mu).exp())
        }
        Kernel::Cosine => {
            let r = f64::from(support_radius(params.a));
            k * k * r * r * (3.0 * PI / 8.0 - 2.0 / PI)
        }
    };
    lambda * WEIGHT_SECOND_MOMENT * energy
}

/// ∫ g² over the plane for the kernel as evaluated, truncation included, by polar quadrature
/// over the support disk of the kernel's frame (the integrand is smooth inside it), times
/// |A⁻¹| = aspect for the plane's own coordinates.
pub fn kernel_energy(params: &Params) -> f64 {
    let shape = KernelShape::new(&Params {
        filtering: Filtering::None,
        ..params.clone()
    });
    let fk = shape.filter(Sym2::ZERO);
    let r = shape.radius;
    let (n_rho, n_theta) = (256, 256);
    let mut sum = 0.0;
    for i in 0..n_rho {
        let rho = (i as f64 + 0.5) / n_rho as f64 * f64::from(r);
        let mut ring = 0.0;
        for t in 0..n_theta {
            let theta = (t as f64 + 0.5) / n_theta as f64 * 2.0 * PI;
            let (dx, dy) = ((rho * theta.cos()) as f32, (rho * theta.sin()) as f32);
            let d2 = dx * dx + dy * dy;
            let g = shape.kernel_value(&fk, dx, dy, d2, params.omega0)[0];
            ring += f64::from(g) * f64::from(g);
        }
        sum += ring / n_theta as f64 * 2.0 * PI * rho;
    }
    sum * f64::from(r) / n_rho as f64 * f64::from(shape.aspect)
}

/// σ² of the noise as rendered: `λ E[w²] ∫g²` with the truncated kernel. The display maps
/// `0.5 + 0.5 n / (3σ)` with this σ.
pub fn variance_truncated(params: &Params) -> f64 {
    mixed(params, |p| {
        f64::from(impulse_density(p)) * WEIGHT_SECOND_MOMENT * kernel_energy(p)
    })
}

/// σ' of the noise filtered by the footprint S (closed form, the untruncated kernel):
/// the 2009 σ times the filtered kernel's contrast σ'/σ; for several lobes √(Σ p_i σ_i'²).
pub fn filtered_sigma(params: &Params, footprint: Sym2) -> f64 {
    mixed(params, |p| {
        let contrast = f64::from(KernelShape::new(p).filter(footprint).contrast);
        variance_formula_one(p) * contrast * contrast
    })
    .sqrt()
}

/// The analytic power spectrum at frequency (fx, fy), cycles per pixel, of the noise filtered by
/// the footprint S (S = 0: unfiltered): `λ E[w²] |G(f)|² exp(-4π² fᵀ S f)` with, for a Gaussian
/// envelope of covariance C (C = I/(2π a²) for eq. 3, R diag(σu², aspect² σu²) Rᵀ for eq. 13),
/// `G(f) = K π √|C| [exp(-2π² (f-μ)ᵀC(f-μ)) + exp(-2π² (f+μ)ᵀC(f+μ))]`, which is
/// `K / (2a²) [exp(-π|f - μ|²/a²) + exp(-π|f + μ|²/a²)]` for eq. 3. The footprint's Gaussian
/// multiplies G by exp(-2π² fᵀ S f). For the isotropic kernel it is averaged over ω (a ring of
/// radius F0), for the cosine kernel it is not given (None). Several lobes: Σ p_i S_i(f).
pub fn power_spectrum(params: &Params, fx: f64, fy: f64, footprint: Sym2) -> Option<f64> {
    if params.kernel == Kernel::Cosine {
        return None;
    }
    Some(mixed(params, |p| {
        power_spectrum_one(p, fx, fy, footprint).unwrap_or(0.0)
    }))
}

fn power_spectrum_one(params: &Params, fx: f64, fy: f64, footprint: Sym2) -> Option<f64> {
    let lambda = f64::from(impulse_density(params));
    let k = f64::from(params.magnitude);
    let a = f64::from(params.a);
    let f0 = f64::from(params.f0);
    let aspect = f64::from(params.effective_aspect());
    let su2 = 1.0 / (2.0 * PI * a * a);
    let lobes = |w: f64| {
        let (c, s) = (w.cos(), w.sin());
        let (mx, my) = (f0 * c, f0 * s);
        // fᵀ C f with C = R diag(σu², aspect² σu²) Rᵀ, R the rotation by ω0.
        let form = |x: f64, y: f64| {
            let along = x * c + y * s;
            let across = -x * s + y * c;
            su2 * (along * along + aspect * aspect * across * across)
        };
        let g = k * 2.0 * PI * su2 * aspect / 2.0
            * ((-2.0 * PI * PI * form(fx - mx, fy - my)).exp()
                + (-2.0 * PI * PI * form(fx + mx, fy + my)).exp());
        g * g
    };
    let g2 = match params.kernel {
        Kernel::Gabor | Kernel::Anisotropic => lobes(f64::from(params.omega0)),
        Kernel::Isotropic => (0..64).map(|i| lobes(i as f64 / 64.0 * PI)).sum::<f64>() / 64.0,
        Kernel::Cosine => return None,
    };
    let s = footprint;
    let f_s_f =
        f64::from(s.xx) * fx * fx + 2.0 * f64::from(s.xy) * fx * fy + f64::from(s.yy) * fy * fy;
    Some(lambda * WEIGHT_SECOND_MOMENT * g2 * (-4.0 * PI * PI * f_s_f).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anisotropic_variance_does_not_depend_on_the_aspect() {
        let base = Params {
            kernel: Kernel::Anisotropic,
            ..Params::default()
        };
        let v1 = variance_formula(&base);
        assert!((v1 - variance_formula(&Params::default())).abs() < 1e-9);
        for aspect in [0.1, 0.5, 4.0, 10.0] {
            let p = Params {
                aspect,
                ..base.clone()
            };
            assert!((variance_formula(&p) / v1 - 1.0).abs() < 1e-6);
            assert!((variance_truncated(&p) / variance_truncated(&base) - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn reference_demo_variance() {
        let p = Params::default();
        let v = variance_formula(&p);
        assert!((v - 1.7804).abs() < 5e-4, "{v}");
        assert!((v.sqrt() * 3.0 - 4.003).abs() < 1e-3);
        // ∫g² = 100.005 for the untruncated kernel; the 5 % cut keeps 1 - 0.05² of it.
        let e = kernel_energy(&p);
        assert!((e - 100.005 * (1.0 - 0.05f64.powi(2))).abs() < 0.2, "{e}");
        // The smooth window keeps 83 % of the energy (the Hann window in |d| kept 53 %).
        let smooth = kernel_energy(&Params {
            truncation: crate::noise::Truncation::Smooth,
            ..p.clone()
        });
        assert!((smooth / e - 0.83).abs() < 0.02, "{}", smooth / e);
    }

    #[test]
    fn cosine_energy_matches_its_closed_form() {
        let p = Params {
            kernel: Kernel::Cosine,
            ..Params::default()
        };
        let ratio = variance_truncated(&p) / variance_formula(&p);
        assert!((ratio - 1.0).abs() < 1e-3, "{ratio}");
    }

    #[test]
    fn spectrum_peaks_at_the_principal_frequency() {
        let p = Params {
            a: 0.02,
            ..Params::default()
        };
        let (c, s) = (
            p.omega0.cos() as f64 * 0.0625,
            p.omega0.sin() as f64 * 0.0625,
        );
        let none = Sym2::ZERO;
        let at_peak = power_spectrum(&p, c, s, none).unwrap();
        assert!(at_peak > power_spectrum(&p, c * 1.1, s * 1.1, none).unwrap());
        assert!(at_peak > 100.0 * power_spectrum(&p, 0.0, 0.0, none).unwrap());
    }
}
