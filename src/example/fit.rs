//! A table of lobes fitted to a Welch spectrum.
//!
//! The model. A Gabor lobe of centre μ and bandwidth a has the power spectrum
//! |G(f)|² ∝ (e^{-π|f-μ|²/a²} + e^{-π|f+μ|²/a²})² (noise::stats), a pair of Gaussians of per-axis
//! variance a²/(4π) (and their cross term at 0, e^{-2π|μ|²/a²} times one at the origin). The Welch
//! estimate blurs it by the Hann window's power kernel, whose per-axis variance is 1/(3 L²) for
//! tiles of L pixels (by Parseval: ∫f²|Ŵ|² / ∫|Ŵ|² = ∫|w'|² / (4π² ∫w²) = 1/(3L²) for
//! w = sin²(πx/L)), taken here as Gaussian; the footprint's filter multiplies it by
//! exp(-4π² s² |f|²). Each column of the design matrix is that spectrum on the Welch bins, scaled
//! to sum 1, so a column's coefficient is its share of the noise's power.
//!
//! The fit. Non-negative least squares, weighted by 1/√(p + ε) per bin (a χ²-like fit: the
//! faint bins count, not only the peak), over a lattice of centres at five bandwidths, the
//! narrowest on every bin, the wider on coarser lattices (a wide lobe needs no fine centre).
//! The table holds at most 16 lobes, so the columns are chosen greedily: each step adds the
//! column most correlated with the weighted residual and solves the NNLS on the chosen ones
//! (Lawson and Hanson's active set on the normal equations).
//!
//! The table. A lobe's weight is the probability that an impulse draws it, and its power share is
//! p_i ∫ g_i² (noise/lobes.rs), with ∫ g² ∝ (1 + e^{-2π F0²/a²}) / a²: so p_i ∝ c_i / ∫ g_i².

use super::welch::{TILE, WelchSpectrum};
use crate::noise::Params;
use crate::noise::lobes::{Lobe, Lobes, MAX_LOBES, MAX_MEAN_PER_CELL, Mixture, WEIGHT_RANGE};
use crate::noise::params::{Filtering, Kernel};
use std::f64::consts::PI;

/// The lattices tried: two bandwidths an octave apart, each with its centres' spacing in bins (a
/// wide lobe needs no fine centre). One octave keeps the cells uncrowded whatever the weights (the
/// narrower lobe's support is at most 4 times the wider's in area, so a cell holds at most
/// 4 N / π impulses on average). The narrowest lobe is about one bin wide.
pub const LATTICES: [[(f32, i32); 2]; 4] = [
    [(0.04, 1), (0.08, 1)],
    [(0.08, 1), (0.16, 2)],
    [(0.16, 2), (0.32, 4)],
    [(0.32, 4), (0.64, 8)],
];

/// What the fit made and how well.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// `base` with the fitted table (the Gabor kernel; lobe 1 in the sliders).
    pub params: Params,
    /// ‖W (p − A c)‖ / ‖W p‖: the weighted residual relative to the spectrum.
    pub residual: f64,
    /// The spectrum the table predicts (sum 1), on the Welch bins.
    pub predicted: Vec<f64>,
    /// Where the table's cells would have been too crowded: impulses lowered, from, to.
    pub impulses_lowered: Option<(f32, f32)>,
    /// The predicted spectrum against the exemplar's: the Bhattacharyya coefficient and the
    /// log-power correlation (the two measures the noise is judged by).
    pub bhattacharyya: f64,
    pub log_correlation: f64,
}

/// One candidate lobe (its column's values are in [`Columns`]).
struct Column {
    mu: (f64, f64),
    a: f32,
    /// The filter's power kept: Σ filtered / Σ unfiltered.
    kept: f64,
}

/// A lattice's columns, their values (on every bin but DC, in bin order) side by side in one
/// block: thousands of separate allocations made most of a first fit's time in the browser
/// (each grows the WASM memory, 0.27 s in the allocator and 0.14 s in V8's collector for the
/// first lattice's 3 216 columns).
struct Columns {
    list: Vec<Column>,
    values: Vec<f32>,
    rows: usize,
}

impl Columns {
    /// Column j's values.
    fn values(&self, j: usize) -> &[f32] {
        &self.values[j * self.rows..(j + 1) * self.rows]
    }
}

impl std::ops::Index<usize> for Columns {
    type Output = Column;
    fn index(&self, j: usize) -> &Column {
        &self.list[j]
    }
}

/// The bins the fit reads: all but DC.
fn rows() -> Vec<usize> {
    let dc = WelchSpectrum::index(0, 0);
    (0..TILE * TILE).filter(|&k| k != dc).collect()
}

