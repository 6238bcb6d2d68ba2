//! What a link carries: the settings the view of its mode uses (a plane link has no camera, a
//! samples link no kernel), with the pan and the time rounded to 1e-4 (of a noise pixel, of a
//! second) so that a link stays short. `to_query` writes it; `apply_query` reads it back
//! to exactly [`AppState::link_view`].

use super::{AppState, DISPLAY_NAMES, Mode, percent_encode, setting_text};

/// Settings only the plane's view uses.
const PLANE_ONLY: [&str; 5] = ["zoom", "pan_x", "pan_y", "spectrum", "plane_impulses"];
/// Settings only the surface's view uses (the evolving surface's time besides: `EVOLVING`).
const SURFACE_ONLY: [&str; 10] = [
    "method",
    "uv_scale",
    "surface_scale",
    "mesh",
    "falloff",
    "direction",
    "orientation",
    "camera",
    "show_samples",
    "versus",
];
/// The evolving surface's settings (`mesh=metaballs`).
const EVOLVING: [&str; 4] = ["time", "play", "speed", "resolution"];
/// What the samples view uses (besides `mode` and `controls`).
const SAMPLES: [&str; 5] = ["radius", "candidates", "strategy", "box", "seed"];

/// The rounding of the pan (noise pixels) and the time (seconds) in a link: to 1e-4, which
/// keeps a pan of -0.0625 or 999999.875 as it is.
const LINK_PRECISION: f64 = 1e4;

impl AppState {
    /// Whether the view of the current mode uses the setting `name`.
    pub fn uses(&self, name: &str) -> bool {
        if matches!(name, "mode" | "controls") {
            return true;
        }
        let evolves = crate::mesh::evolves(&self.surface.mesh);
        match self.mode {
            Mode::Samples => SAMPLES.contains(&name),
            Mode::Plane => {
                !(SURFACE_ONLY.contains(&name) || EVOLVING.contains(&name))
                    && (name == "seed" || !SAMPLES.contains(&name))
            }
            Mode::Surface => {
                !PLANE_ONLY.contains(&name)
                    && (!EVOLVING.contains(&name) || evolves)
                    && (matches!(name, "seed" | "strategy") || !SAMPLES.contains(&name))
            }
        }
    }

    /// The state a link to this view opens: the settings the view does not use at their
    /// defaults, a model file replaced by the default mesh (a link cannot carry the file), the
    /// pan and the time rounded to 1e-4.
    pub fn link_view(&self) -> AppState {
        // The defaults as JSON once (`get` writes and reads the whole state for each name).
        let defaults = AppState::default().to_json();
        let mut view = self.clone();
        for name in crate::noise::params::NAMES.iter().chain(&DISPLAY_NAMES) {
            let file_mesh = *name == "mesh" && !self.has_builtin_mesh();
            if (!self.uses(name) || file_mesh)
                && let Some(value) = defaults.get(*name)
            {
                view.set_json(name, value)
                    .expect("a default reads back as itself");
            }
        }
        let round = |x: f64| (x * LINK_PRECISION).round() / LINK_PRECISION;
        view.pan_x = round(view.pan_x);
        view.pan_y = round(view.pan_y);
        view.surface.time = round(view.surface.time);
        view
    }

    /// The link's query (without '?'): the settings of [`Self::link_view`] that differ from
    /// the defaults.
    pub fn to_query(&self) -> String {
        let view = self.link_view();
        let (defaults, current) = (AppState::default().to_json(), view.to_json());
        crate::noise::params::NAMES
            .iter()
            .chain(&DISPLAY_NAMES)
            .filter_map(|name| {
                let value = current.get(*name)?;
                (defaults.get(*name) != Some(value)).then_some(())?;
                Some(format!("{name}={}", percent_encode(&setting_text(value)?)))
            })
            .collect::<Vec<_>>()
            .join("&")
    }

    /// What a link to this view leaves out that the user may miss (said beside "Copy link").
    pub fn left_out_of_link(&self) -> Option<String> {
        (self.mode == Mode::Surface && !self.has_builtin_mesh()).then(|| {
            format!(
                "A link cannot carry the file {}: it opens with the bunny.",
                self.surface.mesh
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_carries_what_its_view_uses() {
        let mut s = AppState::default();
        s.apply_query("pan_x=-6945.093811035156&zoom=2&kernel=cosine&time=3.3&play=false&radius=0.5&camera=0.1,0.2,300");
        assert_eq!(s.to_query(), "kernel=cosine&zoom=2.0&pan_x=-6945.0938");
        s.set("mode", "samples").unwrap();
        assert_eq!(s.to_query(), "mode=samples&radius=0.5");
        s.set("mode", "surface").unwrap();
        assert_eq!(
            s.to_query(),
            "kernel=cosine&mode=surface&camera=0.1,0.2,300.0"
        );
        s.set("mesh", "metaballs").unwrap();
        assert_eq!(
            s.to_query(),
            "kernel=cosine&mode=surface&mesh=metaballs&camera=0.1,0.2,300.0&time=3.3&play=false"
        );
    }

    #[test]
    fn a_link_reads_back_as_its_view() {
        let mut s = AppState::default();
        s.apply_query("mode=surface&mesh=metaballs&time=1.23456789&pan_x=1.0001&a=0.03");
        let mut t = AppState::default();
        assert!(t.apply_query(&s.to_query()).is_empty());
        assert_eq!(t, s.link_view());
        assert_eq!(t.surface.time, 1.2346);
        assert_eq!(t.pan_x, 0.0, "the surface's link has no pan");
        assert_eq!(t.to_query(), s.to_query());
    }

    #[test]
    fn a_model_file_is_named_not_linked() {
        let mut s = AppState::default();
        s.set("mode", "surface").unwrap();
        assert_eq!(s.left_out_of_link(), None);
        s.surface.mesh = "Duck.gltf".into();
        assert_eq!(s.to_query(), "mode=surface");
        assert!(s.left_out_of_link().unwrap().contains("Duck.gltf"));
    }
}
