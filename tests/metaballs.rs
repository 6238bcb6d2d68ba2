//! The evolving implicit surface (`mesh=metaballs`): topology through a cycle (two pieces, one,
//! two again; a hole that opens and closes), a closed consistently wound mesh at every frame, and
//! a still blob whose geometry does not change at all while the rest moves.

use gabor_lab::mesh::Mesh;
use gabor_lab::mesh::metaballs::{self, PERIOD, STILL};
use glam::Vec3;
use std::collections::HashMap;

/// (connected pieces, total genus from the Euler characteristic, edges with one triangle (holes
/// in the mesh), edges with more than two (Surface Nets' pinches where two sheets share a cell)).
fn topology(mesh: &Mesh) -> (usize, i64, usize, usize) {
    let n = mesh.positions.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
    for t in mesh.indices.chunks_exact(3) {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_default() += 1;
            let (ra, rb) = (find(&mut parent, a as usize), find(&mut parent, b as usize));
            parent[ra] = rb;
        }
    }
    let used: std::collections::HashSet<u32> = mesh.indices.iter().copied().collect();
    let mut roots = std::collections::HashSet::new();
    for &v in &used {
        roots.insert(find(&mut parent, v as usize));
    }
    let open = edges.values().filter(|&&c| c % 2 == 1).count();
    let pinched = edges.values().filter(|&&c| c > 2).count();
    let chi = used.len() as i64 - edges.len() as i64 + (mesh.indices.len() / 3) as i64;
    let pieces = roots.len();
    (pieces, (2 * pieces as i64 - chi) / 2, open, pinched)
}

#[test]
fn through_a_cycle_the_surface_merges_splits_and_opens_a_hole() {
    let mut seen = Vec::new();
    let frames = 48;
    for k in 0..=frames {
        let time = PERIOD * f64::from(k) / f64::from(frames);
        let mesh = metaballs::polygonize(time, 64, 2.0).expect("polygonizes");
        mesh.validate().expect("a valid mesh");
        let (pieces, genus, open, pinched) = topology(&mesh);
        assert_eq!(open, 0, "t = {time}: {open} edges on a hole in the mesh");
        // Wound counter-clockwise from outside: each face's normal agrees with the field's.
        let mut agree = 0;
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from(mesh.positions[i as usize]));
            let face = (b - a).cross(c - a);
            let n = Vec3::from(mesh.normals[t[0] as usize]);
            if face.dot(n) > 0.0 {
                agree += 1;
            }
        }
        let triangles = mesh.indices.len() / 3;
        assert!(
            agree as f64 > 0.99 * triangles as f64,
            "t = {time}: {agree} of {triangles} faces agree with the normals"
        );
        seen.push((time, pieces, genus, pinched));
    }
    println!("(time, pieces, holes, pinched edges): {seen:?}");
    let pieces: Vec<usize> = seen.iter().map(|s| s.1).collect();
    // Two pieces at the start, one when the ring reaches the still blob, two again.
    assert_eq!(pieces[0], 2);
    let merged = pieces
        .iter()
        .position(|&p| p == 1)
        .expect("the pieces merge");
    assert!(
        pieces[merged..].contains(&2),
        "they split again: {pieces:?}"
    );
    // A hole opens through the ring and closes again.
    let genus: Vec<i64> = seen.iter().map(|s| s.2).collect();
    assert!(
        genus.contains(&0) && genus.iter().any(|&g| g >= 1),
        "holes over the cycle: {genus:?}"
    );
}

#[test]
fn where_no_moving_blob_reaches_the_still_blob_does_not_change() {
    // The still blob's left part lies beyond every moving blob's reach at every time: its
    // vertices are the same, bit for bit, at two times.
    let reach = |time: f64| {
        metaballs::blobs_at(time)[1..]
            .iter()
            .map(|b| b.centre.x - b.radius)
            .fold(f32::INFINITY, f32::min)
    };
    let (a, b) = (
        metaballs::polygonize(0.0, 96, 2.0).unwrap(),
        metaballs::polygonize(3.3, 96, 2.0).unwrap(),
    );
    let limit = reach(0.0).min(reach(3.3)) - 0.05;
    let left = |m: &Mesh| {
        let mut v: Vec<([u32; 3], [u32; 3])> = m
            .positions
            .iter()
            .zip(&m.normals)
            .filter(|(p, _)| p[0] < limit)
            .map(|(p, n)| (p.map(f32::to_bits), n.map(f32::to_bits)))
            .collect();
        v.sort();
        v
    };
    let (la, lb) = (left(&a), left(&b));
    assert!(la.len() > 500, "{} vertices left of x = {limit}", la.len());
    assert_eq!(la, lb);
    assert!(STILL.centre.x < limit);
}
