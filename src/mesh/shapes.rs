//! Built-in shapes, generated in code (or, for the bunny, embedded in the binary), so the app has
//! surfaces to show without any file and in the browser.
//!
//! Every shape is wound counter-clockwise seen from outside, and sizes are clamped so that no
//! argument can produce more than [`MAX_TRIANGLES`] triangles.

use std::collections::HashMap;
use std::f64::consts::TAU;

use glam::Vec3;

use super::{MAX_TRIANGLES, Mesh, MeshError, gltf_load};

/// The Stanford bunny as binary glTF (see assets/SOURCES.md).
static BUNNY_GLB: &[u8] = include_bytes!("../../assets/bunny.glb");

/// The most subdivisions [`icosphere`] performs: 20 * 4^8 = 1.3 million triangles (one more level
/// would pass [`MAX_TRIANGLES`]).
const MAX_ICOSPHERE_SUBDIVISIONS: u32 = 8;

/// The most segments or sides [`torus`] uses: 2 * 1500^2 = 4.5 million triangles.
const MAX_TORUS_DIVISIONS: u32 = 1500;

/// The most cells per side [`square`] uses: 2 * 1581^2 is just under [`MAX_TRIANGLES`].
const MAX_SQUARE_CELLS: u32 = 1581;

/// A unit sphere made by subdividing an icosahedron `subdivisions` times (clamped to 8).
///
/// Unit radius, shared vertices, normals = positions (exactly smooth). Chosen over a UV sphere
/// because its triangles are nearly uniform, with no poles where surface noise would pinch.
/// `20 * 4^subdivisions` triangles, `10 * 4^subdivisions + 2` vertices.
pub fn icosphere(subdivisions: u32) -> Mesh {
    let t = (1.0 + 5.0_f32.sqrt()) / 2.0;
    let corners = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let mut positions: Vec<Vec3> = corners.iter().map(|&c| Vec3::from(c).normalize()).collect();
    #[rustfmt::skip]
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ];
    for _ in 0..subdivisions.min(MAX_ICOSPHERE_SUBDIVISIONS) {
        // Each edge's midpoint is made once and shared by the two triangles beside it.
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, positions: &mut Vec<Vec3>| -> u32 {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let m = (positions[a as usize] + positions[b as usize]).normalize();
                positions.push(m);
                (positions.len() - 1) as u32
            })
        };
        let mut finer = Vec::with_capacity(triangles.len() * 4);
        for &[a, b, c] in &triangles {
            let ab = midpoint(a, b, &mut positions);
            let bc = midpoint(b, c, &mut positions);
            let ca = midpoint(c, a, &mut positions);
            finer.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = finer;
    }
    let positions: Vec<[f32; 3]> = positions.into_iter().map(<[f32; 3]>::from).collect();
    Mesh {
        name: "icosphere".to_string(),
        normals: positions.clone(),
        positions,
        indices: triangles.into_iter().flatten().collect(),
        ..Mesh::default()
    }
}

/// A ring torus lying in the XZ plane (y up), centred at the origin.
///
/// `major` is the distance from the centre to the middle of the tube, `minor` the tube's radius;
/// `segments` divisions go around the ring and `sides` around the tube (each clamped to 3..=1500).
/// The seam vertices are shared, so the surface is closed, and the normals are the analytic ones
/// (pointing away from the tube's core circle) rather than averaged faces.
pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> Mesh {
    let segments = segments.clamp(3, MAX_TORUS_DIVISIONS);
    let sides = sides.clamp(3, MAX_TORUS_DIVISIONS);
    let (major, minor) = (f64::from(major), f64::from(minor));
    let mut positions = Vec::with_capacity((segments * sides) as usize);
    let mut normals = Vec::with_capacity((segments * sides) as usize);
    for i in 0..segments {
        let (su, cu) = (TAU * f64::from(i) / f64::from(segments)).sin_cos();
        for j in 0..sides {
            let (sv, cv) = (TAU * f64::from(j) / f64::from(sides)).sin_cos();
            let n = [cv * cu, sv, cv * su];
            let ring = major + minor * cv;
            positions.push([(ring * cu) as f32, (minor * sv) as f32, (ring * su) as f32]);
            normals.push(n.map(|c| c as f32));
        }
    }
    let vertex = |i: u32, j: u32| (i % segments) * sides + (j % sides);
    let mut indices = Vec::with_capacity((6 * segments * sides) as usize);
    for i in 0..segments {
        for j in 0..sides {
            let (a, b, c, d) = (
                vertex(i, j),
                vertex(i, j + 1),
                vertex(i + 1, j + 1),
                vertex(i + 1, j),
            );
            indices.extend([a, b, c, a, c, d]);
        }
    }
    Mesh {
        name: "torus".to_string(),
        positions,
        normals,
        indices,
        ..Mesh::default()
    }
}

