//! wgpu validation errors are bugs: every device we make logs them here, and the CLI and the
//! tests fail when any were logged.

use std::sync::{Arc, Mutex};

#[derive(Clone, Default)]
pub struct ErrorLog {
    errors: Arc<Mutex<Vec<String>>>,
}

impl ErrorLog {
    /// Installs a handler on `device` that records every uncaptured error.
    pub fn attach(device: &wgpu::Device) -> Self {
        let log = Self::default();
        let errors = log.errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            log::error!("wgpu error: {e}");
            if let Ok(mut errors) = errors.lock() {
                errors.push(e.to_string());
            }
        }));
        log
    }

    /// The errors recorded so far, emptying the log.
    pub fn take(&self) -> Vec<String> {
        self.errors
            .lock()
            .map(|mut e| std::mem::take(&mut *e))
            .unwrap_or_default()
    }
}
