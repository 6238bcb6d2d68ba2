//! The Poisson-disk sampler off the page's thread (wasm32 only). The page (web/gabor-lab.js)
//! registers a worker running a second instance of this module (web/sampler-worker.js); a run
//! goes there as JSON and its samples come back as one transferred Float64Array, so sampling
//! takes as long as the sampler needs, whatever the page's frame rate.
//!
//! Two halves: `SamplerTask` is what the worker's instance runs; `WorkerRun` is the page's handle
//! on one run. Without a registered worker (a page that loads the glue itself) the app samples a
//! slice per frame instead (`app::sampling_job`).

use crate::sampling::{PoissonParams, PoissonSampler};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use web_time::Instant;

thread_local! {
    /// `run(request, onProgress, onDone, onError) -> cancel`, from the page.
    static SERVICE: RefCell<Option<js_sys::Function>> = const { RefCell::new(None) };
}

/// Registers the page's sampler worker for every instance of the app on the page.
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

#[derive(Default)]
struct Reports {
    count: usize,
    points: Option<Vec<[f64; 3]>>,
    error: Option<String>,
}

/// What a worker run has come to.
pub enum WorkerPoll {
    Running {
        count: usize,
    },
    Done(Vec<[f64; 3]>),
    /// The worker could not run it (no worker, a failed start): the caller samples in the page.
    Failed(String),
}

/// The page's handle on a run in the worker; dropping it cancels the run.
pub struct WorkerRun {
    reports: Rc<RefCell<Reports>>,
    cancel: Option<js_sys::Function>,
    _callbacks: [Closure<dyn FnMut(JsValue)>; 3],
}

impl WorkerRun {
    /// Hands the run to the page's worker; None when the page registered none.
    pub fn start(params: &PoissonParams<3>) -> Option<Self> {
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
            Closure::new(move |flat: JsValue| {
                let flat = js_sys::Float64Array::from(flat).to_vec();
                let points = flat.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
                reports.borrow_mut().points = Some(points);
            })
        };
        let on_error = {
            let reports = reports.clone();
            Closure::new(move |error: JsValue| {
                let text = error.as_string().unwrap_or_else(|| format!("{error:?}"));
                reports.borrow_mut().error = Some(text);
            })
        };
        let callbacks = [on_progress, on_done, on_error];
        let args = js_sys::Array::of4(
            &JsValue::from_str(&params.to_json()),
            callbacks[0].as_ref(),
            callbacks[1].as_ref(),
            callbacks[2].as_ref(),
        );
        let cancel = service.apply(&JsValue::NULL, &args);
        let cancel = match cancel {
            Ok(cancel) => cancel.dyn_into::<js_sys::Function>().ok(),
            Err(e) => {
                reports.borrow_mut().error = Some(format!("{e:?}"));
                None
            }
        };
        Some(Self {
            reports,
            cancel,
            _callbacks: callbacks,
        })
    }

    pub fn poll(&mut self) -> WorkerPoll {
        let mut reports = self.reports.borrow_mut();
        if let Some(points) = reports.points.take() {
            self.cancel = None;
            WorkerPoll::Done(points)
        } else if let Some(error) = reports.error.take() {
            self.cancel = None;
            WorkerPoll::Failed(error)
        } else {
            WorkerPoll::Running {
                count: reports.count,
            }
        }
    }
}

impl Drop for WorkerRun {
    fn drop(&mut self) {
        if let Some(cancel) = self.cancel.take() {
            let _ = cancel.call0(&JsValue::NULL);
        }
    }
}
