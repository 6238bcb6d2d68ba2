//! What the noise should be, analytically: its variance and its power spectrum
//! (Lagae et al. 2009, section 3.4; numbers in the facts file).

use super::kernel::{cosine_kernel, gabor_kernel, support_radius, truncation_window};
use super::params::{Kernel, Params, Truncation};
use super::plane::impulse_density;
use std::f64::consts::PI;

/// E[w²] for weights uniform in [-1, 1].
pub const WEIGHT_SECOND_MOMENT: f64 = 1.0 / 3.0;

/// The variance of the noise as the 2009 paper gives it, for the kernel without truncation:
/// `σ² = λ E[w²] K² / (4 a²) (1 + exp(-2π F0² / a²))` for both Gabor kernels (∫g² does not depend
/// on ω0); for the cosine kernel `λ E[w²] ∫h² = λ E[w²] K² r² (3π/8 - 2/π)`.
pub fn variance_formula(params: &Params) -> f64 {
    let lambda = f64::from(impulse_density(params));
    let k = f64::from(params.magnitude);
    let a = f64::from(params.a);
    let f0 = f64::from(params.f0);
    let energy = match params.kernel {
        Kernel::Gabor | Kernel::Isotropic => {
            k * k / (4.0 * a * a) * (1.0 + (-2.0 * PI * f0 * f0 / (a * a)).exp())
        }
        Kernel::Cosine => {
            let r = f64::from(support_radius(params.a));
            k * k * r * r * (3.0 * PI / 8.0 - 2.0 / PI)
        }
    };
    lambda * WEIGHT_SECOND_MOMENT * energy
}

/// ∫ g² over the plane for the kernel as evaluated, truncation included, by polar quadrature
/// over the support disk (the integrand is smooth inside it).
pub fn kernel_energy(params: &Params) -> f64 {
    let r = support_radius(params.a);
    let (n_rho, n_theta) = (256, 256);
    let pi_a2 = std::f32::consts::PI * params.a * params.a;
    let (c, s) = (params.omega0.cos(), params.omega0.sin());
    let smooth = params.truncation == Truncation::Smooth;
    let mut sum = 0.0;
    for i in 0..n_rho {
        let rho = (i as f64 + 0.5) / n_rho as f64 * f64::from(r);
        let mut ring = 0.0;
        for t in 0..n_theta {
            let theta = (t as f64 + 0.5) / n_theta as f64 * 2.0 * PI;
            let (dx, dy) = ((rho * theta.cos()) as f32, (rho * theta.sin()) as f32);
            let d2 = dx * dx + dy * dy;
            let g = match params.kernel {
                Kernel::Gabor | Kernel::Isotropic => {
                    gabor_kernel(dx, dy, params.magnitude, pi_a2, params.f0, c, s)
                        * truncation_window(d2, r, smooth)
                }
                Kernel::Cosine => cosine_kernel(d2, params.magnitude, r),
            };
            ring += f64::from(g) * f64::from(g);
        }
        sum += ring / n_theta as f64 * 2.0 * PI * rho;
    }
    sum * f64::from(r) / n_rho as f64
}

/// σ² of the noise as rendered: `λ E[w²] ∫g²` with the truncated kernel. The display maps
/// `0.5 + 0.5 n / (3σ)` with this σ.
pub fn variance_truncated(params: &Params) -> f64 {
    f64::from(impulse_density(params)) * WEIGHT_SECOND_MOMENT * kernel_energy(params)
}

/// The analytic power spectrum at frequency (fx, fy), cycles per pixel:
/// `λ E[w²] |G(f)|²` with `G(f) = K / (2a²) [exp(-π|f - F0 ω|²/a²) + exp(-π|f + F0 ω|²/a²)]`.
/// For the isotropic kernel it is averaged over ω (a ring of radius F0), for the cosine kernel it
/// is not given (None).
pub fn power_spectrum(params: &Params, fx: f64, fy: f64) -> Option<f64> {
    let lambda = f64::from(impulse_density(params));
    let k = f64::from(params.magnitude);
    let a = f64::from(params.a);
    let f0 = f64::from(params.f0);
    let lobes = |w: f64| {
        let (cx, cy) = (f0 * w.cos(), f0 * w.sin());
        let g = k / (2.0 * a * a)
            * ((-PI * ((fx - cx).powi(2) + (fy - cy).powi(2)) / (a * a)).exp()
                + (-PI * ((fx + cx).powi(2) + (fy + cy).powi(2)) / (a * a)).exp());
        g * g
    };
    let g2 = match params.kernel {
        Kernel::Gabor => lobes(f64::from(params.omega0)),
        Kernel::Isotropic => (0..64).map(|i| lobes(i as f64 / 64.0 * PI)).sum::<f64>() / 64.0,
        Kernel::Cosine => return None,
    };
    Some(lambda * WEIGHT_SECOND_MOMENT * g2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_demo_variance() {
        let p = Params::default();
        let v = variance_formula(&p);
        assert!((v - 1.7804).abs() < 5e-4, "{v}");
        assert!((v.sqrt() * 3.0 - 4.003).abs() < 1e-3);
        // ∫g² = 100.005 for the untruncated kernel; the 5 % cut keeps 1 - 0.05² of it.
        let e = kernel_energy(&p);
        assert!((e - 100.005 * (1.0 - 0.05f64.powi(2))).abs() < 0.2, "{e}");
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
        let at_peak = power_spectrum(&p, c, s).unwrap();
        assert!(at_peak > power_spectrum(&p, c * 1.1, s * 1.1).unwrap());
        assert!(at_peak > 100.0 * power_spectrum(&p, 0.0, 0.0).unwrap());
    }
}
