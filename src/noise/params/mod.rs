//! The noise parameters: one type for the sliders, the URL query, the CLI's `--set` and JSON,
//! validated in one place. Every field's name is the key used at all four doors.

use super::lobes::Lobes;
use serde::{Deserialize, Serialize};
use std::fmt;

mod choices;
mod light;
pub use choices::{Filtering, Kernel, Method, Output, Truncation};
pub use light::{DEFAULT_LIGHT, LIGHT_LENGTH};
use light::{check_light, parse_light};

/// The parameters of the 2D noise (paper eqs. 3 and 4). Pixel units: `a = 0.05` is 0.05 per pixel.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    pub kernel: Kernel,
    /// K, the kernel's magnitude.
    pub magnitude: f32,
    /// a, the width of the Gaussian envelope (its bandwidth in the frequency domain).
    pub a: f32,
    /// F0, the principal frequency in cycles per pixel.
    pub f0: f32,
    /// ω0, the orientation of the principal frequency in radians.
    pub omega0: f32,
    /// The mean number of impulses per kernel support (the disk of radius r).
    pub impulses: f32,
    pub seed: u32,
    pub truncation: Truncation,
    /// The anisotropic kernel's envelope length across ω0 over along it (eq. 13).
    pub aspect: f32,
    pub filtering: Filtering,
    /// s, the pixel footprint's standard deviation in screen pixels.
    pub filter_width: f32,
    pub output: Output,
    /// How the noise is put on a surface.
    pub method: Method,
    /// For `method = uv`: noise pixels (object units) per texture unit; `None` ("auto"): the
    /// mesh's own, which makes one noise pixel one object unit on average.
    #[serde(with = "uv_scale_text")]
    pub uv_scale: Option<f32>,
    /// On surfaces, object units per noise pixel: the noise there is the plane's magnified this
    /// many times (a and F0 of every lobe divided by it: [`Params::on_surface`]), so a table
    /// fitted to a photograph's pixels can be laid on a mesh at a size its samples afford.
    pub surface_scale: f32,
    /// Several spectral lobes, each impulse drawing one (noise/lobes.rs); empty: the sliders'
    /// one lobe. The first lobe is always the sliders' f0, omega0, a and aspect.
    pub lobes: Lobes,
    /// The bump map's height (issue 20): the noise as a height field h = bump · n / σ along the
    /// normal, which tilts it to N' = normalize(N - (bump / σ) ∇n) (noise/bump.rs); 0: flat.
    pub bump: f32,
    /// The light's direction in the view's frame: x to the right, y up the screen, z toward the
    /// viewer (it stays put on the screen while the camera orbits). Any length but 0.
    pub light: [f32; 3],
}

/// `uv_scale` as JSON: a number, or "auto" for `None`.
mod uv_scale_text {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(value: &Option<f32>, s: S) -> Result<S::Ok, S::Error> {
        match value {
            Some(v) => s.serialize_f32(*v),
            None => s.serialize_str(AUTO),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f32>, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Text {
            Number(f32),
            Word(String),
        }
        match Text::deserialize(d)? {
            Text::Number(v) => Ok(Some(v)),
            Text::Word(w) if w == AUTO => Ok(None),
            Text::Word(w) => Err(serde::de::Error::custom(format!(
                "uv_scale '{w}' is not allowed; allowed: auto, or a number"
            ))),
        }
    }

    pub const AUTO: &str = "auto";
}

impl Default for Params {
    /// The 2009 reference demo: K = 1, a = 0.05, F0 = 0.0625, ω0 = π/4, 64 impulses per kernel.
    fn default() -> Self {
        Self {
            kernel: Kernel::Gabor,
            magnitude: 1.0,
            a: 0.05,
            f0: 0.0625,
            omega0: std::f32::consts::FRAC_PI_4,
            impulses: 64.0,
            seed: 0,
            truncation: Truncation::Hard,
            aspect: 1.0,
            filtering: Filtering::Anisotropic,
            filter_width: 0.5,
            output: Output::Noise,
            method: Method::SetupFree,
            uv_scale: None,
            surface_scale: 1.0,
            lobes: Lobes::default(),
            bump: 0.0,
            light: DEFAULT_LIGHT,
        }
    }
}

/// A parameter that was refused, with what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub name: String,
    pub message: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.name, self.message)
    }
}

impl std::error::Error for ParamError {}

