// gabor-lab as a module: `const lab = await start(canvasOrSelector, { query, controls })` starts
// one instance on a canvas; several instances on one page share one WASM module and stay
// independent. index.html is itself a page built on it. The API itself is WebHandle in
// src/web.rs; this file adds the page-side parts: the module's one-time loading (with progress),
// `ready`, `on('change')` and `destroy()`, the figure's gestures in a scrolling page
// (web/gestures.js) and labelled HTML controls for assistive technology (web/accessible-controls.js).

import { gateGestures } from './gestures.js';
import { accessibleControls } from './accessible-controls.js';

const PKG = new URL('./pkg/', import.meta.url);
// More losses of the GPU device than this within a minute stop the automatic restarts.
const MAX_LOSSES_PER_MINUTE = 3;
let loading = null;

// Fetches the WASM module, reporting (loaded, total) bytes; total is 0 when unknown (a
// compressed response says only its compressed length).
async function fetchWasm(url, onProgress) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  const encoded = response.headers.get('Content-Encoding');
  const total = encoded ? 0 : Number(response.headers.get('Content-Length')) || 0;
  const reader = response.body.getReader();
  const chunks = [];
  let loaded = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    chunks.push(value);
    loaded += value.length;
    onProgress?.(loaded, total);
  }
  const bytes = new Uint8Array(loaded);
  let offset = 0;
  for (const c of chunks) { bytes.set(c, offset); offset += c.length; }
  return bytes;
}

// The worker (sampler-worker.js), shared by every instance: started on the first job. Returns
// the `run(kind, request, onProgress, onDone, onError) -> cancel` that src/web_worker.rs calls
// (kind 'sample': a sampling run; 'mesh': a model file's {bytes, orientation}; 'fit': a
// photograph's {name, bytes, base}). If the worker cannot start or
// breaks, every job in it gets onError({unavailable}), and the app does the work in the page.
function samplerWorker(glueUrl, module) {
  let worker = null;
  let broken = null;
  let nextId = 1;
  const jobs = new Map();
  const failAll = (error) => {
    broken = error;
    for (const job of jobs.values()) job.onError({ unavailable: error });
    jobs.clear();
    worker?.terminate();
  };
  const started = () => {
    if (worker || broken) return;
    try {
      worker = new Worker(new URL('./sampler-worker.js', import.meta.url), { type: 'module' });
    } catch (e) {
      failAll(`the sampler worker could not start (${e})`);
      return;
    }
    worker.onerror = (e) => failAll(`the sampler worker stopped (${e.message ?? e})`);
    worker.onmessage = ({ data }) => {
      if (data.type === 'failed') { failAll(`the sampler worker could not load the module (${data.error})`); return; }
      const job = jobs.get(data.id);
      if (!job) return;
      if (data.type === 'progress') job.onProgress(data.count);
      else if (data.type === 'done') { jobs.delete(data.id); job.onDone(data.result); }
      else if (data.type === 'error') { jobs.delete(data.id); job.onError(data.error); }
    };
    worker.postMessage({ type: 'init', glue: glueUrl, module });
  };
  return (kind, request, onProgress, onDone, onError) => {
    started();
    if (broken) { onError({ unavailable: broken }); return () => {}; }
    const id = nextId++;
    jobs.set(id, { onProgress, onDone, onError });
    // A model file's bytes are moved, not copied (the page made them for this job).
    const moved = request?.bytes instanceof Uint8Array ? [request.bytes.buffer] : [];
    worker.postMessage({ type: 'run', id, kind, request }, moved);
    return () => { if (jobs.delete(id)) worker.postMessage({ type: 'cancel', id }); };
  };
}

// The smallest module using 128-bit SIMD (i8x16.popcnt of an i8x16.splat of 0),
// the probe wasm-feature-detect uses: .cargo/config.toml builds with +simd128.
const SIMD_PROBE = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0,
  10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11]);

// The module, loaded and compiled once for every instance on the page (and the sampler worker).
function loadModule(onProgress) {
  loading ??= (async () => {
    const glueUrl = new URL('gabor_lab.js', PKG).href;
    const glue = await import(glueUrl);
    const bytes = await fetchWasm(new URL('gabor_lab_bg.wasm', PKG).href, onProgress);
    const module = await WebAssembly.compile(bytes);
    await glue.default({ module_or_path: module });
    glue.useSamplerWorker(samplerWorker(glueUrl, module));
    return glue;
  })();
  return loading;
}

