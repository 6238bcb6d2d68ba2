//! Line fields on meshes for the surface noise's frame (`orientation`): the direction of greatest
//! principal curvature, and a file's tangents. Each is given per vertex as a tensor w d dᵀ
//! ([xx, yy, zz, xy, xz, yz]), which interpolates across a triangle whatever the signs of its
//! corners' d (a curvature direction has no sign); w in [0, 1] says how sure the field is.

use glam::{Mat3, Vec3};

use super::Mesh;

/// w d dᵀ.
pub fn line_tensor(d: Vec3, w: f32) -> [f32; 6] {
    [
        w * d.x * d.x,
        w * d.y * d.y,
        w * d.z * d.z,
        w * d.x * d.y,
        w * d.x * d.z,
        w * d.y * d.z,
    ]
}

/// Rounds of one-ring averaging applied to a line field: 8 takes the metaballs' seam measure
/// from 1.10 to 1.00 and the bunny's turn per edge from 34 % to 14 % over 30°, while the torus'
/// field stays within 0.7° of the tube's direction (tests/it/surface/evolution.rs).
const SMOOTHING_ROUNDS: usize = 8;

/// A basis (e1, e2) of the plane normal to n.
fn tangent_basis(n: Vec3) -> (Vec3, Vec3) {
    let a = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let e1 = (a - a.dot(n) * n).normalize();
    (e1, n.cross(e1))
}

/// The line of greatest |κ| of a shape operator S = [[a, b], [b, c]] on the basis (e1, e2), and
/// how anisotropic S is: (|κmax| - |κmin|) / (|κmax| + |κmin|), 0 at an umbilic.
fn greatest_curvature(s: [f32; 3], e1: Vec3, e2: Vec3) -> (Vec3, f32) {
    let [a, b, c] = s;
    let mean = 0.5 * (a + c);
    let root = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    let (k_plus, k_minus) = (mean + root, mean - root);
    // The eigenvector of k_plus is at θ; that of k_minus at θ + 90°.
    let theta = 0.5 * (2.0 * b).atan2(a - c);
    let theta = if k_plus.abs() >= k_minus.abs() {
        theta
    } else {
        theta + std::f32::consts::FRAC_PI_2
    };
    let (big, small) = (
        k_plus.abs().max(k_minus.abs()),
        k_plus.abs().min(k_minus.abs()),
    );
    let anisotropy = if big > 0.0 {
        (big - small) / (big + small)
    } else {
        0.0
    };
    (theta.cos() * e1 + theta.sin() * e2, confidence(anisotropy))
}

