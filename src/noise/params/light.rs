//! The light's parameter (issue 20): its default, the lengths allowed, and its text form `X,Y,Z`
//! in the view's frame (x to the right, y up the screen, z toward the viewer).

use super::{ParamError, err};

/// Up and to the left of the viewer, as the surface's key light was before the light was a
/// parameter (normalized: (-0.4, 0.5, 0.77) is 0.97 long).
pub const DEFAULT_LIGHT: [f32; 3] = [-0.4, 0.5, 0.77];

/// The light's length must lie in this range (it is normalized; 0 has no direction).
pub const LIGHT_LENGTH: (f32, f32) = (1e-6, 1e6);

/// The light from its text form `X,Y,Z`.
pub(super) fn parse_light(text: &str) -> Result<[f32; 3], ParamError> {
    let parts: Option<Vec<f32>> = text.split(',').map(|x| x.trim().parse().ok()).collect();
    match parts.and_then(|p| <[f32; 3]>::try_from(p).ok()) {
        Some(light) => check_light(light),
        None => Err(light_error(text)),
    }
}

pub(super) fn check_light(light: [f32; 3]) -> Result<[f32; 3], ParamError> {
    let length = light
        .iter()
        .map(|x| f64::from(*x).powi(2))
        .sum::<f64>()
        .sqrt();
    let (lo, hi) = LIGHT_LENGTH;
    if light.iter().all(|x| x.is_finite()) && (f64::from(lo)..=f64::from(hi)).contains(&length) {
        Ok(light)
    } else {
        let text = light.map(|x| x.to_string()).join(",");
        Err(light_error(&text))
    }
}

fn light_error(text: &str) -> ParamError {
    let (lo, hi) = LIGHT_LENGTH;
    err(
        "light",
        format!(
            "'{text}' is not allowed; allowed: X,Y,Z (x to the right, y up the screen, z toward \
             the viewer) whose length is from {lo:e} to {hi:e}"
        ),
    )
}
