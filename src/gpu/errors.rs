//! wgpu validation errors are bugs: every device we make logs them here, and the CLI and the
//! tests fail when any were logged; the app shows them in its messages. A lost device is
//! recorded too, so the app can say so and start again.

use std::sync::{Arc, Mutex};

/// At most this many errors are kept between two `take`s (the rest are counted): a bug that
/// errs every frame must not grow the log without bound.
pub const MAX_KEPT: usize = 16;

#[derive(Default)]
struct Log {
    errors: Vec<String>,
    dropped: usize,
    lost: Option<String>,
}

#[derive(Clone, Default)]
pub struct ErrorLog {
    log: Arc<Mutex<Log>>,
}

impl ErrorLog {
    /// Installs handlers on `device` that record every uncaptured error and a loss.
    pub fn attach(device: &wgpu::Device) -> Self {
        Self::attach_with(device, || {})
    }

    /// As `attach`, calling `wake` after each error and the loss (the app asks for a frame, to
    /// show them at once).
    pub fn attach_with(device: &wgpu::Device, wake: impl Fn() + Send + Sync + 'static) -> Self {
        let this = Self::default();
        let wake = Arc::new(wake);
        let (log, wake_on_error) = (this.log.clone(), wake.clone());
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            log::error!("wgpu error: {e}");
            if let Ok(mut log) = log.lock() {
                if log.errors.len() < MAX_KEPT {
                    log.errors.push(e.to_string());
                } else {
                    log.dropped += 1;
                }
            }
            wake_on_error();
        }));
        let log = this.log.clone();
        device.set_device_lost_callback(move |reason, message| {
            log::error!("wgpu device lost ({reason:?}): {message}");
            if let Ok(mut log) = log.lock() {
                log.lost = Some(format!("{reason:?}: {message}"));
            }
            wake();
        });
        this
    }

    /// The errors recorded so far (and a line for those past [`MAX_KEPT`]), emptying the log.
    pub fn take(&self) -> Vec<String> {
        let Ok(mut log) = self.log.lock() else {
            return Vec::new();
        };
        let mut errors = std::mem::take(&mut log.errors);
        if log.dropped > 0 {
            errors.push(format!("and {} more errors", log.dropped));
            log.dropped = 0;
        }
        errors
    }

    /// Why the device was lost, once it has been.
    pub fn lost(&self) -> Option<String> {
        self.log.lock().ok().and_then(|log| log.lost.clone())
    }
}
