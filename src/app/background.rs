//! The panel and the messages are drawn before the views advance their work, so the frame in
//! which a sampling run, a model file's load or a polygonization finishes (or reports a
//! message) still shows what was there before: when what they show changes, one more frame.

use super::GaborApp;

/// The surface's part: the mesh shown (name, triangles), its samples, whether σ is known,
/// whether a sampling run is going.
type SurfaceKey = (Option<(String, usize)>, Option<usize>, bool, bool);

/// What the panel and the messages show of the work done off the frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BackgroundKey {
    samples: Option<(u64, bool)>,
    surface: Option<SurfaceKey>,
    mesh_loading: bool,
    messages: Vec<String>,
}

impl GaborApp {
    pub(super) fn background_key(&self) -> BackgroundKey {
        BackgroundKey {
            samples: (self.samples.as_ref()).map(|s| (s.generation(), s.running_job().is_some())),
            surface: self.surface.as_ref().map(|s| {
                let (mesh, samples, sigma) = s.background_key();
                (mesh, samples, sigma, s.running_job().is_some())
            }),
            mesh_loading: self.mesh_loading(),
            messages: self.shared.borrow().messages.clone(),
        }
    }

    /// Asks for one more frame when the background work changed what the panel shows.
    pub(super) fn redraw_after_background(&mut self, ctx: &egui::Context) {
        let key = self.background_key();
        if self.background.as_ref().is_some_and(|k| *k != key) {
            ctx.request_repaint();
        }
        self.background = Some(key);
    }
}
