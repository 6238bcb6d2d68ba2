//! What the user has set: the noise parameters plus how they are shown. One name per setting,
//! used by the sliders' tooltips, the URL query, the CLI's `--set`, JSON and `gaborLab.set`.

use crate::noise::params::Method;
use crate::noise::plane_tiles::PlaneImpulses;
use crate::noise::surface::{Falloff, Orientation};
use crate::noise::{Colormap, ParamError, Params, View};
use crate::sampling::{PoissonParams, Strategy};
use serde::{Deserialize, Serialize};

mod controls_list;
mod link;
mod set;
mod text;
use text::{display_error, versus_text};
pub use text::{percent_decode, percent_encode, setting_text};

/// Which view the app shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The 2D noise and its spectrum.
    Plane,
    /// The 3D Poisson-disk samples (the paper's Figure 6).
    Samples,
    /// Setup-free noise on a mesh (the paper's section 3).
    Surface,
}

/// The surface noise's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SurfaceSettings {
    /// A built-in mesh's name, or the name of the file loaded.
    pub mesh: String,
    pub falloff: Falloff,
    /// The global direction the tangent frame follows (ω0 is measured from it).
    pub direction: [f32; 3],
    /// What the frame follows: the direction, the greatest principal curvature, the tangents.
    pub orientation: Orientation,
    /// The orbit camera: yaw and pitch in radians, distance in object units.
    pub camera: [f32; 3],
    /// Marks the samples that lie near the surface.
    pub show_samples: bool,
    /// The evolving surface's time in seconds (`mesh=metaballs`): any frame from a link.
    pub time: f64,
    /// Whether the time runs.
    pub play: bool,
    /// Seconds of the surface's time per second shown.
    pub speed: f32,
    /// Cells along the evolving surface's box for its polygonization.
    pub resolution: u32,
}

impl Default for SurfaceSettings {
    fn default() -> Self {
        Self {
            mesh: "bunny".into(),
            falloff: Falloff::Gaussian,
            direction: [0.0, 1.0, 0.0],
            orientation: Orientation::Direction,
            camera: DEFAULT_CAMERA,
            show_samples: false,
            time: 0.0,
            play: true,
            speed: 1.0,
            resolution: crate::mesh::metaballs::DEFAULT_RESOLUTION,
        }
    }
}

/// The allowed `speed` of the evolving surface's time.
pub const SPEED_RANGE: (f32, f32) = (0.05, 4.0);
/// The allowed `time`, in seconds.
pub const TIME_RANGE: (f64, f64) = (0.0, 1e6);

/// Yaw, pitch, distance: the whole object in view.
pub const DEFAULT_CAMERA: [f32; 3] = [0.6, 0.35, 520.0];

/// Whether `d` normalizes to a finite unit vector in f32 (the shader and the CPU twin normalize
/// it so): its length within [1e-6, 1e6], which also keeps its square inside f32.
///
/// The bounds are compared as the f32 numbers the user's `1e-6` and `1e6` become (9.99999997e-7
/// and 1e6 exactly), the type the direction is given in, so that the stated bound is accepted.
pub fn normalizes(d: [f32; 3]) -> bool {
    let length = d.iter().map(|&x| f64::from(x).powi(2)).sum::<f64>().sqrt();
    (f64::from(1e-6f32)..=f64::from(1e6f32)).contains(&length)
}

/// The Poisson-disk sampler's settings (the samples view; the surface noise later).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SamplerSettings {
    /// r, the smallest distance between two samples.
    pub radius: f64,
    /// k, candidates per active sample.
    pub candidates: u32,
    pub strategy: Strategy,
    /// The box [0, X] × [0, Y] × [0, Z].
    #[serde(rename = "box")]
    pub box_size: [f64; 3],
}

impl Default for SamplerSettings {
    /// The paper's Figure 6: a 6 × 6 × 6 cube with r = 1.
    fn default() -> Self {
        Self {
            radius: 1.0,
            candidates: Strategy::Sphere.default_candidates(),
            strategy: Strategy::Sphere,
            box_size: [6.0; 3],
        }
    }
}

impl SamplerSettings {
    /// The sampler's parameters with the app's seed.
    pub fn params(&self, seed: u32) -> PoissonParams<3> {
        PoissonParams {
            radius: self.radius,
            candidates: self.candidates,
            strategy: self.strategy,
            max: self.box_size,
            seed: u64::from(seed),
            ..PoissonParams::new(self.radius)
        }
    }
}

/// Zoom is clamped to this range (CSS pixels, egui points, per noise pixel).
pub const ZOOM_RANGE: (f32, f32) = (0.05, 32.0);

