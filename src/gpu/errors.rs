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

/// A wgpu error in one line: its kind and its innermost cause ("Validation Error: `MAP` usage
/// can only be combined with …"), the lines naming the call (wgpu's "In …", the browser's
/// "- While calling …") left to the log.
pub fn summary(error: &str) -> String {
    let mut lines = (error.lines().map(str::trim))
        .filter(|l| !(l.is_empty() || *l == "Caused by:" || l.starts_with("- While calling")));
    let kind = lines.next().unwrap_or("");
    match lines.rfind(|l| !l.starts_with("In ")) {
        Some(cause) => format!("{kind}: {cause}"),
        None => kind.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::summary;

    #[test]
    fn a_wgpu_error_reads_as_its_kind_and_innermost_cause() {
        // As wgpu 30 words a validation error (the one the fault drills provoke).
        let error = "Validation Error\n\nCaused by:\n  In Device::create_buffer, label = 'x'\n    `MAP` usage can only be combined with the opposite `COPY`, requested BufferUsages(MAP_READ | VERTEX)\n";
        assert_eq!(
            summary(error),
            "Validation Error: `MAP` usage can only be combined with the opposite `COPY`, requested BufferUsages(MAP_READ | VERTEX)"
        );
        // As Chromium words it.
        let browser = "Buffer usages (BufferUsage::(MapRead|Vertex)) is invalid.\n - While calling [Device \"egui wgpu device\"].CreateBuffer([BufferDescriptor \"\"x\"\"]).\n";
        assert_eq!(
            summary(browser),
            "Buffer usages (BufferUsage::(MapRead|Vertex)) is invalid."
        );
        assert_eq!(summary("Out of Memory"), "Out of Memory");
        assert_eq!(summary(""), "");
    }
}
