//! A photograph's fit that never holds a frame: the steps of `example::FitTask` on a thread on
//! the desktop, in the page's worker in the browser (jobs/worker.rs; the outcome comes back as
//! JSON and is checked as any input), a step per frame only where a page has no worker. Starting
//! the next fit drops this one (a thread's result is never used, the worker's run is cancelled).

use crate::example::task::STEPS;
use crate::example::{FitOutcome, FitTask};
use crate::noise::Params;
use std::sync::Arc;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::atomic::{AtomicUsize, Ordering};
use web_time::Instant;

/// An image file as the user gave it.
#[derive(Clone)]
pub struct ExampleFile {
    pub name: String,
    pub source: ExampleSource,
}

#[derive(Clone)]
pub enum ExampleSource {
    /// The file's bytes (the browser's drops, file picker and `loadFile`).
    Bytes(Arc<Vec<u8>>),
    /// A file on disk (the desktop), read on the fitting thread.
    #[cfg(not(target_arch = "wasm32"))]
    Path(std::path::PathBuf),
}

impl ExampleFile {
    pub fn from_bytes(name: String, bytes: Vec<u8>) -> Self {
        Self {
            name,
            source: ExampleSource::Bytes(Arc::new(bytes)),
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    pub fn from_path(path: &std::path::Path) -> Self {
        let name = path
            .file_name()
            .map_or_else(|| "image".into(), |n| n.to_string_lossy().into_owned());
        Self {
            name,
            source: ExampleSource::Path(path.to_path_buf()),
        }
    }

    /// The file's bytes (read from disk, refused past the exemplar's limit unread).
    /// The file's bytes: shared where they are held already, read from disk (capped) where not.
    fn bytes(&self) -> Result<Arc<Vec<u8>>, String> {
        match &self.source {
            ExampleSource::Bytes(bytes) => Ok(Arc::clone(bytes)),
            #[cfg(not(target_arch = "wasm32"))]
            ExampleSource::Path(path) => crate::example::exemplar::read_capped(path)
                .map(Arc::new)
                .map_err(|e| e.to_string()),
        }
    }
}

/// Whether a file is an image to fit rather than a model to show: by its first bytes (PNG's and
/// JPEG's signatures), else by its name's extension.
pub fn is_image(name: &str, first_bytes: Option<&[u8]>) -> bool {
    if let Some(bytes) = first_bytes
        && (bytes.starts_with(b"\x89PNG\r\n\x1a\n") || bytes.starts_with(&[0xff, 0xd8, 0xff]))
    {
        return true;
    }
    let lower = name.to_ascii_lowercase();
    [".png", ".jpg", ".jpeg"].iter().any(|e| lower.ends_with(e))
}

/// Where a fit runs, in words for its progress line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitPlace {
    Thread,
    Worker,
    Frames,
    /// Over before it ran (a file refused on reading, or no thread to fit on).
    Nowhere,
}

impl FitPlace {
    pub fn words(self) -> &'static str {
        match self {
            FitPlace::Thread => "on a thread",
            FitPlace::Worker => "in the page's worker",
            FitPlace::Frames => "in the page's frames (no worker)",
            FitPlace::Nowhere => "before it started",
        }
    }
}

/// A fit's outcome (boxed: it holds the preview and the spectra), or why the file was refused.
pub type Outcome = Result<Box<FitOutcome>, String>;

enum Run {
    #[cfg(not(target_arch = "wasm32"))]
    Thread(std::sync::mpsc::Receiver<Outcome>, Arc<AtomicUsize>),
    #[cfg(target_arch = "wasm32")]
    Worker(super::worker::WorkerFit),
    /// A step per frame (a page without a worker).
    Frames(Box<FitTask>),
    Done(Option<Outcome>),
}

/// What a fit has come to.
pub enum FitPoll {
    Running { steps_done: usize },
    Done(Outcome),
}

pub struct FitJob {
    pub name: String,
    run: Run,
    started: Instant,
}

impl FitJob {
    /// Starts fitting `file` from `base` (the noise's parameters now).
    pub fn start(file: ExampleFile, base: Params) -> Self {
        #[cfg(not(target_arch = "wasm32"))]
        let run = {
            let (send, receive) = std::sync::mpsc::channel();
            let steps = Arc::new(AtomicUsize::new(0));
            let (job_file, job_steps) = (file.clone(), steps.clone());
            let spawned = std::thread::Builder::new()
                .name("fitting".into())
                .spawn(move || {
                    // The receiver is gone when a newer fit replaced this one.
                    let _ = send.send(fit_on_thread(&job_file, base, &job_steps));
                });
            match spawned {
                Ok(_) => Run::Thread(receive, steps),
                Err(e) => Run::Done(Some(Err(format!("no thread to fit it on: {e}")))),
            }
        };
        #[cfg(target_arch = "wasm32")]
        let run = {
            let ExampleSource::Bytes(bytes) = &file.source;
            match super::worker::WorkerFit::start(&file.name, bytes, &base) {
                Some(worker) => Run::Worker(worker),
                None => Self::in_frames(&file, base),
            }
        };
        Self {
            name: file.name,
            run,
            started: Instant::now(),
        }
    }

