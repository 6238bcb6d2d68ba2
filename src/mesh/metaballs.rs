//! An evolving implicit surface, `mesh=metaballs`: the paper's claim that the surface noise "is
//! robust to surface evolution and even topology change" made visible. A still blob on the left;
//! on the right a ring of five blobs that swings toward it and back, merging with it and
//! splitting off again, and that spreads and gathers, so a hole opens through it and closes.
//!
//! The field is Wyvill's soft-object field, f(x) = Σ (1 - |x - c|²/R²)³ inside each blob's radius
//! R, with the surface at f = `LEVEL`. Its compact support matters: where no moving blob reaches,
//! the field, and so the surface and the noise on it, does not change at all. It is polygonized
//! on a grid fixed in space by marching cubes (`cubes`): closed and manifold (every edge has two
//! triangles) at any resolution, and wound outward where blobs merge and split too (every frame
//! of a cycle at the default resolution, tests/it/mesh/metaballs.rs). The normals come from the field's
//! gradient at each vertex, so the mesh is smooth at any resolution.
//!
//! Everything is in the field's box [-1, 1]³, scaled to the caller's size once: never rescaled
//! to the mesh's own bounds (that would make the noise swim as the shape changes).

use glam::{DVec3, Mat3, Vec3};

use super::{MAX_TRIANGLES, Mesh, MeshError};

mod cube_tables;
mod cubes;

/// The allowed cells along the box (the URL's, the CLI's and the slider's `resolution`).
pub const RESOLUTION_RANGE: (u32, u32) = (32, 160);
/// The default resolution.
pub const DEFAULT_RESOLUTION: u32 = 64;
/// Seconds for one cycle of the motion (merge, split, hole open and closed).
pub const PERIOD: f64 = 8.0;
/// The iso-level of the surface, f = LEVEL.
pub const LEVEL: f32 = 0.25;

/// One soft object: centre and radius of influence, in the box [-1, 1]³.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blob {
    pub centre: Vec3,
    pub radius: f32,
}

/// The still blob's centre and radius: nothing else reaches its left half.
pub const STILL: Blob = Blob {
    centre: Vec3::new(-0.45, 0.0, 0.0),
    radius: 0.62,
};

/// Blobs in the moving ring.
const RING: u32 = 5;

/// The blobs at `time` seconds: the still one, then the ring.
pub fn blobs_at(time: f64) -> Vec<Blob> {
    let phase = std::f64::consts::TAU * time / PERIOD;
    // The ring swings along x, far at time 0 and closest to the still blob half a cycle later,
    // and spreads twice per cycle: gathered it is one lump, spread a ring with a hole.
    let x = 0.33 + 0.30 * phase.cos();
    let radius = 0.3;
    let spread = radius * (0.78 + 0.28 * (2.0 * phase).sin());
    let mut blobs = vec![STILL];
    for k in 0..RING {
        let angle = std::f64::consts::TAU * f64::from(k) / f64::from(RING) + 0.25 * phase;
        blobs.push(Blob {
            centre: DVec3::new(x, spread * angle.cos(), spread * angle.sin()).as_vec3(),
            radius: radius as f32,
        });
    }
    blobs
}

/// The field f at p.
pub fn field(blobs: &[Blob], p: Vec3) -> f32 {
    blobs
        .iter()
        .map(|b| {
            let t = 1.0 - (p - b.centre).length_squared() / (b.radius * b.radius);
            if t > 0.0 { t * t * t } else { 0.0 }
        })
        .sum()
}

/// ∇f at p.
pub fn gradient(blobs: &[Blob], p: Vec3) -> Vec3 {
    blobs
        .iter()
        .map(|b| {
            let r2 = b.radius * b.radius;
            let d = p - b.centre;
            let t = 1.0 - d.length_squared() / r2;
            if t > 0.0 {
                d * (-6.0 * t * t / r2)
            } else {
                Vec3::ZERO
            }
        })
        .sum()
}

