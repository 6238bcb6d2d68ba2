//! Bridson's Poisson-disk sampling ("Fast Poisson Disk Sampling in Arbitrary Dimensions", 2007;
//! the paper's section 3.1 and Algorithm 1) in an axis-aligned box, in 2D and 3D.
//!
//! A background grid of cell r/√d holds at most one sample; an active list holds the samples
//! that may still have room around them. Up to k candidates are drawn around a random active
//! sample; one is accepted when no sample lies within r. Fast because: a flat grid array, the
//! neighbour cells checked nearest-first (most candidates are rejected after one or two looks),
//! and no allocation per candidate. Only exact arithmetic (+, ×, √ and comparisons) is used, so
//! native and WASM builds give the same samples for a seed.

use super::rng::SplitMix64;
use std::fmt;

pub use super::strategy::Strategy;

/// The sphere strategy's ε: candidates at r (1 + ε).
pub const SPHERE_EPSILON: f64 = 1e-3;

/// At most this many samples by default; larger requests need an explicit budget.
pub const DEFAULT_MAX_SAMPLES: u64 = 4_000_000;

/// The largest budget any request may have (`--max-samples` included). A run holds about 60 bytes
/// per sample (24 for the point, 4 in the active list, up to 32 for the grid's cells; more while
/// the point array grows), and the callers copy the points again (12 to 32 bytes each): the CLI
/// peaked at 55 bytes per sample for 7.6 M samples, so 50 M take 3 to 5 GB and a few minutes.
pub const MAX_SAMPLES_CEILING: u64 = 50_000_000;

/// The magnitudes a radius, a box's corners and its extents may have: their squares (and a box's
/// volume) stay normal numbers in f32, the type the GPU and its CPU twin test distances in, so
/// that no r² underflows to 0 (every candidate would be accepted, without end) or overflows.
pub const MAGNITUDE_RANGE: (f64, f64) = (1e-12, 1e12);

/// The background grid may have at most this many cells per sample of the budget (or
/// [`GRID_CELLS_FLOOR`], whichever is more), so its memory (4 bytes a cell) follows from the
/// budget. A cell of side r/√d holds at most one sample; a box that the budget can fill needs
/// about 3.7 cells per sample in 3D (1.7 in 2D), plus its border of empty cells; 8 leaves room
/// for that border on any box that is not far thinner than r (a slab or a rod at its budget
/// needs up to 11 or 31: those are refused with a message).
pub const GRID_CELLS_PER_SAMPLE: u64 = 8;

/// Grids up to this many cells (4 MB) are always allowed: small boxes, whose border of empty
/// cells outnumbers their inside.
pub const GRID_CELLS_FLOOR: u64 = 1 << 20;

/// The most empty cells around the box (the neighbourhood's reach, in cells). The reach grows
/// past 2 only when f32 rounding far from the origin is comparable to r; 8 cells keep the
/// neighbours checked per candidate under 17^d.
const MAX_PAD: usize = 8;

/// The densest packing of equal balls: π/√18 in 3D (Kepler's conjecture, proved by Hales) and
/// π/√12 in 2D (Thue, Fejes Tóth).
fn densest_packing(d: usize) -> f64 {
    if d == 2 {
        std::f64::consts::PI / 12f64.sqrt()
    } else {
        std::f64::consts::PI / 18f64.sqrt()
    }
}

/// The volume of a ball of radius `radius` (an area in 2D).
fn ball_volume(d: usize, radius: f64) -> f64 {
    if d == 2 {
        std::f64::consts::PI * radius.powi(2)
    } else {
        4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
    }
}

/// The background grid a run allocates: cells of side r/√d, `pad` empty cells on every side.
struct GridShape<const D: usize> {
    cell: f64,
    /// The smallest distance kept: r plus the margin for rounding to f32.
    min_dist: f64,
    pad: usize,
    /// Cells along each axis inside the box.
    dims: [usize; D],
    /// All cells, padding included (saturating).
    cells: usize,
}

/// What to sample.
#[derive(Clone, Debug, PartialEq)]
pub struct PoissonParams<const D: usize> {
    /// The smallest distance between two samples.
    pub radius: f64,
    /// k, the candidates tried around an active sample before it is retired.
    pub candidates: u32,
    pub strategy: Strategy,
    pub min: [f64; D],
    pub max: [f64; D],
    pub seed: u64,
    /// Requests whose expected count is above this are refused.
    pub max_samples: u64,
}

