//! Work off the page's thread (wasm32 only): the Poisson-disk sampler and the loading of model
//! files. The page (web/gabor-lab.js) registers a worker running a second instance of this
//! module (web/sampler-worker.js); a sampling run goes there as JSON and its samples come back as
//! one transferred Float64Array, so sampling takes as long as the sampler needs whatever the
//! page's frame rate; a model file goes there as bytes and comes back as transferred arrays, so
//! decoding it never holds a frame.
//!
//! Two halves: `SamplerTask` and `load_mesh_in_worker` are what the worker's instance runs;
//! `WorkerRun` and `WorkerMesh` are the page's handles on one job. Without a registered worker (a
//! page that loads the glue itself) the app does the work in its frames instead
//! (`jobs::sampling`, `jobs::mesh`).

use crate::sampling::{PoissonParams, PoissonSampler};
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;
use wasm_bindgen::prelude::*;
use web_time::Instant;

thread_local! {
    /// `run(kind, request, onProgress, onDone, onError) -> cancel`, from the page; kind is
    /// "sample" or "mesh".
    static SERVICE: RefCell<Option<js_sys::Function>> = const { RefCell::new(None) };
}

/// Registers the page's worker for every instance of the app on the page.
#[wasm_bindgen(js_name = useSamplerWorker)]
pub fn use_sampler_worker(run: js_sys::Function) {
    SERVICE.with(|s| *s.borrow_mut() = Some(run));
}

/// One run inside the worker: advanced in slices so the worker can hear a cancellation.
#[wasm_bindgen]
pub struct SamplerTask {
    sampler: PoissonSampler<3>,
}

#[wasm_bindgen]
impl SamplerTask {
    #[wasm_bindgen(constructor)]
    pub fn new(request: &str) -> Result<SamplerTask, JsError> {
        let params = PoissonParams::<3>::from_json(request).map_err(|e| JsError::new(&e.0))?;
        let sampler = PoissonSampler::new(params).map_err(|e| JsError::new(&e.0))?;
        Ok(Self { sampler })
    }

    /// Samples for about `seconds`; returns whether the run is done.
    pub fn step(&mut self, seconds: f64) -> bool {
        let started = Instant::now();
        while started.elapsed().as_secs_f64() < seconds {
            if self.sampler.step(512) {
                return true;
            }
        }
        self.sampler.is_done()
    }

    pub fn count(&self) -> usize {
        self.sampler.points().len()
    }

    /// The samples as x, y, z triples in f64 (what the page would have computed itself).
    pub fn points(&self) -> js_sys::Float64Array {
        let flat: &[f64] = bytemuck::cast_slice(self.sampler.points());
        js_sys::Float64Array::from(flat)
    }
}

/// A model file decoded and prepared in the worker (`jobs::mesh::prepare`): {name,
/// positions, normals, tangents, uvs, indices, guides, notes}, the arrays typed (tangents, uvs and
/// guides empty when there are none), for the page to copy in slices (`ArrivingMesh`).
#[wasm_bindgen(js_name = loadMeshInWorker)]
pub fn load_mesh_in_worker(bytes: &[u8], orientation: &str) -> Result<js_sys::Object, JsError> {
    let orientation = crate::noise::surface::Orientation::ALL
        .into_iter()
        .find(|o| o.name() == orientation)
        .ok_or_else(|| JsError::new(&format!("no orientation '{orientation}'")))?;
    let prepared =
        super::mesh::load_and_prepare(bytes, None, orientation).map_err(|e| JsError::new(&e))?;
    let mesh = &prepared.mesh;
    let object = js_sys::Object::new();
    let set = |name: &str, value: JsValue| {
        let _ = js_sys::Reflect::set(&object, &name.into(), &value);
    };
    let floats = |v: &[f32]| JsValue::from(js_sys::Float32Array::from(v));
    set("name", JsValue::from_str(&mesh.name));
    set("positions", floats(bytemuck::cast_slice(&mesh.positions)));
    set("normals", floats(bytemuck::cast_slice(&mesh.normals)));
    set("tangents", floats(bytemuck::cast_slice(&mesh.tangents)));
    set("uvs", floats(bytemuck::cast_slice(&mesh.uvs)));
    set(
        "indices",
        JsValue::from(js_sys::Uint32Array::from(mesh.indices.as_slice())),
    );
    let guides: &[f32] = prepared
        .guides
        .as_deref()
        .map_or(&[], |g| bytemuck::cast_slice(g));
    set("guides", floats(guides));
    let notes: js_sys::Array = prepared
        .notes
        .iter()
        .map(|n| JsValue::from_str(n))
        .collect();
    set("notes", notes.into());
    Ok(object)
}

