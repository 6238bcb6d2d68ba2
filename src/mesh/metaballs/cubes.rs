//! The metaballs' polygonization: marching cubes whose ambiguities are decided on the faces.
//!
//! It replaced Naive Surface Nets, which puts one vertex in each cell: where two sheets of the
//! surface pass through one cell (the necks where blobs merge and split) they share it, a face
//! crossed four times gave an edge of four triangles, and the quads folded around the shared
//! vertex faced inward. Here each cell's surface is traced as closed loops of edge crossings over
//! the cell's faces, a loop for each sheet, and a face crossed four times is decided by the field
//! itself at its saddle, from that face's data alone, so the two cells that share it agree. The
//! crossings are the field's own roots on the edges. Each loop is split into the triangles that
//! face the field's outward direction best.
//!
//! Every edge of the mesh has exactly two triangles, by construction: a crossing is one vertex
//! shared by the four cells around its edge; each face segment between two crossings is a side
//! of one triangle on either side of the face; the diagonals that split a loop never join two
//! crossings of one face, so no other cell can make them; and a vertex added inside a loop
//! belongs to it alone.

use glam::Vec3;

use super::cube_tables::{EDGES, NONE, SHARES_A_FACE, loop_successors};
use super::{Blob, LEVEL, field, gradient, hessian};

/// The surface f = LEVEL of the `blobs`' field, polygonized on a grid of `resolution` cells
/// along the box [-1, 1]³.
pub(super) fn surface(blobs: &[Blob], resolution: u32) -> Surface {
    let grid = Samples::new(blobs, resolution);
    Polygonizer::new(blobs, &grid).run()
}

/// The field sampled on the polygonization's grid of points, fixed in the box.
struct Samples {
    /// Points along each axis: the cells plus one.
    n: usize,
    /// The cells' edge.
    cell: f32,
    /// LEVEL - f at each point, x fastest: negative inside.
    values: Vec<f32>,
    /// Each row along x (y, z): its first and last point inside (first after last where none),
    /// so that the rows' outside ends, most of the box, are never visited.
    spans: Vec<(usize, usize)>,
}

impl Samples {
    fn new(blobs: &[Blob], resolution: u32) -> Self {
        let n = resolution as usize + 1;
        let cell = 2.0 / resolution as f32;
        let point = |i: u32| -1.0 + i as f32 * cell;
        // Each blob adds only where it reaches (compact support).
        let mut values = vec![LEVEL; n * n * n];
        for b in blobs {
            // |x - c|² / R² is separable: one table per axis, then one add per grid point.
            let axis = |c: f32| {
                let first = ((c - b.radius + 1.0) / cell).floor().max(0.0) as u32;
                let last = (((c + b.radius + 1.0) / cell).ceil() as u32).min(resolution);
                let squares: Vec<f32> = (first..=last)
                    .map(|i| (point(i) - c).powi(2) / (b.radius * b.radius))
                    .collect();
                (first as usize, squares)
            };
            let ((x0, xs), (y0, ys), (z0, zs)) =
                (axis(b.centre.x), axis(b.centre.y), axis(b.centre.z));
            for (z, dz) in (z0..).zip(&zs) {
                for (y, dy) in (y0..).zip(&ys) {
                    let yz = dy + dz;
                    if yz >= 1.0 {
                        continue;
                    }
                    // x is the fastest axis: a row is contiguous.
                    let row = (z * n + y) * n + x0;
                    for (value, dx) in values[row..row + xs.len()].iter_mut().zip(&xs) {
                        let t = 1.0 - (dx + yz);
                        if t > 0.0 {
                            *value -= t * t * t;
                        }
                    }
                }
            }
        }
        let spans = values
            .chunks_exact(n)
            .map(|row| {
                let first = row.iter().position(|v| *v < 0.0);
                let last = row.iter().rposition(|v| *v < 0.0);
                first.zip(last).unwrap_or((usize::MAX, 0))
            })
            .collect();
        Self {
            n,
            cell,
            values,
            spans,
        }
    }

