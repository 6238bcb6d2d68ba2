//! The plane's impulses made once per frame instead of once per pixel. Eq. 4 on the grid of cells
//! of size r (plane.rs) has every pixel regenerate the impulses of its 3×3 cells (about 183 at
//! the reference demo) to use the ones within r (about 64). Here each cell of the window an image
//! needs is generated once (`generate_tile`; on the GPU a compute pass,
//! shaders/impulse_tiles_generate.wgsl), its impulses bucketed by a 4×4 grid of sub-cells, and a
//! pixel reads only the sub-cells its disk of radius r reaches, row by row (`plane_noise_tiled`,
//! shaders/plane_tiled.wgsl). The impulses, and so the noise, are those of plane.rs; only the
//! order of the sum differs (float rounding).
//!
//! A cell with more impulses than a slot holds, or outside the window, is made by the pixel as in
//! plane.rs, so no capacity changes the noise.

use super::kernel::FilteredKernel;
use super::plane::{PlaneNoise, ViewCells, next_impulse};
use super::prng::{Lcg, MAX_IMPULSES_PER_CELL, cell_seed};
use serde::{Deserialize, Serialize};

/// Sub-cells per cell side: the buckets a cell's impulses are sorted into.
pub const SUBCELLS: u32 = 4;
/// Buckets per cell, their ends packed a byte each into four words.
pub const BUCKETS: usize = (SUBCELLS * SUBCELLS) as usize;
/// The last bucket end of a cell whose impulses did not fit its slot (ends are at most 192).
pub const OVERFLOW: u32 = 255;
/// How far a pixel looks, in cells: the support r with a margin for float rounding, so that every
/// impulse the per-pixel test `d² < r²` keeps is read.
pub const REACH: f32 = 1.0001;
/// At most this many cells in a window (a quarter of a 2048² view at one cell per 2 pixels).
pub const MAX_TILE_CELLS: u64 = 1 << 20;
/// At most this many bytes of impulses in a window; beyond it the pixels make their own.
pub const MAX_TILE_BYTES: u64 = 64 << 20;
/// Bytes of one stored impulse (x, y, weight, ω as f32).
pub const IMPULSE_BYTES: u64 = 16;

const _: () = assert!(MAX_IMPULSES_PER_CELL < OVERFLOW);

/// Where the plane's pixels get their impulses (the setting `plane_impulses`); the same noise
/// either way. Software renderers (lavapipe, SwiftShader) run `per-pixel` faster: they read
/// memory slower than they compute the generator (`gabor-lab bench`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlaneImpulses {
    /// Every pixel makes the impulses of its 3×3 cells (plane.rs).
    #[default]
    PerPixel,
    /// A compute pass makes each cell's impulses once per frame; pixels read those in reach.
    PerFrame,
}

impl PlaneImpulses {
    pub const ALL: [PlaneImpulses; 2] = [PlaneImpulses::PerPixel, PlaneImpulses::PerFrame];

    pub fn name(self) -> &'static str {
        match self {
            PlaneImpulses::PerPixel => "per-pixel",
            PlaneImpulses::PerFrame => "per-frame",
        }
    }

    pub fn from_name(text: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == text)
    }
}

/// The cells an image needs: `size` cells from `origin`, each with a slot of `capacity`
/// impulses. Field for field the uniform of shaders/impulse_tiles.wgsl (gpu/impulse_tiles.rs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TileWindow {
    pub origin: [i32; 2],
    pub size: [u32; 2],
    pub capacity: u32,
}

/// The impulses of a window's cells, bucketed: what the compute pass writes.
#[derive(Clone, Debug, PartialEq)]
pub struct ImpulseTiles {
    pub window: TileWindow,
    /// Per cell, the end of each bucket (a byte each, bucket b in word b/4 at byte b%4); the last
    /// one [`OVERFLOW`] where the cell did not fit.
    pub bucket_ends: Vec<[u32; 4]>,
    /// Per cell, `capacity` slots of (x, y, weight, ω), sorted by bucket.
    pub impulses: Vec<[f32; 4]>,
}