/// A photograph's fit inside the worker: a step at a time (`example::FitTask`), so the worker can
/// report the steps and hear a cancellation between them.
#[wasm_bindgen]
pub struct FitInWorker {
    task: crate::example::FitTask,
    outcome: Option<crate::example::FitOutcome>,
}

#[wasm_bindgen]
impl FitInWorker {
    /// A fit of `bytes` (called `name`) from the noise's parameters `base` (JSON).
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str, bytes: &[u8], base: &str) -> Result<FitInWorker, JsError> {
        let base =
            crate::noise::Params::from_json(base).map_err(|e| JsError::new(&e.to_string()))?;
        let task = crate::example::FitTask::new(name.to_string(), bytes.to_vec(), base);
        Ok(Self {
            task,
            outcome: None,
        })
    }

    /// Takes the next step; returns whether the fit is done (throws the file's refusal).
    pub fn step(&mut self) -> Result<bool, JsError> {
        if self.outcome.is_none() {
            self.outcome = self.task.step().map_err(|e| JsError::new(&e.0))?;
        }
        Ok(self.outcome.is_some())
    }

    #[wasm_bindgen(js_name = stepsDone)]
    pub fn steps_done(&self) -> usize {
        self.task.steps_done()
    }

    /// The outcome as JSON (`FitOutcome`), once done.
    pub fn outcome(&self) -> Result<String, JsError> {
        let outcome = self
            .outcome
            .as_ref()
            .ok_or_else(|| JsError::new("the fit is not done"))?;
        serde_json::to_string(outcome).map_err(|e| JsError::new(&e.to_string()))
    }
}

#[derive(Default)]
struct Reports {
    count: usize,
    result: Option<JsValue>,
    /// (why, whether the worker itself is unavailable rather than the job refused).
    error: Option<(String, bool)>,
}

/// What a job in the worker has come to.
enum Reported {
    Running(usize),
    Done(JsValue),
    /// The job was refused (a file the loader rejects).
    Failed(String),
    /// The worker could not run it (none starts, or it broke): do the work in the page.
    Unavailable(String),
}

/// One job handed to the worker; dropping it cancels the job.
struct WorkerCall {
    reports: Rc<RefCell<Reports>>,
    cancel: Option<js_sys::Function>,
    _callbacks: [Closure<dyn FnMut(JsValue)>; 3],
}

impl WorkerCall {
    /// None when the page registered no worker.
    fn start(kind: &str, request: &JsValue) -> Option<Self> {
        let service = SERVICE.with(|s| s.borrow().clone())?;
        let reports = Rc::new(RefCell::new(Reports::default()));
        let on_progress = {
            let reports = reports.clone();
            Closure::new(move |count: JsValue| {
                reports.borrow_mut().count = count.as_f64().unwrap_or(0.0) as usize;
            })
        };
        let on_done = {
            let reports = reports.clone();
            Closure::new(move |result: JsValue| reports.borrow_mut().result = Some(result))
        };
        let on_error = {
            let reports = reports.clone();
            // A string: the job's own error; {unavailable: why}: the worker's.
            Closure::new(move |error: JsValue| {
                let unavailable = js_sys::Reflect::get(&error, &"unavailable".into())
                    .ok()
                    .and_then(|v| v.as_string());
                reports.borrow_mut().error = Some(match unavailable {
                    Some(why) => (why, true),
                    None => (
                        error.as_string().unwrap_or_else(|| format!("{error:?}")),
                        false,
                    ),
                });
            })
        };
        let callbacks = [on_progress, on_done, on_error];
        let args = js_sys::Array::of5(
            &JsValue::from_str(kind),
            request,
            callbacks[0].as_ref(),
            callbacks[1].as_ref(),
            callbacks[2].as_ref(),
        );
        let cancel = match service.apply(&JsValue::NULL, &args) {
            Ok(cancel) => cancel.dyn_into::<js_sys::Function>().ok(),
            Err(e) => {
                reports.borrow_mut().error = Some((format!("{e:?}"), true));
                None
            }
        };
        Some(Self {
            reports,
            cancel,
            _callbacks: callbacks,
        })
    }

    fn poll(&mut self) -> Reported {
        let mut reports = self.reports.borrow_mut();
        if let Some(result) = reports.result.take() {
            self.cancel = None;
            Reported::Done(result)
        } else if let Some((error, unavailable)) = reports.error.take() {
            self.cancel = None;
            if unavailable {
                Reported::Unavailable(error)
            } else {
                Reported::Failed(error)
            }
        } else {
            Reported::Running(reports.count)
        }
    }
}

impl Drop for WorkerCall {
    fn drop(&mut self) {
        if let Some(cancel) = self.cancel.take() {
            let _ = cancel.call0(&JsValue::NULL);
        }
    }
}