    /// The first and last x inside on any of the rows of points (y, z).
    fn span<const K: usize>(&self, rows: [(usize, usize); K]) -> (usize, usize) {
        rows.iter()
            .map(|&(y, z)| self.spans[z * self.n + y])
            .fold((usize::MAX, 0), |(lo, hi), (a, b)| (lo.min(a), hi.max(b)))
    }

    /// The position of the point (x, y, z).
    fn point(&self, [x, y, z]: [usize; 3]) -> Vec3 {
        Vec3::new(x as f32, y as f32, z as f32) * self.cell - Vec3::ONE
    }
}

/// No vertex, in the crossings' tables.
const NO_VERTEX: u32 = u32::MAX;

/// Newton's steps toward the field's saddle on an ambiguous face.
const SADDLE_STEPS: usize = 3;

/// Whether the inside joins across the ambiguous face through the grid points `corner`,
/// `corner` + a cell along `axes[0]`, along `axes[1]` and along both, whose values are `values`
/// in that order: whether the field's own saddle on the face is inside. The bilinear
/// interpolation of the four values (the asymptotic decider) guesses wrongly where one value is
/// all but zero: at t = 4.9167 it joined, across a face, two sheets that the field keeps apart
/// there, and the loop that ran between them faced inward. Its saddle is the first guess, which
/// Newton's steps on the field restricted to the face refine. All of it comes from the face
/// alone, in an order fixed by the face, so the two cells that share it decide alike.
fn joins_across(
    grid: &Samples,
    blobs: &[Blob],
    corner: [usize; 3],
    axes: [usize; 2],
    values: [f32; 4],
) -> bool {
    let [v00, v10, v01, v11] = values;
    // Not zero: the two diagonals' values have opposite signs.
    let twist = v00 - v10 - v01 + v11;
    let mut uv = [(v00 - v01) / twist, (v00 - v10) / twist].map(|t| t.clamp(0.0, 1.0));
    let origin = grid.point(corner);
    let at = |uv: [f32; 2]| {
        let mut p = origin;
        p[axes[0]] += uv[0] * grid.cell;
        p[axes[1]] += uv[1] * grid.cell;
        p
    };
    for _ in 0..SADDLE_STEPS {
        let p = at(uv);
        let (g, h) = (gradient(blobs, p), hessian(blobs, p));
        let [u, v] = axes;
        let (a, b, d) = (h.col(u)[u], h.col(u)[v], h.col(v)[v]);
        let det = a * d - b * b;
        // Newton heads for the nearest point where the slope is flat: where the Hessian on the
        // face is definite, that is a peak or a pit, not the saddle.
        if det.is_nan() || det >= 0.0 {
            break;
        }
        let step = [(d * g[u] - b * g[v]) / det, (a * g[v] - b * g[u]) / det];
        uv = [0, 1].map(|k| (uv[k] - step[k] / grid.cell).clamp(0.0, 1.0));
    }
    field(blobs, at(uv)) > LEVEL
}

/// Steps of the root search on an edge: Illinois' regula falsi gains about a digit and a half a
/// step from the linear interpolation's guess.
const ROOT_STEPS: usize = 6;

/// A value of LEVEL - f close enough to stop at: the field's gradient is of order 1 near the
/// surface, so about a millionth of the box, a ten-thousandth of the finest cell.
const ROOT_TOLERANCE: f32 = 1e-6;

/// A crossing lies at least this fraction of its edge from either end. Where the field is all
/// but zero at a grid point, the crossings on its edges would meet there and the triangles
/// between them have no area, or a normal that rounding decides; a hundredth of a cell is far
/// under the polygonization's own error.
const MIN_EDGE_FRACTION: f32 = 0.01;

