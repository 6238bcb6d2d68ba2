//! The browser entry (wasm32 only): `WebHandle` starts the app on a canvas and is the page-facing
//! API that index.html exposes as `window.gaborLab` (ready, set, get, readPixels, backend).

use crate::app::GaborApp;
use crate::app::shared::{Shared, SharedHandle};
use crate::app::state::AppState;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
pub struct WebHandle {
    runner: eframe::WebRunner,
    shared: SharedHandle,
}

#[wasm_bindgen]
impl WebHandle {
    /// Reads the initial settings from a URL query (`?kernel=isotropic&a=0.03`); each invalid
    /// entry is ignored and shown as a message.
    #[wasm_bindgen(constructor)]
    pub fn new(query: &str) -> Self {
        let _ = eframe::WebLogger::init(log::LevelFilter::Info);
        let mut state = AppState::default();
        let messages = state.apply_query(query);
        Self {
            runner: eframe::WebRunner::new(),
            shared: Shared::new_handle(state, messages),
        }
    }

    /// Starts the app on `canvas`: WebGPU where the browser has it, else WebGL2.
    pub async fn start(&self, canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
        self.shared.borrow_mut().canvas = Some(canvas.clone());
        let shared = self.shared.clone();
        self.runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(move |cc| Ok(Box::new(GaborApp::new(cc, shared)))),
            )
            .await
    }

    /// Sets a setting by its name, validated as the sliders are; throws with the allowed range.
    /// Takes what `get` gives (numbers, strings, booleans, lists), so `set(name, get(name))`
    /// changes nothing.
    pub fn set(&self, name: &str, value: JsValue) -> Result<(), JsError> {
        let text = if let Some(s) = value.as_string() {
            s
        } else if let Some(n) = value.as_f64() {
            // NaN and infinities reach the validation, which says what is allowed.
            format!("{n}")
        } else if let Some(b) = value.as_bool() {
            b.to_string()
        } else if js_sys::Array::is_array(&value) {
            js_sys::JSON::stringify(&value)
                .ok()
                .and_then(|s| s.as_string())
                .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
                .and_then(|json| crate::app::state::setting_text(&json))
                .ok_or_else(|| JsError::new(&format!("{name}: a list of numbers was expected")))?
        } else {
            return Err(JsError::new(&format!(
                "{name}: expected a number, a string, a boolean or a list"
            )));
        };
        self.shared
            .borrow_mut()
            .set(name, &text)
            .map_err(|e| JsError::new(&e))
    }

    /// The current value of a setting (undefined for an unknown name).
    pub fn get(&self, name: &str) -> JsValue {
        let value = self.shared.borrow().state.get(name);
        value
            .and_then(|v| js_sys::JSON::parse(&v.to_string()).ok())
            .unwrap_or(JsValue::UNDEFINED)
    }

    /// A Promise of `{width, height, values}`: the raw noise of the current view (Float32Array,
    /// row-major, as the CLI's `--raw`), read back from the renderer's own target.
    #[wasm_bindgen(js_name = readPixels)]
    pub fn read_pixels(&self) -> js_sys::Promise {
        let shared = self.shared.clone();
        js_sys::Promise::new(&mut |resolve, reject| {
            let callback =
                Box::new(
                    move |result: Result<crate::app::shared::Pixels, String>| match result {
                        Ok(pixels) => {
                            let object = js_sys::Object::new();
                            let _ = js_sys::Reflect::set(
                                &object,
                                &"width".into(),
                                &pixels.width.into(),
                            );
                            let _ = js_sys::Reflect::set(
                                &object,
                                &"height".into(),
                                &pixels.height.into(),
                            );
                            let values = js_sys::Float32Array::from(pixels.values.as_slice());
                            let _ = js_sys::Reflect::set(&object, &"values".into(), &values.into());
                            let _ = resolve.call1(&JsValue::NULL, &object);
                        }
                        Err(e) => {
                            let _ = reject.call1(&JsValue::NULL, &JsError::new(&e).into());
                        }
                    },
                );
            let mut shared = shared.borrow_mut();
            shared.pixel_requests.push(callback);
            shared.request_repaint();
        })
    }

    /// "webgpu" or "webgl2" once started, else "".
    pub fn backend(&self) -> String {
        self.shared.borrow().backend.clone()
    }

    /// Whether a Poisson-disk sampling run is in progress.
    pub fn sampling(&self) -> bool {
        self.shared.borrow().sampling.is_some()
    }

    /// The samples the run in progress has made so far (what its progress bar shows), or
    /// undefined when none runs.
    #[wasm_bindgen(js_name = sampledSoFar)]
    pub fn sampled_so_far(&self) -> Option<f64> {
        self.shared.borrow().sampling.map(|n| n as f64)
    }

    /// Frames shown since the noise was first drawn.
    pub fn frames(&self) -> f64 {
        self.shared.borrow().frames as f64
    }

    /// Times the plane or surface view was drawn (no faster than the GPU finishes them).
    #[wasm_bindgen(js_name = viewDraws)]
    pub fn view_draws(&self) -> f64 {
        self.shared.borrow().view_draws as f64
    }

    /// The scale of the view's resolution the last frame drew at: below 1 while the view changes
    /// (dynamic resolution), 1 at rest and for every `readPixels`.
    #[wasm_bindgen(js_name = renderScale)]
    pub fn render_scale(&self) -> f64 {
        f64::from(self.shared.borrow().render_scale)
    }

    /// The messages the app shows (refused input, failures), newest last.
    pub fn messages(&self) -> js_sys::Array {
        self.shared
            .borrow()
            .messages
            .iter()
            .map(|m| JsValue::from_str(m))
            .collect()
    }

    /// The app's settings as a URL query, for links and embeds.
    pub fn query(&self) -> String {
        self.shared.borrow().state.to_query()
    }

    /// What the panel showed of the background work when it was last drawn (JSON: the mode,
    /// the finished samples and their r, the surface's mesh, triangles, samples and σ), for
    /// tests that the panel keeps up without input.
    #[wasm_bindgen(js_name = panelShows)]
    pub fn panel_shows(&self) -> String {
        self.shared.borrow().panel_shows.clone()
    }

    /// The current view's settings as controls (JSON: an array of {name, label, kind: "range" |
    /// "choice" | "toggle", min, max, step, options, value}): the page's labelled HTML controls
    /// for assistive technology are made from it (app/state/controls_list.rs).
    pub fn controls(&self) -> String {
        serde_json::Value::Array(self.shared.borrow().state.control_list()).to_string()
    }

    /// Loads a .glb or .gltf file's bytes as the surface mesh (the file picker and drops use the
    /// same path); the outcome shows in `get('mesh')` or, if refused, in `messages()`.
    #[wasm_bindgen(js_name = loadMesh)]
    pub fn load_mesh(&self, name: &str, bytes: &[u8]) {
        let mut shared = self.shared.borrow_mut();
        shared.pending_mesh = Some(crate::jobs::mesh::MeshFile::from_bytes(
            name.to_string(),
            bytes.to_vec(),
        ));
        shared.request_repaint();
    }

    /// Loads any file the view takes (the file picker and drops use the same path): a PNG or
    /// JPEG (by its signature or name) is fitted, its table becoming the noise's (progress and
    /// outcome in `panelShows().fit` and `messages()`); anything else loads as the surface mesh.
    #[wasm_bindgen(js_name = loadFile)]
    pub fn load_file(&self, name: &str, bytes: &[u8]) {
        let mut shared = self.shared.borrow_mut();
        shared.take_file(name.to_string(), bytes.to_vec());
        shared.request_repaint();
    }

    /// Stops the app and frees its GPU resources (the module API's `destroy()`).
    pub fn destroy(&self) {
        self.runner.destroy();
    }

    /// Why the GPU device was lost, once it has been (the module API then starts the app again
    /// on the same canvas with `query()`).
    #[wasm_bindgen(js_name = deviceLost)]
    pub fn device_lost(&self) -> Option<String> {
        self.shared
            .borrow()
            .gpu_errors
            .as_ref()
            .and_then(|log| log.lost())
    }

    /// Loses the GPU device on purpose, as a driver reset would (the browser test of the
    /// recovery).
    #[wasm_bindgen(js_name = loseDeviceForTest)]
    pub fn lose_device_for_test(&self) {
        if let Some(mut app) = self.runner.app_mut::<GaborApp>() {
            app.lose_device();
        }
    }

    /// Makes the GPU device report a validation error on purpose (the browser test that errors
    /// reach the messages).
    #[wasm_bindgen(js_name = provokeGpuErrorForTest)]
    pub fn provoke_gpu_error_for_test(&self) {
        if let Some(mut app) = self.runner.app_mut::<GaborApp>() {
            app.provoke_gpu_error();
        }
    }

    /// The model file the surface shows, as {name, bytes}, or undefined for a built-in shape
    /// (the module API loads it again into the instance it starts after a device loss).
    #[wasm_bindgen(js_name = shownFile)]
    pub fn shown_file(&self) -> JsValue {
        let Some(file) = self
            .runner
            .app_mut::<GaborApp>()
            .and_then(|app| app.shown_file().cloned())
        else {
            return JsValue::UNDEFINED;
        };
        let object = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&object, &"name".into(), &file.name.as_str().into());
        let crate::jobs::mesh::MeshSource::Bytes(bytes) = &file.source;
        let bytes = js_sys::Uint8Array::from(bytes.as_slice());
        let _ = js_sys::Reflect::set(&object, &"bytes".into(), &bytes.into());
        object.into()
    }

    #[wasm_bindgen(js_name = panicMessage)]
    pub fn panic_message(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.message())
    }
}