/// What a sampling run in the worker has come to.
pub enum WorkerPoll {
    Running {
        count: usize,
    },
    Done(Vec<[f64; 3]>),
    /// The worker could not run it (no worker, a failed start): the caller samples in the page.
    Failed(String),
}

/// The page's handle on a sampling run in the worker; dropping it cancels the run.
pub struct WorkerRun(WorkerCall);

impl WorkerRun {
    /// Hands the run to the page's worker; None when the page registered none.
    pub fn start(params: &PoissonParams<3>) -> Option<Self> {
        WorkerCall::start("sample", &JsValue::from_str(&params.to_json())).map(Self)
    }

    pub fn poll(&mut self) -> WorkerPoll {
        match self.0.poll() {
            Reported::Running(count) => WorkerPoll::Running { count },
            Reported::Done(flat) => {
                let flat = js_sys::Float64Array::from(flat).to_vec();
                WorkerPoll::Done(flat.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect())
            }
            Reported::Failed(error) | Reported::Unavailable(error) => WorkerPoll::Failed(error),
        }
    }
}

/// The page's handle on a model file loading in the worker; dropping it cancels the load.
pub struct WorkerMesh(WorkerCall);

impl WorkerMesh {
    /// Hands the file's bytes to the page's worker; None when the page registered none.
    pub fn start(bytes: &[u8], orientation: crate::noise::surface::Orientation) -> Option<Self> {
        let request = js_sys::Object::new();
        let _ = js_sys::Reflect::set(
            &request,
            &"bytes".into(),
            &js_sys::Uint8Array::from(bytes).into(),
        );
        let _ = js_sys::Reflect::set(&request, &"orientation".into(), &orientation.name().into());
        WorkerCall::start("mesh", &request.into()).map(Self)
    }

    /// The worker's arrays, or why the file was refused, once the worker is done; `Err(None)`
    /// when the worker could not run it (the caller loads it in the page).
    pub fn poll(&mut self) -> Option<Result<ArrivingMesh, Option<String>>> {
        match self.0.poll() {
            Reported::Running(_) => None,
            Reported::Failed(error) => Some(Err(Some(error))),
            Reported::Unavailable(why) => {
                log::warn!("the worker could not load the mesh ({why}); loading it in the page");
                Some(Err(None))
            }
            Reported::Done(object) => Some(Ok(ArrivingMesh::new(&object))),
        }
    }
}

/// Floats copied from the worker per slice (4 MiB).
const COPY_SLICE: usize = 1 << 20;

/// One of the worker's typed arrays (f32 or u32) and how much of it is in the page's memory.
struct Arriving<T> {
    /// The array's words, whatever their type.
    source: js_sys::Uint32Array,
    copied: Vec<T>,
}

impl<T: bytemuck::Pod> Arriving<T> {
    fn new(array: &JsValue) -> Self {
        let get = |name: &str| js_sys::Reflect::get(array, &name.into()).ok();
        let number = |name: &str| get(name).and_then(|v| v.as_f64()).unwrap_or(0.0) as u32;
        let source = match get("buffer").and_then(|b| b.dyn_into::<js_sys::ArrayBuffer>().ok()) {
            Some(buffer) => js_sys::Uint32Array::new_with_byte_offset_and_length(
                &buffer,
                number("byteOffset"),
                number("length"),
            ),
            None => js_sys::Uint32Array::new_with_length(0),
        };
        Self {
            source,
            copied: Vec::new(),
        }
    }

    /// Copies the next slice of whole elements; returns whether all of it is copied.
    fn copy_slice(&mut self) -> bool {
        let words = std::mem::size_of::<T>() / 4;
        let total = self.source.length() as usize / words;
        let start = self.copied.len();
        let end = (start + (COPY_SLICE / words).max(1)).min(total);
        if start < end {
            let view = self
                .source
                .subarray((start * words) as u32, (end * words) as u32);
            self.copied.resize(end, T::zeroed());
            view.copy_to(bytemuck::cast_slice_mut(&mut self.copied[start..end]));
        }
        end >= total
    }
}

/// A prepared mesh from the worker, copied into the page's memory a slice at a time, so no frame
/// holds the page for the whole copy.
pub struct ArrivingMesh {
    name: String,
    notes: Vec<String>,
    positions: Arriving<[f32; 3]>,
    normals: Arriving<[f32; 3]>,
    tangents: Arriving<[f32; 4]>,
    uvs: Arriving<[f32; 2]>,
    indices: Arriving<u32>,
    guides: Arriving<[f32; 6]>,
}

