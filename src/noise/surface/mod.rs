//! Noise on surfaces, three ways, as siblings behind one shape ([`SurfaceNoise::value`] of a
//! [`Fragment`]) that the surface pass calls:
//!
//! - `setup_free`: the paper's method (section 3): the 3D Poisson-disk samples near a point
//!   projected on its tangent plane and filtered there; no parameterization at all;
//! - `solid`: 3D Gabor noise at the point from the same samples (Lagae & Drettakis 2011): no
//!   parameterization either, but a 3D texture the surface cuts;
//! - `uv`: the plane's 2D noise through the mesh's texture coordinates: a parameterization.
//!
//! `frame` holds the tangent frame and footprint they share, `samples` the sampler run and the
//! lookup grid. `shaders/surface.wgsl` dispatches to the same three in surface_setup_free.wgsl,
//! surface_solid.wgsl and surface_uv.wgsl, under the same names; the GPU tests hold each pair to
//! each other.

mod frame;
mod lobes;
mod lookup;
mod samples;
mod setup_free;
mod solid;
mod solid_gradient;
mod sym3;
mod uv;

pub use frame::{
    AXIS_FALLBACK, DIRECTION_FALLBACK, Guide, Orientation, direction_guide, frame_guide,
    guided_axis, line_tensor, mesh_guides, ray_footprint, tangent_frame, tangent_jacobian,
};
pub use lobes::{SurfaceLobes, lobes_variance, sample_lobe_uniform};
pub use lookup::Lookup;
pub use samples::{
    OBJECT_SIZE, SurfaceSamples, sampler_params, sampler_params_for, sampler_params_in_box,
    sampler_params_in_box_for,
};
pub use setup_free::{
    Falloff, MAX_VISITS, VisitStats, density_for, falloff_energy, falloff_weight, surface_variance,
};
pub use solid::{
    MAX_SOLID_VISITS, SolidKernel, sample_direction, solid_cosine_second_moment,
    solid_kernel_energy, solid_variance,
};
pub use sym3::Sym3;
pub use uv::{DISTORTION_MAX, texture_cell, texture_stretch, uv_derivatives};

use super::kernel::KernelShape;
use super::kernel_gradient::NoiseSum;
use super::params::{Method, Output, Params};
use super::plane::PlaneNoise;
use super::stats;
use crate::sampling::Grid;
pub(crate) use frame::{cross, normalize};

/// What a surface method needs of one fragment: its point and unit normal, the mesh's line
/// field there, the screen derivatives of the point (`dpdx`, `dpdy` on the GPU; ray
/// differentials on the CPU), and the texture coordinates with their screen derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fragment {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub guide: Guide,
    /// [dp/dx, dp/dy].
    pub dp: [[f32; 3]; 2],
    pub uv: [f32; 2],
    /// [duv/dx, duv/dy].
    pub duv: [[f32; 2]; 2],
}

impl Fragment {
    /// A fragment at p with unit normal n, a point footprint and no texture coordinates.
    pub fn at(position: [f32; 3], normal: [f32; 3]) -> Self {
        Self {
            position,
            normal,
            ..Self::default()
        }
    }
}

/// The derived constants of the surface noise; the GPU uniform is filled from the same numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceNoise {
    /// The kernel; its radius r is in object units.
    pub shape: KernelShape,
    pub falloff: Falloff,
    /// The global direction the tangent frame is built from (unit length); the solid kernels'
    /// ω.
    pub direction: [f32; 3],
    /// What the frame follows: the direction, or a line field of the mesh.
    pub orientation: Orientation,
    pub output: Output,
    /// How the noise is put on the surface.
    pub method: Method,
    /// The plane's impulse grid (`method = uv`): Knuth's threshold and the seed.
    pub exp_neg_mean: f32,
    pub seed: u32,
    /// Noise pixels per texture unit (`method = uv`), resolved for the mesh shown.
    pub uv_scale: f32,
    /// How the sample-based methods walk the grid.
    pub lookup: Lookup,
    /// The table of lobes (one: the sliders' lobe alone); the setup-free and texture methods
    /// draw them all, the solid noise the first.
    pub lobes: SurfaceLobes,
    /// The bump map's height (`Params::bump`; the surface pass's slope is bump / σ) and the
    /// view-frame light (`Params::light`, noise/bump.rs `view_light_to_world`).
    pub bump: f32,
    pub light: [f32; 3],
}

