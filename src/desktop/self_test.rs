//! The desktop app's fault drill, run by tests/desktop.rs with `GABOR_LAB_SELF_TEST=DIR` (the
//! desktop twin of the page's `loseDeviceForTest`). In the first window: the noise drawn is read
//! back (DIR/before.f32), the device is made to report a validation error, and once the app
//! shows it the device is lost; the window's process ends and `supervise` opens a second. In it
//! (DIR/before.f32 exists): once drawn the noise is read back again (DIR/after.f32) and the
//! window closes. Each window writes its settings as a query when read back (DIR/before.query,
//! DIR/after.query) and the messages it showed (DIR/before.txt, DIR/after.txt), and the second
//! the seconds from the loss to its read-back (DIR/back-after); the first writes how many frames
//! it showed while its model file was on its way and the longest of them, in ms of the app's own
//! time (DIR/loading-frames); a
//! step that does not finish in `STEP_SECONDS` writes DIR/failed.txt and closes the window.
//!
//! Raw files: width and height as two little-endian u32, then the view's f32 values row by row
//! (what `readPixels()` gives).

use crate::app::GaborApp;
use crate::app::shared::{Pixels, SharedHandle};
use std::cell::RefCell;
use std::path::PathBuf;
use std::rc::Rc;
use std::time::Instant;

/// A small window: the drill renders on the software adapter.
pub const WINDOW_SIZE: [f32; 2] = [640.0, 480.0];

/// The most a step may take.
const STEP_SECONDS: f64 = 120.0;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Step {
    /// Reading back the first window's drawing.
    Before,
    /// A validation error provoked, waiting for it in the messages.
    Error,
    /// The device destroyed: the window's process ends.
    Lost,
    /// In the second window, reading back its drawing.
    After,
    Done,
}

pub struct Drill {
    dir: PathBuf,
    step: Step,
    step_started: Instant,
    /// Every message the app showed, in order, once each.
    seen: RefCell<Vec<String>>,
    /// The read-back asked for, once answered.
    pixels: Rc<RefCell<Option<Result<Pixels, String>>>>,
    asked: bool,
    /// The app's frames (its CPU time in `ui`) while a model file was on its way: how many, the
    /// longest in seconds.
    loading_frames: (u32, f64),
}

/// The drill, when `GABOR_LAB_SELF_TEST` names its folder.
pub fn from_env() -> Option<Drill> {
    let dir = PathBuf::from(std::env::var_os("GABOR_LAB_SELF_TEST")?);
    let step = if dir.join("before.f32").exists() {
        Step::After
    } else {
        Step::Before
    };
    Some(Drill {
        dir,
        step,
        step_started: Instant::now(),
        seen: RefCell::default(),
        pixels: Rc::default(),
        asked: false,
        loading_frames: (0, 0.0),
    })
}

impl Drill {
    /// The view's raw values, once a read-back asked for now has come back.
    fn read_back(&mut self, shared: &SharedHandle) -> Option<Result<Pixels, String>> {
        if !self.asked {
            self.asked = true;
            let slot = self.pixels.clone();
            shared
                .borrow_mut()
                .pixel_requests
                .push(Box::new(move |result| *slot.borrow_mut() = Some(result)));
        }
        let result = self.pixels.borrow_mut().take()?;
        self.asked = false;
        Some(result)
    }

    fn next(&mut self, step: Step) {
        self.step = step;
        self.step_started = Instant::now();
    }

    fn write(&self, name: &str, bytes: &[u8]) {
        if let Err(e) = std::fs::write(self.dir.join(name), bytes) {
            eprintln!("self test: could not write {name}: {e}");
        }
    }

    /// Writes the messages this window showed (before.txt or after.txt).
    pub fn write_messages(&self, shared: &SharedHandle) {
        self.note_messages(shared);
        let name = if matches!(self.step, Step::After | Step::Done) {
            "after.txt"
        } else {
            "before.txt"
        };
        self.write(name, (self.seen.borrow().join("\n") + "\n").as_bytes());
    }