/// Bridson samples in the box [0, x] × [0, y] × [0, z] as x, y, z f32 triples: the same call as
/// the CLI's `sample`, for the tests that hold WASM to native and for the WASM benchmark.
#[wasm_bindgen(js_name = poissonSample)]
pub fn poisson_sample(
    radius: f64,
    candidates: u32,
    strategy: &str,
    x: f64,
    y: f64,
    z: f64,
    seed: u32,
) -> Result<js_sys::Float32Array, JsError> {
    use crate::sampling::{PoissonParams, Strategy, poisson};
    let strategy = Strategy::from_name(strategy)
        .ok_or_else(|| JsError::new("strategy: allowed annulus, sphere, random"))?;
    let params = PoissonParams {
        radius,
        candidates,
        strategy,
        max: [x, y, z],
        seed: u64::from(seed),
        ..PoissonParams::<3>::new(radius)
    };
    let points = poisson::sample(params).map_err(|e| JsError::new(&e.0))?;
    let flat: Vec<f32> = points.iter().flat_map(|p| p.map(|v| v as f32)).collect();
    Ok(js_sys::Float32Array::from(flat.as_slice()))
}

/// Polygonizes the metaballs at `time` and `resolution` (the surface view's per-frame work);
/// returns the triangle count. For the WASM benchmark beside native.
#[wasm_bindgen(js_name = polygonizeMetaballs)]
pub fn polygonize_metaballs(time: f64, resolution: u32) -> Result<usize, JsError> {
    let mesh =
        crate::mesh::metaballs::polygonize(time, resolution, crate::noise::surface::OBJECT_SIZE)
            .map_err(|e| JsError::new(&e.0))?;
    Ok(mesh.triangle_count())
}
