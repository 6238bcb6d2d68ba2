//! `AppState::set`, the one setter every door goes through (the URL query, the CLI's `--set`,
//! JSON, `gaborLab.set`, the panel's presets): each name's text checked against its range or its
//! names, and refused with the allowed values, nothing changed.

use super::text::{display_error, parse_bool, parse_triple, parse_versus};
use super::*;

/// The longest value a setting takes: a path to a model file (Linux's PATH_MAX).
pub const MAX_VALUE_BYTES: usize = 4096;

impl AppState {
    /// Sets one setting from its text form; on error nothing changes.
    pub fn set(&mut self, name: &str, text: &str) -> Result<(), ParamError> {
        let text = text.trim();
        // Refused before any message can quote it: a 500 KB value made a 500 KB message.
        if text.len() > MAX_VALUE_BYTES {
            return Err(display_error(
                name,
                format!(
                    "a value of {} bytes is longer than any setting's (at most {MAX_VALUE_BYTES})",
                    text.len()
                ),
            ));
        }
        if name.len() > MAX_VALUE_BYTES {
            return Err(display_error(
                &format!("{}…", name.chars().take(32).collect::<String>()),
                format!("a name of {} bytes is not a setting", name.len()),
            ));
        }
        match name {
            "mode" => {
                self.mode = match text {
                    "plane" => Mode::Plane,
                    "samples" => Mode::Samples,
                    "surface" => Mode::Surface,
                    _ => {
                        return Err(display_error(
                            name,
                            format!("'{text}' is not a mode; allowed: plane, samples, surface"),
                        ));
                    }
                }
            }
            "radius" => match text.parse::<f64>() {
                Ok(r) if r.is_finite() && r > 0.0 && r <= 1e6 => self.sampler.radius = r,
                _ => {
                    return Err(display_error(
                        name,
                        format!("'{text}' is not allowed; allowed: a number above 0"),
                    ));
                }
            },
            "candidates" => match text.parse::<u32>() {
                Ok(k) if (CANDIDATES_RANGE.0..=CANDIDATES_RANGE.1).contains(&k) => {
                    self.sampler.candidates = k
                }
                _ => {
                    let (lo, hi) = CANDIDATES_RANGE;
                    return Err(display_error(
                        name,
                        format!("'{text}' is not allowed; allowed: {lo} to {hi}"),
                    ));
                }
            },
            "strategy" => {
                self.sampler.strategy = Strategy::from_name(text).ok_or_else(|| {
                    let names: Vec<&str> = Strategy::ALL.iter().map(|s| s.name()).collect();
                    display_error(
                        name,
                        format!("'{text}' is not a strategy; allowed: {}", names.join(", ")),
                    )
                })?
            }
            "box" => {
                let parts: Option<Vec<f64>> = text
                    .split(',')
                    .map(|x| x.trim().parse::<f64>().ok())
                    .collect();
                let size = match parts.as_deref() {
                    Some([s]) => [*s; 3],
                    Some([x, y, z]) => [*x, *y, *z],
                    _ => [f64::NAN; 3],
                };
                if !size.iter().all(|s| s.is_finite() && *s > 0.0 && *s <= 1e6) {
                    return Err(display_error(
                        name,
                        format!(
                            "'{text}' is not allowed; allowed: X,Y,Z or one edge, each above 0"
                        ),
                    ));
                }
                self.sampler.box_size = size;
            }
            "mesh" => {
                if !crate::mesh::BUILTIN_NAMES.contains(&text) {
                    let names = crate::mesh::BUILTIN_NAMES.join(", ");
                    return Err(display_error(
                        name,
                        format!(
                            "'{text}' is not a built-in mesh; allowed: {names} (or open a file)"
                        ),
                    ));
                }
                self.surface.mesh = text.to_string();
            }
            "falloff" => {
                self.surface.falloff = Falloff::ALL
                    .into_iter()
                    .find(|f| f.name() == text)
                    .ok_or_else(|| {
                        display_error(
                            name,
                            format!("'{text}' is not a falloff; allowed: gaussian, linear"),
                        )
                    })?
            }
            "direction" => match parse_triple(text) {
                Some(d) if normalizes(d) => self.surface.direction = d,
                _ => {
                    return Err(display_error(
                        name,
                        format!(
                            "'{text}' is not allowed; allowed: X,Y,Z whose length is from 1e-6 to 1e6"
                        ),
                    ));
                }
            },
            "orientation" => {
                self.surface.orientation = Orientation::ALL
                    .into_iter()
                    .find(|o| o.name() == text)
                    .ok_or_else(|| {
                    display_error(
                        name,
                        format!(
                            "'{text}' is not an orientation; allowed: direction, curvature, tangent"
                        ),
                    )
                })?
            }
            "show_samples" => self.surface.show_samples = parse_bool(name, text)?,
            "play" => self.surface.play = parse_bool(name, text)?,
            "time" => {
                let (lo, hi) = TIME_RANGE;
                match text.parse::<f64>() {
                    Ok(t) if (lo..=hi).contains(&t) => self.surface.time = t,
                    _ => {
                        return Err(display_error(
                            name,
                            format!("'{text}' is not allowed; allowed: {lo} to {hi} seconds"),
                        ));
                    }
                }
            }
            "speed" => {
                let (lo, hi) = SPEED_RANGE;
                match text.parse::<f32>() {
                    Ok(v) if (lo..=hi).contains(&v) => self.surface.speed = v,
                    _ => {
                        return Err(display_error(
                            name,
                            format!("'{text}' is not allowed; allowed: {lo} to {hi}"),
                        ));
                    }
                }
            }
            "resolution" => {
                let (lo, hi) = crate::mesh::metaballs::RESOLUTION_RANGE;
                match text.parse::<u32>() {
                    Ok(v) if (lo..=hi).contains(&v) => self.surface.resolution = v,
                    _ => {
                        return Err(display_error(
                            name,
                            format!("'{text}' is not allowed; allowed: {lo} to {hi} cells"),
                        ));
                    }
                }
            }
            "compare" => self.compare = parse_bool(name, text)?,
            "versus" => self.versus = parse_versus(text)?,
            "spectrum" => self.spectrum = parse_bool(name, text)?,
            "dynamic_resolution" => self.dynamic_resolution = parse_bool(name, text)?,
            "plane_impulses" => {
                self.plane_impulses = PlaneImpulses::from_name(text).ok_or_else(|| {
                    display_error(
                        name,
                        format!("'{text}' is not allowed; allowed: per-pixel, per-frame"),
                    )
                })?
            }
            "controls" => {
                self.controls = Controls::ALL
                    .into_iter()
                    .find(|c| c.name() == text)
                    .ok_or_else(|| {
                        display_error(
                            name,
                            format!("'{text}' is not allowed; allowed: full, compact, none"),
                        )
                    })?
            }
            "camera" => match parse_triple(text) {
                Some([yaw, pitch, distance])
                    if pitch.abs() <= 1.5 && (1.0..=1e5).contains(&distance) =>
                {
                    self.surface.camera = [yaw, pitch, distance]
                }
                _ => {
                    return Err(display_error(
                        name,
                        format!(
                            "'{text}' is not allowed; allowed: YAW,PITCH,DISTANCE with |PITCH| <= 1.5 and DISTANCE from 1 to 100000 (as the view's zoom)"
                        ),
                    ));
                }
            },
            "colormap" => {
                self.colormap = Colormap::from_name(text).ok_or_else(|| {
                    display_error(
                        name,
                        format!("'{text}' is not a colour map; allowed: gray, viridis, coolwarm"),
                    )
                })?
            }
            "zoom" => {
                let (lo, hi) = ZOOM_RANGE;
                match text.parse::<f32>() {
                    Ok(z) if z.is_finite() && (lo..=hi).contains(&z) => self.zoom = z,
                    _ => {
                        return Err(display_error(
                            name,
                            format!("'{text}' is not allowed; allowed: {lo} to {hi}"),
                        ));
                    }
                }
            }
            "pan_x" | "pan_y" => match text.parse::<f64>() {
                Ok(v) if v.is_finite() && v.abs() <= 1e6 => {
                    if name == "pan_x" {
                        self.pan_x = v
                    } else {
                        self.pan_y = v
                    }
                }
                _ => {
                    return Err(display_error(
                        name,
                        format!("'{text}' is not allowed; allowed: -1000000 to 1000000"),
                    ));
                }
            },
            _ if crate::noise::params::NAMES.contains(&name) => self.params.set(name, text)?,
            _ => {
                let known: Vec<&str> = crate::noise::params::NAMES
                    .iter()
                    .chain(DISPLAY_NAMES.iter())
                    .copied()
                    .collect();
                return Err(display_error(
                    name,
                    format!("unknown parameter; known: {}", known.join(", ")),
                ));
            }
        }
        Ok(())
    }
}
