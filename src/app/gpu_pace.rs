//! One view draw on the GPU at a time, and how long each took there.
//!
//! A frame's commands return from `queue.submit` long before a slow GPU has run them: in the page
//! on SwiftShader, egui's frames came every 150 ms while each surface draw at 1280×720 took 10 s
//! on the GPU, so the draws of a drag queued up behind one another (a minute of work for a
//! 5-second drag) and the time between frames said nothing of the GPU's cost. So a view draws
//! only when its previous draw has finished (the frames in between show the last image), and the
//! time from a draw's submission to its completion (`Queue::on_submitted_work_done`) is what
//! dynamic resolution ([`super::resolution`]) chooses the scale from.

use std::sync::{Arc, Mutex};

use web_time::Instant;

/// A draw still on the GPU for longer than this is taken as finished, so that a completion that
/// never comes (a driver that drops the callback) cannot freeze the view: far past the slowest
/// draw a software renderer takes (about 10 s for 1280×720 on SwiftShader).
const GIVE_UP_SECONDS: f64 = 60.0;

/// The draw on the GPU, if any, and the last one that finished.
#[derive(Default)]
pub struct GpuPace {
    pending: Option<Pending>,
    /// The last finished draw's seconds on the GPU and the scale it drew at, until taken.
    finished: Option<(f64, f32)>,
    /// The last finished draw's seconds on the GPU (kept for the panel).
    pub last_seconds: Option<f64>,
}

struct Pending {
    submitted: Instant,
    scale: f32,
    done: Arc<Mutex<Option<Instant>>>,
}

impl GpuPace {
    /// Whether a view may draw now: no earlier draw is still on the GPU.
    pub fn ready(&mut self, device: &wgpu::Device) -> bool {
        // Natively the completion callbacks run inside a poll (or a submit); in the browser the
        // GPU's promise runs them, and this poll does nothing.
        let _ = device.poll(wgpu::PollType::Poll);
        if let Some(p) = &self.pending {
            let done = *p.done.lock().unwrap_or_else(|e| e.into_inner());
            let waited = p.submitted.elapsed().as_secs_f64();
            if done.is_some() || waited > GIVE_UP_SECONDS {
                let seconds = done.map_or(waited, |d| d.duration_since(p.submitted).as_secs_f64());
                self.finished = Some((seconds, p.scale));
                self.last_seconds = Some(seconds);
                self.pending = None;
            }
        }
        self.pending.is_none()
    }

    /// Records a draw just submitted to `queue` at `scale`; its completion asks `ctx` for a
    /// frame, which draws what changed meanwhile. (No frames are asked for while it runs: on a
    /// software renderer they would take the CPU from the draw itself.)
    pub fn submitted(&mut self, queue: &wgpu::Queue, scale: f32, ctx: &egui::Context) {
        let done = Arc::new(Mutex::new(None));
        let flag = done.clone();
        let ctx = ctx.clone();
        queue.on_submitted_work_done(move || {
            *flag.lock().unwrap_or_else(|e| e.into_inner()) = Some(Instant::now());
            ctx.request_repaint();
        });
        self.pending = Some(Pending {
            submitted: Instant::now(),
            scale,
            done,
        });
    }

    /// Whether a draw is on the GPU (the app asks for frames until it finishes).
    pub fn busy(&self) -> bool {
        self.pending.is_some()
    }

    /// The last finished draw's (seconds on the GPU, scale), once.
    pub fn take_measurement(&mut self) -> Option<(f64, f32)> {
        self.finished.take()
    }
}