/// The allowed candidates per active sample (the URL, `--set`, the slider).
pub const CANDIDATES_RANGE: (u32, u32) = (1, 1000);

/// How much of the controls an embed shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Controls {
    /// The side panel, open where the view is wide enough (collapsed under 960 CSS pixels).
    Full,
    /// The panel collapsed behind its button: the view takes the canvas.
    Compact,
    /// No panel and no buttons: a figure.
    None,
}

impl Controls {
    pub const ALL: [Controls; 3] = [Controls::Full, Controls::Compact, Controls::None];
    pub fn name(self) -> &'static str {
        match self {
            Controls::Full => "full",
            Controls::Compact => "compact",
            Controls::None => "none",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AppState {
    pub mode: Mode,
    #[serde(flatten)]
    pub params: Params,
    #[serde(flatten)]
    pub sampler: SamplerSettings,
    #[serde(flatten)]
    pub surface: SurfaceSettings,
    pub colormap: Colormap,
    /// Screen pixels per noise pixel; 1 shows the paper's pixel units.
    pub zoom: f32,
    /// The plane point at the view's top-left corner, in noise pixels (f64: a far pan stays
    /// exact and small drags are not lost).
    pub pan_x: f64,
    pub pan_y: f64,
    /// The left half of the view unfiltered, the right half filtered (plane and surface).
    pub compare: bool,
    /// On a surface, the method the left half of the view shows beside `method` on the right
    /// (`None`: the whole view shows `method`).
    #[serde(with = "versus_text")]
    pub versus: Option<Method>,
    pub controls: Controls,
    /// The spectrum inset over the plane view.
    pub spectrum: bool,
    /// While the view changes, draw it at a lower resolution chosen from the frame times
    /// (app/resolution.rs), full resolution again when it rests.
    pub dynamic_resolution: bool,
    /// Where the plane's pixels get their impulses: made by each pixel, or once per frame by a
    /// compute pass (noise/plane_tiles.rs); the same noise.
    pub plane_impulses: PlaneImpulses,
}

impl Default for AppState {
    fn default() -> Self {
        Self {
            mode: Mode::Plane,
            params: Params::default(),
            sampler: SamplerSettings::default(),
            surface: SurfaceSettings::default(),
            colormap: Colormap::Gray,
            zoom: 1.0,
            pan_x: 0.0,
            pan_y: 0.0,
            compare: false,
            versus: None,
            controls: Controls::Full,
            spectrum: true,
            dynamic_resolution: true,
            plane_impulses: PlaneImpulses::PerPixel,
        }
    }
}

/// The names that are not noise parameters.
pub const DISPLAY_NAMES: [&str; 25] = [
    "mode",
    "radius",
    "candidates",
    "strategy",
    "box",
    "mesh",
    "falloff",
    "direction",
    "orientation",
    "camera",
    "show_samples",
    "time",
    "play",
    "speed",
    "resolution",
    "colormap",
    "zoom",
    "pan_x",
    "pan_y",
    "compare",
    "versus",
    "controls",
    "spectrum",
    "dynamic_resolution",
    "plane_impulses",
];

impl AppState {
    /// Sets one setting from its JSON value, as `get` gives it (arrays as `X,Y,Z`), so that
    /// `set(name, get(name))` changes nothing.
    pub fn set_json(&mut self, name: &str, value: &serde_json::Value) -> Result<(), ParamError> {
        let text = setting_text(value).ok_or_else(|| {
            display_error(name, format!("{value} is not a number, a string or a list"))
        })?;
        self.set(name, &text)
    }

    pub fn get(&self, name: &str) -> Option<serde_json::Value> {
        self.to_json().get(name).cloned()
    }

    /// The state as JSON, f32 fields written in their shortest form (0.03, not 0.0299999993).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_string(self)
            .ok()
            .and_then(|text| serde_json::from_str(&text).ok())
            .unwrap_or_default()
    }

    /// The part of the plane the view shows, one target pixel per CSS pixel (the CLI, tests).
    pub fn view(&self) -> View {
        self.view_at(1.0)
    }

    /// The part of the plane a target of `pixels_per_point` pixels per CSS pixel shows: zoom is
    /// per CSS pixel, so a link shows the same on a high-density screen.
    pub fn view_at(&self, pixels_per_point: f32) -> View {
        View {
            origin: [self.pan_x, self.pan_y],
            scale: 1.0 / (self.zoom * pixels_per_point),
        }
    }

    /// Applies `key=value&...` (a URL query, with or without the leading '?'). Each bad entry is
    /// ignored and reported; the good ones still apply.
    pub fn apply_query(&mut self, query: &str) -> Vec<String> {
        let mut errors = Vec::new();
        for pair in query
            .trim_start_matches('?')
            .split('&')
            .filter(|p| !p.is_empty())
        {
            let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
            let (key, value) = (percent_decode(key), percent_decode(value));
            if let Err(e) = self.set(&key, &value) {
                errors.push(format!("URL parameter ignored: {e}"));
            }
        }
        errors
    }

    /// Whether the surface view shows the solid noise, in all of it or its left half (which
    /// draws a table's first lobe only).
    pub fn shows_solid(&self) -> bool {
        self.params.method == crate::noise::params::Method::Solid
            || self.versus == Some(crate::noise::params::Method::Solid)
    }

    /// Whether the surface's mesh is a built-in shape (else a file the user opened).
    pub fn has_builtin_mesh(&self) -> bool {
        crate::mesh::BUILTIN_NAMES.contains(&self.surface.mesh.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::Kernel;

    #[test]
    fn a_model_file_stays_out_of_the_link() {
        let mut s = AppState::default();
        s.set("mesh", "torus").unwrap();
        s.set("mode", "surface").unwrap();
        assert_eq!(s.to_query(), "mode=surface&mesh=torus");
        // As the app records an opened file: its name is no setting a link can carry.
        s.surface.mesh = "my model.glb".into();
        let query = s.to_query();
        assert_eq!(query, "mode=surface");
        let mut back = AppState::default();
        assert!(back.apply_query(&query).is_empty());
    }

    #[test]
    fn query_applies_good_values_and_reports_bad_ones() {
        let mut s = AppState::default();
        let errors =
            s.apply_query("?kernel=isotropic&a=0.03&f0=NaN&colormap=viridis&zoom=2&bogus=1");
        assert_eq!(s.params.kernel, Kernel::Isotropic);
        assert_eq!(s.params.a, 0.03);
        assert_eq!(s.params.f0, Params::default().f0);
        assert_eq!(s.colormap, Colormap::Viridis);
        assert_eq!(s.zoom, 2.0);
        assert_eq!(errors.len(), 2, "{errors:?}");
        assert!(errors[0].contains("f0") && errors[0].contains("allowed"));
    }

    #[test]
    fn the_evolving_surface_and_the_orientation_by_name() {
        let mut s = AppState::default();
        let q = "mode=surface&mesh=metaballs&time=1.2345678901234567&play=false&speed=0.25&resolution=96&orientation=curvature";
        assert!(s.apply_query(q).is_empty(), "{:?}", s.apply_query(q));
        assert_eq!(s.surface.time, 1.2345678901234567);
        assert_eq!(
            (s.surface.play, s.surface.speed, s.surface.resolution),
            (false, 0.25, 96)
        );
        assert_eq!(s.surface.orientation, Orientation::Curvature);
        let mut t = AppState::default();
        assert!(t.apply_query(&s.to_query()).is_empty());
        assert_eq!(s.link_view(), t);
        for bad in [
            "time=-1",
            "time=NaN",
            "time=1e7",
            "speed=0",
            "speed=9",
            "resolution=8",
            "resolution=161",
            "orientation=random",
            "direction=1e-30,0,0",
            "direction=1e38,1e38,0",
            "direction=0,0,0",
        ] {
            let mut u = AppState::default();
            let errors = u.apply_query(bad);
            assert_eq!(errors.len(), 1, "{bad}: {errors:?}");
            assert!(errors[0].contains("allowed"), "{bad}: {errors:?}");
            assert_eq!(u, AppState::default(), "{bad} changed the state");
        }
        // The extremes that do normalize are kept.
        assert!(s.apply_query("direction=1e-5,0,0&time=1000000").is_empty());
    }

    #[test]
    fn every_valid_state_reads_back_from_its_query_exactly() {
        // Random values across every range, written with to_query and read with apply_query:
        // exponents ('1e-7', '1e+38' from JSON), separators and escapes must all survive.
        let mut rng = crate::sampling::rng::SplitMix64::new(11);
        let mut pick = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
        for _ in 0..300 {
            let mut s = AppState::default();
            for (name, lo, hi, _) in crate::noise::params::RANGES {
                let v = pick(f64::from(lo), f64::from(hi)) as f32;
                s.set(name, &v.to_string()).unwrap();
            }
            let tiny = pick(1e-6, 1e-3) as f32;
            s.set(
                "direction",
                &format!("{tiny},{},{}", -tiny, pick(-1e5, 1e5) as f32),
            )
            .unwrap();
            s.set("time", &pick(0.0, 1e6).to_string()).unwrap();
            s.set("radius", &pick(1e-3, 1e6).to_string()).unwrap();
            s.set("pan_x", &pick(-1e6, 1e6).to_string()).unwrap();
            s.set("zoom", &(pick(0.05, 32.0) as f32).to_string())
                .unwrap();
            s.set("speed", &(pick(0.05, 4.0) as f32).to_string())
                .unwrap();
            let query = s.to_query();
            let mut t = AppState::default();
            assert!(t.apply_query(&query).is_empty(), "{query}");
            assert_eq!(s.link_view(), t, "{query}");
        }
        // A '+' in a value is escaped (it would read back as a space).
        assert_eq!(percent_encode("1e+38"), "1e%2B38");
        assert_eq!(percent_decode("1e%2B38"), "1e+38");
    }

    #[test]
    fn query_round_trips() {
        let mut s = AppState::default();
        s.apply_query("kernel=cosine&omega0=1.5&seed=7&colormap=coolwarm&pan_x=10.0");
        let mut t = AppState::default();
        assert!(t.apply_query(&s.to_query()).is_empty());
        assert_eq!(s.link_view(), t);
        assert_eq!(
            s.to_query(),
            "kernel=cosine&omega0=1.5&seed=7&colormap=coolwarm&pan_x=10.0"
        );
        s.set("a", "0.03").unwrap();
        assert_eq!(s.get("a").unwrap().to_string(), "0.03");
    }

    #[test]
    fn sampler_settings_by_name() {
        let mut s = AppState::default();
        assert!(
            s.apply_query("mode=samples&radius=0.5&strategy=annulus&candidates=30&box=2,3,4")
                .is_empty()
        );
        assert_eq!(s.mode, Mode::Samples);
        assert_eq!(s.sampler.box_size, [2.0, 3.0, 4.0]);
        let mut t = AppState::default();
        assert!(t.apply_query(&s.to_query()).is_empty(), "{}", s.to_query());
        assert_eq!(s.link_view(), t);
        for bad in [
            "radius=0",
            "radius=NaN",
            "candidates=0",
            "strategy=grid",
            "box=1,2",
            "box=-1",
            "mode=volume",
        ] {
            assert_eq!(s.apply_query(bad).len(), 1, "{bad}");
        }
        assert_eq!(s.link_view(), t);
    }

    #[test]
    fn filtering_settings_round_trip_through_the_query() {
        let mut s = AppState::default();
        let query = "kernel=anisotropic&truncation=smooth&aspect=3.5&filtering=isotropic&filter_width=1.25&output=phasor&pan_x=999999.875&pan_y=-0.0625&compare=true";
        assert!(s.apply_query(query).is_empty());
        assert_eq!(s.params.aspect, 3.5);
        assert_eq!(s.pan_x, 999_999.875);
        assert!(s.compare);
        assert_eq!(s.to_query(), query);
        let mut t = AppState::default();
        assert!(t.apply_query(&s.to_query()).is_empty());
        assert_eq!(s.link_view(), t);
        for name in ["aspect", "filtering", "filter_width", "output", "compare"] {
            let value = s.get(name).unwrap();
            let text = value
                .as_str()
                .map_or_else(|| value.to_string(), str::to_string);
            let mut u = s.clone();
            u.set(name, &text).unwrap();
            assert_eq!(u, s, "{name}");
        }
        for bad in [
            "aspect=0.01",
            "aspect=11",
            "filter_width=0",
            "filtering=box",
            "output=x",
            "compare=2",
        ] {
            assert_eq!(s.apply_query(bad).len(), 1, "{bad}");
        }
        assert_eq!(s.link_view(), t);
    }

    #[test]
    fn every_setting_round_trips_through_get_and_set() {
        let mut s = AppState::default();
        s.apply_query(
            "mode=surface&camera=0.5,-0.25,300&direction=1,2,3&box=2,3,4&radius=0.25&controls=compact&spectrum=false&omega0=-1.2",
        );
        for name in crate::noise::params::NAMES
            .iter()
            .chain(DISPLAY_NAMES.iter())
        {
            let value = s.get(name).unwrap_or_else(|| panic!("{name}"));
            let mut t = s.clone();
            t.set_json(name, &value)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(t, s, "{name} = {value}");
        }
        let e = s.set("nonsense", "1").unwrap_err();
        for name in ["kernel", "mode", "camera", "controls", "filter_width"] {
            assert!(e.message.contains(name), "{e}");
        }
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%3D1+b"), "a=1 b");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz"), "%zz");
    }
}