impl<const D: usize> PoissonParams<D> {
    /// The unit box with the default strategy (sphere) and its default k.
    pub fn new(radius: f64) -> Self {
        Self {
            radius,
            candidates: Strategy::Sphere.default_candidates(),
            strategy: Strategy::Sphere,
            min: [0.0; D],
            max: [1.0; D],
            seed: 0,
            max_samples: DEFAULT_MAX_SAMPLES,
        }
    }

    pub fn volume(&self) -> f64 {
        (0..D).map(|i| self.max[i] - self.min[i]).product()
    }

    /// An upper bound on the number of samples, true for any box, however thin.
    ///
    /// The samples are the centres of disjoint balls of radius r/2 (no two are closer than r), and
    /// those balls lie in the box grown by r/2 on every side. Copies of that grown box tile space,
    /// so the balls in all the copies make one packing, whose density is at most the densest
    /// packing's ([`densest_packing`]): count ≤ density · volume(grown box) / volume(ball).
    /// A maximal set usually has about half that (the app's 6³ box at r = 0.07: 438 269 samples
    /// for a bound of 922 k).
    ///
    /// Computed as a product of ratios to r, (L_i / r + 1), over the ball of radius 1/2, so that
    /// no power of a tiny or huge r underflows or overflows on the way (a NaN bound would pass any
    /// comparison): for finite inputs above 0 it is finite or +∞, and +∞ is refused.
    pub fn expected_count_bound(&self) -> f64 {
        let grown_in_r: f64 = (0..D)
            .map(|i| (self.max[i] - self.min[i]) / self.radius + 1.0)
            .product();
        densest_packing(D) * grown_in_r / ball_volume(D, 0.5)
    }

    /// The grid the sampler would allocate (computed, not allocated).
    fn grid_shape(&self) -> GridShape<D> {
        let cell = self.radius / (D as f64).sqrt();
        // Coordinates rounded to f32 move by at most 2^-24 of their magnitude each, so two
        // samples' distance by at most 2 √d 2^-24 M: sample with r plus twice that.
        let magnitude = (0..D)
            .map(|i| self.min[i].abs().max(self.max[i].abs()))
            .fold(0.0, f64::max);
        let margin = 4.0 * (D as f64).sqrt() * magnitude * f64::from(f32::EPSILON) * 0.5;
        let min_dist = self.radius + margin;
        let pad = (min_dist / cell).ceil() as usize;
        let dims: [usize; D] =
            std::array::from_fn(|i| (((self.max[i] - self.min[i]) / cell).ceil() as usize).max(1));
        let padding = 2 * pad.min(usize::MAX / 4);
        let cells = dims.iter().fold(1usize, |cells, &d| {
            cells.saturating_mul(d.saturating_add(padding))
        });
        GridShape {
            cell,
            min_dist,
            pad,
            dims,
            cells,
        }
    }