/// The slot size for a mean of `-ln(exp_neg_mean)` impulses per cell: the mean and six of its
/// standard deviations, and 8 more, in multiples of 4 (a cell fuller than this is about
/// 10⁻⁹ likely at the reference demo and is then made by the pixel).
pub fn slot_capacity(exp_neg_mean: f32) -> u32 {
    let mean = if exp_neg_mean > 0.0 {
        -f64::from(exp_neg_mean).ln()
    } else {
        f64::from(MAX_IMPULSES_PER_CELL)
    };
    let wanted = (mean + 6.0 * mean.sqrt() + 8.0).ceil() as u32;
    wanted.next_multiple_of(4).min(MAX_IMPULSES_PER_CELL)
}

impl TileWindow {
    /// The window of every cell the pixels of a `width` × `height` image at `cells` read (each
    /// pixel's cell and its 8 neighbours, one more for rounding), or why it is not made: the
    /// image is empty, its cells are not finite, or they exceed [`MAX_TILE_CELLS`] or
    /// `max_bytes` of slots.
    pub fn for_image(
        cells: &ViewCells,
        width: u32,
        height: u32,
        capacity: u32,
        max_bytes: u64,
    ) -> Result<Self, String> {
        if width == 0 || height == 0 {
            return Err("the image is empty".into());
        }
        let (w, h) = (width as f32, height as f32);
        let corner = |x: f32, y: f32| {
            [
                cells.frac[0] + (cells.step[0] * x + cells.step[1] * y),
                cells.frac[1] + (cells.step[2] * x + cells.step[3] * y),
            ]
        };
        let corners = [
            corner(0.0, 0.0),
            corner(w, 0.0),
            corner(0.0, h),
            corner(w, h),
        ];
        let mut low = [f64::INFINITY; 2];
        let mut high = [f64::NEG_INFINITY; 2];
        for c in corners {
            for axis in 0..2 {
                low[axis] = low[axis].min(f64::from(c[axis]).floor());
                high[axis] = high[axis].max(f64::from(c[axis]).floor());
            }
        }
        let mut origin = [0i32; 2];
        let mut size = [0u32; 2];
        for axis in 0..2 {
            let span = high[axis] - low[axis] + 5.0;
            if !span.is_finite() || span > MAX_TILE_CELLS as f64 {
                return Err(format!("{span} cells across is more than a window holds"));
            }
            origin[axis] = (i64::from(cells.base[axis]) + low[axis] as i64 - 2) as i32;
            size[axis] = span as u32;
        }
        let count = u64::from(size[0]) * u64::from(size[1]);
        let bytes = count * u64::from(capacity) * IMPULSE_BYTES;
        if count > MAX_TILE_CELLS || bytes > max_bytes {
            return Err(format!(
                "{count} cells ({bytes} bytes of impulses) are more than a window holds ({MAX_TILE_CELLS} cells, {max_bytes} bytes)"
            ));
        }
        Ok(Self {
            origin,
            size,
            capacity,
        })
    }

    pub fn cell_count(&self) -> usize {
        self.size[0] as usize * self.size[1] as usize
    }

    /// The index of `cell` in the window, or None outside it.
    pub fn tile_index(&self, cell: [i32; 2]) -> Option<usize> {
        let x = cell[0].wrapping_sub(self.origin[0]) as u32;
        let y = cell[1].wrapping_sub(self.origin[1]) as u32;
        (x < self.size[0] && y < self.size[1])
            .then(|| y as usize * self.size[0] as usize + x as usize)
    }
}

/// The bucket of an impulse at (x, y) in its cell's units: sub-cell row-major.
pub fn bucket_of(ux: f32, uy: f32) -> usize {
    let sub = |u: f32| ((u * SUBCELLS as f32) as u32).min(SUBCELLS - 1);
    (sub(uy) * SUBCELLS + sub(ux)) as usize
}

/// The impulses of bucket `b` of a cell: slots [start, end).
pub fn bucket_range(ends: &[u32; 4], b: usize) -> (u32, u32) {
    let end_of = |b: usize| (ends[b / 4] >> ((b % 4) * 8)) & 0xff;
    let start = if b == 0 { 0 } else { end_of(b - 1) };
    (start, end_of(b))
}

/// Whether a cell's impulses are in its slot.
pub fn fits(ends: &[u32; 4]) -> bool {
    (ends[3] >> 24) != OVERFLOW
}

