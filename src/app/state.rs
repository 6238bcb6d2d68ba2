//! What the user has set: the noise parameters plus how they are shown. One name per setting,
//! used by the sliders' tooltips, the URL query, the CLI's `--set`, JSON and `gaborLab.set`.

use crate::noise::{Colormap, ParamError, Params, View};
use serde::{Deserialize, Serialize};

/// Zoom is clamped to this range (screen pixels per noise pixel).
pub const ZOOM_RANGE: (f32, f32) = (0.05, 32.0);

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AppState {
    #[serde(flatten)]
    pub params: Params,
    pub colormap: Colormap,
    /// Screen pixels per noise pixel; 1 shows the paper's pixel units.
    pub zoom: f32,
    /// The plane point at the view's top-left corner, in noise pixels.
    pub pan_x: f32,
    pub pan_y: f32,
}

impl Default for AppState {
    fn default() -> Self {
        Self {
            params: Params::default(),
            colormap: Colormap::Gray,
            zoom: 1.0,
            pan_x: 0.0,
            pan_y: 0.0,
        }
    }
}

/// The names that are not noise parameters.
pub const DISPLAY_NAMES: [&str; 4] = ["colormap", "zoom", "pan_x", "pan_y"];

fn display_error(name: &str, message: String) -> ParamError {
    ParamError {
        name: name.to_string(),
        message,
    }
}

impl AppState {
    /// Sets one setting from its text form; on error nothing changes.
    pub fn set(&mut self, name: &str, text: &str) -> Result<(), ParamError> {
        let text = text.trim();
        match name {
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
            "pan_x" | "pan_y" => match text.parse::<f32>() {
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
            _ => self.params.set(name, text)?,
        }
        Ok(())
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

    /// The part of the plane the view shows.
    pub fn view(&self) -> View {
        View {
            origin: [self.pan_x, self.pan_y],
            scale: 1.0 / self.zoom,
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

    /// The settings that differ from the defaults, as a URL query (without '?').
    pub fn to_query(&self) -> String {
        let defaults = AppState::default().to_json();
        let current = self.to_json();
        let mut parts = Vec::new();
        if let (Some(cur), Some(def)) = (current.as_object(), defaults.as_object()) {
            for name in crate::noise::params::NAMES
                .iter()
                .chain(DISPLAY_NAMES.iter())
            {
                if let Some(value) = cur.get(*name)
                    && def.get(*name) != Some(value)
                {
                    let text = value
                        .as_str()
                        .map_or_else(|| value.to_string(), str::to_string);
                    parts.push(format!("{name}={text}"));
                }
            }
        }
        parts.join("&")
    }
}

/// Decodes `%XX` escapes and '+' (as a space) of a query component.
pub fn percent_decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' if i + 2 < bytes.len() => {
                let hex = |c: u8| (c as char).to_digit(16);
                match (hex(bytes[i + 1]), hex(bytes[i + 2])) {
                    (Some(hi), Some(lo)) => {
                        out.push((hi * 16 + lo) as u8);
                        i += 2;
                    }
                    _ => out.push(b'%'),
                }
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::Kernel;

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
    fn query_round_trips() {
        let mut s = AppState::default();
        s.apply_query("kernel=cosine&omega0=1.5&seed=7&colormap=coolwarm&pan_x=10.0");
        let mut t = AppState::default();
        assert!(t.apply_query(&s.to_query()).is_empty());
        assert_eq!(s, t);
        assert_eq!(
            s.to_query(),
            "kernel=cosine&omega0=1.5&seed=7&colormap=coolwarm&pan_x=10.0"
        );
        s.set("a", "0.03").unwrap();
        assert_eq!(s.get("a").unwrap().to_string(), "0.03");
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%3D1+b"), "a=1 b");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz"), "%zz");
    }
}
