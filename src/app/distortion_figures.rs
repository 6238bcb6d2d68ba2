//! The panel's figures for `output = distortion` on a surface: the mean and range of the local
//! frequency over F0 across the visible surface, read back from the raw target after each redraw
//! (one read-back in flight at a time; natively polled here, in the browser answered by a later
//! frame).

use crate::gpu::Readback;
use crate::gpu::readback::to_f32;

/// Mean, smallest and largest distortion over the covered pixels, and how many there were.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistortionFigures {
    pub mean: f64,
    pub min: f32,
    pub max: f32,
    pub pixels: usize,
}

impl DistortionFigures {
    /// Over the raw values of a surface target (NaN where no surface was hit).
    pub fn of(raw: &[f32]) -> Option<Self> {
        let covered = raw.iter().copied().filter(|v| v.is_finite());
        let (mut sum, mut min, mut max, mut pixels) = (0.0f64, f32::MAX, f32::MIN, 0usize);
        for v in covered {
            sum += f64::from(v);
            min = min.min(v);
            max = max.max(v);
            pixels += 1;
        }
        (pixels > 0).then(|| Self {
            mean: sum / pixels as f64,
            min,
            max,
            pixels,
        })
    }
}

/// The read-back of one drawn frame's raw values and the figures of the last one finished.
#[derive(Default)]
pub struct DistortionReadback {
    in_flight: Option<(u64, Readback)>,
    /// The figures and the draw they describe.
    pub figures: Option<(u64, DistortionFigures)>,
}

impl DistortionReadback {
    /// Starts reading draw `drawn` of `raw`, unless one is in flight or already read.
    pub fn want(&mut self, rs: &eframe::egui_wgpu::RenderState, raw: &wgpu::Texture, drawn: u64) {
        let read = self.figures.is_some_and(|(d, _)| d == drawn);
        if self.in_flight.is_none() && !read {
            self.in_flight = Some((drawn, Readback::start(&rs.device, &rs.queue, raw)));
        }
    }

    /// Takes a finished read-back into the figures; whether one is still in flight.
    pub fn poll(&mut self, rs: &eframe::egui_wgpu::RenderState) -> bool {
        #[cfg(not(target_arch = "wasm32"))]
        let _ = rs.device.poll(wgpu::PollType::Poll);
        #[cfg(target_arch = "wasm32")]
        let _ = rs;
        let Some((drawn, readback)) = &self.in_flight else {
            return false;
        };
        match readback.try_take() {
            None => true,
            Some(result) => {
                if let Some(figures) = result.ok().and_then(|b| DistortionFigures::of(&to_f32(&b)))
                {
                    self.figures = Some((*drawn, figures));
                }
                self.in_flight = None;
                false
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_skip_the_background() {
        let f = DistortionFigures::of(&[1.0, f32::NAN, 3.0, 0.5]).unwrap();
        assert_eq!((f.min, f.max, f.pixels), (0.5, 3.0, 3));
        assert!((f.mean - 1.5).abs() < 1e-12);
        assert!(DistortionFigures::of(&[f32::NAN]).is_none());
    }
}