/// One point's noise: the complex sum, the samples counted toward the cap, the filtered kernel's
/// contrast (it scales the phasor output), and the local frequency the method puts there over F0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceValue {
    pub sum: [f32; 2],
    pub visits: u32,
    pub contrast: f32,
    pub distortion: f32,
}

impl SurfaceValue {
    /// The value an output shows (`output_value`; the distortion is the method's own).
    pub fn output(&self, output: Output) -> f32 {
        if output == Output::Distortion {
            return self.distortion;
        }
        super::plane::output_value(self.sum, output, self.contrast)
    }
}

/// One point's noise and the gradient of its real part in object space, tangent to the surface
/// (bump mapping, noise/bump.rs): `value` is [`SurfaceNoise::value`]'s, bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceGradient {
    pub value: SurfaceValue,
    pub gradient: [f32; 3],
}

/// A term of a surface method's sum with the gradient of its real part in object space: what
/// the methods' loops add up (as `[f32; 2]` for the value alone) when a bump needs the gradient.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct SumGradient {
    pub sum: [f32; 2],
    pub gradient: [f32; 3],
}

impl NoiseSum for SumGradient {
    fn plus(self, other: Self) -> Self {
        let g = (self.gradient, other.gradient);
        SumGradient {
            sum: self.sum.plus(other.sum),
            gradient: [g.0[0] + g.1[0], g.0[1] + g.1[1], g.0[2] + g.1[2]],
        }
    }

    fn weighted(self, weight: f32) -> Self {
        SumGradient {
            sum: self.sum.weighted(weight),
            gradient: self.gradient.map(|x| weight * x),
        }
    }
}

impl SurfaceNoise {
    pub fn new(params: &Params, falloff: Falloff, direction: [f32; 3]) -> Self {
        let plane = PlaneNoise::new(params);
        Self {
            shape: KernelShape::new(params),
            falloff,
            direction: normalize(direction),
            orientation: Orientation::Direction,
            output: params.output,
            method: params.method,
            exp_neg_mean: plane.exp_neg_mean,
            seed: plane.seed,
            uv_scale: params.uv_scale.unwrap_or(1.0),
            lookup: Lookup::Rows,
            lobes: SurfaceLobes::new(params, falloff),
            bump: params.bump,
            light: params.light,
        }
    }

    pub fn with_orientation(self, orientation: Orientation) -> Self {
        Self {
            orientation,
            ..self
        }
    }

    pub fn with_method(self, method: Method) -> Self {
        Self { method, ..self }
    }

    pub fn with_uv_scale(self, uv_scale: f32) -> Self {
        Self { uv_scale, ..self }
    }

    /// The lookup's walk (the benchmarks compare the two).
    pub fn with_lookup(self, lookup: Lookup) -> Self {
        Self { lookup, ..self }
    }

    /// The plane noise the texture-coordinate method reads.
    pub fn plane(&self) -> PlaneNoise {
        PlaneNoise {
            shape: self.shape,
            exp_neg_mean: self.exp_neg_mean,
            seed: self.seed,
            output: self.output,
            lobes: crate::noise::plane_lobes::PlaneLobes::single(self.shape),
            light: crate::noise::plane_light::PlaneLight::NONE,
        }
    }

    /// The frame (t, b) at normal n where the mesh's line field is `vertex_guide` (interpolated;
    /// ignored when the frame follows the direction).
    pub fn frame(&self, n: [f32; 3], vertex_guide: &Guide) -> ([f32; 3], [f32; 3]) {
        let guide = frame_guide(
            self.orientation,
            vertex_guide,
            &direction_guide(self.direction),
        );
        let t = guided_axis(n, &guide, self.direction);
        (t, cross(n, t))
    }

    /// The noise at a fragment by the method (`unfiltered`: the left half of a compare view).
    /// Setup-free and solid read `grid` (counting at most [`MAX_VISITS`], [`MAX_SOLID_VISITS`]
    /// samples: reaching it means the cap cut the sum); uv reads the plane's impulses.
    pub fn value(&self, grid: &Grid, f: &Fragment, unfiltered: bool) -> SurfaceValue {
        let lobes = self.lobes.is_mixture();
        match self.method {
            Method::SetupFree if lobes => self.setup_free_lobes_value(grid, f, unfiltered),
            Method::SetupFree => self.setup_free_value(grid, f, unfiltered),
            Method::Solid => self.solid_value(grid, f, unfiltered),
            Method::Uv if lobes => self.uv_lobes_value(f, unfiltered),
            Method::Uv => self.uv_value(f, unfiltered),
        }
    }

