//! The solid noise's exact gradient on the surface, for bump maps (issue 20): per sample the
//! analytic gradient of the filtered 3D kernel (solid.rs) at x = p - x_k,
//!
//!   g = K' e^(-xᵀPx) W(|A x|²) e^(i 2π μ'·x),
//!   ∇ Re g = (-2 e Px + K' e^(-xᵀPx) W'(|A x|²) ∇|A x|²) cos φ - Im g · 2π μ'
//!
//! (e = K' e^(-xᵀPx) W the envelope, φ the phase; W' = -(π / 2r²) sin(π d² / r²) for the smooth
//! window, 0 inside the hard cut, which steps to 0 at r instead), or the cosine kernel's
//! ∇h = -K (π/2) (sin(π s) / s) E⁻¹ x, s² = xᵀE⁻¹x (kernel_gradient.rs, in 3D); summed in the
//! value's own loop (`SurfaceNoise::solid_sum`), then projected on the tangent plane:
//! ∇n - (∇n·N) N. shaders/surface_solid.wgsl `solid_term` and `solid_value` (with
//! `want_gradient`) are the twins.

use super::frame::dot;
use super::solid::SolidKernel;
use super::{Fragment, SumGradient, SurfaceGradient, SurfaceNoise};
use crate::noise::kernel_gradient::NoiseSum;
use crate::noise::params::Kernel;
use crate::sampling::Grid;
use std::f32::consts::PI;

/// A term of the solid noise's sum: the complex value alone, or with its real part's gradient.
pub(super) trait SolidTerm: NoiseSum {
    /// The term of value `value`, the gradient `re` computes where the sum keeps it.
    fn term(value: [f32; 2], re: impl FnOnce() -> [f32; 3]) -> Self;
    fn value(&self) -> [f32; 2];
}

impl SolidTerm for [f32; 2] {
    fn term(value: [f32; 2], _: impl FnOnce() -> [f32; 3]) -> Self {
        value
    }

    fn value(&self) -> [f32; 2] {
        *self
    }
}

impl SolidTerm for SumGradient {
    fn term(value: [f32; 2], re: impl FnOnce() -> [f32; 3]) -> Self {
        SumGradient {
            sum: value,
            gradient: re(),
        }
    }

    fn value(&self) -> [f32; 2] {
        self.sum
    }
}

/// What one Gabor term's gradient needs of its value: μ', K' e^(-xᵀPx), the envelope (times the
/// window), cos φ and the weighted imaginary part w e sin φ.
pub(super) struct Wave {
    pub frequency: [f32; 3],
    pub gaussian: f32,
    pub envelope: f32,
    pub cos: f32,
    pub im: f32,
}

/// The cosine kernel's gradient at x, s² = q = xᵀE⁻¹x: -K (π/2) (sin(π s)/s) E⁻¹ x (its limit
/// at s = 0: -K (π²/2) E⁻¹ x); 0 outside s < 1, where the kernel is 0.
pub(super) fn cosine_gradient(kernel: &SolidKernel, x: [f32; 3], q: f32) -> [f32; 3] {
    if q >= 1.0 {
        return [0.0; 3];
    }
    let s = q.sqrt();
    let sinc = if s > 1e-6 { (PI * s).sin() / s } else { PI };
    let slope = -kernel.magnitude * 0.5 * PI * sinc;
    kernel.envelope.times(x).map(|v| slope * v)
}

impl SurfaceNoise {
    /// ∇|A x|²: 2x, or for the 3D eq. 13 (|A x|² = (ω·x)² + (|x|² - (ω·x)²) / aspect²)
    /// 2 (ω·x) ω + 2 (x - (ω·x) ω) / aspect².
    fn solid_frame_distance2_gradient(&self, x: [f32; 3]) -> [f32; 3] {
        if self.shape.kernel != Kernel::Anisotropic {
            return x.map(|v| 2.0 * v);
        }
        let d = self.direction;
        let along = dot(x, d);
        let across = 2.0 / (self.shape.aspect * self.shape.aspect);
        std::array::from_fn(|i| 2.0 * along * d[i] + across * (x[i] - along * d[i]))
    }

    /// The gradient in p of the real part of one Gabor term, w Re g (the module doc).
    pub(super) fn wave_gradient(
        &self,
        kernel: &SolidKernel,
        x: [f32; 3],
        d2: f32,
        weight: f32,
        wave: &Wave,
    ) -> [f32; 3] {
        let px = kernel.envelope.times(x);
        let r2 = self.shape.radius * self.shape.radius;
        // K' e^(-xᵀPx) W'(d²): the window's slope, 0 for the hard cut.
        let window_slope = if self.shape.is_smooth() && d2 < r2 {
            -wave.gaussian * (0.5 * PI / r2) * (PI * d2 / r2).sin()
        } else {
            0.0
        };
        let dd2 = self.solid_frame_distance2_gradient(x);
        std::array::from_fn(|i| {
            let envelope = -2.0 * wave.envelope * px[i] + window_slope * dd2[i];
            weight * envelope * wave.cos - wave.im * 2.0 * PI * wave.frequency[i]
        })
    }

    /// The solid noise at a fragment (the same value, bit for bit, as `solid_value`) and its
    /// gradient on the surface: the 3D gradient without its part along the fragment's normal.
    pub(super) fn solid_gradient(
        &self,
        grid: &Grid,
        f: &Fragment,
        unfiltered: bool,
    ) -> SurfaceGradient {
        let (value, sum) = self.solid_evaluate::<SumGradient>(grid, f, unfiltered);
        SurfaceGradient {
            value,
            gradient: tangent_part(sum.gradient, f.normal),
        }
    }
}

/// v - (v·n) n: v's part in the plane of unit normal n.
pub(super) fn tangent_part(v: [f32; 3], n: [f32; 3]) -> [f32; 3] {
    let along = dot(v, n);
    std::array::from_fn(|i| v[i] - along * n[i])
}
