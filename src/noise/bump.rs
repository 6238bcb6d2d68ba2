//! Bump mapping (issue 20): the noise as a height field h = bump · n / σ along the normal, and
//! the normal tilted by its exact gradient, N' = normalize(N - (bump / σ) ∇n), lit by Lambert's
//! law. The gradient comes from the kernels' analytic gradients in the noise's own loop
//! (`PlaneNoise::pixel_gradient`; on surfaces `SurfaceNoise::gradient`, in object space and
//! tangent to the surface), filtered as the noise is, so a zoomed-out bump flattens instead of
//! aliasing.

use super::surface::{cross, normalize};

/// The ambient light: a lit colour is albedo · (AMBIENT + (1 - AMBIENT) · Lambert's term), so a
/// face turned from the light is dim, not black (noise.wgsl `AMBIENT`).
pub const AMBIENT: f32 = 0.25;

/// Lambert's term max(0, N'·l̂) for the plane seen face on, in the view's frame (x to the right,
/// y up the screen, z toward the viewer, N = (0, 0, 1)). `gradient` is the noise's in the
/// plane's x (noise pixels: i to the right, j down the screen), `slope` = bump / σ.
pub fn plane_shading(gradient: [f32; 2], slope: f32, light: [f32; 3]) -> f32 {
    // ∂/∂y (up) is -∂/∂j.
    lambert([-slope * gradient[0], slope * gradient[1], 1.0], light)
}

/// Lambert's term max(0, N'·l̂) on a surface: N' = normalize(N - slope ∇n) with N the signed unit
/// normal, ∇n the noise's gradient in object space (tangent: `SurfaceNoise::gradient`), slope =
/// bump / σ, and the light in object space ([`view_light_to_world`]); shaders/surface.wgsl
/// `surface_shading`.
pub fn surface_shading(
    normal: [f32; 3],
    gradient: [f32; 3],
    slope: f32,
    light_world: [f32; 3],
) -> f32 {
    let tilted = std::array::from_fn(|i| normal[i] - slope * gradient[i]);
    lambert(tilted, light_world)
}

/// The view-frame light (x to the right, y up the screen, z toward the viewer) in object space
/// for a camera at `eye` looking at the origin: back = eye / |eye|, right = (0, 1, 0) × back
/// normalized, up = back × right, and l = lx right + ly up + lz back, unit length
/// (shaders/surface.wgsl `view_light_to_world`).
pub fn view_light_to_world(eye: [f32; 3], light: [f32; 3]) -> [f32; 3] {
    let back = normalize(eye);
    let right = normalize(cross([0.0, 1.0, 0.0], back));
    let up = cross(back, right);
    normalize(std::array::from_fn(|i| {
        light[0] * right[i] + light[1] * up[i] + light[2] * back[i]
    }))
}

/// max(0, n̂·l̂) for any non-zero n and l; 0 for a zero light.
pub fn lambert(n: [f32; 3], light: [f32; 3]) -> f32 {
    let dot = n[0] * light[0] + n[1] * light[1] + n[2] * light[2];
    let lengths = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
        * (light[0] * light[0] + light[1] * light[1] + light[2] * light[2]).sqrt();
    if lengths > 0.0 {
        (dot / lengths).max(0.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_plane_shows_the_lights_z_and_a_slope_turns_it() {
        let light = [0.0, 0.6, 0.8];
        assert!((plane_shading([0.0, 0.0], 3.0, light) - 0.8).abs() < 1e-6);
        // Falling toward the top of the screen (n grows with j, down the screen) faces a light
        // from above; rising, it turns away.
        let toward = plane_shading([0.0, 0.1], 3.0, light);
        let away = plane_shading([0.0, -0.1], 3.0, light);
        assert!(toward > 0.8 && away < 0.8, "{toward} {away}");
        // N' = (0, 0.3, 1) / |.|: N'·l̂ = (0.18 + 0.8) / 1.04403.
        assert!((toward - 0.98 / 1.044_030_7).abs() < 1e-6, "{toward}");
        assert_eq!(lambert([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]), 0.0);
        assert_eq!(lambert([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]), 0.0);
    }
}