/// The column of the lobe (μ, a), its values appended to `values` (`scratch` is reused). Never
/// inlined, as `dot8`: called per column, V8 optimizes it during the first fit.
#[inline(never)]
fn column(
    (mu, a): ((f64, f64), f32),
    filter_sd: f64,
    rows: &[usize],
    scratch: &mut Vec<f64>,
    values: &mut Vec<f32>,
) -> Column {
    let a = f64::from(a);
    let variance = a * a / (4.0 * PI) + 1.0 / (3.0 * (TILE * TILE) as f64);
    // Every term is separable in x and y: 1D factors over the 64 frequencies of an axis.
    let axis = |centre: f64| -> Vec<f64> {
        (0..TILE)
            .map(|k| {
                let f = (k as f64 - (TILE / 2) as f64) / TILE as f64;
                (-(f - centre) * (f - centre) / (2.0 * variance)).exp()
            })
            .collect()
    };
    let (px, py, mx, my, zx, zy) = (
        axis(mu.0),
        axis(mu.1),
        axis(-mu.0),
        axis(-mu.1),
        axis(0.0),
        axis(0.0),
    );
    let filter: Vec<f64> = (0..TILE)
        .map(|k| {
            let f = (k as f64 - (TILE / 2) as f64) / TILE as f64;
            (-4.0 * PI * PI * filter_sd * filter_sd * f * f).exp()
        })
        .collect();
    let cross = 2.0 * (-2.0 * PI * (mu.0 * mu.0 + mu.1 * mu.1) / (a * a)).exp();
    let (mut raw, mut filtered) = (0.0, 0.0);
    scratch.clear();
    scratch.extend(rows.iter().map(|&k| {
        let (x, y) = (k % TILE, k / TILE);
        let v = px[x] * py[y] + mx[x] * my[y] + cross * zx[x] * zy[y];
        let f = v * filter[x] * filter[y];
        raw += v;
        filtered += f;
        f
    }));
    let sum = filtered.max(f64::MIN_POSITIVE);
    values.extend(scratch.iter().map(|v| (v / sum) as f32));
    Column {
        mu,
        a: a as f32,
        kept: filtered / raw.max(f64::MIN_POSITIVE),
    }
}

/// The lattice's columns: centres in the half-plane (ky > 0, or ky = 0 and kx ≥ 0) with F0 ≤ ½.
fn lattice(filter_sd: f64, rows: &[usize], bandwidths: &[(f32, i32)]) -> Columns {
    let half = (TILE / 2) as i32;
    let mut lobes = Vec::new();
    for &(a, step) in bandwidths {
        for ky in (0..half).step_by(step as usize) {
            for kx in (-half..half).step_by(step as usize) {
                if ky == 0 && kx < 0 {
                    continue;
                }
                let mu = (f64::from(kx) / TILE as f64, f64::from(ky) / TILE as f64);
                if (mu.0 * mu.0 + mu.1 * mu.1).sqrt() <= 0.5 {
                    lobes.push((mu, a));
                }
            }
        }
    }
    let mut values = Vec::with_capacity(lobes.len() * rows.len());
    let mut scratch = Vec::with_capacity(rows.len());
    let list = lobes
        .into_iter()
        .map(|lobe| column(lobe, filter_sd, rows, &mut scratch, &mut values))
        .collect();
    Columns {
        list,
        values,
        rows: rows.len(),
    }
}

/// Non-negative least squares on the normal equations G x = h (Lawson and Hanson's active set).
pub fn nnls(g: &[Vec<f64>], h: &[f64]) -> Vec<f64> {
    let n = h.len();
    let mut x = vec![0.0; n];
    let mut passive = vec![false; n];
    let scale = h
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    for _ in 0..3 * n + 3 {
        let gradient: Vec<f64> = (0..n)
            .map(|i| h[i] - (0..n).map(|j| g[i][j] * x[j]).sum::<f64>())
            .collect();
        let Some(t) = (0..n)
            .filter(|&i| !passive[i] && gradient[i] > 1e-12 * scale)
            .max_by(|&i, &j| gradient[i].total_cmp(&gradient[j]))
        else {
            break;
        };
        passive[t] = true;
        for _ in 0..3 * n + 3 {
            let z = solve_passive(g, h, &passive);
            if (0..n).all(|i| !passive[i] || z[i] > 0.0) {
                x = z;
                break;
            }
            // Step toward z until the first passive coefficient reaches 0; release it.
            let alpha = (0..n)
                .filter(|&i| passive[i] && z[i] <= 0.0)
                .map(|i| x[i] / (x[i] - z[i]))
                .fold(1.0f64, f64::min);
            for i in 0..n {
                x[i] += alpha * (z[i] - x[i]);
                if passive[i] && x[i] <= 1e-15 * scale {
                    passive[i] = false;
                    x[i] = 0.0;
                }
            }
        }
    }
    x
}

