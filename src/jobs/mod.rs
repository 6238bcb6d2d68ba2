//! Work that must not hold a frame, below the app that starts it and above the pure layers it runs:
//! a Poisson-disk sampling run (`sampling`), a model file's loading and preparation (`mesh`), a
//! photograph's fit (`fit`), and,
//! in the browser, the page worker they go to (`worker`: both its halves, the worker's instance
//! and the page's handles). The app (and the desktop's and the page's entries) use these; nothing
//! here uses the app, so the arrows point one way.

pub mod fit;
pub mod mesh;
pub mod sampling;
#[cfg(target_arch = "wasm32")]
pub mod worker;
