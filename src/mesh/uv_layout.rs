//! Texture coordinates for the built-in shapes, the layouts a modeller would give them, so that
//! `method = uv` can show what a parameterization does to a noise: the sphere's longitude and
//! latitude (a seam, pinched poles), the torus' two angles, one square per face of the cube, the
//! square's corners. A seam is where the layout cuts the surface: the vertices on it are split, so
//! each triangle's texture coordinates are continuous inside it and jump between the two sides.

use std::collections::HashMap;
use std::f32::consts::TAU;

use super::Mesh;
use super::orientation::principal_directions;

/// The sphere (unit, centred, y up) with u = longitude / 2π (the seam where it turns, on the -x
/// side) and v = colatitude / 2π: square texels at the equator, u squeezed by sin(colatitude)
/// toward the poles (v in [0, 1/2]).
pub fn latitude_longitude(mesh: Mesh) -> Mesh {
    let uv = |p: [f32; 3]| {
        let ring = (p[0] * p[0] + p[2] * p[2]).sqrt();
        let longitude = (ring > 1e-6).then(|| 0.5 + p[2].atan2(p[0]) / TAU);
        let colatitude = p[1].clamp(-1.0, 1.0).acos() / TAU;
        (longitude, colatitude)
    };
    split_at_seams(with_principal(mesh), uv, [1.0, f32::INFINITY])
}

/// The torus of `torus(major, minor, ..)` (in the XZ plane, y up) with u the angle around the
/// ring over 2π and v the angle around the tube over 2π times minor / major: square texels on the
/// tube's centre line, stretched outside it and squeezed inside.
pub fn torus_angles(mesh: Mesh, major: f32, minor: f32) -> Mesh {
    let v_period = minor / major;
    let uv = move |p: [f32; 3]| {
        let ring = (p[0] * p[0] + p[2] * p[2]).sqrt();
        let around_ring = (0.5 + p[2].atan2(p[0]) / TAU).rem_euclid(1.0);
        let around_tube = (0.5 + p[1].atan2(ring - major) / TAU).rem_euclid(1.0);
        (Some(around_ring), around_tube * v_period)
    };
    split_at_seams(with_principal(mesh), uv, [1.0, v_period])
}

