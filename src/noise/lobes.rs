//! Several spectral lobes in one noise: each impulse draws its kernel from a table of lobes
//! (weight, F0, ω0, a, aspect), lobe i with probability p_i = w_i / Σ w.
//!
//! Why the spectrum and the variance are the weighted sums. The noise is a sum over a Poisson
//! process of impulses x_k with independent marks (weight w_k, lobe l_k): N(x) = Σ w_k g_{l_k}(x -
//! x_k). By Campbell's theorem its autocovariance is λ E[w²] E_l[∫ g_l(y) g_l(y + τ) dy]
//! = λ E[w²] Σ_i p_i (g_i ⋆ g_i)(τ), so its power spectrum (the Fourier transform) is
//! λ E[w²] Σ_i p_i |G_i(f)|², and its variance (τ = 0) λ E[w²] Σ_i p_i ∫ g_i². One density λ
//! holds for all lobes: with N the mean number of impulses per support, λ = N / Σ_i p_i π r_i²
//! aspect_i (N per support on average over the lobes). Each lobe's term is then the one-lobe
//! formula at N_i = λ π r_i² aspect_i impulses per its own support ([`Mixture`]).
//!
//! The first lobe is the sliders' (f0, omega0, a, aspect), so a table of one lobe is today's
//! noise bit for bit, and the text form `w:f0:omega0:a:aspect;…` is the whole table.

use super::kernel::support_radius;
use super::params::{ParamError, Params, range_of};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// The most lobes a table may hold (the GPU's uniform array is this long).
pub const MAX_LOBES: usize = 16;

/// The allowed range of a lobe's weight (weights are relative: only their ratios count).
pub const WEIGHT_RANGE: (f32, f32) = (1e-4, 1e4);

/// The most impulses a cell may hold on average: the cell is the widest lobe's support, so
/// lobes of very different sizes crowd it. Twice this is `MAX_IMPULSES_PER_CELL` (192), which a
/// Poisson count of mean 96 passes with probability below 1e-16: the cap never changes the noise.
pub const MAX_MEAN_PER_CELL: f64 = 96.0;

/// One lobe of the spectrum: a kernel's frequency, orientation, bandwidth and envelope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lobe {
    pub weight: f32,
    pub f0: f32,
    pub omega0: f32,
    pub a: f32,
    /// The anisotropic kernel's envelope across ω0 over along it (1 for the other kernels).
    pub aspect: f32,
}

/// The table of lobes: empty (the sliders' one lobe), or the whole table with the sliders'
/// lobe first. Text form: `w:f0:omega0:a:aspect` per lobe, `;` between lobes (aspect may be
/// left out: 1); numbers in their shortest form, so the text reads back to the same table.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lobes(pub Vec<Lobe>);

fn err(message: impl Into<String>) -> ParamError {
    ParamError {
        name: "lobes".into(),
        message: message.into(),
    }
}

impl Lobe {
    /// The sliders' lobe of `params`, of weight `weight`.
    pub fn of(params: &Params, weight: f32) -> Self {
        Lobe {
            weight,
            f0: params.f0,
            omega0: params.omega0,
            a: params.a,
            aspect: params.aspect,
        }
    }

