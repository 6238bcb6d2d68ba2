//! A Bridson run that never freezes the page: in the page's sampler worker where there is one
//! (web/sampler-worker.js, through `jobs::worker`), else advanced a few milliseconds per frame.
//! Shared by the samples view and the surface view.

use crate::sampling::poisson::{PoissonParams, PoissonSampler, SampleError};
use std::time::Duration;
use web_time::Instant;

/// Sampling time per frame, when the run is in the page.
pub const SLICE_SECONDS: f64 = 0.008;

enum Run {
    /// Advanced by `SLICE_SECONDS` per frame.
    InFrame {
        sampler: PoissonSampler<3>,
        busy_seconds: f64,
    },
    #[cfg(target_arch = "wasm32")]
    Worker {
        run: super::worker::WorkerRun,
        count: usize,
        started: Instant,
    },
}

pub struct SamplingJob {
    pub params: PoissonParams<3>,
    run: Run,
}

impl SamplingJob {
    /// Refuses what the sampler would refuse, before any work (in the worker too).
    pub fn new(params: PoissonParams<3>) -> Result<Self, SampleError> {
        // Validation covers the grid's size too: the grid itself is made only where the run goes.
        params.validate()?;
        #[cfg(target_arch = "wasm32")]
        if let Some(run) = super::worker::WorkerRun::start(&params) {
            return Ok(Self {
                params,
                run: Run::Worker {
                    run,
                    count: 0,
                    started: Instant::now(),
                },
            });
        }
        Ok(Self {
            run: Run::InFrame {
                sampler: PoissonSampler::new(params.clone())?,
                busy_seconds: 0.0,
            },
            params,
        })
    }

    /// Samples for one slice (or looks at the worker); returns the points once the run is done.
    pub fn advance(&mut self) -> Option<Vec<[f64; 3]>> {
        match &mut self.run {
            Run::InFrame {
                sampler,
                busy_seconds,
            } => {
                let started = Instant::now();
                while started.elapsed().as_secs_f64() < SLICE_SECONDS {
                    if sampler.step(512) {
                        break;
                    }
                }
                *busy_seconds += started.elapsed().as_secs_f64();
                sampler.is_done().then(|| sampler.points().to_vec())
            }
            #[cfg(target_arch = "wasm32")]
            Run::Worker { run, count, .. } => match run.poll() {
                super::worker::WorkerPoll::Running { count: now } => {
                    *count = now;
                    None
                }
                super::worker::WorkerPoll::Done(points) => Some(points),
                super::worker::WorkerPoll::Failed(error) => {
                    // Still correct, only slower: the same run in the page.
                    log::warn!("the sampler worker failed ({error}); sampling in the page");
                    let sampler =
                        PoissonSampler::new(self.params.clone()).expect("validated in new()");
                    self.run = Run::InFrame {
                        sampler,
                        busy_seconds: 0.0,
                    };
                    None
                }
            },
        }
    }

    /// How soon the next frame should look at the run: every frame when it runs in the frames,
    /// `OFF_FRAME_REPAINT` in the page's worker.
    pub fn repaint_after(&self) -> Duration {
        match self.run {
            Run::InFrame { .. } => Duration::ZERO,
            #[cfg(target_arch = "wasm32")]
            Run::Worker { .. } => super::OFF_FRAME_REPAINT,
        }
    }

    /// Samples so far.
    pub fn count(&self) -> usize {
        match &self.run {
            Run::InFrame { sampler, .. } => sampler.points().len(),
            #[cfg(target_arch = "wasm32")]
            Run::Worker { count, .. } => *count,
        }
    }

    /// Sampling time so far: the slices' time in the page, the wall time in the worker.
    pub fn seconds(&self) -> f64 {
        match &self.run {
            Run::InFrame { busy_seconds, .. } => *busy_seconds,
            #[cfg(target_arch = "wasm32")]
            Run::Worker { started, .. } => started.elapsed().as_secs_f64(),
        }
    }

    /// (samples so far, samples per second of sampling time, estimated fraction done).
    pub fn progress(&self) -> (usize, f64, f32) {
        let (count, seconds) = (self.count(), self.seconds());
        // Bridson fills about this fraction of the box with balls of radius r/2.
        let typical = self.params.strategy.typical_packing();
        let ball = std::f64::consts::PI / 6.0 * self.params.radius.powi(3);
        let expected = typical * self.params.volume() / ball;
        (
            count,
            count as f64 / seconds.max(1e-6),
            (count as f64 / expected).min(0.99) as f32,
        )
    }
}