/// The least-squares solution on the passive set (0 elsewhere), by Gaussian elimination.
fn solve_passive(g: &[Vec<f64>], h: &[f64], passive: &[bool]) -> Vec<f64> {
    let p: Vec<usize> = (0..h.len()).filter(|&i| passive[i]).collect();
    let m = p.len();
    let mut a: Vec<Vec<f64>> = p
        .iter()
        .map(|&i| {
            let mut row: Vec<f64> = p.iter().map(|&j| g[i][j]).collect();
            row.push(h[i]);
            row
        })
        .collect();
    for col in 0..m {
        let pivot = (col..m)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .expect("a row");
        a.swap(col, pivot);
        let d = a[col][col];
        if d.abs() < 1e-300 {
            continue;
        }
        let pivot_row = a[col].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / d;
                for (v, p) in row.iter_mut().zip(&pivot_row).skip(col) {
                    *v -= f * p;
                }
            }
        }
    }
    let mut x = vec![0.0; h.len()];
    for (k, &i) in p.iter().enumerate() {
        x[i] = if a[k][k].abs() < 1e-300 {
            0.0
        } else {
            a[k][m] / a[k][k]
        };
    }
    x
}

/// Fits `spectrum` with at most 16 lobes; `base` gives the kernel's other parameters (the
/// filter's width among them: the fit predicts the filtered noise at zoom 1). Fits it on each of
/// the [`LATTICES`] and keeps the fit whose predicted spectrum agrees best with it
/// ([`fit_lattice`], [`best_fit`]: the steps `example::FitTask` takes one at a time).
pub fn fit_exemplar(spectrum: &WelchSpectrum, base: &Params) -> Fit {
    let fits = (0..LATTICES.len()).map(|k| fit_lattice(spectrum, base, k));
    best_fit(fits.collect()).expect("a lattice")
}

/// The fit on lattice `index` of [`LATTICES`], with its score: the Bhattacharyya coefficient plus
/// the log-power correlation of its predicted spectrum with `spectrum` (the two measures the
/// noise is judged by).
pub fn fit_lattice(spectrum: &WelchSpectrum, base: &Params, index: usize) -> (f64, Fit) {
    let fit = fit_with(spectrum, base, &LATTICES[index]);
    (fit.bhattacharyya + fit.log_correlation, fit)
}

/// The best-scoring of the lattices' fits (the last of equals); None for none.
pub fn best_fit(fits: Vec<(f64, Fit)>) -> Option<Fit> {
    fits.into_iter()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, fit)| fit)
}

/// Σ a_k b_k in eight interleaved partial sums, added in a fixed order: the same bits natively
/// and in WASM, and a loop both targets vectorize (one sequential chain of adds cannot be
/// reordered, so it runs at one add per latency). The greedy selection's scores are ~4·10^8 of
/// these multiply-adds, most of a fit's time. Never inlined: V8 runs a module first from its
/// baseline compiler and optimizes a function once it has been called often enough, never
/// during a call; inlined into the fit's one long call, the first fit ran unoptimized (the
/// first lattice 0.65 s against 0.26 s once optimized), while a call per column is optimized
/// a few columns in.
#[inline(never)]
fn dot8(a: &[f32], b: &[f32]) -> f32 {
    let n = a.len().min(b.len());
    let (a8, a_rest) = a[..n].as_chunks::<8>();
    let (b8, b_rest) = b[..n].as_chunks::<8>();
    let mut sums = [0.0f32; 8];
    for (x, y) in a8.iter().zip(b8) {
        for i in 0..8 {
            sums[i] += x[i] * y[i];
        }
    }
    let tail: f32 = a_rest.iter().zip(b_rest).map(|(x, y)| x * y).sum();
    ((sums[0] + sums[4]) + (sums[1] + sums[5])) + ((sums[2] + sums[6]) + (sums[3] + sums[7])) + tail
}

