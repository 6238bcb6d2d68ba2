//! Dynamic resolution: while the view changes (dragged, zoomed, a slider moved, the metaballs
//! playing) the plane and surface views draw into a smaller target, its scale chosen from the
//! measured frame times so that frames come at about [`TARGET_FRAME_SECONDS`], and egui stretches
//! it over the view; within [`SETTLE_SECONDS`] of the last change the view is drawn at full
//! resolution again. `readPixels` and "Save PNG" always get a full-resolution frame, and the CLI
//! and the tests never use this (`dynamic_resolution=false` turns it off).

use web_time::Instant;

/// The frame time aimed for while the view changes: 10 frames per second.
pub const TARGET_FRAME_SECONDS: f64 = 0.1;

/// How long after the last change the view stays at the interactive scale.
pub const SETTLE_SECONDS: f64 = 0.35;

/// The scales a view may draw at (fractions of each side), coarsest last: steps, so that the
/// targets are not made anew every frame. 1/8 of each side is 1/64 of the pixels.
const SCALES: [f32; 8] = [1.0, 0.75, 0.5, 0.375, 0.25, 0.1875, 0.15, 0.125];

/// The governor's state across frames.
pub struct Resolution {
    /// The scale while the view changes (kept between interactions).
    interactive: f32,
    /// When the view last changed.
    last_change: Option<Instant>,
    /// The scale the last frame drew at.
    pub scale: f32,
}

impl Default for Resolution {
    fn default() -> Self {
        Self {
            interactive: 1.0,
            last_change: None,
            scale: 1.0,
        }
    }
}

impl Resolution {
    /// The scale to draw this frame at: `changing` (input on the view, a new state, an
    /// animation), `measured` (a draw that has just finished: its seconds on the GPU and the
    /// scale it drew at), `full` (a read-back wants full resolution), `enabled` (the setting).
    pub fn update(
        &mut self,
        changing: bool,
        measured: Option<(f64, f32)>,
        full: bool,
        enabled: bool,
    ) -> f32 {
        let now = Instant::now();
        // A draw's time at its scale says what a scale costs: the cost goes as the pixels, the
        // square of the scale. A draw at rest counts too: it tells the next drag where to start.
        if let Some((seconds, at)) = measured.filter(|(s, _)| *s > 0.0) {
            let wanted = at * (TARGET_FRAME_SECONDS / seconds).sqrt() as f32;
            self.interactive = nearest_step(wanted);
        }
        if changing {
            self.last_change = Some(now);
        }
        let recent = self
            .last_change
            .is_some_and(|t| now.duration_since(t).as_secs_f64() < SETTLE_SECONDS);
        if !recent {
            self.last_change = None;
        }
        self.scale = if enabled && recent && !full {
            self.interactive
        } else {
            1.0
        };
        self.scale
    }

    /// Whether the view waits to go back to full resolution (the app asks for a frame then).
    pub fn settling(&self) -> bool {
        self.scale < 1.0
    }
}

/// The largest step at or below `scale` (the coarsest where it is below all).
fn nearest_step(scale: f32) -> f32 {
    SCALES
        .iter()
        .copied()
        .find(|&s| s <= scale)
        .unwrap_or(SCALES[SCALES.len() - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slow_draw_lowers_the_scale_and_rest_brings_it_back() {
        let mut r = Resolution::default();
        // Fast draws at full resolution keep it.
        assert_eq!(r.update(true, Some((0.016, 1.0)), false, true), 1.0);
        // A draw of 1.6 s at full resolution: 16x too slow, so a quarter of each side.
        assert_eq!(r.update(true, Some((1.6, 1.0)), false, true), 0.25);
        // At a quarter it takes 0.1 s: it stays; a frame without a finished draw says nothing.
        assert_eq!(r.update(true, Some((0.1, 0.25)), false, true), 0.25);
        assert_eq!(r.update(true, None, false, true), 0.25);
        // A read-back wants full resolution; the setting off, too.
        assert_eq!(r.update(true, None, true, true), 1.0);
        assert_eq!(r.update(true, None, false, false), 1.0);
        // Within the settling time after a change: the interactive scale.
        assert_eq!(r.update(false, None, false, true), 0.25);
        assert!(r.settling());
        std::thread::sleep(std::time::Duration::from_secs_f64(SETTLE_SECONDS + 0.05));
        assert_eq!(r.update(false, None, false, true), 1.0);
        assert!(!r.settling());
        // The full-resolution draw at rest took 1.6 s: the next drag starts at a quarter.
        assert_eq!(r.update(false, Some((1.6, 1.0)), false, true), 1.0);
        assert_eq!(r.update(true, None, false, true), 0.25);
        // Fast draws raise it again, up to full resolution.
        assert_eq!(r.update(true, Some((0.025, 0.25)), false, true), 0.5);
        assert_eq!(r.update(true, Some((0.02, 0.5)), false, true), 1.0);
        assert_eq!(nearest_step(0.01), 0.125);
    }
}
