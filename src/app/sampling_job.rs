//! A Bridson run advanced a few milliseconds per frame, so the page never freezes: shared by
//! the samples view and the surface view.

use crate::sampling::poisson::{PoissonParams, PoissonSampler, SampleError, Strategy};
use web_time::Instant;

/// Sampling time per frame.
pub const SLICE_SECONDS: f64 = 0.008;

pub struct SamplingJob {
    pub params: PoissonParams<3>,
    sampler: PoissonSampler<3>,
    pub busy_seconds: f64,
}

impl SamplingJob {
    pub fn new(params: PoissonParams<3>) -> Result<Self, SampleError> {
        Ok(Self {
            sampler: PoissonSampler::new(params.clone())?,
            params,
            busy_seconds: 0.0,
        })
    }

    /// Samples for one slice; returns the points once the run is done.
    pub fn advance(&mut self) -> Option<Vec<[f64; 3]>> {
        let started = Instant::now();
        while started.elapsed().as_secs_f64() < SLICE_SECONDS {
            if self.sampler.step(512) {
                break;
            }
        }
        self.busy_seconds += started.elapsed().as_secs_f64();
        self.sampler
            .is_done()
            .then(|| self.sampler.points().to_vec())
    }

    /// (samples so far, samples per second of sampling time, estimated fraction done).
    pub fn progress(&self) -> (usize, f64, f32) {
        let count = self.sampler.points().len();
        let typical = match self.params.strategy {
            Strategy::Annulus => 0.31,
            Strategy::Sphere => 0.365,
        };
        let expected = typical * self.params.expected_count_bound() / 0.45;
        (
            count,
            count as f64 / self.busy_seconds.max(1e-6),
            (count as f64 / expected).min(0.99) as f32,
        )
    }
}

/// The progress bar drawn over a view while a run goes on.
pub fn show_progress(ui: &mut egui::Ui, rect: egui::Rect, progress: (usize, f64, f32)) {
    let (count, rate, fraction) = progress;
    let bar = egui::Rect::from_min_size(
        rect.left_top() + egui::vec2(12.0, 12.0),
        egui::vec2((rect.width() - 24.0).min(420.0), 22.0),
    );
    ui.put(
        bar,
        egui::ProgressBar::new(fraction)
            .text(format!("sampling: {count} samples, {:.0} k/s", rate / 1e3)),
    );
}