/// The Hessian of f at p (for the principal curvature directions).
pub fn hessian(blobs: &[Blob], p: Vec3) -> Mat3 {
    let mut h = Mat3::ZERO;
    for b in blobs {
        let r2 = b.radius * b.radius;
        let d = p - b.centre;
        let t = 1.0 - d.length_squared() / r2;
        if t > 0.0 {
            // ∂²/∂x∂xᵀ of t³: 24 t d dᵀ / r⁴ - 6 t² I / r².
            let outer = Mat3::from_cols(d * d.x, d * d.y, d * d.z);
            h += outer * (24.0 * t / (r2 * r2)) - Mat3::IDENTITY * (6.0 * t * t / r2);
        }
    }
    h
}

/// The surface at `time`, polygonized with `resolution` cells along the box and scaled so the
/// box's edge is `size` (centred on the origin). Refuses a resolution outside
/// [`RESOLUTION_RANGE`] or a time that is not finite.
pub fn polygonize(time: f64, resolution: u32, size: f32) -> Result<Mesh, MeshError> {
    polygonize_with(time, resolution, size, false)
}

/// The same with `curvature`: also the greatest principal curvature's line field from the
/// field's Hessian (`Mesh::principal`), for `orientation=curvature` (a third of the time).
pub fn polygonize_with(
    time: f64,
    resolution: u32,
    size: f32,
    curvature: bool,
) -> Result<Mesh, MeshError> {
    let (lo, hi) = RESOLUTION_RANGE;
    if !(lo..=hi).contains(&resolution) {
        return Err(MeshError(format!(
            "resolution {resolution} must be from {lo} to {hi} cells"
        )));
    }
    if !time.is_finite() {
        return Err(MeshError(format!(
            "time {time} must be a finite number of seconds"
        )));
    }
    let blobs = blobs_at(time);
    let surface = cubes::surface(&blobs, resolution);
    if surface.indices.len() / 3 > MAX_TRIANGLES {
        return Err(MeshError(
            "the metaballs' mesh is over the triangle limit".into(),
        ));
    }
    let scale = size / 2.0;
    let mut mesh = Mesh {
        name: "metaballs".into(),
        positions: surface
            .positions
            .iter()
            .map(|p| (*p * scale).to_array())
            .collect(),
        normals: surface.normals.iter().map(|n| n.to_array()).collect(),
        indices: surface.indices,
        ..Mesh::default()
    };
    if curvature {
        // The principal directions from the Hessian, smoothed as the estimated ones are.
        let exact = surface
            .positions
            .iter()
            .zip(&surface.normals)
            .map(|(&p, &normal)| {
                super::orientation::principal_from_hessian(
                    normal,
                    hessian(&blobs, p),
                    gradient(&blobs, p).length(),
                )
            })
            .collect();
        mesh.principal = super::orientation::smoothed_on(&mesh, exact);
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_and_hessian_match_finite_differences() {
        let blobs = blobs_at(1.3);
        let h = 1e-3;
        for p in [
            Vec3::new(-0.3, 0.2, 0.1),
            Vec3::new(0.3, 0.1, -0.05),
            Vec3::new(0.5, -0.2, 0.2),
        ] {
            let g = gradient(&blobs, p);
            let hess = hessian(&blobs, p);
            for axis in 0..3 {
                let e = Vec3::AXES[axis] * h;
                let fd = (field(&blobs, p + e) - field(&blobs, p - e)) / (2.0 * h);
                assert!(
                    (fd - g[axis]).abs() < 1e-3 * (1.0 + g.length()),
                    "∂f/∂x{axis}: {fd} vs {}",
                    g[axis]
                );
                let gd = (gradient(&blobs, p + e) - gradient(&blobs, p - e)) / (2.0 * h);
                let col = hess.col(axis);
                assert!(
                    (gd - col).length() < 1e-2 * (1.0 + col.length()),
                    "H col {axis}: {gd} vs {col}"
                );
            }
        }
    }

    #[test]
    fn refuses_a_resolution_out_of_range_and_a_time_that_is_not_finite() {
        assert!(
            polygonize(0.0, 16, 2.0)
                .unwrap_err()
                .0
                .contains("from 32 to 160")
        );
        assert!(
            polygonize(f64::NAN, 64, 2.0)
                .unwrap_err()
                .0
                .contains("finite")
        );
    }
}
