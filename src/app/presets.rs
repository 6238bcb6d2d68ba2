//! Presets that reproduce the paper's figures: each is a URL query applied to the 2009 reference
//! demo's parameters (K = 1, a = 0.05, F0 = 0.0625, ω0 = π/4, 64 impulses per kernel), so a
//! preset is exactly what its link would show.

use super::state::AppState;
use crate::noise::Params;

pub struct Preset {
    pub name: String,
    /// `key=value&...`: the parameters that differ from the reference demo, and the view.
    pub query: String,
}

impl Preset {
    fn new(name: impl Into<String>, query: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            query: query.into(),
        }
    }

    /// `state` with the preset applied: the reference demo's noise parameters, then the query.
    pub fn applied_to(&self, state: &AppState) -> AppState {
        let mut next = AppState {
            params: Params::default(),
            ..state.clone()
        };
        let errors = next.apply_query(&self.query);
        debug_assert!(errors.is_empty(), "{}: {errors:?}", self.name);
        next
    }

    /// Whether `state` shows this preset: applying it would change nothing.
    pub fn is_shown(&self, state: &AppState) -> bool {
        self.applied_to(state) == *state
    }
}

pub fn all() -> Vec<Preset> {
    let mut presets = vec![Preset::new("Reference demo (2009)", "mode=plane")];
    for (label, a) in [("2a", "0.01"), ("2b", "0.05"), ("2c", "0.1")] {
        presets.push(Preset::new(
            format!("Fig. {label}: a = {a}"),
            format!("mode=plane&a={a}"),
        ));
    }
    for (label, f0) in [("3a", "0.0325"), ("3b", "0.0625"), ("3c", "0.1")] {
        presets.push(Preset::new(
            format!("Fig. {label}: F0 = {f0}"),
            format!("mode=plane&f0={f0}"),
        ));
    }
    for (label, text, omega0) in [
        ("4a", "-π/4", -std::f32::consts::FRAC_PI_4),
        ("4b", "π/2", std::f32::consts::FRAC_PI_2),
        ("4c", "π/4", std::f32::consts::FRAC_PI_4),
    ] {
        presets.push(Preset::new(
            format!("Fig. {label}: ω0 = {text}"),
            format!("mode=plane&omega0={omega0}"),
        ));
    }
    // Section 3.3 in the plane, zoomed out to 1/16 (F0 / 16 is past Nyquist), and Figure 9 on
    // the bunny.
    let far = "mode=plane&zoom=0.0625&pan_x=0&pan_y=0";
    // Surface presets start from the Poisson-disk samples and the whole view by one method.
    let bunny = "mode=surface&mesh=bunny&compare=false&versus=none&strategy=sphere";
    for (name, view, query) in [
        (
            "Zoom 1/16, point-sampled (aliased)",
            far,
            "filtering=none&compare=false",
        ),
        (
            "Zoom 1/16, filtered (anisotropic)",
            far,
            "filtering=anisotropic&compare=false",
        ),
        (
            "Zoom 1/16, compare: left none, right filtered",
            far,
            "filtering=anisotropic&compare=true",
        ),
        (
            "Fig. 9a: isotropic filtering (bunny)",
            bunny,
            "filtering=isotropic",
        ),
        (
            "Fig. 9b: anisotropic filtering (bunny)",
            bunny,
            "filtering=anisotropic",
        ),
        (
            "Fig. 9c: anisotropic Gaussian kernel, eq. 13 (bunny)",
            bunny,
            "kernel=anisotropic&aspect=3&filtering=anisotropic",
        ),
        // Section 3's claim: robust to surface evolution and topology change.
        (
            "Evolving surface: merges, splits, opens a hole (metaballs)",
            "mode=surface&mesh=metaballs&compare=false&versus=none&strategy=sphere",
            "play=true",
        ),
        // The paper's future work: a field to guide the filter. The same stripes twice: by a
        // fixed direction (which the torus' curvature does not follow) and by the field, so
        // going from one to the other shows what the field does. ω0 = π/2 turns the wave
        // vector across the frame's axis, so the crests run along it.
        (
            "Torus, stripes by a fixed direction x (before the field)",
            "mode=surface&mesh=torus&compare=false&versus=none&strategy=sphere&camera=0.6,0.75,520",
            "orientation=direction&direction=1,0,0&kernel=gabor&omega0=1.5707964&a=0.03&f0=0.1",
        ),
        (
            "Torus, stripes around the tube: along the greatest curvature",
            "mode=surface&mesh=torus&compare=false&versus=none&strategy=sphere&camera=0.6,0.75,520",
            "orientation=curvature&direction=1,0,0&kernel=gabor&omega0=1.5707964&a=0.03&f0=0.1",
        ),
    ] {
        presets.push(Preset::new(name, format!("{view}&{query}")));
    }
    presets.extend(why_setup_free());
    presets.extend(bumped());
    presets
}

/// Noise as a material (issue 20): the noise as a height field under a light from the upper
/// left, with the smooth window (no ring in the slope at r).
fn bumped() -> Vec<Preset> {
    let light = "truncation=smooth&light=-0.5,0.6,0.62";
    [
        (
            "Brushed metal: a long anisotropic kernel, bumped",
            "mode=plane&kernel=anisotropic&aspect=10&a=0.04&f0=0.15&omega0=0&bump=3&colormap=gray",
        ),
        (
            "Fabric: two crossed lobes, bumped",
            "mode=plane&lobes=1:0.0625:0:0.03;1:0.0625:1.5707964:0.03&bump=2&colormap=gray",
        ),
        (
            "Torus, stripes along the curvature, bumped",
            "mode=surface&mesh=torus&compare=false&versus=none&strategy=sphere&camera=0.6,0.75,520\
             &orientation=curvature&direction=1,0,0&kernel=gabor&omega0=1.5707964&a=0.03&f0=0.1&bump=2",
        ),
        (
            "Bump shading alone (output shading): Lambert's term of the bumped normal",
            "mode=plane&bump=2&output=shading",
        ),
    ]
    .into_iter()
    .map(|(name, query)| Preset::new(name, format!("{query}&{light}")))
    .collect()
}