    fn note_messages(&self, shared: &SharedHandle) {
        let mut seen = self.seen.borrow_mut();
        for m in &shared.borrow().messages {
            if !seen.contains(m) {
                seen.push(m.clone());
            }
        }
    }

    /// Writes what this window found and closes it for good.
    fn finish(&mut self, ctx: &egui::Context, shared: &SharedHandle, failure: Option<String>) {
        if let Some(failure) = failure {
            self.write("failed.txt", (failure + "\n").as_bytes());
        }
        self.next(Step::Done);
        self.write_messages(shared);
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
    }

    fn save(&self, name: &str, pixels: &Pixels) {
        let mut bytes = Vec::with_capacity(8 + pixels.values.len() * 4);
        bytes.extend_from_slice(&pixels.width.to_le_bytes());
        bytes.extend_from_slice(&pixels.height.to_le_bytes());
        bytes.extend_from_slice(bytemuck::cast_slice(&pixels.values));
        self.write(name, &bytes);
    }

    /// One frame's part of the drill (after the app's own frame, which took `frame_seconds`).
    pub fn drive(
        &mut self,
        ctx: &egui::Context,
        app: &mut GaborApp,
        shared: &SharedHandle,
        frame_seconds: f64,
    ) {
        self.note_messages(shared);
        // The first frame (shaders made, the load started) does not count.
        if app.mesh_loading() && shared.borrow().frames > 1 {
            let (count, longest) = &mut self.loading_frames;
            *count += 1;
            *longest = longest.max(frame_seconds);
        }
        ctx.request_repaint();
        let seconds = self.step_started.elapsed().as_secs_f64();
        if self.step != Step::Done && seconds > STEP_SECONDS {
            let failure = format!("step {:?} took over {STEP_SECONDS} s", self.step);
            self.finish(ctx, shared, Some(failure));
            return;
        }
        match self.step {
            Step::Before | Step::After if !self.asked && !shared.borrow().messages.is_empty() => {
                // Both windows are read back with no message strip, so at the same size.
                shared.borrow_mut().messages.clear();
            }
            // A model file still on its way is waited for: the drill reads the file's noise.
            Step::Before | Step::After if !self.asked && app.mesh_loading() => {}
            Step::Before | Step::After => match self.read_back(shared) {
                None => {}
                Some(Err(e)) => self.finish(ctx, shared, Some(format!("read-back refused: {e}"))),
                Some(Ok(pixels)) if self.step == Step::Before => {
                    self.save("before.f32", &pixels);
                    let (count, longest) = self.loading_frames;
                    let frames = format!("{count} {:.3}", longest * 1e3);
                    self.write("loading-frames", frames.as_bytes());
                    self.write(
                        "before.query",
                        settings_text(&shared.borrow().state).as_bytes(),
                    );
                    app.provoke_gpu_error();
                    self.next(Step::Error);
                }
                Some(Ok(pixels)) => {
                    self.save("after.f32", &pixels);
                    // From the loss to the new device's drawing read back.
                    let lost_at = std::fs::read_to_string(self.dir.join("lost-at"))
                        .ok()
                        .and_then(|t| t.trim().parse::<f64>().ok());
                    if let Some(lost_at) = lost_at {
                        let seconds = unix_seconds() - lost_at;
                        self.write("back-after", format!("{seconds:.3}").as_bytes());
                    }
                    self.write(
                        "after.query",
                        settings_text(&shared.borrow().state).as_bytes(),
                    );
                    self.finish(ctx, shared, None);
                }
            },
            Step::Error => {
                let shown = (self.seen.borrow().iter()).any(|m| m.starts_with("GPU error:"));
                if shown {
                    self.next(Step::Lost);
                    self.write("lost-at", unix_seconds().to_string().as_bytes());
                    app.lose_device();
                }
            }
            Step::Lost | Step::Done => {}
        }
    }
}

fn unix_seconds() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// The settings as the test compares them: the link's query (which leaves a model file out) and
/// the mesh shown, so that the file loaded again shows as the same.
fn settings_text(state: &crate::app::state::AppState) -> String {
    format!("{}&mesh={}", state.to_query(), state.surface.mesh)
}
