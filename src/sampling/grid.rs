//! The uniform grid that finds the samples near a point: cell = the kernel's support radius
//! (the caller's choice), built by counting sort into two flat arrays ready for the GPU:
//! `cell_start` (cells + 1 offsets) and the samples reordered by cell.

/// A sample as the GPU sees it: position, weight in [-1, 1], orientation in [0, 2π).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GridSample {
    pub position: [f32; 3],
    pub weight: f32,
    pub orientation: f32,
    /// The sample's index in the sampler's output.
    pub id: u32,
    pub _pad: [u32; 2],
}

/// At most this many cells; a finer grid is refused.
pub const MAX_CELLS: usize = 1 << 26;

#[derive(Clone, Debug)]
pub struct Grid {
    pub origin: [f32; 3],
    pub cell_size: f32,
    pub dims: [u32; 3],
    /// Samples of cell c are `samples[cell_start[c]..cell_start[c + 1]]`.
    pub cell_start: Vec<u32>,
    pub samples: Vec<GridSample>,
}

impl Grid {
    /// Buckets `samples` into cells of `cell_size` over the box [min, max].
    pub fn build(
        samples: &[GridSample],
        min: [f32; 3],
        max: [f32; 3],
        cell_size: f32,
    ) -> Result<Self, String> {
        if !(cell_size.is_finite() && cell_size > 0.0) {
            return Err(format!("grid cell size {cell_size} must be above 0"));
        }
        let mut dims = [1u32; 3];
        let mut cells = 1usize;
        for i in 0..3 {
            let extent = max[i] - min[i];
            if !(extent.is_finite() && extent >= 0.0) {
                return Err("the grid's box is empty or inverted".into());
            }
            dims[i] = ((extent / cell_size).ceil() as u32).max(1);
            cells = cells.saturating_mul(dims[i] as usize);
        }
        if cells > MAX_CELLS {
            return Err(format!(
                "the grid would need {cells} cells (at most {MAX_CELLS}); use a larger cell"
            ));
        }
        let mut grid = Self {
            origin: min,
            cell_size,
            dims,
            cell_start: vec![0; cells + 1],
            samples: Vec::new(),
        };
        let cell_of: Vec<u32> = samples
            .iter()
            .map(|s| grid.cell_index(grid.cell_of(s.position)))
            .collect();
        // Counting sort: count, prefix-sum, place.
        for &c in &cell_of {
            grid.cell_start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            grid.cell_start[c + 1] += grid.cell_start[c];
        }
        let mut next = grid.cell_start.clone();
        grid.samples = vec![GridSample::zeroed_sample(); samples.len()];
        for (s, &c) in samples.iter().zip(&cell_of) {
            grid.samples[next[c as usize] as usize] = *s;
            next[c as usize] += 1;
        }
        Ok(grid)
    }

    /// The cell holding p, clamped to the grid.
    pub fn cell_of(&self, p: [f32; 3]) -> [u32; 3] {
        let mut c = [0u32; 3];
        for i in 0..3 {
            let x = ((p[i] - self.origin[i]) / self.cell_size).floor();
            c[i] = (x.max(0.0) as u32).min(self.dims[i] - 1);
        }
        c
    }

