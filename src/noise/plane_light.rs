//! The plane lit as a bump map (issue 20): what the plane pass's `PlaneView` carries for it
//! (shaders/plane.wgsl `shade_lit`), and the CPU twin of its pixels. The slope is bump / σ per
//! noise pixel, σ the noise's as drawn (`stats::variance_truncated`, the display's σ).

use super::bump::{AMBIENT, plane_shading};
use super::colormap::{Colormap, display_output};
use super::params::{Output, Params};
use super::stats;

/// The bump's slope and the light, for the plane seen face on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneLight {
    /// bump / σ per noise pixel (0: no bump).
    pub slope: f32,
    /// The unit light in the view's frame (x right, y up the screen, z toward the viewer).
    pub light: [f32; 3],
    /// 1 over the flat plane's light, AMBIENT + (1 - AMBIENT) max(0, l̂_z): the unbumped plane
    /// keeps its colours, and the bump shows as light and shade about them.
    pub flat: f32,
}

impl PlaneLight {
    /// No bump, the light from the viewer: for the plane noise that surfaces put on themselves
    /// (the surface pass lights them, shaders/surface.wgsl).
    pub const NONE: PlaneLight = PlaneLight {
        slope: 0.0,
        light: [0.0, 0.0, 1.0],
        flat: 1.0,
    };

    pub fn new(params: &Params) -> Self {
        let light = params.light_direction();
        // σ is an integral: made only where there is a bump.
        let slope = if params.bump > 0.0 {
            (f64::from(params.bump) / stats::variance_truncated(params).sqrt()) as f32
        } else {
            0.0
        };
        Self {
            slope,
            light,
            flat: 1.0 / (AMBIENT + (1.0 - AMBIENT) * light[2].max(0.0)),
        }
    }

    /// Whether a pixel needs the noise's gradient (the shader's `wants_gradient`).
    pub fn wants_gradient(&self, output: Output) -> bool {
        self.slope > 0.0 || output == Output::Shading
    }

    /// Lambert's term of the bumped normal at a pixel whose noise has the real part's gradient
    /// `gradient` (the plane's x, noise pixels).
    pub fn lambert(&self, gradient: [f32; 2]) -> f32 {
        plane_shading(gradient, self.slope, self.light)
    }

    /// A pixel's colour (sRGB-encoded, as the colour target holds it): the shading in grey, or
    /// the colour-mapped output `n` lit by Lambert plus ambient over the flat plane's light.
    pub fn colour(
        &self,
        colormap: Colormap,
        output: Output,
        n: f32,
        lambert: f32,
        three_sigma: f32,
    ) -> [u8; 3] {
        let grey = |t: f32| (t.clamp(0.0, 1.0) * 255.0).round() as u8;
        if output == Output::Shading {
            return [grey(lambert); 3];
        }
        let albedo = colormap.map(display_output(n, output, three_sigma));
        let light = (AMBIENT + (1.0 - AMBIENT) * lambert) * self.flat;
        albedo.map(|c| grey(linear_to_srgb(srgb_to_linear(f32::from(c) / 255.0) * light)))
    }
}

/// The sRGB transfer function and its inverse (colormap.wgsl's twins).
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flat_plane_keeps_its_colours_and_a_bump_has_a_slope() {
        let p = Params::default();
        let light = PlaneLight::new(&p);
        assert_eq!(light.slope, 0.0);
        assert!(!light.wants_gradient(Output::Noise) && light.wants_gradient(Output::Shading));
        let lz = light.light[2];
        let flat = light.lambert([0.0, 0.0]);
        assert!((flat - lz).abs() < 1e-6, "{flat} {lz}");
        let c = light.colour(Colormap::Viridis, Output::Noise, 0.3, flat, 3.0);
        let unlit = Colormap::Viridis.map(display_output(0.3, Output::Noise, 3.0));
        for (a, b) in c.iter().zip(unlit) {
            assert!(a.abs_diff(b) <= 1, "{c:?} {unlit:?}");
        }
        let bumped = PlaneLight::new(&Params {
            bump: 2.0,
            ..p.clone()
        });
        let sigma = stats::variance_truncated(&p).sqrt();
        assert!((f64::from(bumped.slope) - 2.0 / sigma).abs() < 1e-5 * bumped.slope as f64);
        for x in [0.0, 0.2, 0.5, 0.9, 1.0] {
            assert!((linear_to_srgb(srgb_to_linear(x)) - x).abs() < 1e-6, "{x}");
        }
    }
}