/// Where the surface crosses the edge `origin` + t `step`, t in [0, 1], whose ends have the
/// values `ends` (LEVEL - f, of opposite signs): the root of the field itself, not of its
/// linear interpolation. Where two sheets of the surface pass within a cell of each other (the
/// moment two blobs merge or split), the interpolated root can land beyond the field's saddle
/// between them, where its gradient, the outward direction, faces the other way.
fn root_on_edge(blobs: &[Blob], origin: Vec3, step: Vec3, ends: [f32; 2]) -> f32 {
    let ([mut lo, mut hi], [mut a, mut b]) = ([0.0f32, 1.0], ends);
    // Which end the last step moved: -1 the low one, 1 the high one.
    let mut moved = 0;
    let mut t = a / (a - b);
    for _ in 0..ROOT_STEPS {
        let value = LEVEL - field(blobs, origin + t * step);
        if value.abs() <= ROOT_TOLERANCE {
            break;
        }
        // Illinois: where the same end moves twice, the other end's value is halved, so that
        // it moves too (plain regula falsi keeps one end for good on a convex stretch).
        if (value < 0.0) == (a < 0.0) {
            (lo, a) = (t, value);
            if moved == -1 {
                b *= 0.5;
            }
            moved = -1;
        } else {
            (hi, b) = (t, value);
            if moved == 1 {
                a *= 0.5;
            }
            moved = 1;
        }
        t = lo + (hi - lo) * a / (a - b);
    }
    t.clamp(MIN_EDGE_FRACTION, 1.0 - MIN_EDGE_FRACTION)
}

/// A loop's split is kept when each of its triangles is within this cosine of the outward
/// direction; else a vertex inside the loop may do better.
const GOOD_ENOUGH: f32 = 0.5;

/// Steps that move the vertex of a fan over a loop toward where its triangles all face outward.
const CENTRE_STEPS: usize = 12;

/// The cosine between `u` and `v`, -1 where either has no length.
fn cosine(u: Vec3, v: Vec3) -> f32 {
    let lengths = (u.length_squared() * v.length_squared()).sqrt();
    if lengths > 0.0 {
        u.dot(v) / lengths
    } else {
        -1.0
    }
}

/// The outward unit normal, -∇f normalized (f grows inward).
fn outward(blobs: &[Blob], p: Vec3) -> Vec3 {
    (-gradient(blobs, p)).normalize_or(Vec3::X)
}

/// The polygonized surface in the box, before scaling.
pub(super) struct Surface {
    pub(super) positions: Vec<Vec3>,
    /// Outward unit normals from the field's gradient.
    pub(super) normals: Vec<Vec3>,
    pub(super) indices: Vec<u32>,
}

struct Polygonizer<'a> {
    blobs: &'a [Blob],
    grid: &'a Samples,
    surface: Surface,
    /// The vertex where the surface crosses each edge from the points of two consecutive planes
    /// z (even, odd): [axis][y n + x] in each, [`NO_VERTEX`] where it does not. A layer of
    /// cells reads the planes below and above it, so two are all it keeps.
    crossings: [Vec<u32>; 2],
}

impl<'a> Polygonizer<'a> {
    fn new(blobs: &'a [Blob], grid: &'a Samples) -> Self {
        let plane = 3 * grid.n * grid.n;
        Self {
            blobs,
            grid,
            surface: Surface {
                positions: Vec::new(),
                normals: Vec::new(),
                indices: Vec::new(),
            },
            crossings: [vec![NO_VERTEX; plane], vec![NO_VERTEX; plane]],
        }
    }

    /// Every layer of cells, bottom to top.
    fn run(mut self) -> Surface {
        let cells = self.grid.n - 1;
        self.find_crossings(0, 0..2);
        for z in 0..cells {
            self.find_crossings(z, 2..3);
            self.find_crossings(z + 1, 0..2);
            for y in 0..cells {
                // A cell is crossed only where one of its corners is inside.
                let rows = [(y, z), (y + 1, z), (y, z + 1), (y + 1, z + 1)];
                let (lo, hi) = self.grid.span(rows);
                for x in lo.saturating_sub(1)..=hi.min(cells - 1) {
                    self.cell([x, y, z]);
                }
            }
        }
        self.surface
    }