    fn fields(&self) -> [(&'static str, f32); 5] {
        [
            ("weight", self.weight),
            ("f0", self.f0),
            ("omega0", self.omega0),
            ("a", self.a),
            ("aspect", self.aspect),
        ]
    }

    /// Whether the lobe has the sliders' f0, omega0, a and aspect.
    pub fn is_the_sliders(&self, params: &Params) -> bool {
        Lobe::of(params, self.weight) == *self
    }
}

/// The range of a lobe's field: the weight's own, the others the sliders'.
fn field_range(name: &str) -> (f32, f32) {
    if name == "weight" {
        WEIGHT_RANGE
    } else {
        range_of(name).expect("a lobe field is a parameter")
    }
}

impl Lobes {
    /// Reads the text form; every number is checked against its range.
    pub fn parse(text: &str) -> Result<Self, ParamError> {
        let text = text.trim();
        if text.is_empty() {
            return Ok(Lobes::default());
        }
        let parts: Vec<&str> = text.split(';').map(str::trim).collect();
        if parts.len() > MAX_LOBES {
            return Err(err(format!(
                "{} lobes is too many; allowed: 1 to {MAX_LOBES}",
                parts.len()
            )));
        }
        let mut lobes = Vec::with_capacity(parts.len());
        for (i, part) in parts.iter().enumerate() {
            let numbers: Vec<&str> = part.split(':').map(str::trim).collect();
            if !(4..=5).contains(&numbers.len()) {
                return Err(err(format!(
                    "lobe {} '{part}' is not w:f0:omega0:a or w:f0:omega0:a:aspect; allowed: up \
                     to {MAX_LOBES} lobes w:f0:omega0:a:aspect separated by ; (aspect may be left \
                     out), or nothing for the sliders' one lobe",
                    i + 1
                )));
            }
            let mut values = [1.0f32; 5];
            for (value, text) in values.iter_mut().zip(&numbers) {
                *value = text
                    .parse::<f32>()
                    .map_err(|_| err(format!("lobe {}: '{text}' is not a number", i + 1)))?;
            }
            let [weight, f0, omega0, a, aspect] = values;
            let lobe = Lobe {
                weight,
                f0,
                omega0,
                a,
                aspect,
            };
            lobe_in_range(&lobe, i)?;
            lobes.push(lobe);
        }
        Ok(Lobes(lobes))
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// More than one lobe: the noise draws a lobe per impulse.
    pub fn is_mixture(&self) -> bool {
        self.0.len() > 1
    }

    /// Checks every lobe's range, the count, and that the first lobe is the sliders'.
    pub fn validate(&self, params: &Params) -> Result<(), ParamError> {
        if self.0.len() > MAX_LOBES {
            return Err(err(format!(
                "{} lobes is too many; allowed: 1 to {MAX_LOBES}",
                self.0.len()
            )));
        }
        for (i, lobe) in self.0.iter().enumerate() {
            lobe_in_range(lobe, i)?;
        }
        if let Some(first) = self.0.first()
            && !first.is_the_sliders(params)
        {
            return Err(err(format!(
                "the first lobe ({first}) is the sliders' lobe, so it must have their f0 {}, \
                 omega0 {}, a {} and aspect {}",
                params.f0, params.omega0, params.a, params.aspect
            )));
        }
        if self.is_mixture() {
            let mean = Mixture::new(params).mean_per_cell;
            if mean > MAX_MEAN_PER_CELL {
                return Err(err(format!(
                    "these lobes' sizes differ so much that a cell (the widest lobe's support) \
                     would hold {mean:.0} impulses on average, more than {MAX_MEAN_PER_CELL}: give \
                     the widest lobe (the smallest a) more weight, or lower impulses"
                )));
            }
        }
        Ok(())
    }
}

fn lobe_in_range(lobe: &Lobe, index: usize) -> Result<(), ParamError> {
    for (name, value) in lobe.fields() {
        let (lo, hi) = field_range(name);
        if !value.is_finite() || !(lo..=hi).contains(&value) {
            return Err(err(format!(
                "lobe {}: {name} {value} is out of range; allowed: {lo} to {hi}",
                index + 1
            )));
        }
    }
    Ok(())
}

impl fmt::Display for Lobe {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}:{}:{}",
            self.weight, self.f0, self.omega0, self.a, self.aspect
        )
    }
}

impl fmt::Display for Lobes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.0.iter().map(Lobe::to_string).collect();
        f.write_str(&parts.join(";"))
    }
}

impl Serialize for Lobes {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> Deserialize<'de> for Lobes {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        Lobes::parse(&text).map_err(|e| serde::de::Error::custom(e.to_string()))
    }
}