/// The allowed range of each numeric parameter: (name, min, max, what it means).
pub const RANGES: [(&str, f32, f32, &str); 10] = [
    ("magnitude", 0.001, 100.0, "the kernel magnitude K"),
    ("a", 0.005, 1.0, "the Gaussian width a, per pixel"),
    (
        "f0",
        0.0,
        0.5,
        "the principal frequency F0, cycles per pixel",
    ),
    (
        "omega0",
        -2.0 * std::f32::consts::PI,
        2.0 * std::f32::consts::PI,
        "the orientation ω0, radians",
    ),
    (
        "impulses",
        1.0,
        256.0,
        "the mean number of impulses per kernel support",
    ),
    (
        "aspect",
        0.1,
        10.0,
        "the anisotropic kernel's envelope, across ω0 over along it",
    ),
    (
        "filter_width",
        0.1,
        4.0,
        "the pixel footprint's standard deviation s, screen pixels",
    ),
    (
        "uv_scale",
        0.01,
        1_000_000.0,
        "for method uv: noise pixels (object units) per texture unit, or auto (the mesh's own)",
    ),
    (
        "surface_scale",
        0.1,
        100.0,
        "on surfaces: object units per noise pixel (the noise magnified this many times)",
    ),
    (
        "bump",
        0.0,
        10.0,
        "the bump map's height: h = bump · n / σ along the normal (0: flat)",
    ),
];

/// Every parameter name, in the order the panel shows them.
pub const NAMES: [&str; 18] = [
    "kernel",
    "magnitude",
    "a",
    "f0",
    "omega0",
    "impulses",
    "seed",
    "truncation",
    "aspect",
    "filtering",
    "filter_width",
    "output",
    "method",
    "uv_scale",
    "surface_scale",
    "lobes",
    "bump",
    "light",
];

/// The range of a numeric parameter.
pub fn range_of(name: &str) -> Option<(f32, f32)> {
    RANGES.iter().find(|r| r.0 == name).map(|r| (r.1, r.2))
}

fn err(name: &str, message: impl Into<String>) -> ParamError {
    ParamError {
        name: name.to_string(),
        message: message.into(),
    }
}

fn check_range(name: &str, value: f32) -> Result<f32, ParamError> {
    let (lo, hi) = range_of(name).expect("a numeric parameter");
    if !value.is_finite() {
        return Err(err(
            name,
            format!("{value} is not a finite number; allowed: {lo} to {hi}"),
        ));
    }
    if !(lo..=hi).contains(&value) {
        return Err(err(
            name,
            format!("{value} is out of range; allowed: {lo} to {hi}"),
        ));
    }
    Ok(value)
}

/// A named choice from its text form.
fn parse_choice<T: Copy>(
    name: &str,
    text: &str,
    all: &[T],
    name_of: fn(T) -> &'static str,
) -> Result<T, ParamError> {
    all.iter()
        .copied()
        .find(|v| name_of(*v) == text)
        .ok_or_else(|| {
            let allowed: Vec<&str> = all.iter().map(|v| name_of(*v)).collect();
            err(
                name,
                format!("'{text}' is not allowed; allowed: {}", allowed.join(", ")),
            )
        })
}

fn parse_number(name: &str, text: &str) -> Result<f32, ParamError> {
    let (lo, hi) = range_of(name).expect("a numeric parameter");
    text.trim()
        .parse::<f32>()
        .map_err(|_| {
            err(
                name,
                format!("'{text}' is not a number; allowed: {lo} to {hi}"),
            )
        })
        .and_then(|v| check_range(name, v))
}

impl Params {
    /// The light's unit direction in the view's frame.
    pub fn light_direction(&self) -> [f32; 3] {
        let l = self.light.map(f64::from);
        let length = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
        l.map(|x| (x / length) as f32)
    }

    /// Sets one parameter from its text form (URL, CLI, JS). On error nothing changes.
    pub fn set(&mut self, name: &str, text: &str) -> Result<(), ParamError> {
        let text = text.trim();
        match name {
            "kernel" => self.kernel = parse_choice(name, text, &Kernel::ALL, Kernel::name)?,
            "truncation" => {
                self.truncation = parse_choice(name, text, &Truncation::ALL, Truncation::name)?
            }
            "filtering" => {
                self.filtering = parse_choice(name, text, &Filtering::ALL, Filtering::name)?
            }
            "output" => self.output = parse_choice(name, text, &Output::ALL, Output::name)?,
            "method" => self.method = parse_choice(name, text, &Method::ALL, Method::name)?,
            "uv_scale" if text == uv_scale_text::AUTO => self.uv_scale = None,
            "uv_scale" => {
                let scale = parse_number(name, text).map_err(|e| ParamError {
                    message: format!("{}, or auto (the mesh's own)", e.message),
                    ..e
                })?;
                self.uv_scale = Some(scale)
            }
            "seed" => {
                self.seed = text.parse::<u32>().map_err(|_| {
                    err(
                        name,
                        format!(
                            "'{text}' is not allowed; allowed: a whole number from 0 to {}",
                            u32::MAX
                        ),
                    )
                })?
            }
            "magnitude" => self.magnitude = parse_number(name, text)?,
            "a" | "f0" | "omega0" | "aspect" => self.set_sliders_lobe(name, text)?,
            "impulses" => {
                // More impulses may crowd a table's cells: checked before it is taken.
                let mut next = self.clone();
                next.impulses = parse_number(name, text)?;
                next.lobes.validate(&next)?;
                *self = next;
            }
            "lobes" => self.set_lobes(text)?,
            "filter_width" => self.filter_width = parse_number(name, text)?,
            "surface_scale" => self.surface_scale = parse_number(name, text)?,
            "bump" => self.bump = parse_number(name, text)?,
            "light" => self.light = parse_light(text)?,
            _ => {
                return Err(err(
                    name,
                    format!("unknown parameter; known: {}", NAMES.join(", ")),
                ));
            }
        }
        Ok(())
    }

