//! A model file's loading that never blocks a frame: on a thread on the desktop, in the page's
//! worker in the browser (web_worker.rs, the sampler's worker), in the frame only where a page
//! has no worker. Starting the next load drops this one (its result is never used).

use crate::mesh::Mesh;
use web_time::Instant;

enum Run {
    #[cfg(not(target_arch = "wasm32"))]
    Thread(std::sync::mpsc::Receiver<Result<Mesh, String>>),
    /// In the page's worker; the bytes kept to load them in the page should the worker fail.
    #[cfg(target_arch = "wasm32")]
    Worker(crate::web_worker::WorkerMesh, Vec<u8>),
    /// Loaded already (no worker), waiting to be taken.
    Done(Option<Result<Mesh, String>>),
}

pub struct MeshJob {
    pub name: String,
    run: Run,
    started: Instant,
}

impl MeshJob {
    /// Starts loading `bytes` (a .glb or .gltf; external buffers from `base_dir` on the desktop).
    pub fn start(name: String, bytes: Vec<u8>, base_dir: Option<std::path::PathBuf>) -> Self {
        #[cfg(not(target_arch = "wasm32"))]
        let run = {
            let (send, receive) = std::sync::mpsc::channel();
            let spawned = std::thread::Builder::new()
                .name("mesh loading".into())
                .spawn(move || {
                    // The receiver is gone when a newer load replaced this one.
                    let _ = send.send(load_now(&bytes, base_dir.as_deref()));
                });
            match spawned {
                Ok(_) => Run::Thread(receive),
                Err(e) => Run::Done(Some(Err(format!("no thread to load it on: {e}")))),
            }
        };
        #[cfg(target_arch = "wasm32")]
        let run = match crate::web_worker::WorkerMesh::start(&bytes) {
            Some(worker) => Run::Worker(worker, bytes),
            None => Run::Done(Some(load_now(&bytes, base_dir.as_deref()))),
        };
        Self {
            name,
            run,
            started: Instant::now(),
        }
    }

    /// The loaded mesh or why it was refused, once the load is over.
    pub fn poll(&mut self) -> Option<Result<Mesh, String>> {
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
            Run::Worker(worker, bytes) => match worker.poll()? {
                Ok(mesh) => Some(Ok(mesh)),
                Err(Some(refused)) => Some(Err(refused)),
                Err(None) => Some(load_now(bytes, None)),
            },
            Run::Done(result) => result.take(),
        }
    }

    /// Seconds since the load started.
    pub fn seconds(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }
}

fn load_now(bytes: &[u8], base_dir: Option<&std::path::Path>) -> Result<Mesh, String> {
    crate::mesh::gltf_load::load_gltf(bytes, base_dir).map_err(|e| e.0)
}
