//! The exact gradient of the kernels of kernel.rs, filtered or not, for bump maps (issue 20):
//! the same value as `KernelShape::kernel_value`, from the same operations, and the gradient of
//! its real and imaginary parts in the kernel's frame, with no finite differences.

use super::kernel::{
    FilteredKernel, KernelShape, cosine_kernel, envelope_exponent, reduced_phase, truncation_window,
};
use super::params::Kernel;
use std::f32::consts::PI;

/// A complex kernel value and the gradients of its real and imaginary parts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KernelGradient {
    pub value: [f32; 2],
    /// ∂re/∂y and ∂im/∂y, in the kernel's frame.
    pub re: [f32; 2],
    pub im: [f32; 2],
}

impl KernelGradient {
    /// The gradients taken from the kernel's frame y = A x to x: ∇ₓ = Aᵀ ∇_y = A ∇_y (A is
    /// symmetric, `KernelShape::to_kernel_frame`).
    pub fn to_plane(self, shape: &KernelShape) -> Self {
        let back = |v: [f32; 2]| {
            let (x, y) = shape.to_kernel_frame(v[0], v[1]);
            [x, y]
        };
        KernelGradient {
            value: self.value,
            re: back(self.re),
            im: back(self.im),
        }
    }
}

/// A sum the noise loops add up term by term, w_i g(x - x_i): the complex value, or the value
/// with its gradient. One loop serves both, so the gradient's noise is the value's, bit for bit.
pub trait NoiseSum: Copy + Default {
    fn plus(self, other: Self) -> Self;
    /// The term times an impulse's weight.
    fn weighted(self, weight: f32) -> Self;
}

impl NoiseSum for [f32; 2] {
    fn plus(self, other: Self) -> Self {
        [self[0] + other[0], self[1] + other[1]]
    }

    fn weighted(self, weight: f32) -> Self {
        [weight * self[0], weight * self[1]]
    }
}

impl NoiseSum for KernelGradient {
    fn plus(self, other: Self) -> Self {
        KernelGradient {
            value: self.value.plus(other.value),
            re: self.re.plus(other.re),
            im: self.im.plus(other.im),
        }
    }

    fn weighted(self, weight: f32) -> Self {
        KernelGradient {
            value: self.value.weighted(weight),
            re: self.re.weighted(weight),
            im: self.im.weighted(weight),
        }
    }
}

