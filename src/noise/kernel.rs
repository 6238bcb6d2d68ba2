//! The kernels of the paper's section 2, evaluated at an offset (dx, dy) from the impulse, in
//! pixels. `shaders/noise.wgsl` has the same functions under the same names.

use super::params::{Kernel, Params, Truncation};
use std::f32::consts::PI;

/// The Gaussian is cut where it falls to 5 % of its peak, as in the 2009 reference code.
pub const TRUNCATION_LEVEL: f64 = 0.05;

/// The support radius `r = sqrt(-ln 0.05 / π) / a = 0.97651 / a` (facts file); also the grid's
/// cell size, so a point needs its own cell and the 8 around it.
pub fn support_radius(a: f32) -> f32 {
    ((-TRUNCATION_LEVEL.ln() / std::f64::consts::PI).sqrt() / f64::from(a)) as f32
}

/// The Gabor kernel of eq. 3 without its truncation:
/// `K exp(-π a² d²) cos(2π F0 (dx cos ω + dy sin ω))`.
/// `pi_a2` is π a². The phase is reduced to [0, 1) cycles before the cosine, so that the GPU's
/// cosine, accurate only near [-π, π], sees small arguments.
pub fn gabor_kernel(
    dx: f32,
    dy: f32,
    magnitude: f32,
    pi_a2: f32,
    f0: f32,
    cos_w: f32,
    sin_w: f32,
) -> f32 {
    let d2 = dx * dx + dy * dy;
    let gaussian = magnitude * (-pi_a2 * d2).exp();
    let cycles = f0 * (dx * cos_w + dy * sin_w);
    let phase = cycles - cycles.floor();
    gaussian * (2.0 * PI * phase).cos()
}

/// Lewis' smooth cosine kernel, eq. 1, `h(s) = 1/2 + 1/2 cos(π s)`, scaled so that s = |d| / r.
pub fn cosine_kernel(d2: f32, magnitude: f32, radius: f32) -> f32 {
    let s = d2.sqrt() / radius;
    magnitude * (0.5 + 0.5 * (PI * s).cos())
}

/// The truncation window at squared distance `d2`: the hard 5 % cut, or a Hann window
/// `1/2 + 1/2 cos(π |d| / r)` that reaches 0 at r with zero slope (Blender's choice), so the
/// kernel is C1 and bump maps show no ring.
pub fn truncation_window(d2: f32, radius: f32, smooth: bool) -> f32 {
    if d2 >= radius * radius {
        0.0
    } else if smooth {
        0.5 + 0.5 * (PI * d2.sqrt() / radius).cos()
    } else {
        1.0
    }
}

/// The kernel as the noise evaluates it, derived once from validated [`Params`]; shared by the
/// plane and the surface noise (and their GPU uniforms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelShape {
    pub kernel: Kernel,
    pub truncation: Truncation,
    pub magnitude: f32,
    /// π a², the Gaussian's exponent factor.
    pub pi_a2: f32,
    pub f0: f32,
    pub cos_omega0: f32,
    pub sin_omega0: f32,
    /// r, the support radius (the plane's cell size), in pixels or object units.
    pub radius: f32,
}

impl KernelShape {
    pub fn new(params: &Params) -> Self {
        Self {
            kernel: params.kernel,
            truncation: params.truncation,
            magnitude: params.magnitude,
            pi_a2: PI * params.a * params.a,
            f0: params.f0,
            cos_omega0: params.omega0.cos(),
            sin_omega0: params.omega0.sin(),
            radius: support_radius(params.a),
        }
    }

    pub fn is_smooth(&self) -> bool {
        self.truncation == Truncation::Smooth
    }

    /// One impulse's kernel at offset (dx, dy) with d2 = dx² + dy² < r²: eq. 3 oriented by ω0
    /// (Gabor) or by the impulse's own `orientation` (isotropic), times the truncation window;
    /// or eq. 1 (cosine).
    pub fn kernel_value(&self, dx: f32, dy: f32, d2: f32, orientation: f32) -> f32 {
        let (cos_w, sin_w) = match self.kernel {
            Kernel::Gabor => (self.cos_omega0, self.sin_omega0),
            Kernel::Isotropic => (orientation.cos(), orientation.sin()),
            Kernel::Cosine => return cosine_kernel(d2, self.magnitude, self.radius),
        };
        gabor_kernel(dx, dy, self.magnitude, self.pi_a2, self.f0, cos_w, sin_w)
            * truncation_window(d2, self.radius, self.is_smooth())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radius_is_the_reference_value() {
        assert!((support_radius(0.05) - 19.530).abs() < 1e-3);
        assert!((support_radius(1.0) - 0.97651).abs() < 1e-5);
    }

    #[test]
    fn gaussian_is_five_percent_at_the_radius() {
        let a = 0.05f32;
        let r = support_radius(a);
        let g = gabor_kernel(r, 0.0, 1.0, PI * a * a, 0.0, 1.0, 0.0);
        assert!((g - 0.05).abs() < 1e-5, "{g}");
    }

    #[test]
    fn gabor_oscillates_along_omega() {
        // One period along ω0 = 0 is 1 / F0 pixels: a zero crossing at a quarter period.
        let g = gabor_kernel(4.0, 0.0, 1.0, 0.0, 0.0625, 1.0, 0.0);
        assert!(g.abs() < 1e-6, "{g}");
        let g = gabor_kernel(8.0, 0.0, 1.0, 0.0, 0.0625, 1.0, 0.0);
        assert!((g + 1.0).abs() < 1e-6, "{g}");
    }

    #[test]
    fn cosine_kernel_is_one_at_the_centre_and_zero_at_the_radius() {
        assert_eq!(cosine_kernel(0.0, 2.0, 10.0), 2.0);
        assert!(cosine_kernel(100.0, 2.0, 10.0).abs() < 1e-6);
        assert!((cosine_kernel(25.0, 1.0, 10.0) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn smooth_window_is_continuous_at_the_radius() {
        let r = 10.0f32;
        assert!(truncation_window((r * 0.9999).powi(2), r, true) < 1e-6);
        assert_eq!(truncation_window(r * r, r, true), 0.0);
        assert_eq!(truncation_window(0.0, r, true), 1.0);
        assert_eq!(truncation_window(r * r * 0.999, r, false), 1.0);
    }
}