/// Why the paper's method (section 1): the same surface by texture coordinates, by solid noise
/// and by the setup-free noise, side by side (the left half `versus`, the right half the paper's),
/// and the paper's Figure 5 (random against Poisson-disk samples).
fn why_setup_free() -> Vec<Preset> {
    let side_by_side =
        "mode=surface&compare=false&strategy=sphere&orientation=direction&method=setup-free";
    let mut presets: Vec<Preset> = [
        (
            // The frame follows x, so its own singular points are on the equator, off the view.
            "Sphere at its pole: uv | setup-free (texture coordinates pinch)",
            "mesh=icosphere&versus=uv&direction=1,0,0&camera=0.3,1.25,440",
        ),
        (
            "Sphere at its seam: uv | setup-free (texture coordinates jump)",
            "mesh=icosphere&versus=uv&camera=-1.2,0.15,440",
        ),
        (
            "Cube: solid | setup-free (the top's normal is the direction: solid stripes vanish)",
            "mesh=cube&versus=solid&camera=0.6,0.6,480",
        ),
        (
            "Metaballs: solid | setup-free (both survive topology change; solid does not follow the surface)",
            "mesh=metaballs&versus=solid&play=true",
        ),
        (
            "Distortion: uv | setup-free (local frequency over F0, sphere)",
            "mesh=icosphere&versus=uv&output=distortion&colormap=coolwarm",
        ),
    ]
    .into_iter()
    .map(|(name, query)| Preset::new(name, format!("{side_by_side}&{query}")))
    .collect();
    for (name, strategy) in [
        ("Fig. 5 left: random samples (as many)", "random"),
        ("Fig. 5 right: Poisson-disk samples", "sphere"),
    ] {
        presets.push(Preset::new(
            name,
            format!("mode=samples&strategy={strategy}&candidates=12&radius=1&box=6,6,6"),
        ));
    }
    // Several lobes (issue 19): two crossed lobe pairs make a weave; the spectrum inset shows
    // both, and dragging either moves it.
    presets.push(Preset::new(
        "Two lobes crossed: a weave (drag them on the spectrum)",
        "mode=plane&lobes=1:0.0625:0:0.03;1:0.0625:1.5707964:0.03",
    ));
    presets
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::state::Mode;
    use crate::noise::params::{Filtering, Kernel};

    #[test]
    fn presets_are_valid_and_match_the_figures() {
        let presets = all();
        assert_eq!(presets.len(), 31);
        let base = AppState::default();
        for p in &presets {
            let mut state = base.clone();
            assert!(state.apply_query(&p.query).is_empty(), "{}", p.name);
            let applied = p.applied_to(&base);
            applied.params.validate().unwrap();
            assert!(p.is_shown(&applied), "{}", p.name);
        }
        assert_eq!(presets[1].applied_to(&base).params.a, 0.01);
        assert_eq!(presets[6].applied_to(&base).params.f0, 0.1);
        assert_eq!(
            presets[8].applied_to(&base).params.omega0,
            std::f32::consts::FRAC_PI_2
        );
        let far = presets[10].applied_to(&base);
        assert_eq!((far.zoom, far.params.filtering), (0.0625, Filtering::None));
        let fig9c = presets[15].applied_to(&base);
        assert_eq!(fig9c.mode, Mode::Surface);
        assert_eq!(
            (fig9c.params.kernel, fig9c.params.aspect),
            (Kernel::Anisotropic, 3.0)
        );
        // Why setup-free: each side-by-side preset names the left method and keeps the paper's
        // on the right; Figure 5 is the same box and radius by both strategies.
        use crate::noise::params::Method;
        let pole = presets[19].applied_to(&base);
        assert_eq!(
            (pole.params.method, pole.versus, pole.surface.mesh.as_str()),
            (Method::SetupFree, Some(Method::Uv), "icosphere")
        );
        assert_eq!(presets[21].applied_to(&base).versus, Some(Method::Solid));
        let (left, right) = (presets[24].applied_to(&base), presets[25].applied_to(&base));
        assert_eq!(left.sampler.strategy, crate::sampling::Strategy::Random);
        assert_eq!(
            (left.sampler.radius, left.sampler.box_size),
            (right.sampler.radius, right.sampler.box_size)
        );
        let weave = presets[26].applied_to(&base).params;
        assert_eq!(
            (weave.lobes.len(), weave.f0, weave.omega0),
            (2, 0.0625, 0.0)
        );
        // Noise as a material: every one bumped, lit from the upper left, smooth.
        for p in &presets[27..] {
            let params = p.applied_to(&base).params;
            assert!(params.bump > 0.0 && params.light[0] < 0.0, "{}", p.name);
            assert_eq!(params.truncation, crate::noise::Truncation::Smooth);
        }
        let metal = presets[27].applied_to(&base).params;
        assert_eq!((metal.kernel, metal.aspect), (Kernel::Anisotropic, 10.0));
        assert_eq!(presets[28].applied_to(&base).params.lobes.len(), 2);
        assert_eq!(presets[29].applied_to(&base).mode, Mode::Surface);
    }
}
