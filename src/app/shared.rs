//! The state the app shares with whoever drives it from outside the UI: page scripts through
//! `window.gaborLab` (src/web.rs), and the desktop entry. Single-threaded: the page's calls run
//! between frames.

use super::state::AppState;
use std::cell::RefCell;
use std::rc::Rc;

/// Raw noise values of the current view, read back from the renderer's own target; the same
/// layout as the CLI's `--raw`: row-major, pixel (i, j) at `view.point(i, j)`.
pub struct Pixels {
    pub width: u32,
    pub height: u32,
    pub values: Vec<f32>,
}

pub type PixelCallback = Box<dyn FnOnce(Result<Pixels, String>)>;

/// How many messages stay on screen.
const MAX_MESSAGES: usize = 6;

#[derive(Default)]
pub struct Shared {
    pub state: AppState,
    /// Messages for the user (refused input, failures), newest last.
    pub messages: Vec<String>,
    /// Page scripts waiting for `readPixels()`.
    pub pixel_requests: Vec<PixelCallback>,
    /// Frames shown since the noise was first drawn (0 until then).
    pub frames: u64,
    /// Times the plane or surface view was drawn (a frame shows the last draw while the GPU is
    /// still on it, so this grows no faster than the GPU draws).
    pub view_draws: u64,
    /// The samples of the Poisson-disk run in progress so far, None when none runs.
    pub sampling: Option<usize>,
    /// "webgpu", "webgl2", or the native backend's name, once known.
    pub backend: String,
    /// The GPU device's errors and loss (the page asks it whether the device is lost, at once,
    /// without waiting for a frame).
    pub gpu_errors: Option<crate::gpu::ErrorLog>,
    /// Why the GPU device was lost, once the app has said so.
    pub device_lost: Option<String>,
    pub egui_ctx: Option<egui::Context>,
    /// A mesh file to load, from a drop on the window, the page's file picker or `--open`.
    pub pending_mesh: Option<crate::jobs::mesh::MeshFile>,
    /// An image to fit (noise by example), from a drop, the file picker or `loadFile`.
    pub pending_example: Option<crate::jobs::fit::ExampleFile>,
    /// The scale the view drew its last frame at (dynamic resolution; 1: full).
    pub render_scale: f32,
    /// What the panel showed of the background work when it was last drawn (JSON): the
    /// finished samples, the surface's mesh and σ.
    pub panel_shows: String,

    /// The canvas the app runs on (for full screen).
    #[cfg(target_arch = "wasm32")]
    pub canvas: Option<web_sys::HtmlCanvasElement>,
}

pub type SharedHandle = Rc<RefCell<Shared>>;

impl Shared {
    pub fn new_handle(state: AppState, messages: Vec<String>) -> SharedHandle {
        let shared = Rc::new(RefCell::new(Shared {
            state,
            render_scale: 1.0,
            ..Default::default()
        }));
        for m in messages {
            shared.borrow_mut().report(m);
        }
        shared
    }

    /// Takes back the messages that begin with `prefix` (they no longer apply).
    pub fn retract(&mut self, prefix: &str) {
        self.messages.retain(|m| !m.starts_with(prefix));
    }

    /// Shows a message to the user (and logs it), once: a message already on screen moves to
    /// the end instead of showing twice.
    pub fn report(&mut self, message: impl Into<String>) {
        let message = message.into();
        log::warn!("{message}");
        self.messages.retain(|m| *m != message);
        self.messages.push(message);
        if self.messages.len() > MAX_MESSAGES {
            self.messages.remove(0);
        }
        self.request_repaint();
    }

    /// Queues a file the view was given (its bytes): an image to fit, else a model to show.
    pub fn take_file(&mut self, name: String, bytes: Vec<u8>) {
        if crate::jobs::fit::is_image(&name, Some(&bytes)) {
            self.pending_example = Some(crate::jobs::fit::ExampleFile::from_bytes(name, bytes));
        } else {
            self.pending_mesh = Some(crate::jobs::mesh::MeshFile::from_bytes(name, bytes));
        }
    }

    /// Dismisses the message at `index`.
    pub fn dismiss(&mut self, index: usize) {
        if index < self.messages.len() {
            self.messages.remove(index);
        }
    }

    /// Sets one setting by name (validated as the sliders are); the next frame shows it.
    pub fn set(&mut self, name: &str, text: &str) -> Result<(), String> {
        self.state.set(name, text).map_err(|e| e.to_string())?;
        self.request_repaint();
        Ok(())
    }

    pub fn request_repaint(&self) {
        if let Some(ctx) = &self.egui_ctx {
            ctx.request_repaint();
        }
    }
}

/// `compare`: the left half unfiltered, the right half filtered by `filtering` (named over
/// each half on a plate, as a `versus` view's methods are).
pub fn compare_divider(
    ui: &egui::Ui,
    rect: egui::Rect,
    filtering: crate::noise::params::Filtering,
) {
    let right = match filtering {
        crate::noise::params::Filtering::None => "filtering: none (pick one)".to_string(),
        f => format!("filtered ({})", f.name()),
    };
    half_labels(ui, rect, "unfiltered", &right);
}

/// The two methods of a `versus` view named over their halves.
pub fn method_labels(
    ui: &egui::Ui,
    rect: egui::Rect,
    left: crate::noise::params::Method,
    right: crate::noise::params::Method,
) {
    half_labels(ui, rect, left.name(), right.name());
}

/// Two halves of a view named over each, each name on a plate so it reads over any noise, with
/// the line between them.
fn half_labels(ui: &egui::Ui, rect: egui::Rect, left: &str, right: &str) {
    let x = rect.center().x;
    let painter = ui.painter_at(rect);
    painter.vline(
        x,
        rect.y_range(),
        egui::Stroke::new(1.5, egui::Color32::from_gray(235)),
    );
    let top = rect.top() + 30.0;
    for (text, at, align) in [
        (left, egui::pos2(x - 10.0, top), egui::Align2::RIGHT_TOP),
        (right, egui::pos2(x + 10.0, top), egui::Align2::LEFT_TOP),
    ] {
        plate_text(&painter, text, (at, align), 15.0);
    }
}

/// White text on a dark rounded plate, so it reads over any noise; `(at, align)` places the
/// text as `Painter::text` does.
pub fn plate_text(
    painter: &egui::Painter,
    text: &str,
    (at, align): (egui::Pos2, egui::Align2),
    size: f32,
) {
    let font = egui::FontId::proportional(size);
    let galley = painter.layout_no_wrap(text.to_string(), font, egui::Color32::WHITE);
    let margin = egui::vec2(6.0, 3.0) * (size / 15.0);
    let plate = align.anchor_size(at, galley.size()).expand2(margin);
    painter.rect_filled(plate, 4.0, egui::Color32::from_black_alpha(190));
    painter.galley(plate.min + margin, galley, egui::Color32::WHITE);
}

/// The page's address without its query (origin and path), in the browser.
pub fn page_address() -> Option<String> {
    #[cfg(target_arch = "wasm32")]
    {
        let location = web_sys::window()?.location();
        Some(format!(
            "{}{}",
            location.origin().ok()?,
            location.pathname().ok()?
        ))
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        None
    }
}
