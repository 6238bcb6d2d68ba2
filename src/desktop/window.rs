//! The window's process: parses the settings (or resumes the last window's), opens the eframe
//! window, keeps its settings in the state file for the next window, and ends with
//! `DEVICE_LOST_EXIT` as soon as its device is lost (before egui paints on the dead device).
//!
//! State file, three lines: the settings as a URL query (the link's form, which reads back
//! identically), the model file's path when one is shown (else empty), and the window's inner
//! size in points.

use super::{DEVICE_LOST_EXIT, RESTART_NOTE_ENV, self_test};
use crate::app::GaborApp;
use crate::app::shared::{Shared, SharedHandle};
use crate::app::state::AppState;
use crate::cli::WindowArgs;
use crate::jobs::mesh::{MeshFile, MeshSource};
use std::path::PathBuf;

pub fn run(args: WindowArgs, state_file: PathBuf) -> i32 {
    let mut state = AppState::default();
    let mut messages = Vec::new();
    let mut open = args.open;
    let mut size = None;
    for pair in &args.set {
        match pair.split_once('=') {
            Some((k, v)) => {
                messages.extend(state.set(k, v).err().map(|e| format!("--set ignored: {e}")))
            }
            None => messages.push(format!("--set '{pair}' ignored: expected NAME=VALUE")),
        }
    }
    if let Some(path) = &args.resume {
        match std::fs::read_to_string(path) {
            Ok(text) => {
                let mut lines = text.lines();
                messages.extend(state.apply_query(lines.next().unwrap_or("")));
                open = lines.next().filter(|l| !l.is_empty()).map(PathBuf::from);
                size = lines.next().and_then(parse_size);
            }
            Err(e) => messages.push(format!("the last window's settings are lost: {e}")),
        }
    }
    if let Some(why) = std::env::var_os(RESTART_NOTE_ENV) {
        messages.push(format!(
            "The window was opened again because {}: the same settings, a new GPU device.",
            why.to_string_lossy()
        ));
    }
    let shared = Shared::new_handle(state, messages);
    if let Some(path) = open {
        crate::app::queue_file(&shared, &path);
    }
    let drill = self_test::from_env();
    let size = size.unwrap_or(if drill.is_some() {
        self_test::WINDOW_SIZE
    } else {
        [1280.0, 800.0]
    });
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(size)
            .with_title("gabor-lab"),
        ..Default::default()
    };
    let result = eframe::run_native(
        "gabor-lab",
        options,
        Box::new(move |cc| {
            let app = GaborApp::new(cc, shared.clone());
            Ok(Box::new(Window {
                app,
                shared,
                state_file,
                kept: None,
                drill,
            }))
        }),
    );
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("gabor-lab: could not open the window: {e}");
            1
        }
    }
}

/// The app, its settings kept for the next window, and the fault drill when one runs.
struct Window {
    app: GaborApp,
    shared: SharedHandle,
    state_file: PathBuf,
    /// What the state file holds.
    kept: Option<Kept>,
    drill: Option<self_test::Drill>,
}

/// What the state file says: the settings, the model file shown, the window's inner size.
#[derive(PartialEq)]
struct Kept {
    state: AppState,
    file: Option<PathBuf>,
    size: Option<[f32; 2]>,
}

impl Kept {
    /// The file's three lines (a shown file's name stands for no built-in shape, so the query
    /// names the default one instead).
    fn text(&self) -> String {
        let mut state = self.state.clone();
        if self.file.is_some() {
            state.surface.mesh = AppState::default().surface.mesh;
        }
        let file = self
            .file
            .as_ref()
            .map_or(String::new(), |p| p.display().to_string());
        let size = self.size.map_or(String::new(), |[w, h]| format!("{w} {h}"));
        format!("{}\n{file}\n{size}\n", state.to_query())
    }
}

impl Window {
    /// What the state file should say now.
    fn now(&self, ctx: &egui::Context) -> Kept {
        let state = self.shared.borrow().state.clone();
        let file = match self.app.shown_file() {
            Some(MeshFile {
                name,
                source: MeshSource::Path(path),
            }) if *name == state.surface.mesh => Some(path.clone()),
            _ => None,
        };
        let size = ctx
            .input(|i| i.viewport().inner_rect)
            .map(|r| [r.width(), r.height()]);
        Kept { state, file, size }
    }

    /// Writes the state file when what it says changed (the query is made only then, not every
    /// frame).
    fn keep_state(&mut self, ctx: &egui::Context) {
        let now = self.now(ctx);
        if self.kept.as_ref() == Some(&now) {
            return;
        }
        // Written whole or not at all: the next window must not read half a file.
        let partial = self.state_file.with_extension("partial");
        let saved = std::fs::write(&partial, now.text())
            .and_then(|()| std::fs::rename(&partial, &self.state_file));
        match saved {
            Ok(()) => self.kept = Some(now),
            Err(e) => log::warn!("the window's settings could not be kept: {e}"),
        }
    }
}

impl eframe::App for Window {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let started = std::time::Instant::now();
        self.app.ui(ui, frame);
        if let Some(drill) = &mut self.drill {
            let seconds = started.elapsed().as_secs_f64();
            drill.drive(ui.ctx(), &mut self.app, &self.shared, seconds);
        }
        self.keep_state(ui.ctx());
        let lost = self
            .shared
            .borrow()
            .gpu_errors
            .as_ref()
            .and_then(|log| log.lost());
        if let Some(reason) = lost {
            if let Some(drill) = &self.drill {
                drill.write_messages(&self.shared);
            }
            eprintln!("gabor-lab: the GPU device was lost ({reason})");
            std::process::exit(DEVICE_LOST_EXIT);
        }
    }
}

/// "W H" in points, each from 100 to 16384 (a window that can open on any screen).
fn parse_size(line: &str) -> Option<[f32; 2]> {
    let (w, h) = line.split_once(' ')?;
    let valid = |v: &str| {
        v.parse::<f32>()
            .ok()
            .filter(|v| (100.0..=16384.0).contains(v))
    };
    Some([valid(w)?, valid(h)?])
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_kept_window_size_reads_back_and_a_bad_one_is_ignored() {
        use super::parse_size;
        assert_eq!(parse_size("640 480"), Some([640.0, 480.0]));
        assert_eq!(
            parse_size(&format!("{} {}", 1280.5f32, 799.25f32)),
            Some([1280.5, 799.25])
        );
        for bad in ["", "640", "640 x", "NaN 480", "0 480", "640 1e9", "-5 5"] {
            assert_eq!(parse_size(bad), None, "{bad}");
        }
    }
}
