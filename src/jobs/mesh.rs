//! A model file's loading that never blocks a frame: decoding, validation, scaling and the line
//! field (`prepare`) on a thread on the desktop, in the page's worker in the browser
//! (jobs/worker.rs, the sampler's worker; the worker's arrays then copied into the page a slice
//! per frame), in the frame only where a page has no worker. The upload to the GPU follows a
//! slice per frame too (`gpu::surface_mesh::MeshUpload`). Starting the next load drops this one
//! (its result is never used).

use crate::mesh::Mesh;
use crate::noise::surface::{Guide, OBJECT_SIZE, Orientation, mesh_guides};
use std::sync::Arc;
use web_time::Instant;

/// The most a frame spends copying a loaded mesh (into the page's memory, onto the GPU); the rest
/// waits for the next frames.
pub const UPLOAD_BUDGET: web_time::Duration = web_time::Duration::from_millis(4);

/// A model file as the user gave it: kept with the mesh shown, to load it again for another
/// orientation or on a new GPU device.
#[derive(Clone)]
pub struct MeshFile {
    pub name: String,
    pub source: MeshSource,
}

#[derive(Clone)]
pub enum MeshSource {
    /// The file's bytes (the browser's drops, file picker and `loadMesh`).
    Bytes(Arc<Vec<u8>>),
    /// A file on disk (the desktop), read on the loading thread, its external buffers beside it.
    #[cfg(not(target_arch = "wasm32"))]
    Path(std::path::PathBuf),
}

impl MeshFile {
    pub fn from_bytes(name: String, bytes: Vec<u8>) -> Self {
        Self {
            name,
            source: MeshSource::Bytes(Arc::new(bytes)),
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    pub fn from_path(path: &std::path::Path) -> Self {
        let name = path
            .file_name()
            .map_or_else(|| "mesh".into(), |n| n.to_string_lossy().into_owned());
        Self {
            name,
            source: MeshSource::Path(path.to_path_buf()),
        }
    }

    /// Decodes and prepares it (what the thread runs; the worker runs `load_and_prepare`).
    fn load(&self, orientation: Orientation) -> Result<PreparedMesh, String> {
        match &self.source {
            MeshSource::Bytes(bytes) => load_and_prepare(bytes, None, orientation),
            #[cfg(not(target_arch = "wasm32"))]
            MeshSource::Path(path) => {
                use crate::mesh::MAX_FILE_BYTES;
                // Refused past the limit, or when not a regular file (a device, a pipe), unread.
                let limit = format!("the limit of {MAX_FILE_BYTES} bytes for a model");
                let bytes = crate::mesh::gltf_load::read_file(path, MAX_FILE_BYTES, &limit)
                    .map_err(|e| format!("it could not be read: {e}"))?;
                load_and_prepare(&bytes, path.parent(), orientation)
            }
        }
    }
}

/// A mesh ready for the GPU: validated, in object space, with its line field for `orientation`.
pub struct PreparedMesh {
    pub mesh: Mesh,
    pub orientation: Orientation,
    /// One per vertex; None when the frame follows the direction.
    pub guides: Option<Vec<Guide>>,
    /// What the user should know (an orientation this mesh cannot give).
    pub notes: Vec<String>,
}

/// Validates `mesh`, scales it to the object size and derives its line field: the work between
/// a decoded file and its upload, done off the frame.
pub fn prepare(mesh: Mesh, orientation: Orientation) -> Result<PreparedMesh, String> {
    mesh.validate().map_err(|e| e.to_string())?;
    let mesh = mesh.normalized(OBJECT_SIZE);
    let mut notes = Vec::new();
    let guides = mesh_guides(&mesh, orientation).unwrap_or_else(|note| {
        notes.push(format!("orientation={}: {note}", orientation.name()));
        None
    });
    Ok(PreparedMesh {
        mesh,
        orientation,
        guides,
        notes,
    })
}

/// Decodes and prepares a file (what the thread and the worker run).
pub fn load_and_prepare(
    bytes: &[u8],
    base_dir: Option<&std::path::Path>,
    orientation: Orientation,
) -> Result<PreparedMesh, String> {
    let mesh = crate::mesh::gltf_load::load_gltf(bytes, base_dir).map_err(|e| e.0)?;
    prepare(mesh, orientation)
}

enum Run {
    #[cfg(not(target_arch = "wasm32"))]
    Thread(std::sync::mpsc::Receiver<Result<PreparedMesh, String>>),
    /// In the page's worker.
    #[cfg(target_arch = "wasm32")]
    Worker(super::worker::WorkerMesh),
    /// The worker's result, copied into the page's memory a slice per frame.
    #[cfg(target_arch = "wasm32")]
    Arriving(super::worker::ArrivingMesh),
    /// Prepared already (no worker), waiting to be taken (boxed: a mesh's arrays are large
    /// beside the other variants).
    Done(Option<Box<Result<PreparedMesh, String>>>),
}

pub struct MeshJob {
    pub file: MeshFile,
    pub orientation: Orientation,
    run: Run,
    started: Instant,
}

impl MeshJob {
    /// Starts loading `file` with the line field of `orientation`.
    pub fn start(file: MeshFile, orientation: Orientation) -> Self {
        #[cfg(not(target_arch = "wasm32"))]
        let run = {
            let (send, receive) = std::sync::mpsc::channel();
            let job_file = file.clone();
            let spawned = std::thread::Builder::new()
                .name("mesh loading".into())
                .spawn(move || {
                    // The receiver is gone when a newer load replaced this one.
                    let _ = send.send(job_file.load(orientation));
                });
            match spawned {
                Ok(_) => Run::Thread(receive),
                Err(e) => Run::Done(Some(Box::new(Err(format!("no thread to load it on: {e}"))))),
            }
        };
        #[cfg(target_arch = "wasm32")]
        let run = {
            let MeshSource::Bytes(bytes) = &file.source;
            match super::worker::WorkerMesh::start(bytes, orientation) {
                Some(worker) => Run::Worker(worker),
                None => Run::Done(Some(Box::new(file.load(orientation)))),
            }
        };
        Self {
            file,
            orientation,
            run,
            started: Instant::now(),
        }
    }

    /// The prepared mesh or why it was refused, once the load is over.
    pub fn poll(&mut self) -> Option<Result<PreparedMesh, String>> {
        match &mut self.run {
            #[cfg(not(target_arch = "wasm32"))]
            Run::Thread(receive) => match receive.try_recv() {
                Ok(result) => Some(result),
                Err(std::sync::mpsc::TryRecvError::Empty) => None,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    Some(Err("the loading thread stopped".into()))
                }
            },
            #[cfg(target_arch = "wasm32")]
            Run::Worker(worker) => match worker.poll()? {
                Ok(arriving) => {
                    self.run = Run::Arriving(arriving);
                    None
                }
                Err(Some(refused)) => Some(Err(refused)),
                Err(None) => Some(self.file.load(self.orientation)),
            },
            #[cfg(target_arch = "wasm32")]
            Run::Arriving(arriving) => arriving.copy_some(UPLOAD_BUDGET, self.orientation).map(Ok),
            Run::Done(result) => result.take().map(|r| *r),
        }
    }

    /// Seconds since the load started.
    pub fn seconds(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }
}