impl KernelShape {
    /// [`KernelShape::kernel_value`] (the same value, the same operations) and its exact gradient
    /// in y, for bump maps. For g = K' e^(-yᵀPy) w(d²) e^(i 2π μ'·y):
    ///   ∇g = g (-2 P y + i 2π μ') + K' e^(-yᵀPy) e^(i 2π μ'·y) ∇w,
    /// ∇w = -(π/r²) sin(π d²/r²) y for the smooth window and 0 inside the hard cut (which jumps
    /// to 0 at r instead). For the cosine kernel h = K (½ + ½ cos(π s)), s² = yᵀEy:
    /// ∇h = -K (π/2) (sin(π s)/s) E y, whose limit at s = 0 is -K (π²/2) E y.
    pub fn kernel_gradient(
        &self,
        fk: &FilteredKernel,
        dx: f32,
        dy: f32,
        d2: f32,
        orientation: f32,
    ) -> KernelGradient {
        let [pxx, pxy, pyy] = fk.envelope;
        let py = [pxx * dx + pxy * dy, pxy * dx + pyy * dy];
        let q = envelope_exponent(fk, dx, dy);
        if self.kernel == Kernel::Cosine {
            if q >= 1.0 {
                return KernelGradient::default();
            }
            let s = q.sqrt();
            let sinc = if s > 1e-6 { (PI * s).sin() / s } else { PI };
            let slope = -fk.magnitude * 0.5 * PI * sinc;
            return KernelGradient {
                value: [cosine_kernel(q, fk.magnitude), 0.0],
                re: [slope * py[0], slope * py[1]],
                im: [0.0, 0.0],
            };
        }
        let (frequency, magnitude) = self.impulse_wave(fk, orientation);
        let gaussian = magnitude * (-q).exp();
        let envelope = gaussian * truncation_window(d2, self.radius, self.is_smooth());
        let angle = reduced_phase(frequency, dx, dy);
        let (cos, sin) = (angle.cos(), angle.sin());
        let value = [envelope * cos, envelope * sin];
        // ∇ of the envelope (the Gaussian's and the window's), then the wave's i 2π μ'.
        let r2 = self.radius * self.radius;
        let window_slope = if self.is_smooth() && d2 < r2 {
            -gaussian * (PI / r2) * (PI * d2 / r2).sin()
        } else {
            0.0
        };
        let grad_envelope = [
            -2.0 * envelope * py[0] + window_slope * dx,
            -2.0 * envelope * py[1] + window_slope * dy,
        ];
        let wave = [2.0 * PI * frequency[0], 2.0 * PI * frequency[1]];
        KernelGradient {
            value,
            re: [
                grad_envelope[0] * cos - value[1] * wave[0],
                grad_envelope[1] * cos - value[1] * wave[1],
            ],
            im: [
                grad_envelope[0] * sin + value[0] * wave[0],
                grad_envelope[1] * sin + value[0] * wave[1],
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::kernel::Sym2;
    use crate::noise::params::{Params, Truncation};

    fn shape(params: &Params) -> KernelShape {
        KernelShape::new(params)
    }

    /// The analytic gradient against central differences of `kernel_value`, for every kernel
    /// and truncation, filtered and not, at points over the support (not across the hard cut's
    /// step at r).
    #[test]
    fn the_kernel_gradient_is_the_derivative_of_the_kernel() {
        for kernel in Kernel::ALL {
            for truncation in Truncation::ALL {
                for footprint in [0.0, 9.0] {
                    let p = Params {
                        kernel,
                        truncation,
                        aspect: 3.0,
                        ..Params::default()
                    };
                    let k = shape(&p);
                    let fk = k.filter(Sym2::scalar(footprint));
                    let value = |x: f32, y: f32| k.kernel_value(&fk, x, y, x * x + y * y, 0.7);
                    let h = 2e-3 * k.radius;
                    let (mut worst, mut energy, mut n) = (0.0f32, 0.0f32, 0);
                    for i in 0..400 {
                        let angle = i as f32 * 2.399_963; // the golden angle
                        let rho = 0.97 * k.radius * ((i as f32 + 0.5) / 400.0).sqrt();
                        let (x, y) = (rho * angle.cos(), rho * angle.sin());
                        let g = k.kernel_gradient(&fk, x, y, x * x + y * y, 0.7);
                        assert_eq!(g.value, value(x, y));
                        if rho + h >= k.radius {
                            continue;
                        }
                        for (part, analytic) in [(0, g.re), (1, g.im)] {
                            let ddx = (value(x + h, y)[part] - value(x - h, y)[part]) / (2.0 * h);
                            let ddy = (value(x, y + h)[part] - value(x, y - h)[part]) / (2.0 * h);
                            worst = worst.max((ddx - analytic[0]).abs());
                            worst = worst.max((ddy - analytic[1]).abs());
                            energy += analytic[0] * analytic[0] + analytic[1] * analytic[1];
                            n += 2;
                        }
                    }
                    let rms = (energy / n as f32).sqrt();
                    // Central differences err by h² f‴ / 6, about (2π F0 h)² / 6 = 4e-5 of the
                    // slope, and f32 rounding by about 1e-7 / h.
                    eprintln!(
                        "{kernel:?} {truncation:?} S = {footprint}: worst {:.1e} of the rms",
                        worst / rms
                    );
                    assert!(
                        worst < 1e-3 * rms && rms > 0.0,
                        "{kernel:?} {truncation:?} S = {footprint}: worst {worst:e}, rms {rms:e}"
                    );
                }
            }
        }
    }
}
