//! How a fragment finds the samples its method needs in the grid (shaders/grid.wgsl): the region
//! that can hold a contributing sample (the setup-free noise's slab and support, the solid
//! noise's ball or ellipsoid), read row by row or cell by cell.

use crate::noise::kernel_gradient::NoiseSum;
use crate::sampling::{Grid, GridSample};

/// The lookup's grid and walk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lookup {
    /// Cells of r/4, walked row by row along x: each row cut to the x interval its centre line
    /// meets the region grown by the row's half-diagonal (`Region::row_span`), whose cells'
    /// samples are contiguous. Reads about 1.9 times the samples that contribute (bunny, 64
    /// impulses: 235 for 125, where the cell walk below read 701; 1.5 to 1.9 for any aspect from
    /// 1 to 10; 2.2 at aspect 0.5, 5.3 at 0.1, where the support is narrower than the cells).
    Rows,
    /// The first lookup, kept for the benchmarks' "before": cells of r, every cell around p
    /// whose bounding sphere meets the region (`Region::cell_in_reach`), the samples within the
    /// region's bounding ball.
    Cells,
}

impl Lookup {
    /// The grid cells this walk reads best with, as fractions of the kernel's radius r, finest
    /// first: where the finest would make too many cells, the next.
    pub fn cell_fractions(self) -> &'static [f32] {
        match self {
            Lookup::Rows => &[0.25, 0.5, 1.0],
            Lookup::Cells => &[1.0],
        }
    }
}

/// The part of space where a fragment's method may find a contributing sample, for both walks.
pub(super) trait Region {
    /// The region's bounding ball's radius (`Lookup::Cells`).
    fn reach(&self) -> f32;
    /// Whether a cell (centre, half its side) can hold a sample of the region (`Lookup::Cells`).
    fn cell_in_reach(&self, centre: [f32; 3], half: f32) -> bool;
    /// The half-extents of the region's bounding box (`Lookup::Rows`).
    fn extent(&self) -> [f32; 3];
    /// The x interval where the line (·, y, z) comes within `spread` of the region, or None
    /// (`Lookup::Rows`: `spread` is a row's half-diagonal).
    fn row_span(&self, yz: [f32; 2], spread: f32) -> Option<[f32; 2]>;
    /// A sample's contribution, or None where it lies outside the support (not counted).
    fn contribution(&self, s: &GridSample) -> Option<[f32; 2]>;
}

/// The half-diagonal of a row's cross-section: any point of a row is within it of the row's
/// centre line at the same x.
pub(super) fn row_spread(grid: &Grid) -> f32 {
    grid.cell_size * std::f32::consts::FRAC_1_SQRT_2
}

/// The region's samples, each offered to `visit` (which says whether it counted), stopping at
/// `cap`; returns how many counted.
pub(super) fn visit_region(
    grid: &Grid,
    lookup: Lookup,
    p: [f32; 3],
    cap: u32,
    region: &impl Region,
    visit: impl FnMut(&GridSample) -> bool,
) -> u32 {
    match lookup {
        Lookup::Rows => {
            let spread = row_spread(grid);
            let span = |yz| region.row_span(yz, spread);
            grid.query_rows(p, region.extent(), cap, span, visit)
        }
        Lookup::Cells => {
            let in_reach = |centre, half| region.cell_in_reach(centre, half);
            grid.query_culled(p, region.reach(), cap, in_reach, visit)
        }
    }
}

/// How many sample positions the walk reads for the region.
pub(super) fn samples_read(
    grid: &Grid,
    lookup: Lookup,
    p: [f32; 3],
    region: &impl Region,
) -> usize {
    match lookup {
        Lookup::Rows => {
            let spread = row_spread(grid);
            grid.count_in_rows(p, region.extent(), |yz| region.row_span(yz, spread))
        }
        Lookup::Cells => {
            let in_reach = |centre, half| region.cell_in_reach(centre, half);
            grid.count_in_cells(p, region.reach(), in_reach)
        }
    }
}

/// The terms `term` gives the region's samples, summed, and how many counted (at most `cap`):
/// one loop for a sum of any kind (the value, or the value with its gradient).
pub(super) fn sum_terms<S: NoiseSum>(
    grid: &Grid,
    lookup: Lookup,
    p: [f32; 3],
    cap: u32,
    region: &impl Region,
    term: impl Fn(&GridSample) -> Option<S>,
) -> (S, u32) {
    let mut sum = S::default();
    let visits = visit_region(grid, lookup, p, cap, region, |s| {
        let Some(g) = term(s) else {
            return false;
        };
        sum = sum.plus(g);
        true
    });
    (sum, visits)
}

/// A row's span with no bound yet (finite, as WGSL has no infinity; an unbounded side meets a
/// bounded one: a line cannot be both along and across the normal).
pub(super) const FAR: f32 = 3.0e38;

/// The interval of s where |n_x s + offset| ≤ h: a row's span of a slab of half-width h whose
/// normal has x component n_x (`offset` the rest of n·x); unbounded where the row runs along the
/// slab inside it, None outside (shaders/surface_setup_free.wgsl `slab_span`).
pub(super) fn slab_span(nx: f32, offset: f32, h: f32) -> Option<[f32; 2]> {
    if nx.abs() > 1e-6 {
        let (a, b) = ((-h - offset) / nx, (h - offset) / nx);
        Some([a.min(b), a.max(b)])
    } else if offset.abs() > h {
        None
    } else {
        Some([-FAR, FAR])
    }
}

/// The interval of s where α s² + 2β s + γ ≤ 0 (α ≥ 0), cut to [lo, hi]; None where empty.
pub(super) fn quadratic_span(
    alpha: f32,
    beta: f32,
    gamma: f32,
    lo: f32,
    hi: f32,
) -> Option<[f32; 2]> {
    let (mut lo, mut hi) = (lo, hi);
    if alpha > 1e-12 {
        let disc = beta * beta - alpha * gamma;
        if disc < 0.0 {
            return None;
        }
        let root = disc.sqrt();
        lo = lo.max((-beta - root) / alpha);
        hi = hi.min((-beta + root) / alpha);
    } else if gamma > 0.0 {
        return None;
    }
    (lo <= hi).then_some([lo, hi])
}
