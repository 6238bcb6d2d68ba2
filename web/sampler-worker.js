// The page's work off its thread: a second instance of the same WASM module (the page sends its
// compiled WebAssembly.Module, so nothing is downloaded or compiled twice). Runs one job at a
// time. A sampling run ('sample') goes in slices of SLICE_SECONDS with a yield between them, so a
// cancellation (the next setting) is heard within a slice; its samples go back as one
// transferred Float64Array of x, y, z triples. A model file ('mesh': {bytes, orientation}) is
// decoded and prepared (validated, scaled, its line field) at once and goes back as transferred
// typed arrays, which the page copies in slices. A photograph's fit ('fit': {name, bytes, base})
// goes a step at a time (decoding, the Welch spectrum, one lattice each) with a yield between
// them; its outcome goes back as JSON text, which the page checks.
//
// Messages in:  {type: 'init', glue, module} | {type: 'run', id, kind, request}
//               | {type: 'cancel', id}
// Messages out: {type: 'ready'} | {type: 'failed', error} | {type: 'progress', id, count}
//               | {type: 'done', id, result} | {type: 'error', id, error}

const SLICE_SECONDS = 0.05;
let glue = null;
const queue = [];
const cancelled = new Set();
let draining = false;

// A zero-delay yield (setTimeout would wait at least 4 ms once nested).
const yieldToMessages = () => new Promise((resolve) => {
  const channel = new MessageChannel();
  channel.port1.onmessage = resolve;
  channel.port2.postMessage(0);
});

async function drain() {
  if (draining || !glue) return;
  draining = true;
  while (queue.length > 0) {
    const { id, kind, request } = queue.shift();
    if (cancelled.delete(id)) continue;
    if (kind === 'mesh') {
      try {
        const mesh = glue.loadMeshInWorker(request.bytes, request.orientation);
        const buffers = [mesh.positions, mesh.normals, mesh.tangents, mesh.uvs, mesh.indices, mesh.guides]
          .map(a => a.buffer);
        if (!cancelled.delete(id)) self.postMessage({ type: 'done', id, result: mesh }, buffers);
      } catch (e) {
        self.postMessage({ type: 'error', id, error: String(e?.message ?? e) });
      }
      continue;
    }
    if (kind === 'fit') {
      let fit = null;
      try {
        fit = new glue.FitInWorker(request.name, request.bytes, request.base);
        while (!fit.step()) {
          self.postMessage({ type: 'progress', id, count: fit.stepsDone() });
          await yieldToMessages();
          if (cancelled.has(id)) break;
        }
        if (!cancelled.delete(id)) self.postMessage({ type: 'done', id, result: fit.outcome() });
      } catch (e) {
        self.postMessage({ type: 'error', id, error: String(e?.message ?? e) });
      } finally {
        fit?.free();
      }
      continue;
    }
    let task = null;
    try {
      task = new glue.SamplerTask(request);
      while (!task.step(SLICE_SECONDS)) {
        self.postMessage({ type: 'progress', id, count: task.count() });
        await yieldToMessages();
        if (cancelled.has(id)) break;
      }
      if (!cancelled.delete(id)) {
        const points = task.points();
        self.postMessage({ type: 'done', id, result: points }, [points.buffer]);
      }
    } catch (e) {
      self.postMessage({ type: 'error', id, error: String(e?.message ?? e) });
    } finally {
      task?.free();
    }
  }
  draining = false;
}

self.onmessage = async ({ data }) => {
  if (data.type === 'init') {
    try {
      glue = await import(data.glue);
      await glue.default({ module_or_path: data.module });
      self.postMessage({ type: 'ready' });
    } catch (e) {
      self.postMessage({ type: 'failed', error: String(e?.message ?? e) });
      return;
    }
    drain();
  } else if (data.type === 'run') {
    queue.push(data);
    drain();
  } else if (data.type === 'cancel') {
    cancelled.add(data.id);
  }
};