/// The table as the noise and the statistics use it: each lobe's parameters and probability,
/// and the one density they share.
#[derive(Clone, Debug, PartialEq)]
pub struct Mixture {
    /// (p_i, the lobe's parameters with `impulses` = N_i, its impulses per own support at the
    /// shared density): the one-lobe formulas at these give each lobe's term.
    pub lobes: Vec<(f64, Params)>,
    /// R = max r_i max(1, aspect_i): the cell size, in which every lobe's support fits.
    pub cell: f64,
    /// λ R²: the mean number of impulses in a cell.
    pub mean_per_cell: f64,
}

impl Mixture {
    /// The mixture of `params`' table; a table of at most one lobe gives `params` itself.
    pub fn new(params: &Params) -> Self {
        let single = Params {
            lobes: Lobes::default(),
            ..params.clone()
        };
        if !params.lobes.is_mixture() {
            let r = f64::from(support_radius(params.a));
            let aspect = f64::from(params.effective_aspect());
            return Mixture {
                lobes: vec![(1.0, single)],
                cell: r * aspect.max(1.0),
                mean_per_cell: f64::from(params.impulses) / std::f64::consts::PI * aspect.max(1.0),
            };
        }
        let total: f64 = params.lobes.0.iter().map(|l| f64::from(l.weight)).sum();
        let lobes: Vec<(f64, Params)> = params
            .lobes
            .0
            .iter()
            .map(|l| {
                let p = Params {
                    f0: l.f0,
                    omega0: l.omega0,
                    a: l.a,
                    aspect: l.aspect,
                    ..single.clone()
                };
                (f64::from(l.weight) / total, p)
            })
            .collect();
        let support = |p: &Params| {
            let r = f64::from(support_radius(p.a));
            (r, f64::from(p.effective_aspect()))
        };
        // Σ p_i π r_i² aspect_i: the mean support; λ = N over it.
        let mean_support: f64 = lobes
            .iter()
            .map(|(w, p)| {
                let (r, aspect) = support(p);
                w * std::f64::consts::PI * r * r * aspect
            })
            .sum();
        let lambda = f64::from(params.impulses) / mean_support;
        let cell = lobes
            .iter()
            .map(|(_, p)| {
                let (r, aspect) = support(p);
                r * aspect.max(1.0)
            })
            .fold(0.0, f64::max);
        let lobes = lobes
            .into_iter()
            .map(|(w, p)| {
                let (r, aspect) = support(&p);
                let impulses = (lambda * std::f64::consts::PI * r * r * aspect) as f32;
                (w, Params { impulses, ..p })
            })
            .collect();
        Mixture {
            lobes,
            cell,
            mean_per_cell: lambda * cell * cell,
        }
    }
}

/// Walker's alias table: a lobe drawn from one uniform u in [0, 1) in O(1): column
/// i = ⌊u n⌋ keeps its own lobe where the rest of u n is below `keep[i]`, else takes
/// `alias[i]`. The WGSL twin is `pick_lobe` (shaders/lobes.wgsl).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AliasTable {
    pub count: u32,
    pub keep: [f32; MAX_LOBES],
    pub alias_lobe: [u32; MAX_LOBES],
}

impl AliasTable {
    /// The table for probabilities `p` (at most `MAX_LOBES`, summing to 1), by Vose's method.
    pub fn new(p: &[f64]) -> Self {
        let n = p.len().clamp(1, MAX_LOBES);
        let mut keep = [1.0f32; MAX_LOBES];
        let mut alias: [u32; MAX_LOBES] = std::array::from_fn(|i| i as u32);
        let mut scaled: Vec<f64> = p.iter().take(n).map(|x| x * n as f64).collect();
        scaled.resize(n, 1.0);
        let (mut small, mut large): (Vec<usize>, Vec<usize>) =
            (0..n).partition(|&i| scaled[i] < 1.0);
        while let (Some(s), Some(&l)) = (small.pop(), large.last()) {
            keep[s] = scaled[s] as f32;
            alias[s] = l as u32;
            scaled[l] -= 1.0 - scaled[s];
            if scaled[l] < 1.0 {
                large.pop();
                small.push(l);
            }
        }
        // What is left is 1 up to rounding: those columns keep their own lobe.
        AliasTable {
            count: n as u32,
            keep,
            alias_lobe: alias,
        }
    }