/// Fits `spectrum` on one lattice of (a, spacing) pairs.
fn fit_with(spectrum: &WelchSpectrum, base: &Params, bandwidths: &[(f32, i32)]) -> Fit {
    let rows = rows();
    let filter_sd = match base.filtering {
        Filtering::None => 0.0,
        _ => f64::from(base.filter_width),
    };
    let columns = lattice(filter_sd, &rows, bandwidths);
    let target: Vec<f64> = rows.iter().map(|&k| spectrum.power[k]).collect();
    let epsilon = 0.01 / rows.len() as f64;
    let weight: Vec<f64> = target.iter().map(|p| 1.0 / (p + epsilon).sqrt()).collect();
    let wb: Vec<f64> = target.iter().zip(&weight).map(|(p, w)| p * w).collect();
    // W a_j per column in f32 (the scores' inner loop; one block, as the columns') and ‖W a_j‖.
    let mut weighted = Vec::with_capacity(columns.values.len());
    for c in columns.values.chunks_exact(rows.len()) {
        weighted.extend(c.iter().zip(&weight).map(|(v, w)| v * *w as f32));
    }
    let norms: Vec<f32> = (weighted.chunks_exact(rows.len()))
        .map(|c| {
            c.iter()
                .map(|v| v * v)
                .sum::<f32>()
                .sqrt()
                .max(f32::MIN_POSITIVE)
        })
        .collect();
    let mut chosen: Vec<usize> = Vec::new();
    let mut coefficients: Vec<f64> = Vec::new();
    let mut residual = wb.clone();
    for _ in 0..MAX_LOBES {
        let r: Vec<f32> = residual.iter().map(|&v| v as f32).collect();
        let scores = (weighted.chunks_exact(rows.len()))
            .enumerate()
            .map(|(j, c)| (j, dot8(c, &r) / norms[j]));
        let Some((best, score)) = scores
            .filter(|(j, _)| !chosen.contains(j))
            .max_by(|a, b| a.1.total_cmp(&b.1))
        else {
            break;
        };
        if score <= 0.0 {
            break;
        }
        chosen.push(best);
        (chosen, coefficients) = solve_chosen(&columns, &weight, &wb, chosen);
        let weighted = |j: usize, k: usize| f64::from(columns.values(j)[k]) * weight[k];
        residual = wb.clone();
        for (&j, &c) in chosen.iter().zip(&coefficients) {
            for (k, r) in residual.iter_mut().enumerate() {
                *r -= c * weighted(j, k);
            }
        }
    }
    // Lobes of very different widths crowd the cells (the narrowest sets the cell): the
    // narrowest lobe of least power leaves until the table fits, and the rest are solved again.
    loop {
        let (params, _) = table_params(base, &columns, &chosen, &coefficients);
        let at_base = Params {
            impulses: base.impulses,
            ..params
        };
        if Mixture::new(&at_base).mean_per_cell <= MAX_MEAN_PER_CELL || chosen.len() <= 1 {
            break;
        }
        let narrowest = chosen
            .iter()
            .map(|&j| columns[j].a)
            .fold(f32::MAX, f32::min);
        let (drop, _) = chosen
            .iter()
            .zip(&coefficients)
            .enumerate()
            .filter(|(_, (j, _))| columns[**j].a == narrowest)
            .min_by(|a, b| a.1.1.total_cmp(b.1.1))
            .expect("a narrowest lobe");
        chosen.remove(drop);
        (chosen, coefficients) = solve_chosen(&columns, &weight, &wb, chosen);
    }
    residual = wb.clone();
    for (&j, &c) in chosen.iter().zip(&coefficients) {
        for (k, r) in residual.iter_mut().enumerate() {
            *r -= c * f64::from(columns.values(j)[k]) * weight[k];
        }
    }
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let relative = norm(&residual) / norm(&wb).max(f64::MIN_POSITIVE);
    let mut predicted = vec![0.0; TILE * TILE];
    for (&j, &c) in chosen.iter().zip(&coefficients) {
        for (k, &row) in rows.iter().enumerate() {
            predicted[row] += c * f64::from(columns.values(j)[k]);
        }
    }
    let (params, impulses_lowered) = table_params(base, &columns, &chosen, &coefficients);
    let agreement = WelchSpectrum {
        power: predicted,
        tiles: 0,
    };
    Fit {
        params,
        residual: relative,
        bhattacharyya: agreement.bhattacharyya(spectrum),
        log_correlation: agreement.log_correlation(spectrum),
        predicted: agreement.power,
        impulses_lowered,
    }
}