/// The cube of `shapes::cube` (24 vertices, 4 per face in face order) with each face on its own
/// square of a 3 × 2 atlas (u in [0, 1], v in [0, 2/3]): six seams, one per edge pair.
pub fn cube_faces(mut mesh: Mesh) -> Mesh {
    const CORNERS: [[f32; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    mesh.uvs = (0..mesh.positions.len())
        .map(|i| {
            let face = (i / 4) as f32;
            let (column, row) = (face % 3.0, (face / 3.0).floor());
            let [s, t] = CORNERS[i % 4];
            [(column + s) / 3.0, (row + t) / 3.0]
        })
        .collect();
    mesh
}

/// The square [-1, 1]² of `shapes::square` with its corners at (0, 0) and (1, 1).
pub fn square_corners(mut mesh: Mesh) -> Mesh {
    mesh.uvs = (mesh.positions.iter())
        .map(|p| [0.5 * (p[0] + 1.0), 0.5 * (p[1] + 1.0)])
        .collect();
    mesh
}

/// The greatest curvature's line field estimated on the closed mesh, before its seams split it
/// (a split vertex would see only half its one-ring), carried to the split vertices.
fn with_principal(mut mesh: Mesh) -> Mesh {
    if mesh.principal.len() != mesh.positions.len() {
        mesh.principal = principal_directions(&mesh);
    }
    mesh
}

/// Gives every triangle continuous texture coordinates: `uv(p)` per vertex (u None where it is
/// undefined: a pole), each coordinate unwrapped by its `period` inside the triangle (a corner
/// more than half a period from the others moves by a period), an undefined u taking the mean of
/// the triangle's others. Vertices whose coordinates differ between their triangles are split.
fn split_at_seams(
    mesh: Mesh,
    uv: impl Fn([f32; 3]) -> (Option<f32>, f32),
    period: [f32; 2],
) -> Mesh {
    let mut out = Mesh {
        name: mesh.name.clone(),
        ..Mesh::default()
    };
    let mut made: HashMap<(u32, [u32; 2]), u32> = HashMap::new();
    let at = |i: u32| uv(mesh.positions[i as usize]);
    for triangle in mesh.indices.chunks_exact(3) {
        let corners = [at(triangle[0]), at(triangle[1]), at(triangle[2])];
        let us = unwrap(corners.map(|c| c.0), period[0]);
        let vs = unwrap(corners.map(|c| Some(c.1)), period[1]);
        for k in 0..3 {
            let (old, coordinate) = (triangle[k], [us[k], vs[k]]);
            let key = (old, coordinate.map(f32::to_bits));
            let index = *made.entry(key).or_insert_with(|| {
                let o = old as usize;
                out.positions.push(mesh.positions[o]);
                out.normals.push(mesh.normals[o]);
                if let Some(t) = mesh.tangents.get(o) {
                    out.tangents.push(*t);
                }
                if let Some(g) = mesh.principal.get(o) {
                    out.principal.push(*g);
                }
                out.uvs.push(coordinate);
                (out.positions.len() - 1) as u32
            });
            out.indices.push(index);
        }
    }
    out
}

/// Three corners' coordinate made continuous: those more than half a period below the largest
/// move up by a period (no period: as they are); an undefined one takes the others' mean.
fn unwrap(values: [Option<f32>; 3], period: f32) -> [f32; 3] {
    let defined: Vec<f32> = values.iter().flatten().copied().collect();
    let top = defined.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let lift = |x: f32| {
        if period.is_finite() && top - x > 0.5 * period {
            x + period
        } else {
            x
        }
    };
    let lifted: Vec<f32> = defined.iter().map(|&x| lift(x)).collect();
    let mean = if lifted.is_empty() {
        0.0
    } else {
        lifted.iter().sum::<f32>() / lifted.len() as f32
    };
    values.map(|v| v.map_or(mean, lift))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::shapes;

    #[test]
    fn the_sphere_is_split_only_along_its_seam_and_at_its_poles() {
        let plain = shapes::icosphere(4);
        let mapped = latitude_longitude(plain.clone());
        mapped.validate().unwrap();
        assert_eq!(mapped.uvs.len(), mapped.positions.len());
        assert_eq!(mapped.triangle_count(), plain.triangle_count());
        let added = mapped.positions.len() - plain.positions.len();
        // One extra vertex per seam vertex, and one per triangle at each of the two poles.
        assert!(added > 10 && added < 120, "{added} vertices added");
        // Inside every triangle the coordinates span less than a quarter turn.
        for t in mapped.indices.chunks_exact(3) {
            let us = [t[0], t[1], t[2]].map(|i| mapped.uvs[i as usize][0]);
            let span = us.iter().copied().fold(f32::MIN, f32::max)
                - us.iter().copied().fold(f32::MAX, f32::min);
            assert!(span < 0.25, "{us:?}");
        }
        assert!(mapped.uvs.iter().all(|uv| (0.0..=0.5).contains(&uv[1])));
    }

    #[test]
    fn the_torus_wraps_both_ways_and_keeps_its_curvature_field() {
        let mapped = torus_angles(shapes::torus(1.0, 0.4, 32, 16), 1.0, 0.4);
        mapped.validate().unwrap();
        assert_eq!(mapped.principal.len(), mapped.positions.len());
        let (umax, vmax) = mapped
            .uvs
            .iter()
            .fold((0.0f32, 0.0f32), |(u, v), uv| (u.max(uv[0]), v.max(uv[1])));
        assert!(
            (umax - 1.0).abs() < 1e-5 && (vmax - 0.4).abs() < 1e-5,
            "{umax} {vmax}"
        );
    }

    #[test]
    fn cube_faces_take_six_squares() {
        let mapped = cube_faces(shapes::cube());
        let area: f32 = mapped
            .indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| mapped.uvs[i as usize]);
                0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs()
            })
            .sum();
        assert!((area - 6.0 / 9.0).abs() < 1e-6, "{area}");
    }
}
