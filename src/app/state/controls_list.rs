//! The settings of the current mode as a list of controls (name, label, kind, range, options,
//! value): the page's labelled HTML controls for assistive technology (web/accessible-controls.js)
//! are made from it, since egui's own widgets are not in the browser's accessibility tree.

use super::{AppState, DISPLAY_NAMES, SPEED_RANGE};
use crate::noise::params::{Filtering, Method, Output, RANGES};
use crate::noise::plane_tiles::PlaneImpulses;
use crate::noise::surface::{Falloff, Orientation};
use crate::noise::{Colormap, Kernel, Truncation};
use crate::sampling::Strategy;
use serde_json::{Value, json};

/// A choice's options by name, for the settings that are a choice.
fn options(name: &str) -> Option<Vec<&'static str>> {
    Some(match name {
        "mode" => vec!["plane", "samples", "surface"],
        "kernel" => Kernel::ALL.map(Kernel::name).to_vec(),
        "truncation" => Truncation::ALL.map(Truncation::name).to_vec(),
        "filtering" => Filtering::ALL.map(Filtering::name).to_vec(),
        "output" => Output::ALL.map(Output::name).to_vec(),
        "method" => Method::ALL.map(Method::name).to_vec(),
        "versus" => [&["none"][..], &Method::ALL.map(Method::name)].concat(),
        "colormap" => Colormap::ALL.map(Colormap::name).to_vec(),
        "strategy" => Strategy::ALL.map(Strategy::name).to_vec(),
        "falloff" => Falloff::ALL.map(Falloff::name).to_vec(),
        "orientation" => Orientation::ALL.map(Orientation::name).to_vec(),
        "plane_impulses" => PlaneImpulses::ALL.map(PlaneImpulses::name).to_vec(),
        "mesh" => crate::mesh::BUILTIN_NAMES.to_vec(),
        _ => return None,
    })
}

/// What a choice picks, for its label.
fn choice_help(name: &str) -> &'static str {
    match name {
        "mode" => "what the view shows: the 2D noise, the Poisson-disk samples or a surface",
        "kernel" => "the kernel: Gabor, isotropic, cosine or the anisotropic Gaussian",
        "truncation" => "the cut at the support: hard at 5 %, or smooth",
        "filtering" => "how each pixel's footprint filters the noise",
        "output" => "what is shown of the complex noise",
        "method" => "how the noise goes on the surface",
        "versus" => "the method the left half shows beside it",
        "colormap" => "the colour map",
        "strategy" => "how the sampler places candidates",
        "falloff" => "how a sample's weight falls with its distance to the tangent plane",
        "orientation" => "what the tangent frame follows",
        "plane_impulses" => "where the plane's pixels get their impulses",
        "mesh" => "the surface's mesh",
        _ => "",
    }
}

/// A numeric setting's (min, max, step, label) besides the noise parameters' `RANGES`.
fn numeric(name: &str) -> Option<(f64, f64, f64, &'static str)> {
    Some(match name {
        "seed" => (0.0, 4_294_967_295.0, 1.0, "the random seed"),
        "radius" => (
            0.01,
            100.0,
            0.0,
            "r, the smallest distance between two samples",
        ),
        "candidates" => (1.0, 1000.0, 1.0, "k, candidates per active sample"),
        "zoom" => (0.05, 32.0, 0.0, "screen pixels per noise pixel"),
        "speed" => (
            f64::from(SPEED_RANGE.0),
            f64::from(SPEED_RANGE.1),
            0.0,
            "the evolving surface's speed",
        ),
        "time" => (
            0.0,
            crate::mesh::metaballs::PERIOD,
            0.0,
            "the evolving surface's time, s",
        ),
        _ => return None,
    })
}

impl AppState {
    /// The controls of the settings the current view uses (see [`AppState::uses`]), in the
    /// panel's order; "range" (min, max, step: 0 for any), "choice" (options) or "toggle".
    /// Settings of three numbers (the camera, the box, the direction) and the pan are left to
    /// the view's own input and to `set`.
    pub fn control_list(&self) -> Vec<Value> {
        let json = self.to_json();
        let names = crate::noise::params::NAMES.iter().chain(&DISPLAY_NAMES);
        names
            .filter(|name| self.uses(name))
            .filter_map(|&name| {
                let value = json.get(name)?.clone();
                if let Some(options) = options(name) {
                    let label = format!("{name}: {}", choice_help(name));
                    return Some(json!({"name": name, "label": label, "kind": "choice",
                        "options": options, "value": value}));
                }
                if value.is_boolean() {
                    let label = name.replace('_', " ");
                    return Some(
                        json!({"name": name, "label": label, "kind": "toggle", "value": value}),
                    );
                }
                let (min, max, step, help) = match RANGES.iter().find(|r| r.0 == name) {
                    Some(&(_, lo, hi, help)) => (f64::from(lo), f64::from(hi), 0.0, help),
                    None => numeric(name)?,
                };
                Some(
                    json!({"name": name, "label": format!("{name}: {help}"), "kind": "range",
                    "min": min, "max": max, "step": step, "value": value}),
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_control_sets_its_own_value_back() {
        for mode in ["plane", "samples", "surface"] {
            let mut s = AppState::default();
            s.set("mode", mode).unwrap();
            let list = s.control_list();
            assert!(list.len() >= 3, "{mode}: {list:?}");
            for control in &list {
                let name = control["name"].as_str().unwrap();
                let mut t = s.clone();
                t.set_json(name, &control["value"]).unwrap();
                assert_eq!(t, s, "{name}");
                if control["kind"] == "choice" {
                    for option in control["options"].as_array().unwrap() {
                        let mut u = s.clone();
                        u.set(name, option.as_str().unwrap())
                            .unwrap_or_else(|e| panic!("{name}={option}: {e}"));
                    }
                }
                if control["kind"] == "range" {
                    let (lo, hi) = (
                        control["min"].as_f64().unwrap(),
                        control["max"].as_f64().unwrap(),
                    );
                    assert!(lo < hi, "{name}");
                    for v in [lo, hi] {
                        let mut u = s.clone();
                        u.set(name, &v.to_string())
                            .unwrap_or_else(|e| panic!("{name}={v}: {e}"));
                    }
                }
            }
        }
        let plane = AppState::default().control_list();
        let names: Vec<&str> = plane.iter().filter_map(|c| c["name"].as_str()).collect();
        assert!(names.contains(&"a") && names.contains(&"kernel") && !names.contains(&"camera"));
    }
}