impl ArrivingMesh {
    fn new(object: &JsValue) -> Self {
        let get =
            |name: &str| js_sys::Reflect::get(object, &name.into()).unwrap_or(JsValue::UNDEFINED);
        let notes = js_sys::Array::from(&get("notes"))
            .iter()
            .filter_map(|n| n.as_string())
            .collect();
        Self {
            name: get("name").as_string().unwrap_or_default(),
            notes,
            positions: Arriving::new(&get("positions")),
            normals: Arriving::new(&get("normals")),
            tangents: Arriving::new(&get("tangents")),
            uvs: Arriving::new(&get("uvs")),
            indices: Arriving::new(&get("indices")),
            guides: Arriving::new(&get("guides")),
        }
    }

    /// Copies slices for about `budget`; the prepared mesh (its line field for `orientation`)
    /// once all is copied.
    pub fn copy_some(
        &mut self,
        budget: web_time::Duration,
        orientation: crate::noise::surface::Orientation,
    ) -> Option<super::mesh::PreparedMesh> {
        let started = Instant::now();
        loop {
            let done = self.positions.copy_slice()
                && self.normals.copy_slice()
                && self.tangents.copy_slice()
                && self.uvs.copy_slice()
                && self.indices.copy_slice()
                && self.guides.copy_slice();
            if done {
                return Some(self.take(orientation));
            }
            if started.elapsed() >= budget {
                return None;
            }
        }
    }

    fn take(
        &mut self,
        orientation: crate::noise::surface::Orientation,
    ) -> super::mesh::PreparedMesh {
        let guides = std::mem::take(&mut self.guides.copied);
        super::mesh::PreparedMesh {
            mesh: crate::mesh::Mesh {
                name: std::mem::take(&mut self.name),
                positions: std::mem::take(&mut self.positions.copied),
                normals: std::mem::take(&mut self.normals.copied),
                tangents: std::mem::take(&mut self.tangents.copied),
                uvs: std::mem::take(&mut self.uvs.copied),
                indices: std::mem::take(&mut self.indices.copied),
                principal: Vec::new(),
            },
            orientation,
            guides: (!guides.is_empty()).then_some(guides),
            notes: std::mem::take(&mut self.notes),
        }
    }
}

/// What a fit in the worker has come to.
pub enum WorkerFitPoll {
    Running(usize),
    /// The outcome, checked as any input, or why the file was refused.
    Done(super::fit::Outcome),
    /// The worker could not run it: the caller fits in the page (the file and base given back).
    Unavailable(super::fit::ExampleFile, crate::noise::Params),
}

/// The page's handle on a fit in the worker; dropping it cancels the fit.
pub struct WorkerFit {
    call: WorkerCall,
    file: super::fit::ExampleFile,
    base: crate::noise::Params,
}

impl WorkerFit {
    /// Hands the file's bytes to the page's worker; None when the page registered none.
    pub fn start(name: &str, bytes: &Arc<Vec<u8>>, base: &crate::noise::Params) -> Option<Self> {
        let request = js_sys::Object::new();
        let set = |key: &str, value: JsValue| {
            let _ = js_sys::Reflect::set(&request, &key.into(), &value);
        };
        set("name", name.into());
        set("bytes", js_sys::Uint8Array::from(bytes.as_slice()).into());
        let base_json = serde_json::to_string(base).unwrap_or_default();
        set("base", base_json.into());
        let call = WorkerCall::start("fit", &request.into())?;
        Some(Self {
            call,
            file: super::fit::ExampleFile {
                name: name.to_string(),
                source: super::fit::ExampleSource::Bytes(bytes.clone()),
            },
            base: base.clone(),
        })
    }

    pub fn poll(&mut self) -> WorkerFitPoll {
        match self.call.poll() {
            Reported::Running(steps) => WorkerFitPoll::Running(steps),
            Reported::Failed(error) => WorkerFitPoll::Done(Err(error)),
            Reported::Unavailable(why) => {
                log::warn!("the worker could not fit the image ({why}); fitting it in the page");
                WorkerFitPoll::Unavailable(self.file.clone(), self.base.clone())
            }
            Reported::Done(json) => WorkerFitPoll::Done(fit_outcome(&json)),
        }
    }
}

/// The worker's outcome, parsed and checked as any input.
fn fit_outcome(json: &JsValue) -> super::fit::Outcome {
    let text = json.as_string().ok_or("the worker sent no outcome text")?;
    let outcome: crate::example::FitOutcome = serde_json::from_str(&text)
        .map_err(|e| format!("the worker's outcome cannot be read: {e}"))?;
    outcome
        .validate()
        .map_err(|e| format!("the worker's outcome is refused: {e}"))?;
    Ok(Box::new(outcome))
}