/// How sure a line of greatest curvature is, from the anisotropy (|κmax| - |κmin|) / (|κmax| +
/// |κmin|): 0 near an umbilic (a sphere has no such line, and near one the line turns fast),
/// rising smoothly to 1, so the frame hands over to the direction there without a seam.
fn confidence(anisotropy: f32) -> f32 {
    let t = ((anisotropy - 0.05) / 0.2).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The direction of greatest principal curvature at every vertex, estimated from how the normal
/// turns along the one-ring's edges: the shape operator S (dn ≈ S e on the tangent plane) fitted
/// by least squares, then averaged over the one-ring a few times (which also evens out noisy
/// estimates) as tensors.
pub fn principal_directions(mesh: &Mesh) -> Vec<[f32; 6]> {
    let neighbours = one_rings(mesh);
    let field: Vec<[f32; 6]> = (0..mesh.positions.len())
        .map(|i| {
            let (p, normal) = (Vec3::from(mesh.positions[i]), Vec3::from(mesh.normals[i]));
            let (e1, e2) = tangent_basis(normal);
            // Normal equations of min Σ |S (eu, ev) - (du, dv)|² over S = [[a, b], [b, c]].
            let (mut ata, mut atb) = (Mat3::ZERO, Vec3::ZERO);
            for &j in &neighbours[i] {
                let e = Vec3::from(mesh.positions[j as usize]) - p;
                let dn = Vec3::from(mesh.normals[j as usize]) - normal;
                let (eu, ev, du, dv) = (e.dot(e1), e.dot(e2), dn.dot(e1), dn.dot(e2));
                for (row, rhs) in [(Vec3::new(eu, ev, 0.0), du), (Vec3::new(0.0, eu, ev), dv)] {
                    ata += Mat3::from_cols(row * row.x, row * row.y, row * row.z);
                    atb += row * rhs;
                }
            }
            // Too few independent edges (a lone vertex, a needle): no estimate here.
            let scale = ata.x_axis.x + ata.y_axis.y + ata.z_axis.z;
            let determinant = ata.determinant().abs();
            if determinant.is_nan() || determinant <= 1e-9 * scale.powi(3) {
                return [0.0; 6];
            }
            let s = ata.inverse() * atb;
            let (d, w) = greatest_curvature(s.to_array(), e1, e2);
            if w.is_finite() && d.is_finite() {
                line_tensor(d, w)
            } else {
                [0.0; 6]
            }
        })
        .collect();
    smoothed(&neighbours, field)
}

/// Each vertex's neighbours along the mesh's edges, each once, in increasing order.
///
/// The edges are sorted and deduplicated rather than looked up in each vertex's list, so the
/// time is O(E log E) whatever the valence: a fan of a million triangles around one vertex
/// (576 bytes as a glTF TRIANGLE_FAN) costs what a million triangles of a grid cost (issue 17).
fn one_rings(mesh: &Mesh) -> Vec<Vec<u32>> {
    let mut edges: Vec<(u32, u32)> = mesh
        .indices
        .chunks_exact(3)
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .filter(|&(a, b)| a != b)
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let mut valence = vec![0u32; mesh.positions.len()];
    for &(a, b) in &edges {
        valence[a as usize] += 1;
        valence[b as usize] += 1;
    }
    let mut neighbours: Vec<Vec<u32>> = valence
        .iter()
        .map(|&n| Vec::with_capacity(n as usize))
        .collect();
    for &(a, b) in &edges {
        neighbours[a as usize].push(b);
        neighbours[b as usize].push(a);
    }
    for ring in &mut neighbours {
        ring.sort_unstable();
    }
    neighbours
}

/// The field averaged over each one-ring `SMOOTHING_ROUNDS` times, as tensors.
fn smoothed(neighbours: &[Vec<u32>], mut field: Vec<[f32; 6]>) -> Vec<[f32; 6]> {
    for _ in 0..SMOOTHING_ROUNDS {
        field = (0..field.len())
            .map(|i| {
                let mut sum = field[i];
                for &j in &neighbours[i] {
                    for (s, v) in sum.iter_mut().zip(field[j as usize]) {
                        *s += v;
                    }
                }
                let count = (neighbours[i].len() + 1) as f32;
                sum.map(|v| v / count)
            })
            .collect();
    }
    field
}

/// A known line field (the metaballs' exact one) smoothed as the estimated ones are: near an
/// umbilic the exact line turns faster than the mesh can interpolate.
pub fn smoothed_on(mesh: &Mesh, field: Vec<[f32; 6]>) -> Vec<[f32; 6]> {
    smoothed(&one_rings(mesh), field)
}

/// The line field of a surface whose shape operator is known at each vertex: from the Hessian H
/// of an implicit function f with normal n = -∇f / |∇f| (the metaballs), S = -P H P / |∇f|.
pub fn principal_from_hessian(n: Vec3, hessian: Mat3, gradient_length: f32) -> [f32; 6] {
    let (e1, e2) = tangent_basis(n);
    let scale = -1.0 / gradient_length.max(f32::MIN_POSITIVE);
    let s = [
        scale * e1.dot(hessian * e1),
        scale * e1.dot(hessian * e2),
        scale * e2.dot(hessian * e2),
    ];
    let (d, w) = greatest_curvature(s, e1, e2);
    if w.is_finite() && d.is_finite() {
        line_tensor(d, w)
    } else {
        [0.0; 6]
    }
}

/// A file's tangents (xyz of glTF's TANGENT) as a line field, None when the mesh has none.
pub fn tangent_directions(mesh: &Mesh) -> Option<Vec<[f32; 6]>> {
    if mesh.tangents.len() != mesh.positions.len() || mesh.tangents.is_empty() {
        return None;
    }
    Some(
        mesh.tangents
            .iter()
            .map(|t| {
                let d = Vec3::new(t[0], t[1], t[2]);
                match d.try_normalize() {
                    Some(d) => line_tensor(d, 1.0),
                    None => [0.0; 6],
                }
            })
            .collect(),
    )
}