    /// The crossings of the edges along `axes` from the points of plane `z`.
    fn find_crossings(&mut self, z: usize, axes: std::ops::Range<usize>) {
        let n = self.grid.n;
        let mut slots = std::mem::take(&mut self.crossings[z % 2]);
        for axis in axes {
            slots[axis * n * n..(axis + 1) * n * n].fill(NO_VERTEX);
            let stride = [1, n, n * n][axis];
            let rows = if axis == 1 { n - 1 } else { n };
            let last = if axis == 0 { n - 2 } else { n - 1 };
            for y in 0..rows {
                // An edge is crossed only where one of its ends is inside.
                let (lo, hi) = match axis {
                    0 => self.grid.span([(y, z)]),
                    1 => self.grid.span([(y, z), (y + 1, z)]),
                    _ => self.grid.span([(y, z), (y, z + 1)]),
                };
                let lo = if axis == 0 { lo.saturating_sub(1) } else { lo };
                for x in lo..=hi.min(last) {
                    let i = (z * n + y) * n + x;
                    let (a, b) = (self.grid.values[i], self.grid.values[i + stride]);
                    if (a < 0.0) != (b < 0.0) {
                        let origin = self.grid.point([x, y, z]);
                        let step = Vec3::AXES[axis] * self.grid.cell;
                        let t = root_on_edge(self.blobs, origin, step, [a, b]);
                        slots[(axis * n + y) * n + x] = self.add_vertex(origin + t * step);
                    }
                }
            }
        }
        self.crossings[z % 2] = slots;
    }

    fn add_vertex(&mut self, p: Vec3) -> u32 {
        let s = &mut self.surface;
        s.positions.push(p);
        s.normals.push(outward(self.blobs, p));
        (s.positions.len() - 1) as u32
    }

    /// The crossing on edge `e` of the cell whose lowest corner is the point `corner`.
    fn crossing(&self, [x, y, z]: [usize; 3], e: usize) -> u32 {
        let [c, _] = EDGES[e];
        let bit = |k: u8| usize::from((c >> k) & 1);
        let n = self.grid.n;
        let slot = ((e / 4) * n + y + bit(1)) * n + x + bit(0);
        self.crossings[(z + bit(2)) % 2][slot]
    }

    /// The cell whose lowest corner is the point `corner`: its loops, each triangulated.
    fn cell(&mut self, corner: [usize; 3]) {
        let [x, y, z] = corner;
        let n = self.grid.n;
        let base = (z * n + y) * n + x;
        let values: [f32; 8] = std::array::from_fn(|c| {
            self.grid.values[base + (c & 1) + ((c >> 1) & 1) * n + (c >> 2) * n * n]
        });
        let inside = (0..8).fold(0u8, |bits, c| bits | u8::from(values[c] < 0.0) << c);
        if inside == 0 || inside == u8::MAX {
            return;
        }
        let next = loop_successors(inside, |face| {
            // The face's lowest corner and its axes in order, as the cell across it sees them.
            let (axis, far) = (face / 2, face % 2);
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let axes = [u.min(v), u.max(v)];
            let mut point = corner;
            point[axis] += far;
            let four = [
                0,
                1 << axes[0],
                1 << axes[1],
                (1 << axes[0]) | (1 << axes[1]),
            ];
            let four = four.map(|bits| values[(far << axis) | bits]);
            joins_across(self.grid, self.blobs, point, axes, four)
        });
        let mut traced = 0u16;
        for start in 0..12 {
            if next[start] == NONE || (traced >> start) & 1 == 1 {
                continue;
            }
            let (mut edges, mut ring, mut len) = ([0u8; 12], [0u32; 12], 0);
            let mut e = start;
            loop {
                traced |= 1 << e;
                edges[len] = e as u8;
                ring[len] = self.crossing(corner, e);
                len += 1;
                e = usize::from(next[e]);
                if e == start {
                    break;
                }
            }
            self.triangulate(&edges[..len], &ring[..len]);
        }
    }

