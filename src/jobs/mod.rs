//! Work that must not hold a frame, below the app that starts it and above the pure layers it runs:
//! a Poisson-disk sampling run (`sampling`), a model file's loading and preparation (`mesh`), a
//! photograph's fit (`fit`), and,
//! in the browser, the page worker they go to (`worker`: both its halves, the worker's instance
//! and the page's handles). The app (and the desktop's and the page's entries) use these; nothing
//! here uses the app, so the arrows point one way.

/// How often the frames look at work running off them (on a thread or in the page's worker):
/// 4 times a second, for a progress line. That work needs no frames, and where the page draws on
/// a software renderer (SwiftShader) each frame takes the very cores the work runs on (at 20
/// frames a second a fit in the worker took 4 times its native time).
pub const OFF_FRAME_REPAINT: std::time::Duration = std::time::Duration::from_millis(250);

pub mod fit;
pub mod mesh;
pub mod sampling;
#[cfg(target_arch = "wasm32")]
pub mod worker;