/// Makes `cell`'s impulses (as plane.rs draws them) into `slot`, sorted by bucket, and returns
/// the packed bucket ends: the impulses drawn twice, once to count the buckets and once to place
/// them, so nothing but the slot is stored. A cell over `slot.len()` is marked [`OVERFLOW`].
pub fn generate_tile(noise: &PlaneNoise, cell: [i32; 2], slot: &mut [[f32; 4]]) -> [u32; 4] {
    let mut rng = Lcg::new(cell_seed(cell[0], cell[1], noise.seed));
    let count = rng.next_poisson(noise.exp_neg_mean);
    if count as usize > slot.len() {
        return [0, 0, 0, OVERFLOW << 24];
    }
    let first = rng;
    let mut counts = [0u32; BUCKETS];
    for _ in 0..count {
        let [ux, uy, _, _] = next_impulse(&mut rng);
        counts[bucket_of(ux, uy)] += 1;
    }
    let mut next = [0u32; BUCKETS];
    let mut ends = [0u32; 4];
    let mut end = 0;
    for b in 0..BUCKETS {
        next[b] = end;
        end += counts[b];
        ends[b / 4] |= end << ((b % 4) * 8);
    }
    let mut rng = first;
    for _ in 0..count {
        let impulse = next_impulse(&mut rng);
        let b = bucket_of(impulse[0], impulse[1]);
        slot[next[b] as usize] = impulse;
        next[b] += 1;
    }
    ends
}

impl ImpulseTiles {
    /// Every cell of `window` made by [`generate_tile`] (the compute pass's CPU twin).
    pub fn generate(noise: &PlaneNoise, window: TileWindow) -> Self {
        let capacity = window.capacity as usize;
        let mut impulses = vec![[0.0; 4]; window.cell_count() * capacity];
        let mut bucket_ends = Vec::with_capacity(window.cell_count());
        for (t, slot) in impulses.chunks_mut(capacity.max(1)).enumerate() {
            let x = (t % window.size[0] as usize) as i32;
            let y = (t / window.size[0] as usize) as i32;
            let cell = [
                window.origin[0].wrapping_add(x),
                window.origin[1].wrapping_add(y),
            ];
            bucket_ends.push(generate_tile(noise, cell, &mut slot[..capacity]));
        }
        bucket_ends.resize(window.cell_count(), [0, 0, 0, OVERFLOW << 24]);
        Self {
            window,
            bucket_ends,
            impulses,
        }
    }

    /// The cell's index where its impulses are in the tiles.
    fn usable(&self, cell: [i32; 2]) -> Option<usize> {
        self.window
            .tile_index(cell)
            .filter(|&t| fits(&self.bucket_ends[t]))
    }
}

/// What one evaluation from the tiles did: its complex sum and the impulses it read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TiledValue {
    pub sum: [f32; 2],
    pub read: u32,
}