    /// Refuses what cannot be sampled, or not within the budget, with a message: before anything
    /// is allocated, so every caller (the CLI, the app, the page's worker) refuses alike.
    pub fn validate(&self) -> Result<(), SampleError> {
        let err = |m: String| Err(SampleError(m));
        let (lo, hi) = MAGNITUDE_RANGE;
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return err(format!(
                "radius {} must be a finite number above 0",
                self.radius
            ));
        }
        if !(lo..=hi).contains(&self.radius) {
            return err(format!(
                "radius {:?} is outside {lo:e} to {hi:e} (its square must stay a normal number in \
                 f32, the GPU's type, or no distance test holds)",
                self.radius
            ));
        }
        if self.candidates == 0 || self.candidates > 1000 {
            return err(format!(
                "candidates {} must be from 1 to 1000",
                self.candidates
            ));
        }
        for i in 0..D {
            if !(self.min[i].is_finite() && self.max[i].is_finite()) {
                return err("the box must have finite corners".into());
            }
            if self.max[i] <= self.min[i] {
                return err(format!(
                    "the box is empty or inverted along axis {i}: {} to {}",
                    self.min[i], self.max[i]
                ));
            }
            let extent = self.max[i] - self.min[i];
            if self.min[i].abs().max(self.max[i].abs()) > hi || extent < lo {
                return err(format!(
                    "the box along axis {i}, {:?} to {:?}, must lie within ±{hi:e} and be at least \
                     {lo:e} wide (squares of its coordinates and its volume must stay normal \
                     numbers)",
                    self.min[i], self.max[i]
                ));
            }
        }
        if self.max_samples > MAX_SAMPLES_CEILING {
            return err(format!(
                "a budget of {} samples is more than the most allowed, {MAX_SAMPLES_CEILING} \
                 (about 100 bytes of memory per sample)",
                self.max_samples
            ));
        }
        let expected = self.expected_count_bound();
        if expected > self.max_samples as f64 {
            // Past the ceiling no budget helps: say so rather than send the user to raise it.
            let advice = if expected > MAX_SAMPLES_CEILING as f64 {
                format!(
                    "use a larger radius or a smaller box (no budget may exceed {MAX_SAMPLES_CEILING})"
                )
            } else {
                "use a larger radius or raise the budget".to_string()
            };
            return err(format!(
                "radius {} in this box would make up to {:.0} samples, above the budget of {}; {advice}",
                self.radius, expected, self.max_samples
            ));
        }
        self.check_grid()
    }

    /// Refuses a background grid out of proportion to the budget (see [`GRID_CELLS_PER_SAMPLE`]),
    /// or a neighbourhood widened past [`MAX_PAD`] cells by rounding far from the origin.
    fn check_grid(&self) -> Result<(), SampleError> {
        let grid = self.grid_shape();
        if grid.pad > MAX_PAD {
            return Err(SampleError(format!(
                "the box lies too far from the origin for radius {}: rounding to f32 there needs \
                 a margin of {:.3}, so samples would be kept {:.3} apart; use a larger radius or a \
                 box nearer the origin",
                self.radius,
                grid.min_dist - self.radius,
                grid.min_dist
            )));
        }
        let allowed = self
            .max_samples
            .saturating_mul(GRID_CELLS_PER_SAMPLE)
            .max(GRID_CELLS_FLOOR);
        if grid.cells as u64 > allowed {
            return Err(SampleError(format!(
                "radius {} in this box needs a background grid of {} cells ({:.0} MB), more than \
                 {GRID_CELLS_PER_SAMPLE} per sample of the budget of {} ({allowed} cells); a box \
                 much thinner than the radius wastes most of them: make it thicker, use a larger \
                 radius or raise the budget",
                self.radius,
                grid.cells,
                grid.cells as f64 * 4.0 / 1e6,
                self.max_samples
            )));
        }
        Ok(())
    }
}

/// The 3D request as JSON, as it travels to the page's sampler worker (a second instance of the
/// same module): every field, so the worker samples exactly what the page would.
#[derive(serde::Serialize, serde::Deserialize)]
struct Request3 {
    radius: f64,
    candidates: u32,
    strategy: Strategy,
    min: [f64; 3],
    max: [f64; 3],
    seed: u64,
    max_samples: u64,
}

impl PoissonParams<3> {
    pub fn to_json(&self) -> String {
        serde_json::to_string(&Request3 {
            radius: self.radius,
            candidates: self.candidates,
            strategy: self.strategy,
            min: self.min,
            max: self.max,
            seed: self.seed,
            max_samples: self.max_samples,
        })
        .expect("plain numbers serialize")
    }