    /// The lobe for a uniform u in [0, 1).
    pub fn pick(&self, u: f32) -> usize {
        let t = u * self.count as f32;
        let column = (t as u32).min(self.count - 1);
        if t - (column as f32) < self.keep[column as usize] {
            column as usize
        } else {
            self.alias_lobe[column as usize] as usize
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_text_form_reads_back_exactly() {
        let text = "1:0.0625:0.7853982:0.05:1;0.3:0.1:-1.2:0.03:2.5;0.0001:0.5:6.2831855:1:0.1";
        let lobes = Lobes::parse(text).unwrap();
        assert_eq!(lobes.len(), 3);
        assert_eq!(lobes.to_string(), text);
        assert_eq!(Lobes::parse(&lobes.to_string()).unwrap(), lobes);
        // Aspect left out reads as 1.
        assert_eq!(Lobes::parse("2:0.1:0:0.05").unwrap().0[0].aspect, 1.0);
        assert!(Lobes::parse("").unwrap().is_empty());
    }

    #[test]
    fn bad_tables_are_refused_naming_the_range() {
        let seventeen = vec!["1:0.1:0:0.05"; 17].join(";");
        for (text, says) in [
            (seventeen.as_str(), "allowed: 1 to 16"),
            ("1:0.6:0:0.05", "f0 0.6 is out of range; allowed: 0 to 0.5"),
            (
                "0:0.1:0:0.05",
                "weight 0 is out of range; allowed: 0.0001 to 10000",
            ),
            ("1:0.1:0:NaN", "a NaN is out of range; allowed: 0.005 to 1"),
            (
                "1:0.1:0:0.05:11",
                "aspect 11 is out of range; allowed: 0.1 to 10",
            ),
            ("1:0.1:0", "is not w:f0:omega0:a"),
            ("1:0.1:x:0.05", "'x' is not a number"),
        ] {
            let e = Lobes::parse(text).unwrap_err();
            assert!(e.message.contains(says), "{text}: {e}");
        }
    }

    #[test]
    fn the_alias_table_draws_each_lobe_with_its_probability() {
        let p = [0.5, 0.3, 0.15, 0.05];
        let table = AliasTable::new(&p);
        let n = 1 << 20;
        let mut counts = [0usize; 4];
        for k in 0..n {
            counts[table.pick((k as f32 + 0.5) / n as f32)] += 1;
        }
        for (c, p) in counts.iter().zip(p) {
            let measured = *c as f64 / n as f64;
            assert!((measured - p).abs() < 1e-5, "{counts:?}");
        }
        assert_eq!(AliasTable::new(&[1.0]).pick(0.99), 0);
    }

    #[test]
    fn one_density_for_all_lobes() {
        let mut params = Params::default();
        params.lobes = Lobes(vec![
            Lobe::of(&params, 1.0),
            Lobe {
                weight: 3.0,
                a: 0.1,
                ..Lobe::of(&params, 1.0)
            },
        ]);
        let m = Mixture::new(&params);
        let (r0, r1) = (support_radius(0.05) as f64, support_radius(0.1) as f64);
        assert!((m.cell - r0).abs() < 1e-9);
        // N_i / (π r_i²) is the same λ for both, and Σ p_i N_i = N.
        let lambda =
            |i: usize, r: f64| f64::from(m.lobes[i].1.impulses) / (std::f64::consts::PI * r * r);
        assert!((lambda(0, r0) / lambda(1, r1) - 1.0).abs() < 1e-6);
        let mean_n: f64 = m.lobes.iter().map(|(w, p)| w * f64::from(p.impulses)).sum();
        assert!((mean_n - 64.0).abs() < 1e-3, "{mean_n}");
        assert!((m.lobes[1].0 - 0.75).abs() < 1e-12);
    }
}
