//! Vertex normals computed from the geometry, for files and shapes that come without them.

use glam::DVec3;

/// Smooth per-vertex normals: area-weighted sum of the face normals of the triangles around each
/// vertex (vertices that share a position but not an index are NOT merged; degenerate triangles
/// ignored; a vertex with no valid triangle gets (0,0,1)).
///
/// Area weighting falls out of summing unnormalized cross products, and keeps a sliver triangle
/// from tilting a vertex as much as a large one. Not merging by position keeps creases that the
/// file encodes by splitting vertices (a cube with 24 vertices stays sharp). Triangles that name an
/// out-of-range index are skipped rather than trusted; an incomplete final triangle is ignored.
pub fn smooth_normals(positions: &[[f32; 3]], indices: &[u32]) -> Vec<[f32; 3]> {
    // Summed in f64: exact for flat regions and free of drift over many triangles.
    let mut sums = vec![DVec3::ZERO; positions.len()];
    for triangle in indices.chunks_exact(3) {
        let [a, b, c] = [triangle[0], triangle[1], triangle[2]].map(|i| i as usize);
        let (Some(&pa), Some(&pb), Some(&pc)) =
            (positions.get(a), positions.get(b), positions.get(c))
        else {
            continue;
        };
        let [pa, pb, pc] = [pa, pb, pc].map(|p| DVec3::from(p.map(f64::from)));
        // Twice the triangle's area, along its normal.
        let n = (pb - pa).cross(pc - pa);
        if !n.is_finite() || n == DVec3::ZERO {
            continue;
        }
        sums[a] += n;
        sums[b] += n;
        sums[c] += n;
    }
    sums.into_iter()
        .map(|n| n.try_normalize().unwrap_or(DVec3::Z).as_vec3().to_array())
        .collect()
}