    /// The fit a step per frame (where the page has no worker, or it could not run it).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    fn in_frames(file: &ExampleFile, base: Params) -> Run {
        match file.bytes() {
            Ok(bytes) => Run::Frames(Box::new(FitTask::new(file.name.clone(), bytes, base))),
            Err(e) => Run::Done(Some(Err(e))),
        }
    }

    pub fn place(&self) -> FitPlace {
        match &self.run {
            #[cfg(not(target_arch = "wasm32"))]
            Run::Thread(..) => FitPlace::Thread,
            #[cfg(target_arch = "wasm32")]
            Run::Worker(_) => FitPlace::Worker,
            Run::Frames(_) => FitPlace::Frames,
            Run::Done(_) => FitPlace::Nowhere,
        }
    }

    /// How far the fit is, or its outcome (or why the file was refused) once it is over. In the
    /// frames it takes one step here.
    pub fn poll(&mut self) -> FitPoll {
        match &mut self.run {
            #[cfg(not(target_arch = "wasm32"))]
            Run::Thread(receive, steps) => match receive.try_recv() {
                Ok(result) => FitPoll::Done(result),
                Err(std::sync::mpsc::TryRecvError::Empty) => FitPoll::Running {
                    steps_done: steps.load(Ordering::Relaxed),
                },
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    FitPoll::Done(Err("the fitting thread stopped".into()))
                }
            },
            #[cfg(target_arch = "wasm32")]
            Run::Worker(worker) => match worker.poll() {
                super::worker::WorkerFitPoll::Running(steps_done) => {
                    FitPoll::Running { steps_done }
                }
                super::worker::WorkerFitPoll::Done(result) => FitPoll::Done(result),
                super::worker::WorkerFitPoll::Unavailable(file, base) => {
                    self.run = Self::in_frames(&file, base);
                    FitPoll::Running { steps_done: 0 }
                }
            },
            Run::Frames(task) => match task.step() {
                Ok(Some(outcome)) => FitPoll::Done(Ok(Box::new(outcome))),
                Ok(None) => FitPoll::Running {
                    steps_done: task.steps_done(),
                },
                Err(e) => FitPoll::Done(Err(e.to_string())),
            },
            Run::Done(result) => FitPoll::Done(
                result
                    .take()
                    .unwrap_or_else(|| Err("the fit is over".into())),
            ),
        }
    }

    /// When the frames should look at the fit again. In the frames: soon (each frame takes a
    /// step). On a thread or in the page's worker: `OFF_FRAME_REPAINT`.
    pub fn repaint_after(&self) -> std::time::Duration {
        match self.run {
            Run::Frames(_) => std::time::Duration::from_millis(50),
            _ => super::OFF_FRAME_REPAINT,
        }
    }

    /// Seconds since the fit started.
    pub fn seconds(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// "fitting grass.png: step 3 of 6, 0.7 s, in the page's worker".
    pub fn progress_line(&self, steps_done: usize) -> String {
        format!(
            "fitting {}: step {} of {STEPS}, {:.1} s, {}",
            self.name,
            (steps_done + 1).min(STEPS),
            self.seconds(),
            self.place().words()
        )
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn fit_on_thread(file: &ExampleFile, base: Params, steps: &AtomicUsize) -> Outcome {
    let mut task = FitTask::new(file.name.clone(), file.bytes()?, base);
    loop {
        let outcome = task.step().map_err(|e| e.to_string())?;
        steps.store(task.steps_done(), Ordering::Relaxed);
        if let Some(outcome) = outcome {
            return Ok(Box::new(outcome));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn images_are_told_from_models_by_signature_then_by_name() {
        assert!(is_image("x.bin", Some(b"\x89PNG\r\n\x1a\n....")));
        assert!(is_image("x", Some(&[0xff, 0xd8, 0xff, 0xe0])));
        assert!(is_image("Grass.JPG", None));
        assert!(!is_image("duck.glb", Some(b"glTF....")));
        assert!(!is_image("duck.gltf", None));
    }

    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn a_file_that_is_no_image_comes_back_refused_from_the_thread() {
        let file = ExampleFile::from_bytes("notes.png".into(), b"not an image".to_vec());
        let mut job = FitJob::start(file, Params::default());
        assert_eq!(job.place(), FitPlace::Thread);
        let started = Instant::now();
        let result = loop {
            if let FitPoll::Done(result) = job.poll() {
                break result;
            }
            assert!(
                started.elapsed().as_secs() < 60,
                "the thread never answered"
            );
            std::thread::sleep(std::time::Duration::from_millis(5));
        };
        assert!(result.unwrap_err().contains("not a PNG or JPEG"));
    }
}
