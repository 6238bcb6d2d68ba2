//! The cube's tables for the metaballs' marching cubes (`cubes`): its corners, edges and faces,
//! and the loops the surface traces over a cube's faces for a pattern of corners inside.

/// The cube's corners are numbered by their offsets as bits: x is bit 0, y bit 1, z bit 2.
/// Edge 4a + k runs along axis a from the k-th corner whose bit a is 0.
pub(super) const EDGES: [[u8; 2]; 12] = cube_edges();

const fn cube_edges() -> [[u8; 2]; 12] {
    let mut edges = [[0u8; 2]; 12];
    let mut axis = 0;
    while axis < 3 {
        let (mut k, mut c) = (0, 0u8);
        while c < 8 {
            if (c >> axis) & 1 == 0 {
                edges[axis * 4 + k] = [c, c | 1 << axis];
                k += 1;
            }
            c += 1;
        }
        axis += 1;
    }
    edges
}

/// The cube's faces, x = 0, x = 1, y = 0, y = 1, z = 0 and z = 1 (face f lies across axis f / 2,
/// on its far side where f is odd), each by its corners counter-clockwise seen from outside.
pub(super) const FACES: [[u8; 4]; 6] = [
    [0, 4, 6, 2],
    [1, 3, 7, 5],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 2, 3, 1],
    [4, 5, 7, 6],
];

/// Each face's edges: the k-th from its corner k to its corner k + 1.
pub(super) const FACE_EDGES: [[u8; 4]; 6] = face_edges();

const fn face_edges() -> [[u8; 4]; 6] {
    let mut out = [[0u8; 4]; 6];
    let mut f = 0;
    while f < 6 {
        let mut k = 0;
        while k < 4 {
            let (a, b) = (FACES[f][k], FACES[f][(k + 1) % 4]);
            let mut e = 0;
            while e < 12 {
                let [p, q] = EDGES[e];
                if (p == a && q == b) || (p == b && q == a) {
                    out[f][k] = e as u8;
                }
                e += 1;
            }
            k += 1;
        }
        f += 1;
    }
    out
}

/// For each edge, the edges on a face with it (itself included), as bits: a diagonal between
/// the crossings of two such edges could also be made by the cell across that face.
pub(super) const SHARES_A_FACE: [u16; 12] = shares_a_face();

const fn shares_a_face() -> [u16; 12] {
    let mut out = [0u16; 12];
    let mut f = 0;
    while f < 6 {
        let mut bits = 0u16;
        let mut k = 0;
        while k < 4 {
            bits |= 1 << FACE_EDGES[f][k];
            k += 1;
        }
        k = 0;
        while k < 4 {
            out[FACE_EDGES[f][k] as usize] |= bits;
            k += 1;
        }
        f += 1;
    }
    out
}

/// No edge, in a loop's successor table.
pub(super) const NONE: u8 = u8::MAX;

