//! The evolving implicit surface (`mesh=metaballs`): topology through a cycle (two pieces, one,
//! two again; a hole that opens and closes), a closed manifold mesh wound outward at every frame
//! (where blobs merge and split too), and a still blob whose geometry does not change at all
//! while the rest moves.

use gabor_lab::mesh::Mesh;
use gabor_lab::mesh::metaballs::{self, PERIOD, STILL};
use glam::Vec3;
use std::collections::HashMap;

/// (connected pieces, total genus from the Euler characteristic, edges with one triangle (holes
/// in the mesh), edges with more than two (where two sheets of the surface would share a vertex,
/// as Surface Nets made them)).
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
        assert_eq!(
            pinched, 0,
            "t = {time}: {pinched} edges of more than two triangles"
        );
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

/// What is wrong with one frame's mesh.
#[derive(Clone, Copy, Debug, Default)]
struct Defects {
    /// Faces whose geometric normal (b − a) × (c − a) points against the field's outward
    /// direction −∇f at their centroid (f grows inward), or has no length.
    inverted: usize,
    /// The inverted faces' share of the mesh's area.
    inverted_area: f64,
    /// Faces whose geometric normal points against the sum of their vertices' normals.
    against_normals: usize,
    /// Edges not shared by exactly two faces.
    non_manifold: usize,
    /// Faces without area.
    degenerate: usize,
}

fn defects(mesh: &Mesh, time: f64, size: f32) -> Defects {
    let blobs = metaballs::blobs_at(time);
    let scale = size / 2.0;
    let mut found = Defects::default();
    let (mut area, mut inverted_area) = (0.0f64, 0.0f64);
    let mut edges = Vec::with_capacity(mesh.indices.len());
    for t in mesh.indices.chunks_exact(3) {
        let p = |i: u32| Vec3::from(mesh.positions[i as usize]) / scale;
        let n = |i: u32| Vec3::from(mesh.normals[i as usize]);
        let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
        let face = (b - a).cross(c - a);
        let face_area = 0.5 * f64::from(face.length());
        area += face_area;
        if face.dot(-metaballs::gradient(&blobs, (a + b + c) / 3.0)) <= 0.0 {
            found.inverted += 1;
            inverted_area += face_area;
        }
        if face.dot(n(t[0]) + n(t[1]) + n(t[2])) <= 0.0 {
            found.against_normals += 1;
        }
        if face_area == 0.0 {
            found.degenerate += 1;
        }
        for k in 0..3 {
            let (u, v) = (t[k], t[(k + 1) % 3]);
            edges.push((u.min(v), u.max(v)));
        }
    }
    edges.sort_unstable();
    found.non_manifold = edges
        .chunk_by(|a, b| a == b)
        .filter(|run| run.len() != 2)
        .count();
    found.inverted_area = inverted_area / area.max(f64::MIN_POSITIVE);
    found
}

/// How the frames of one cycle at a resolution fare.
#[derive(Debug, Default)]
struct Cycle {
    frames: usize,
    /// Frames with a face wound against −∇f at its centroid.
    inverted: usize,
    /// Frames with a face wound against its vertices' normals.
    against_normals: usize,
    non_manifold: usize,
    degenerate: usize,
    /// The frame with the most inverted faces, and its defects.
    worst: (f64, Defects),
    /// Triangles per frame, on average.
    triangles: usize,
    /// Seconds per polygonization, on average.
    seconds: f64,
}

/// The frames t = k / 60 s of one cycle (k = 0, `step`, 2 `step`, … under 480) at `resolution`.
fn cycle(resolution: u32, step: usize) -> Cycle {
    let mut c = Cycle::default();
    for k in (0..(PERIOD * 60.0) as u32).step_by(step) {
        let time = f64::from(k) / 60.0;
        let start = std::time::Instant::now();
        let mesh = metaballs::polygonize(time, resolution, 2.0).expect("polygonizes");
        c.seconds += start.elapsed().as_secs_f64();
        let found = defects(&mesh, time, 2.0);
        c.frames += 1;
        c.inverted += usize::from(found.inverted > 0);
        c.against_normals += usize::from(found.against_normals > 0);
        c.non_manifold += usize::from(found.non_manifold > 0);
        c.degenerate += usize::from(found.degenerate > 0);
        c.triangles += mesh.triangle_count();
        if found.inverted > c.worst.1.inverted {
            c.worst = (time, found);
        }
        if found.inverted + found.against_normals + found.non_manifold + found.degenerate > 0 {
            eprintln!("resolution {resolution}, t = {time:.4}: {found:?}");
        }
    }
    c.triangles /= c.frames;
    c.seconds /= c.frames as f64;
    eprintln!(
        "resolution {resolution}, {} frames: {} wound against -∇f at a centroid (worst t = {:.4}: \
         {} faces, {:.1e} of the area), {} against the vertex normals, {} not manifold, {} with \
         faces without area; {} triangles, {:.2} ms per polygonization",
        c.frames,
        c.inverted,
        c.worst.0,
        c.worst.1.inverted,
        c.worst.1.inverted_area,
        c.against_normals,
        c.non_manifold,
        c.degenerate,
        c.triangles,
        c.seconds * 1e3
    );
    c
}

#[test]
fn every_frame_of_the_cycle_is_wound_outward_and_manifold() {
    // All 480 frames of a cycle, 1/60 s apart, at the default resolution: every face faces the
    // field's outward direction at its centroid, every edge has two faces, every face has area.
    // (Surface Nets gave 25 frames with faces wound inward at the necks, the worst 15 faces at
    // t = 2.7167, and 61 frames with edges of four triangles.)
    let c = cycle(metaballs::DEFAULT_RESOLUTION, 1);
    assert_eq!(c.frames, 480);
    assert_eq!(c.inverted, 0, "frames wound inward: {c:?}");
    assert_eq!(c.non_manifold, 0, "frames not manifold: {c:?}");
    assert_eq!(c.degenerate, 0, "frames with faces without area: {c:?}");
    // Against the vertices' normals, only where the ring's front closes on the still blob's
    // over a wide disc (t = 2.7167): two faces of a loop that stands across the gap between
    // them, thinner than a cell there, whose vertices' normals point both ways.
    assert!(c.against_normals <= 1, "{c:?}");
}

#[test]
fn at_other_resolutions_every_frame_is_manifold_and_all_but_one_wound_outward() {
    // All 480 frames at the range's ends and three resolutions between. Manifold and with area
    // everywhere; wound outward everywhere but at 48 and 128 cells, where one frame each (t =
    // 2.6833: 8 faces, 0.18 % of the area; t = 2.7167: 1 face) has faces wound inward in the gap
    // between the ring and the still blob as it closes, thinner than a cell there: the grid's
    // signs cannot see it, and that cell's loop stands across it.
    let (lo, hi) = metaballs::RESOLUTION_RANGE;
    for resolution in [lo, 48, 96, 128, hi] {
        let c = cycle(resolution, 1);
        assert_eq!(c.non_manifold, 0, "resolution {resolution}: {c:?}");
        assert_eq!(c.degenerate, 0, "resolution {resolution}: {c:?}");
        assert!(
            c.inverted <= 1 && c.worst.1.inverted <= 8 && c.worst.1.inverted_area < 2e-3,
            "resolution {resolution}: {c:?}"
        );
    }
}