    /// The noise at a fragment and its gradient for bump mapping, by the method as [`Self::value`]
    /// (whose value it gives, bit for bit).
    pub fn gradient(&self, grid: &Grid, f: &Fragment, unfiltered: bool) -> SurfaceGradient {
        let lobes = self.lobes.is_mixture();
        match self.method {
            Method::SetupFree if lobes => self.setup_free_lobes_gradient(grid, f, unfiltered),
            Method::SetupFree => self.setup_free_gradient(grid, f, unfiltered),
            Method::Solid => self.solid_gradient(grid, f, unfiltered),
            Method::Uv if lobes => self.uv_lobes_gradient(f, unfiltered),
            Method::Uv => self.uv_gradient(f, unfiltered),
        }
    }

    /// The noise at p with normal n (unit) and screen derivatives `dp`; the frame follows the
    /// direction.
    pub fn surface_noise(
        &self,
        grid: &Grid,
        p: [f32; 3],
        n: [f32; 3],
        dp: [[f32; 3]; 2],
        unfiltered: bool,
    ) -> SurfaceValue {
        self.surface_noise_guided(grid, p, n, &[0.0; 6], dp, unfiltered)
    }

    /// The same where the mesh's line field is `vertex_guide`.
    pub fn surface_noise_guided(
        &self,
        grid: &Grid,
        p: [f32; 3],
        n: [f32; 3],
        vertex_guide: &Guide,
        dp: [[f32; 3]; 2],
        unfiltered: bool,
    ) -> SurfaceValue {
        let f = Fragment {
            guide: *vertex_guide,
            dp,
            ..Fragment::at(p, n)
        };
        self.value(grid, &f, unfiltered)
    }
}

/// `uv_scale` as the noise uses it on a mesh: the one set, else the mesh's own
/// (`Mesh::texture_scale`), else 1.
pub fn resolved_uv_scale(params: &Params, mesh_scale: Option<f32>) -> f32 {
    params.uv_scale.or(mesh_scale).unwrap_or(1.0)
}

/// σ² of the noise `method` puts on a surface for samples of density λ3: the setup-free noise's
/// (`surface_variance`, with several lobes `lobes_variance`), the solid noise's
/// (`solid_variance`), or the plane's (uv, every lobe). The solid noise draws a table's first
/// lobe (the sliders'), so σ is its alone.
pub fn method_variance(params: &Params, method: Method, falloff: Falloff, density: f64) -> f64 {
    let first_lobe = Params {
        lobes: Default::default(),
        ..params.clone()
    };
    match method {
        Method::SetupFree if params.lobes.is_mixture() => lobes_variance(params, falloff, density),
        Method::SetupFree => surface_variance(params, falloff, density),
        Method::Solid => solid_variance(&first_lobe, density),
        Method::Uv => stats::variance_truncated(params),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use frame::dot;

    #[test]
    fn a_line_field_is_followed_whatever_the_sign_of_its_corners() {
        let noise = SurfaceNoise::new(&Params::default(), Falloff::Gaussian, [0.0, 1.0, 0.0])
            .with_orientation(Orientation::Curvature);
        let n = [0.0, 0.0, 1.0];
        let line = normalize([1.0, 1.0, 0.0]);
        // Two corners with opposite signs interpolate to the same tensor.
        let (a, b) = (line_tensor(line, 1.0), line_tensor(line.map(|x| -x), 1.0));
        let mid: Guide = std::array::from_fn(|i| 0.5 * (a[i] + b[i]));
        let (t, _) = noise.frame(n, &mid);
        assert!(dot(t, line).abs() > 0.9999, "{t:?}");
        // Where the field fades (an umbilic) the direction takes over.
        let (t, _) = noise.frame(n, &[0.0; 6]);
        assert!(dot(t, [0.0, 1.0, 0.0]) > 0.9999, "{t:?}");
    }
}