    /// How well the triangle (a, b, c) faces outward, `normals` the sum of its vertices'
    /// normals: the cosine between its geometric normal and the field's outward direction at its
    /// centroid, which must be positive, and where it is, the least of that and the cosine with
    /// the vertices' mean normal. A triangle facing against the field scores under -2 (below
    /// any other), one facing against only its vertices' normals from -1 to 0.
    fn facing(&self, [a, b, c]: [Vec3; 3], normals: Vec3) -> f32 {
        let face = (b - a).cross(c - a);
        let field = cosine(face, -gradient(self.blobs, (a + b + c) / 3.0));
        if field > 0.0 {
            field.min(cosine(face, normals))
        } else {
            field - 2.0
        }
    }

    /// How well the triangle of the vertices `triangle` faces outward.
    fn vertices_facing(&self, triangle: [u32; 3]) -> f32 {
        let s = &self.surface;
        let [a, b, c] = triangle.map(|v| v as usize);
        let positions = [s.positions[a], s.positions[b], s.positions[c]];
        self.facing(positions, s.normals[a] + s.normals[b] + s.normals[c])
    }

    /// Splits a loop into triangles, counter-clockwise seen from outside as the loop runs: of
    /// all the ways to split it by diagonals, the one whose worst triangle faces outward best;
    /// where even that faces badly, a fan from a vertex inside the loop if one does better
    /// (some 45 loops of the 2.3 million in a cycle at the default resolution).
    fn triangulate(&mut self, edges: &[u8], ring: &[u32]) {
        let (split, facing) = self.best_split(edges, ring);
        if facing < GOOD_ENOUGH
            && let Some(centre) = self.better_centre(ring, facing)
        {
            let c = self.add_vertex(centre);
            for (k, &a) in ring.iter().enumerate() {
                let b = ring[(k + 1) % ring.len()];
                self.surface.indices.extend_from_slice(&[c, a, b]);
            }
            return;
        }
        // Each stretch (i, k) of the loop, from the whole (0, len - 1) down: the triangle on its
        // chord, then the stretches on the triangle's other two sides.
        let mut pending = [(0, 0); 12];
        pending[0] = (0, ring.len() - 1);
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (i, k) = pending[top];
            if k >= i + 2 {
                let j = usize::from(split[i][k]);
                self.surface
                    .indices
                    .extend_from_slice(&[ring[i], ring[j], ring[k]]);
                pending[top] = (i, j);
                pending[top + 1] = (j, k);
                top += 2;
            }
        }
    }

    /// The split of a loop by diagonals whose worst triangle faces outward best, by dynamic
    /// programming over the loop's stretches (of a loop of k crossings, each of its k(k - 1)
    /// (k - 2) / 6 triangles is measured once): for each stretch (i, k) the crossing j of the
    /// triangle on its chord, and the worst facing of the whole loop's split. A diagonal may not
    /// join two crossings of one face: the cell across it could make it too, and it would have
    /// four triangles.
    fn best_split(&self, edges: &[u8], ring: &[u32]) -> ([[u8; 12]; 12], f32) {
        let len = ring.len();
        let joinable = |i: usize, k: usize| {
            k == i + 1
                || (i == 0 && k == len - 1)
                || (SHARES_A_FACE[usize::from(edges[i])] >> edges[k]) & 1 == 0
        };
        let mut split = [[0u8; 12]; 12];
        // The worst facing in the best split of each stretch; a side needs none.
        let mut worst = [[f32::NEG_INFINITY; 12]; 12];
        for i in 0..len - 1 {
            worst[i][i + 1] = f32::INFINITY;
        }
        for span in 2..len {
            for i in 0..len - span {
                let k = i + span;
                if !joinable(i, k) {
                    continue;
                }
                for j in i + 1..k {
                    let sides = worst[i][j].min(worst[j][k]);
                    if sides <= worst[i][k] {
                        continue;
                    }
                    let facing = sides.min(self.vertices_facing([ring[i], ring[j], ring[k]]));
                    if facing > worst[i][k] {
                        (worst[i][k], split[i][k]) = (facing, j as u8);
                    }
                }
            }
        }
        (split, worst[0][len - 1])
    }

    /// A vertex for a fan over the whole loop whose worst triangle faces outward better than
    /// `facing`, if one is found: from the loop's centroid, moved toward where each triangle
    /// faces the field's outward direction, within the loop's bounds (so in the cell).
    fn better_centre(&self, ring: &[u32], facing: f32) -> Option<Vec3> {
        let s = &self.surface;
        let len = ring.len();
        let at = |k: usize| s.positions[ring[k % len] as usize];
        let (lo, hi) = (0..len).fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), k| {
            (lo.min(at(k)), hi.max(at(k)))
        });
        let fan_facing = |centre: Vec3| {
            let normal = outward(self.blobs, centre);
            (0..len)
                .map(|k| {
                    let (a, b) = (ring[k] as usize, ring[(k + 1) % len] as usize);
                    let normals = normal + s.normals[a] + s.normals[b];
                    self.facing([centre, s.positions[a], s.positions[b]], normals)
                })
                .fold(f32::INFINITY, f32::min)
        };
        let mut centre = (0..len).map(at).sum::<Vec3>() / len as f32;
        let mut best = (fan_facing(centre), centre);
        // The triangle (c, a, b) faces g where (a - c) × (b - c) · g = a × b · g + c · (a - b) × g
        // is positive: for each triangle (g held) a half-space of c. Each step moves c onto the
        // worst triangle's plane of a small positive margin (Agmon and Motzkin's relaxation),
        // which heads for a point of all the half-spaces, where they meet.
        for _ in 0..CENTRE_STEPS {
            let worst = (0..len)
                .map(|k| {
                    let (a, b) = (at(k), at(k + 1));
                    let g = (-gradient(self.blobs, (centre + a + b) / 3.0)).normalize_or_zero();
                    let margin = 0.25 * (a - b).length() * (hi - lo).max_element();
                    (
                        (a - centre).cross(b - centre).dot(g) - margin,
                        (a - b).cross(g),
                    )
                })
                .min_by(|x, y| x.0.total_cmp(&y.0));
            let Some((short, w)) = worst.filter(|w| w.0 < 0.0) else {
                break;
            };
            let moved = centre - short * w / w.length_squared().max(f32::MIN_POSITIVE);
            centre = moved.clamp(lo, hi);
            let f = fan_facing(centre);
            if f > best.0 {
                best = (f, centre);
            }
        }
        (best.0 > facing).then_some(best.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_are_the_fields_own_roots() {
        // One blob: along an edge from its centre outward, the crossing is where
        // (1 - d² / R²)³ = LEVEL, not where a straight line between the ends puts it.
        let blob = Blob {
            centre: Vec3::ZERO,
            radius: 0.5,
        };
        let exact = 0.5 * (1.0 - LEVEL.cbrt()).sqrt();
        let (origin, step) = (Vec3::new(0.25, 0.0, 0.0), Vec3::new(0.125, 0.0, 0.0));
        let ends = [origin, origin + step].map(|p| LEVEL - field(&[blob], p));
        let t = root_on_edge(&[blob], origin, step, ends);
        let linear = ends[0] / (ends[0] - ends[1]);
        assert!((origin.x + t * step.x - exact).abs() < 1e-5, "{t}");
        assert!(
            (origin.x + linear * step.x - exact).abs() > 1e-3,
            "{linear}"
        );
    }
}