    /// One parameter as JSON (numbers as numbers, names as strings).
    pub fn get(&self, name: &str) -> Option<serde_json::Value> {
        // Through text, so f32 fields read in their shortest form (0.03, not 0.0299999993).
        let text = serde_json::to_string(self).ok()?;
        serde_json::from_str::<serde_json::Value>(&text)
            .ok()?
            .get(name)
            .cloned()
    }

    /// Checks every field (for values built in code or read from JSON).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("magnitude", self.magnitude)?;
        check_range("a", self.a)?;
        check_range("f0", self.f0)?;
        check_range("omega0", self.omega0)?;
        check_range("impulses", self.impulses)?;
        check_range("aspect", self.aspect)?;
        check_range("filter_width", self.filter_width)?;
        if let Some(scale) = self.uv_scale {
            check_range("uv_scale", scale)?;
        }
        check_range("surface_scale", self.surface_scale)?;
        check_range("bump", self.bump)?;
        check_light(self.light)?;
        self.lobes.validate(self)
    }

    /// The parameters a surface draws with: a and F0 of the sliders and of every lobe divided
    /// by `surface_scale` (the plane's noise magnified that many times, in object units), the
    /// rest as they are. At scale 1 the parameters themselves.
    pub fn on_surface(&self) -> Params {
        let s = self.surface_scale;
        if s == 1.0 {
            return self.clone();
        }
        let mut lobes = self.lobes.clone();
        for lobe in &mut lobes.0 {
            lobe.a /= s;
            lobe.f0 /= s;
        }
        Params {
            a: self.a / s,
            f0: self.f0 / s,
            lobes,
            ..self.clone()
        }
    }

    /// Sets f0, omega0, a or aspect: the sliders' lobe, which is also the table's first. The
    /// table is checked with the new value (a smaller a may crowd the cells), so on error nothing
    /// changes.
    fn set_sliders_lobe(&mut self, name: &str, text: &str) -> Result<(), ParamError> {
        let value = parse_number(name, text)?;
        let mut next = self.clone();
        match name {
            "a" => next.a = value,
            "f0" => next.f0 = value,
            "omega0" => next.omega0 = value,
            _ => next.aspect = value,
        }
        if let Some(first) = next.lobes.0.first().map(|l| l.weight) {
            next.lobes.0[0] = super::lobes::Lobe::of(&next, first);
        }
        next.lobes.validate(&next)?;
        *self = next;
        Ok(())
    }

    /// Sets the whole table; its first lobe becomes the sliders' f0, omega0, a and aspect.
    fn set_lobes(&mut self, text: &str) -> Result<(), ParamError> {
        let lobes = Lobes::parse(text)?;
        let mut next = self.clone();
        if let Some(first) = lobes.0.first() {
            next.f0 = first.f0;
            next.omega0 = first.omega0;
            next.a = first.a;
            next.aspect = first.aspect;
        }
        next.lobes = lobes;
        next.lobes.validate(&next)?;
        *self = next;
        Ok(())
    }

    /// The envelope's aspect as the kernel uses it: `aspect` for the anisotropic kernel, else 1.
    pub fn effective_aspect(&self) -> f32 {
        if self.kernel == Kernel::Anisotropic {
            self.aspect
        } else {
            1.0
        }
    }

    /// Reads and validates parameters from a JSON object; missing keys keep their defaults.
    pub fn from_json(text: &str) -> Result<Self, ParamError> {
        let params: Params = serde_json::from_str(text).map_err(|e| err("json", format!("{e}")))?;
        params.validate()?;
        Ok(params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_reference_demo_and_valid() {
        let p = Params::default();
        assert_eq!(
            (p.magnitude, p.a, p.f0, p.impulses),
            (1.0, 0.05, 0.0625, 64.0)
        );
        p.validate().unwrap();
    }

    #[test]
    fn set_and_get_use_the_same_names() {
        let mut p = Params::default();
        p.set("kernel", "isotropic").unwrap();
        p.set("a", "0.03").unwrap();
        p.set("seed", "42").unwrap();
        p.set("truncation", "smooth").unwrap();
        assert_eq!(p.get("kernel").unwrap(), "isotropic");
        assert_eq!(p.get("a").unwrap().as_f64().unwrap(), 0.03);
        assert_eq!(p.get("seed").unwrap(), 42);
        assert_eq!(p.get("truncation").unwrap(), "smooth");
        for name in NAMES {
            assert!(p.get(name).is_some(), "{name}");
        }
    }

    #[test]
    fn bad_values_are_refused_with_the_allowed_range() {
        let mut p = Params::default();
        for (name, value) in [
            ("a", "NaN"),
            ("a", "0"),
            ("a", "-1"),
            ("f0", "-0.1"),
            ("impulses", "1e9"),
            ("kernel", "perlin"),
            ("seed", "-3"),
            ("magnitude", "inf"),
            ("nope", "1"),
        ] {
            let e = p.set(name, value).unwrap_err();
            assert!(
                e.message.contains("allowed")
                    || e.message.contains("known")
                    || e.message.contains("whole number"),
                "{e}"
            );
        }
        assert_eq!(p, Params::default());
    }

    #[test]
    fn json_round_trips_and_validates() {
        let p = Params {
            kernel: Kernel::Cosine,
            seed: 9,
            ..Params::default()
        };
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(Params::from_json(&text).unwrap(), p);
        assert!(Params::from_json(r#"{"a": -1}"#).is_err());
        assert!(Params::from_json(r#"{"colour": 1}"#).is_err());
    }

    #[test]
    fn a_surface_scale_magnifies_every_lobe() {
        let mut p = Params::default();
        p.set("lobes", "1:0.2:0.5:0.4;2:0.1:1:0.2").unwrap();
        p.set("surface_scale", "4").unwrap();
        let s = p.on_surface();
        assert_eq!((s.a, s.f0), (0.1, 0.05));
        let lobes: Vec<(f32, f32)> = s.lobes.0.iter().map(|l| (l.a, l.f0)).collect();
        assert_eq!(lobes, [(0.1, 0.05), (0.05, 0.025)]);
        assert_eq!((s.omega0, s.impulses, s.surface_scale), (0.5, 64.0, 4.0));
        assert_eq!(Params::default().on_surface(), Params::default());
        for bad in ["0.05", "101", "NaN"] {
            let e = p.set("surface_scale", bad).unwrap_err();
            assert!(e.message.contains("allowed: 0.1 to 100"), "{e}");
        }
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(Params::from_json(&text).unwrap(), p);
    }

    #[test]
    fn bump_and_light_read_back_and_bad_ones_are_refused() {
        let mut p = Params::default();
        assert_eq!((p.bump, p.light), (0.0, DEFAULT_LIGHT));
        p.set("bump", "2.5").unwrap();
        p.set("light", " 0.3, -0.5 ,0.81").unwrap();
        p.set("output", "shading").unwrap();
        assert_eq!(
            (p.bump, p.light, p.output),
            (2.5, [0.3, -0.5, 0.81], Output::Shading)
        );
        assert_eq!(
            p.get("light").unwrap(),
            serde_json::json!([0.3, -0.5, 0.81])
        );
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(Params::from_json(&text).unwrap(), p);
        let l = p.light_direction();
        assert!(
            (l[0] * l[0] + l[1] * l[1] + l[2] * l[2] - 1.0).abs() < 1e-6,
            "{l:?}"
        );
        let before = p.clone();
        for (name, value) in [
            ("bump", "-1"),
            ("bump", "10.5"),
            ("bump", "NaN"),
            ("light", "0,0,0"),
            ("light", "1,2"),
            ("light", "1,2,3,4"),
            ("light", "NaN,1,1"),
            ("light", "inf,0,1"),
            ("light", "1e7,0,0"),
            ("light", "up"),
        ] {
            let e = p.set(name, value).unwrap_err();
            assert!(e.message.contains("allowed"), "{name}={value}: {e}");
        }
        assert_eq!(p, before);
        assert!(Params::from_json(r#"{"light": [0, 0, 0]}"#).is_err());
        assert!(Params::from_json(r#"{"light": [1, 2]}"#).is_err());
        assert!(Params::from_json(r#"{"bump": 11}"#).is_err());
    }
}