    pub fn cell_index(&self, c: [u32; 3]) -> u32 {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// The sample ranges of the cells overlapping the ball of `radius` around p for which
    /// `cell_in_reach(centre, half_size)` holds, in the order the GPU's `grid_query` reads them
    /// (x fastest).
    fn cells_read<'a>(
        &'a self,
        p: [f32; 3],
        radius: f32,
        cell_in_reach: impl Fn([f32; 3], f32) -> bool + 'a,
    ) -> impl Iterator<Item = std::ops::Range<usize>> + 'a {
        let lo = self.cell_of([p[0] - radius, p[1] - radius, p[2] - radius]);
        let hi = self.cell_of([p[0] + radius, p[1] + radius, p[2] + radius]);
        let half = 0.5 * self.cell_size;
        (lo[2]..=hi[2])
            .flat_map(move |z| (lo[1]..=hi[1]).map(move |y| (y, z)))
            .flat_map(move |(y, z)| (lo[0]..=hi[0]).map(move |x| [x, y, z]))
            .filter(move |cell| {
                let centre =
                    [0, 1, 2].map(|i| self.origin[i] + (cell[i] as f32 + 0.5) * self.cell_size);
                cell_in_reach(centre, half)
            })
            .map(move |cell| {
                let c = self.cell_index(cell) as usize;
                self.cell_start[c] as usize..self.cell_start[c + 1] as usize
            })
    }

    /// The sample ranges a [`Grid::query_rows`] reads: for each row of cells along x whose
    /// (y, z) cell lies within `extent` of p (z, then y), the cells covering the x interval
    /// `span(y, z)` gives for the row's centre line (None: none of it); those cells' samples are
    /// one contiguous range, since cells are ordered x fastest (shaders/grid.wgsl
    /// `grid_query_rows`, the same rows in the same order).
    fn rows_read<'a>(
        &'a self,
        p: [f32; 3],
        extent: [f32; 3],
        span: impl Fn([f32; 2]) -> Option<[f32; 2]> + 'a,
    ) -> impl Iterator<Item = std::ops::Range<usize>> + 'a {
        let lo = self.cell_of([p[0] - extent[0], p[1] - extent[1], p[2] - extent[2]]);
        let hi = self.cell_of([p[0] + extent[0], p[1] + extent[1], p[2] + extent[2]]);
        let c = self.cell_size;
        let x_end = self.origin[0] + self.dims[0] as f32 * c;
        (lo[2]..=hi[2])
            .flat_map(move |z| (lo[1]..=hi[1]).map(move |y| (y, z)))
            .filter_map(move |(y, z)| {
                let yz = [
                    self.origin[1] + (y as f32 + 0.5) * c,
                    self.origin[2] + (z as f32 + 0.5) * c,
                ];
                let [x0, x1] = span(yz)?;
                if x1 < self.origin[0] || x0 > x_end {
                    return None;
                }
                let first = self.cell_of([x0, yz[0], yz[1]])[0];
                let last = self.cell_of([x1, yz[0], yz[1]])[0];
                let row = (z * self.dims[1] + y) * self.dims[0];
                let start = self.cell_start[(row + first) as usize] as usize;
                Some(start..self.cell_start[(row + last) as usize + 1] as usize)
            })
    }

    /// Calls `visit` for the samples a row-by-row lookup reads (see `rows_read`), where it says
    /// whether a sample counts, stopping once `max_visits` have; returns how many did.
    pub fn query_rows(
        &self,
        p: [f32; 3],
        extent: [f32; 3],
        max_visits: u32,
        span: impl Fn([f32; 2]) -> Option<[f32; 2]>,
        mut visit: impl FnMut(&GridSample) -> bool,
    ) -> u32 {
        let mut visits = 0u32;
        for range in self.rows_read(p, extent, span) {
            for s in &self.samples[range] {
                if visit(s) {
                    visits += 1;
                    if visits == max_visits {
                        return visits;
                    }
                }
            }
        }
        visits
    }

    /// How many samples a [`Grid::query_rows`] reads the positions of.
    pub fn count_in_rows(
        &self,
        p: [f32; 3],
        extent: [f32; 3],
        span: impl Fn([f32; 2]) -> Option<[f32; 2]>,
    ) -> usize {
        self.rows_read(p, extent, span).map(|r| r.len()).sum()
    }

    /// How many samples the cells a [`Grid::query_culled`] reads hold: what it reads positions
    /// of.
    pub fn count_in_cells(
        &self,
        p: [f32; 3],
        radius: f32,
        cell_in_reach: impl Fn([f32; 3], f32) -> bool,
    ) -> usize {
        self.cells_read(p, radius, cell_in_reach)
            .map(|r| r.len())
            .sum()
    }

    /// Calls `visit` for every sample within `radius` of p (any radius: the cells overlapping
    /// the ball are visited).
    pub fn query(&self, p: [f32; 3], radius: f32, mut visit: impl FnMut(&GridSample)) {
        self.query_capped(p, radius, u32::MAX, |s| {
            visit(s);
            true
        });
    }

    /// The same, where `visit` says whether a sample counts (it could contribute), stopping once
    /// `max_visits` samples have counted; returns how many did (shaders/grid.wgsl `grid_query`:
    /// the same cells in the same order, so both stop at the same sample).
    pub fn query_capped(
        &self,
        p: [f32; 3],
        radius: f32,
        max_visits: u32,
        visit: impl FnMut(&GridSample) -> bool,
    ) -> u32 {
        self.query_culled(p, radius, max_visits, |_, _| true, visit)
    }

    /// The same, skipping the cells for which `cell_in_reach(centre, half_size)` is false (the
    /// caller's region is smaller than the ball: the surface's slab and support), so their
    /// samples are not even read (grid.wgsl `cell_in_reach`).
    pub fn query_culled(
        &self,
        p: [f32; 3],
        radius: f32,
        max_visits: u32,
        cell_in_reach: impl Fn([f32; 3], f32) -> bool,
        mut visit: impl FnMut(&GridSample) -> bool,
    ) -> u32 {
        let mut visits = 0u32;
        let r2 = radius * radius;
        for range in self.cells_read(p, radius, cell_in_reach) {
            for s in &self.samples[range] {
                let d2: f32 = (0..3).map(|i| (s.position[i] - p[i]).powi(2)).sum();
                if d2 <= r2 && visit(s) {
                    visits += 1;
                    if visits == max_visits {
                        return visits;
                    }
                }
            }
        }
        visits
    }
}

impl GridSample {
    fn zeroed_sample() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}