/**
 * Starts gabor-lab on a canvas (an element or a CSS selector).
 * options.query: the starting settings, as a URL query ('kernel=isotropic&a=0.03');
 * options.controls: 'full' | 'compact' | 'none' (overrides the query's);
 * options.onProgress(loaded, total): the module's download, in bytes (first instance only).
 * options.gestures: 'always' | 'activate'. 'always': the wheel and drags over the canvas are the
 *   figure's (zoom, pan, orbit). 'activate': as embedded maps do, the canvas lets the wheel and
 *   one-finger drags scroll the page until a click or tap on it (or keyboard focus) activates it
 *   (a subtle outline then); a click or tap elsewhere, Escape or the canvas losing focus gives
 *   them back to the page. Ctrl+wheel and a two-finger pinch are always the figure's; a wheel
 *   over an inactive figure shows a hint for a moment. Default: 'always' where the canvas covers
 *   the whole viewport (a full-page app such as index.html), else 'activate'. `lab.active()`
 *   says whether the figure takes the gestures now.
 * options.accessible (default true): a visually hidden form beside the canvas, shown when a
 *   control in it has keyboard focus, with one labelled HTML control (slider, select, checkbox)
 *   per setting of the current mode, following the app's state: egui's widgets are not in the
 *   browser's accessibility tree. Made with controls=none too. `lab.controls()` is its list.
 * Resolves once the app runs; `lab.ready` resolves after its first frame and rejects if it stops.
 */