/// The NNLS on the chosen columns (G = Mᵀ M, h = Mᵀ W p with M = W A_chosen); the columns it
/// sets to 0 leave.
fn solve_chosen(
    columns: &Columns,
    weight: &[f64],
    wb: &[f64],
    chosen: Vec<usize>,
) -> (Vec<usize>, Vec<f64>) {
    let weighted = |j: usize, k: usize| f64::from(columns.values(j)[k]) * weight[k];
    let g: Vec<Vec<f64>> = chosen
        .iter()
        .map(|&i| {
            chosen
                .iter()
                .map(|&j| (0..wb.len()).map(|k| weighted(i, k) * weighted(j, k)).sum())
                .collect()
        })
        .collect();
    let h: Vec<f64> = chosen
        .iter()
        .map(|&i| (0..wb.len()).map(|k| weighted(i, k) * wb[k]).sum())
        .collect();
    let x = nnls(&g, &h);
    chosen.into_iter().zip(x).filter(|(_, c)| *c > 0.0).unzip()
}

/// The largest a a fitted table draws with on a surface (per object unit): a photograph's
/// pixels are much finer than a 256-unit mesh's samples afford (their count grows as a³:
/// grass's a = 0.64 would take 200 million samples on the bunny).
pub const SURFACE_A: f32 = 0.16;

/// The `surface_scale` a fitted table takes: the smallest power of two that brings every lobe's
/// a to at most [`SURFACE_A`] on a surface (grass 0.64: 4).
fn surface_scale_for(params: &Params) -> f32 {
    let largest = (params.lobes.0.iter()).fold(params.a, |m, l| m.max(l.a));
    let mut scale = 1.0;
    while largest / scale > SURFACE_A && scale < 64.0 {
        scale *= 2.0;
    }
    scale
}

/// The table of the chosen columns: p_i ∝ c_i / (∫g_i² · kept_i), largest first, scaled to a
/// largest weight of 1 (weights below the range's floor dropped); the impulses lowered where the
/// cells would be too crowded.
fn table_params(
    base: &Params,
    columns: &Columns,
    chosen: &[usize],
    coefficients: &[f64],
) -> (Params, Option<(f32, f32)>) {
    let mut lobes: Vec<Lobe> = chosen
        .iter()
        .zip(coefficients)
        .map(|(&j, &c)| {
            let col = &columns[j];
            let (a, f0) = (f64::from(col.a), col.mu.0.hypot(col.mu.1));
            let energy = (1.0 + (-2.0 * PI * f0 * f0 / (a * a)).exp()) / (a * a);
            Lobe {
                weight: (c / (energy * col.kept)) as f32,
                f0: f0 as f32,
                omega0: col.mu.1.atan2(col.mu.0) as f32,
                a: col.a,
                aspect: 1.0,
            }
        })
        .collect();
    lobes.sort_by(|x, y| y.weight.total_cmp(&x.weight));
    let top = lobes.first().map_or(1.0, |l| l.weight);
    lobes.iter_mut().for_each(|l| l.weight /= top);
    lobes.retain(|l| l.weight >= WEIGHT_RANGE.0);
    let mut params = Params {
        kernel: Kernel::Gabor,
        lobes: Lobes::default(),
        ..base.clone()
    };
    if let Some(first) = lobes.first() {
        params.f0 = first.f0;
        params.omega0 = first.omega0;
        params.a = first.a;
        params.aspect = first.aspect;
    }
    params.lobes = Lobes(lobes);
    params.surface_scale = surface_scale_for(&params);
    let mean = Mixture::new(&params).mean_per_cell;
    let mut lowered = None;
    if mean > MAX_MEAN_PER_CELL {
        let from = params.impulses;
        params.impulses = ((f64::from(from) * MAX_MEAN_PER_CELL / mean).floor() as f32).max(1.0);
        lowered = Some((from, params.impulses));
    }
    (params, lowered)
}

#[cfg(test)]
mod tests {
    use super::dot8;

    /// The eight-sum dot product against the sum in f64, at lengths around the chunk of 8 and at
    /// the fit's 4 095 bins.
    #[test]
    fn dot8_is_the_dot_product() {
        for n in (0..=19).chain([4095]) {
            let a: Vec<f32> = (0..n).map(|k| ((k * 37 % 11) as f32 - 5.0) / 3.0).collect();
            let b: Vec<f32> = (0..n).map(|k| ((k * 13 % 7) as f32 + 0.5) / 7.0).collect();
            let exact: f64 = a
                .iter()
                .zip(&b)
                .map(|(x, y)| f64::from(*x) * f64::from(*y))
                .sum();
            let scale: f64 = a
                .iter()
                .zip(&b)
                .map(|(x, y)| f64::from((x * y).abs()))
                .sum();
            let got = f64::from(dot8(&a, &b));
            assert!(
                (got - exact).abs() <= 1e-6 * scale.max(1.0),
                "n = {n}: {got} against {exact}"
            );
        }
    }
}