/// The loops of the surface over a cube's faces: for each edge the surface crosses, the next
/// edge along its loop ([`NONE`] where it crosses none). `inside` has bit c set where corner c
/// is inside (its value negative); `joins(f)` says whether the inside joins across face f where
/// it is inside at two opposite corners only. Each face segment runs from the edge where,
/// counter-clockwise around the face seen from outside the cube, the inside begins to the one
/// where it ends, so each loop runs counter-clockwise seen from outside the surface.
pub(super) fn loop_successors(inside: u8, mut joins: impl FnMut(usize) -> bool) -> [u8; 12] {
    let mut next = [NONE; 12];
    for (face, (corners, edges)) in FACES.iter().zip(&FACE_EDGES).enumerate() {
        let is_in = corners.map(|c| (inside >> c) & 1 == 1);
        let entering = |k: usize| !is_in[k] && is_in[(k + 1) % 4];
        let leaving = |k: usize| is_in[k] && !is_in[(k + 1) % 4];
        let ambiguous = is_in[0] == is_in[2] && is_in[1] == is_in[3] && is_in[0] != is_in[1];
        // Joined, each segment cuts off an outside corner; else an inside one.
        let joined = ambiguous && joins(face);
        for k in (0..4).filter(|&k| entering(k)) {
            let end = if joined {
                (k + 3) % 4
            } else {
                (1..4)
                    .map(|s| (k + s) % 4)
                    .find(|&j| leaving(j))
                    .unwrap_or(k)
            };
            next[edges[k] as usize] = edges[end];
        }
    }
    next
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A corner's position in the unit cube.
    fn corner(c: u8) -> Vec3 {
        Vec3::new(
            f32::from(c & 1),
            f32::from((c >> 1) & 1),
            f32::from((c >> 2) & 1),
        )
    }

    #[test]
    fn the_cube_tables_agree() {
        for (f, (corners, edges)) in FACES.iter().zip(&FACE_EDGES).enumerate() {
            // Face f lies across axis f / 2, counter-clockwise seen from outside.
            let [a, b, c, _] = corners.map(corner);
            let centre = corners.map(corner).iter().sum::<Vec3>() / 4.0 - Vec3::splat(0.5);
            assert_eq!(centre.abs().max_element(), 0.5);
            assert_eq!(centre[f / 2], if f % 2 == 1 { 0.5 } else { -0.5 });
            assert!(
                (b - a).cross(c - b).dot(centre) > 0.0,
                "face {f} is clockwise"
            );
            for k in 0..4 {
                let [p, q] = EDGES[edges[k] as usize];
                let ends = [corners[k], corners[(k + 1) % 4]];
                assert!(ends == [p, q] || ends == [q, p], "face {f}, edge {k}");
            }
        }
        for (e, [p, q]) in EDGES.iter().enumerate() {
            assert_eq!(
                q ^ p,
                1 << (e / 4),
                "edge {e} runs along its axis from its low end"
            );
            let mut faces = 0;
            for (f, edges) in FACE_EDGES.iter().enumerate() {
                if edges.contains(&(e as u8)) {
                    faces += 1;
                    for other in edges {
                        assert!((SHARES_A_FACE[e] >> other) & 1 == 1, "{e}, {other} on {f}");
                    }
                }
            }
            assert_eq!(faces, 2);
            assert_eq!(
                SHARES_A_FACE[e].count_ones(),
                7,
                "itself and the three others on each of its two faces"
            );
        }
    }

    #[test]
    fn every_pattern_of_corners_gives_closed_loops() {
        for inside in 0..=u8::MAX {
            for joined in [false, true] {
                let next = loop_successors(inside, |_| joined);
                let crossed = |e: usize| {
                    let [p, q] = EDGES[e];
                    ((inside >> p) & 1) != ((inside >> q) & 1)
                };
                let mut arrivals = [0; 12];
                for e in 0..12 {
                    assert_eq!(next[e] != NONE, crossed(e), "{inside:08b}, edge {e}");
                    if next[e] != NONE {
                        arrivals[usize::from(next[e])] += 1;
                        // A loop has at least three crossings.
                        let after = usize::from(next[usize::from(next[e])]);
                        assert!(after != e && usize::from(next[e]) != e, "{inside:08b}");
                    }
                }
                // Each crossed edge follows exactly one other.
                for (e, &count) in arrivals.iter().enumerate() {
                    assert_eq!(count, usize::from(crossed(e)), "{inside:08b}, edge {e}");
                }
            }
        }
    }

    #[test]
    fn a_loop_around_one_corner_faces_away_from_the_inside() {
        // With the crossings at the edges' midpoints, the loop around a corner alone inside
        // turns counter-clockwise seen from outside: its normal points into the cube, away
        // from the corner; and the other way round where the corner alone is outside.
        for c in 0..8u8 {
            for (inside, away) in [(1u8 << c, 1.0), (!(1u8 << c), -1.0)] {
                let next = loop_successors(inside, |_| false);
                let start = (0..12).find(|&e| next[e] != NONE).unwrap();
                let mut ring = vec![start];
                while usize::from(next[*ring.last().unwrap()]) != start {
                    ring.push(usize::from(next[*ring.last().unwrap()]));
                }
                assert_eq!(ring.len(), 3);
                let [a, b, d] = [0, 1, 2].map(|k| {
                    let [p, q] = EDGES[ring[k]];
                    (corner(p) + corner(q)) / 2.0
                });
                let normal = (b - a).cross(d - a);
                assert!(
                    normal.dot(Vec3::splat(0.5) - corner(c)) * away > 0.0,
                    "corner {c}"
                );
            }
        }
    }
}