/// A cube of edge 2 centred at the origin: 24 vertices, FACE normals (sharp edges, on purpose).
///
/// Each face has its own four vertices so that its normal is exactly the face's: the cube is the
/// shape that shows how surface noise behaves across a crease.
pub fn cube() -> Mesh {
    let mut mesh = Mesh {
        name: "cube".to_string(),
        ..Mesh::default()
    };
    for axis in 0..3 {
        for sign in [1.0_f32, -1.0] {
            let n = Vec3::AXES[axis] * sign;
            // (u, v, n) is right-handed, so u then v turns counter-clockwise seen from outside.
            let (mut u, mut v) = (Vec3::AXES[(axis + 1) % 3], Vec3::AXES[(axis + 2) % 3]);
            if sign < 0.0 {
                std::mem::swap(&mut u, &mut v);
            }
            let first = mesh.positions.len() as u32;
            for (s, t) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                mesh.positions.push((n + s * u + t * v).to_array());
                mesh.normals.push(n.to_array());
            }
            mesh.indices.extend([0, 1, 2, 0, 2, 3].map(|k| first + k));
        }
    }
    mesh
}

/// The square [-1,1]x[-1,1] in the z = 0 plane, an n x n grid of quads (2 n^2 triangles), normals
/// (0,0,1).
///
/// Facing +z. `n` is clamped to 1..=1581; the grid gives per-vertex effects (and the GPU's
/// interpolation) something to work with, where two triangles would do for per-pixel noise alone.
pub fn square(n: u32) -> Mesh {
    let n = n.clamp(1, MAX_SQUARE_CELLS);
    let row = n + 1;
    let mut positions = Vec::with_capacity((row * row) as usize);
    for j in 0..row {
        for i in 0..row {
            let coordinate = |k: u32| (2.0 * f64::from(k) / f64::from(n) - 1.0) as f32;
            positions.push([coordinate(i), coordinate(j), 0.0]);
        }
    }
    let mut indices = Vec::with_capacity((6 * n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            let a = j * row + i;
            let (b, c, d) = (a + 1, a + row + 1, a + row);
            indices.extend([a, b, c, a, c, d]);
        }
    }
    Mesh {
        name: "square".to_string(),
        normals: vec![[0.0, 0.0, 1.0]; positions.len()],
        positions,
        indices,
        ..Mesh::default()
    }
}

/// The Stanford bunny (3674 triangles, y up, in its file's units), with smooth normals computed.
///
/// Loaded from a glTF embedded with `include_bytes!`, through the same loader as user files.
pub fn bunny() -> Result<Mesh, MeshError> {
    let mut mesh = gltf_load::load_gltf(BUNNY_GLB, None)?;
    mesh.name = "bunny".to_string();
    Ok(mesh)
}

// The clamps keep every shape within the triangle limit.
const _: () = assert!(20 * 4_usize.pow(MAX_ICOSPHERE_SUBDIVISIONS) <= MAX_TRIANGLES);
const _: () = assert!(2 * (MAX_TORUS_DIVISIONS as usize).pow(2) <= MAX_TRIANGLES);
const _: () = assert!(2 * (MAX_SQUARE_CELLS as usize).pow(2) <= MAX_TRIANGLES);