    pub fn from_json(text: &str) -> Result<Self, SampleError> {
        let r: Request3 = serde_json::from_str(text)
            .map_err(|e| SampleError(format!("a sampling request could not be read: {e}")))?;
        Ok(Self {
            radius: r.radius,
            candidates: r.candidates,
            strategy: r.strategy,
            min: r.min,
            max: r.max,
            seed: r.seed,
            max_samples: r.max_samples,
        })
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct SampleError(pub String);

impl fmt::Display for SampleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SampleError {}

const EMPTY: u32 = u32::MAX;

/// A Bridson run that can be advanced a slice at a time (the browser samples a few milliseconds
/// per frame) or run to the end.
pub struct PoissonSampler<const D: usize> {
    params: PoissonParams<D>,
    rng: SplitMix64,
    inv_cell: f64,
    /// Cells along each axis inside the box.
    dims: [usize; D],
    /// The grid is padded by `pad` empty cells on every side, so neighbour lookups need no
    /// bounds checks; `strides` are the padded grid's.
    pad: usize,
    strides: [usize; D],
    grid: Vec<u32>,
    points: Vec<[f64; D]>,
    active: Vec<u32>,
    /// Linear offsets of the neighbour cells that can hold a sample within r, nearest first.
    neighbours: Vec<isize>,
    /// r², grown by the margin that keeps samples r apart after rounding to f32.
    min_dist2: f64,
    started: bool,
    /// For `Strategy::Random`: whether the points have been moved to random places yet.
    relocated: bool,
}

impl<const D: usize> PoissonSampler<D> {
    pub fn new(params: PoissonParams<D>) -> Result<Self, SampleError> {
        params.validate()?;
        // Within the limits `validate` checked: cells <= 8 * MAX_SAMPLES_CEILING, pad <= MAX_PAD.
        let GridShape {
            cell,
            min_dist,
            pad,
            dims,
            cells,
        } = params.grid_shape();
        let reach = min_dist / cell;
        let mut strides = [0usize; D];
        let mut stride = 1usize;
        for i in 0..D {
            strides[i] = stride;
            stride *= dims[i] + 2 * pad;
        }
        let neighbours = neighbour_offsets::<D>(reach)
            .into_iter()
            .map(|o| (0..D).map(|i| o[i] as isize * strides[i] as isize).sum())
            .collect();
        Ok(Self {
            rng: SplitMix64::new(params.seed),
            inv_cell: 1.0 / cell,
            dims,
            pad,
            strides,
            grid: vec![EMPTY; cells],
            points: Vec::new(),
            active: Vec::new(),
            neighbours,
            min_dist2: min_dist * min_dist,
            params,
            started: false,
            relocated: false,
        })
    }

    pub fn points(&self) -> &[[f64; D]] {
        &self.points
    }

    pub fn into_points(self) -> Vec<[f64; D]> {
        self.points
    }

    pub fn is_done(&self) -> bool {
        self.started
            && self.active.is_empty()
            && (self.relocated || self.params.strategy != Strategy::Random)
    }

    /// Runs to the end and returns the samples.
    pub fn run(mut self) -> Vec<[f64; D]> {
        while !self.is_done() {
            self.step(usize::MAX);
        }
        self.points
    }

    /// Processes up to `max_iterations` active samples; returns whether it is done.
    pub fn step(&mut self, max_iterations: usize) -> bool {
        if !self.started {
            self.started = true;
            let mut first = [0.0; D];
            for (i, x) in first.iter_mut().enumerate() {
                *x = self.params.min[i]
                    + self.rng.next_f64() * (self.params.max[i] - self.params.min[i]);
            }
            self.insert(first);
        }
        let mut iterations = 0;
        while !self.active.is_empty() && iterations < max_iterations {
            iterations += 1;
            let slot = self.rng.below(self.active.len());
            let parent = self.points[self.active[slot] as usize];
            let mut found = false;
            for _ in 0..self.params.candidates {
                let candidate = self.candidate_around(&parent);
                if self.inside(&candidate) && self.is_far_enough(&candidate) {
                    self.insert(candidate);
                    found = true;
                    if self.params.strategy != Strategy::Annulus {
                        break; // keep the parent active and pack around it again
                    }
                }
            }
            if !found {
                self.active.swap_remove(slot);
            }
        }
        if self.active.is_empty() && self.params.strategy == Strategy::Random && !self.relocated {
            self.relocate_uniformly();
        }
        self.is_done()
    }

    /// `Strategy::Random`: the same number of points, each uniform in the box, from a generator
    /// of its own (so the count is the Poisson-disk set's and the places are independent of it).
    fn relocate_uniformly(&mut self) {
        let mut rng = SplitMix64::new(self.params.seed ^ 0x9e37_79b9_7f4a_7c15);
        let (min, max) = (self.params.min, self.params.max);
        for p in &mut self.points {
            for i in 0..D {
                p[i] = min[i] + rng.next_f64() * (max[i] - min[i]);
            }
        }
        self.relocated = true;
    }

    fn candidate_around(&mut self, parent: &[f64; D]) -> [f64; D] {
        let r = self.params.radius;
        let mut offset = [0.0; D];
        match self.params.strategy {
            Strategy::Annulus => loop {
                // Uniform in the shell [r, 2r] by rejection from the cube [-2r, 2r]^d.
                let mut n2 = 0.0;
                for o in offset.iter_mut() {
                    *o = (self.rng.next_f64() * 4.0 - 2.0) * r;
                    n2 += *o * *o;
                }
                if n2 >= r * r && n2 <= 4.0 * r * r {
                    break;
                }
            },
            Strategy::Sphere | Strategy::Random => loop {
                // A uniform direction by rejection from the unit cube, scaled to r (1 + ε).
                let mut n2 = 0.0;
                for o in offset.iter_mut() {
                    *o = self.rng.next_f64() * 2.0 - 1.0;
                    n2 += *o * *o;
                }
                if n2 > 1e-6 && n2 <= 1.0 {
                    let scale = r * (1.0 + SPHERE_EPSILON) / n2.sqrt();
                    offset.iter_mut().for_each(|o| *o *= scale);
                    break;
                }
            },
        }
        let mut candidate = *parent;
        for i in 0..D {
            candidate[i] += offset[i];
        }
        candidate
    }

    fn inside(&self, p: &[f64; D]) -> bool {
        (0..D).all(|i| p[i] >= self.params.min[i] && p[i] < self.params.max[i])
    }

    /// The padded grid's index of the cell holding p (p inside the box).
    fn cell_index(&self, p: &[f64; D]) -> usize {
        (0..D)
            .map(|i| {
                let c =
                    (((p[i] - self.params.min[i]) * self.inv_cell) as usize).min(self.dims[i] - 1);
                (c + self.pad) * self.strides[i]
            })
            .sum()
    }

    fn is_far_enough(&self, p: &[f64; D]) -> bool {
        let home = self.cell_index(p) as isize;
        for &offset in &self.neighbours {
            let other = self.grid[(home + offset) as usize];
            if other != EMPTY {
                let q = &self.points[other as usize];
                let mut d2 = 0.0;
                for i in 0..D {
                    d2 += (p[i] - q[i]) * (p[i] - q[i]);
                }
                if d2 < self.min_dist2 {
                    return false;
                }
            }
        }
        true
    }

    fn insert(&mut self, p: [f64; D]) {
        let index = self.cell_index(&p);
        let id = self.points.len() as u32;
        self.grid[index] = id;
        self.points.push(p);
        self.active.push(id);
    }
}

/// The offsets of the cells that can hold a sample within `reach` cells, nearest first: the
/// order that rejects most candidates after a look or two.
fn neighbour_offsets<const D: usize>(reach: f64) -> Vec<[i32; D]> {
    let span = reach.ceil() as i32;
    let mut offsets = Vec::new();
    let side = (2 * span + 1) as usize;
    for k in 0..side.pow(D as u32) {
        let mut o = [0i32; D];
        let mut rest = k;
        for x in o.iter_mut() {
            *x = (rest % side) as i32 - span;
            rest /= side;
        }
        // The smallest distance between a point in the home cell and one in this cell.
        let gap2: f64 = o
            .iter()
            .map(|&x| f64::from((x.abs() - 1).max(0)).powi(2))
            .sum();
        if gap2 < reach * reach {
            offsets.push((gap2, o));
        }
    }
    offsets.sort_by(|a, b| {
        a.0.total_cmp(&b.0).then(
            a.1.iter()
                .map(|x| x.abs())
                .sum::<i32>()
                .cmp(&b.1.iter().map(|x| x.abs()).sum()),
        )
    });
    offsets.into_iter().map(|(_, o)| o).collect()
}

/// Samples a box to the end.
pub fn sample<const D: usize>(params: PoissonParams<D>) -> Result<Vec<[f64; D]>, SampleError> {
    Ok(PoissonSampler::new(params)?.run())
}

/// The fraction of the box that balls of radius r/2 around the samples fill.
pub fn packing_fraction<const D: usize>(params: &PoissonParams<D>, count: usize) -> f64 {
    let ball = match D {
        2 => std::f64::consts::PI / 4.0 * params.radius.powi(2),
        _ => std::f64::consts::PI / 6.0 * params.radius.powi(3),
    };
    count as f64 * ball / params.volume()
}