export async function start(canvasOrSelector, { query = '', controls, onProgress, gestures, accessible = true } = {}) {
  const canvas = typeof canvasOrSelector === 'string'
    ? document.querySelector(canvasOrSelector) : canvasOrSelector;
  if (!(canvas instanceof HTMLCanvasElement)) throw new Error(`gabor-lab: ${canvasOrSelector} is not a canvas`);
  if (!WebAssembly.validate(SIMD_PROBE)) {
    throw new Error('this browser does not run WebAssembly SIMD, which gabor-lab is built with: '
      + 'it needs Chrome or Edge 91, Firefox 89 or Safari 16.4 or later.');
  }
  let glue;
  try {
    glue = await loadModule(onProgress);
  } catch (e) {
    throw new Error(`the app's code could not be loaded (${e}). Build it with web/build.sh.`);
  }
  const params = new URLSearchParams(String(query).replace(/^\?/, ''));
  if (controls) params.set('controls', controls);
  let handle = new glue.WebHandle(params.toString());
  try {
    await handle.start(canvas);
  } catch (e) {
    handle.free?.();
    throw new Error(`this browser offers neither WebGPU nor WebGL2 to gabor-lab (${e}).`);
  }
  // eframe's hidden text input, put right after the canvas by each start.
  const textAgent = () => (canvas.nextElementSibling?.tagName === 'INPUT' ? canvas.nextElementSibling : null);
  const gate = gateGestures(canvas, { mode: gestures, textAgent: textAgent() });

  let markReady, markFailed;
  const ready = new Promise((resolve, reject) => { markReady = resolve; markFailed = reject; });
  ready.catch(() => {}); // callers may await it or not
  const listeners = { change: new Set() };
  let lastQuery = handle.query();
  let destroyed = false;
  let started = false; // drew its first frame
  // A lost GPU device (a driver reset, the GPU process gone): a new instance on the same canvas
  // with the same settings and model file, its own device and every GPU resource made again.
  // Where that fails, or the device was lost more than MAX_LOSSES_PER_MINUTE times, a notice over
  // the canvas says so with a button that tries again (no page reload).
  let restarts = 0;
  let restarting = false;
  const losses = [];
  let notice = null;
  let retry = null;
  const showNotice = (text, onRetry) => {
    notice?.remove();
    notice = document.createElement('div');
    notice.className = 'gabor-lab-notice';
    notice.setAttribute('role', 'alert');
    Object.assign(notice.style, {
      position: 'absolute', left: `${canvas.offsetLeft}px`, top: `${canvas.offsetTop}px`,
      width: `${canvas.offsetWidth}px`, height: `${canvas.offsetHeight}px`, boxSizing: 'border-box',
      display: 'flex', flexDirection: 'column', alignItems: 'center', justifyContent: 'center', gap: '12px',
      padding: '16px', background: '#1b1b1b', color: '#eee', font: '15px sans-serif', textAlign: 'center',
    });
    const message = document.createElement('p');
    message.textContent = text;
    const button = document.createElement('button');
    button.textContent = 'Start again';
    button.onclick = onRetry;
    notice.append(message, button);
    canvas.insertAdjacentElement('afterend', notice);
  };
  const startAgain = async (settings, file) => {
    restarting = true;
    notice?.remove();
    notice = null;
    handle.destroy();
    handle = new glue.WebHandle(settings);
    try {
      await handle.start(canvas);
      gate.setTextAgent(textAgent());
      started = false;
      if (file) handle.loadMesh(file.name, file.bytes);
      restarts += 1;
      retry = null;
    } catch (e) {
      retry = () => startAgain(settings, file);
      showNotice(`The GPU device was lost and gabor-lab could not start again: ${e?.message ?? e}`, retry);
    }
    restarting = false;
  };
  const restart = () => {
    // The model file shown is loaded again; its name is no built-in shape, so not in the query.
    const file = handle.shownFile();
    const settings = new URLSearchParams(handle.query());
    if (file) settings.delete('mesh');
    const now = performance.now();
    losses.push(now);
    while (now - losses[0] > 60_000) losses.shift();
    if (losses.length > MAX_LOSSES_PER_MINUTE) {
      restarting = true;
      retry = () => { losses.length = 0; startAgain(settings.toString(), file); };
      showNotice(`The GPU device was lost ${losses.length} times within a minute (${handle.deviceLost()}).`, retry);
      return;
    }
    startAgain(settings.toString(), file);
  };
  const watch = setInterval(() => {
    if (restarting || destroyed || retry) return;
    if (handle.deviceLost()) {
      restart();
      return;
    }
    const panic = handle.panicMessage();
    if (panic) {
      clearInterval(watch);
      markFailed(new Error(panic));
      return;
    }
    if (handle.frames() > 0 && !started) {
      started = true;
      gate.releaseFocus();
      markReady();
    }
    const now = handle.query();
    if (now !== lastQuery) {
      lastQuery = now;
      for (const f of listeners.change) f(now);
    }
  }, 50);

  const alive = () => { if (destroyed) throw new Error('gabor-lab: this instance was destroyed'); };
  const controlList = () => {
    alive();
    if (typeof handle.controls !== 'function') {
      throw new Error('gabor-lab: this build of the module has no controls(); build it again with web/build.sh');
    }
    return JSON.parse(handle.controls());
  };
  const on = (event, callback) => {
    if (!listeners[event]) throw new Error(`gabor-lab: no event '${event}'; there is 'change'`);
    listeners[event].add(callback);
    return () => listeners[event].delete(callback);
  };
  let form = null;
  if (accessible && typeof handle.controls === 'function') {
    form = accessibleControls(canvas, { controls: controlList, set: (name, value) => handle.set(name, value), on },
      textAgent() ?? canvas);
  } else if (accessible) {
    console.warn('gabor-lab: this build of the module has no controls(): no accessible controls');
  }
  return {
    ready,
    set: (name, value) => { alive(); handle.set(name, value); },
    get: (name) => { alive(); return handle.get(name); },
    readPixels: () => (destroyed ? Promise.reject(new Error('gabor-lab: this instance was destroyed')) : handle.readPixels()),
    backend: () => handle.backend(),
    sampling: () => handle.sampling(),
    sampledSoFar: () => handle.sampledSoFar(),
    frames: () => handle.frames(),
    /** What the panel showed of the work done off the frame when last drawn (JSON text). */
    panelShows: () => handle.panelShows(),
    /** Times the plane or surface view was drawn (no faster than the GPU finishes them). */
    viewDraws: () => handle.viewDraws(),
    /** The scale of the view's resolution the last frame drew at (below 1 while it changes). */
    renderScale: () => handle.renderScale(),
    messages: () => handle.messages(),
    query: () => handle.query(),
    panicMessage: () => handle.panicMessage(),
    /** How many times the instance was started again after losing its GPU device. */
    restarts: () => restarts,
    /** The notice over the canvas when the app could not start again by itself, else null. */
    notice: () => notice?.querySelector('p').textContent ?? null,
    /** Loses the GPU device on purpose (tests of the recovery). */
    loseDeviceForTest: () => handle.loseDeviceForTest(),
    /** Makes the GPU device report a validation error on purpose (tests of the messages). */
    provokeGpuErrorForTest: () => handle.provokeGpuErrorForTest(),
    // The surface mesh from bytes (.glb, or .gltf with embedded buffers): the same path as the
    // file picker and a drop on the view.
    loadMesh: (name, bytes) => { alive(); handle.loadMesh(name, bytes); },
    // Any file the view takes, by its signature or name: a PNG or JPEG is fitted (noise by
    // example, in the worker), anything else loads as the surface mesh.
    loadFile: (name, bytes) => { alive(); handle.loadFile(name, bytes); },
    /** on('change', callback): callback(query) after each change of the settings. */
    on,
    /** Whether the figure takes the wheel and drags now (see options.gestures). */
    active: () => gate.active(),
    /** The settings of the current mode as controls: [{name, label, kind: 'range' | 'choice' |
     * 'toggle', min, max, step, options, value}] (the accessible form is made from it). */
    controls: controlList,
    /** Stops the instance and frees its GPU resources; its canvas stays in the page. */
    destroy: () => {
      if (destroyed) return;
      destroyed = true;
      clearInterval(watch);
      notice?.remove();
      gate.destroy();
      form?.destroy();
      handle.destroy();
      markFailed(new Error('gabor-lab: destroyed'));
    },
  };
}