impl PlaneNoise {
    /// [`PlaneNoise::plane_noise`] with the impulses read from `tiles`: the sub-cells of the 3×3
    /// cells within [`REACH`] of the point, row by row, each row cut to the chord of the disk;
    /// cells the tiles lack made here.
    pub fn plane_noise_tiled(
        &self,
        tiles: &ImpulseTiles,
        cell: [i32; 2],
        frac: [f32; 2],
        fk: &FilteredKernel,
    ) -> TiledValue {
        let (ix, iy) = (frac[0].floor(), frac[1].floor());
        let (fx, fy) = (frac[0] - ix, frac[1] - iy);
        let c = [
            cell[0].wrapping_add(ix as i32),
            cell[1].wrapping_add(iy as i32),
        ];
        let mut sum = [0.0, 0.0];
        let mut read = 0;
        if fk.amplitude == 0.0 {
            return TiledValue { sum, read };
        }
        let neighbour = |di: i32, dj: i32| [c[0].wrapping_add(di), c[1].wrapping_add(dj)];
        for dj in -1..=1 {
            for di in -1..=1 {
                let n = neighbour(di, dj);
                if tiles.usable(n).is_none() {
                    let seed = cell_seed(n[0], n[1], self.seed);
                    let v = self.cell_contribution(seed, fx - di as f32, fy - dj as f32, fk);
                    sum = [sum[0] + v[0], sum[1] + v[1]];
                }
            }
        }
        let sub = SUBCELLS as f32;
        let last = 3 * SUBCELLS as i32 - 1;
        for gy in 0..=last {
            let y0 = gy as f32 / sub - 1.0;
            let dy = (y0 - fy).max(fy - (y0 + 1.0 / sub)).max(0.0);
            if dy >= REACH {
                continue;
            }
            let half = (REACH * REACH - dy * dy).sqrt();
            let gx0 = (((fx - half + 1.0) * sub).floor() as i32).max(0);
            let gx1 = (((fx + half + 1.0) * sub).floor() as i32).min(last);
            let dj = gy / SUBCELLS as i32 - 1;
            for gx in gx0..=gx1 {
                let di = gx / SUBCELLS as i32 - 1;
                let Some(t) = tiles.usable(neighbour(di, dj)) else {
                    continue;
                };
                let b = (gy % SUBCELLS as i32 * SUBCELLS as i32 + gx % SUBCELLS as i32) as usize;
                let (start, end) = bucket_range(&tiles.bucket_ends[t], b);
                let slot = t * tiles.window.capacity as usize;
                let (px, py) = (fx - di as f32, fy - dj as f32);
                for k in start..end {
                    read += 1;
                    let impulse = tiles.impulses[slot + k as usize];
                    if let Some(v) = self.impulse_contribution(fk, px, py, impulse) {
                        sum = [sum[0] + v[0], sum[1] + v[1]];
                    }
                }
            }
        }
        TiledValue { sum, read }
    }
}

/// The impulses around one point: those its 3×3 cells hold (what a pixel makes without tiles)
/// and those within its support (what it uses).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImpulsesAround {
    pub generated: u32,
    pub contributing: u32,
}

impl PlaneNoise {
    /// Counts the impulses around cell coordinates `cell + frac` (for the benchmarks and tests).
    pub fn impulses_around(&self, cell: [i32; 2], frac: [f32; 2]) -> ImpulsesAround {
        let (ix, iy) = (frac[0].floor(), frac[1].floor());
        let (fx, fy) = (frac[0] - ix, frac[1] - iy);
        let mut counts = ImpulsesAround::default();
        for dj in -1..=1 {
            for di in -1..=1 {
                let n = [
                    cell[0].wrapping_add(ix as i32 + di),
                    cell[1].wrapping_add(iy as i32 + dj),
                ];
                let mut rng = Lcg::new(cell_seed(n[0], n[1], self.seed));
                for _ in 0..rng.next_poisson(self.exp_neg_mean) {
                    let [ux, uy, _, _] = next_impulse(&mut rng);
                    let (dx, dy) = (fx - di as f32 - ux, fy - dj as f32 - uy);
                    counts.generated += 1;
                    counts.contributing += u32::from(dx * dx + dy * dy < 1.0);
                }
            }
        }
        counts
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::Params;

    #[test]
    fn the_reference_slot_holds_the_mean_and_six_deviations() {
        let noise = PlaneNoise::new(&Params::default());
        // 64 / π = 20.4 per cell: 20.4 + 6 · 4.5 + 8 = 55.5 -> 56.
        assert_eq!(slot_capacity(noise.exp_neg_mean), 56);
        assert_eq!(slot_capacity(0.0), MAX_IMPULSES_PER_CELL);
    }

    #[test]
    fn buckets_pack_a_byte_each() {
        let mut slot = vec![[0.0; 4]; 64];
        let noise = PlaneNoise::new(&Params::default());
        let ends = generate_tile(&noise, [3, -7], &mut slot);
        let mut previous = 0;
        for b in 0..BUCKETS {
            let (start, end) = bucket_range(&ends, b);
            assert_eq!(start, previous);
            for impulse in &slot[start as usize..end as usize] {
                assert_eq!(bucket_of(impulse[0], impulse[1]), b);
            }
            previous = end;
        }
        assert!(fits(&ends));
        let mut small = vec![[0.0; 4]; 2];
        assert!(!fits(&generate_tile(&noise, [3, -7], &mut small)));
    }
}
