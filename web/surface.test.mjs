// The surface view in the page: the bunny's noise with NaN around it, a glTF replacing the mesh
// and a broken one refused, a table of lobes as the CLI draws it, the metaballs playing and a
// time from a link, and a big model loaded in the worker while hostile files and values are
// refused.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { ROOT, OUT, CLI, serveDemo, openPage, waitReady, readPixels, surfaceDrawn, settledPixels, samePixels } from './harness.mjs';

serveDemo();

// A small figure: every pixel of a surface costs SwiftShader time (a table of three lobes drew
// 640 × 400 in 24 s here), and none of these needs more to show what it asserts.
const SMALL = { width: 320, height: 240 };

test('surface mode: the bunny renders, NaN around it, a glTF replaces the mesh, a broken file is refused', async () => {
  const { context, page, errors } = await openPage('?mode=surface&mesh=bunny', { viewport: SMALL });
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('mode')), 'surface');
    // Wait for the samples, then read the surface's raw values.
    await surfaceDrawn(page);
    const bunny = await readPixels(page);
    const covered = bunny.values.filter(Number.isFinite).length;
    console.log(`bunny: ${covered} of ${bunny.values.length} pixels on the surface`);
    assert.ok(covered > 0.05 * bunny.values.length && covered < 0.8 * bunny.values.length, `${covered}`);
    assert.ok(Number.isNaN(bunny.values[0]), 'the corner shows no surface: NaN');
    const finite = bunny.values.filter(Number.isFinite);
    const spread = Math.max(...finite) - Math.min(...finite);
    assert.ok(spread > 1, `noise on the object (spread ${spread})`);
    await page.screenshot({ path: `${OUT}/surface.png` });

    // A glTF file through loadMesh (the file picker's path) replaces the mesh.
    const duck = readFileSync(`${ROOT}tests/data/gltf/Duck.gltf`);
    await page.evaluate(b64 => {
      const bytes = Uint8Array.from(atob(b64), c => c.charCodeAt(0));
      window.gaborLab.loadMesh('Duck.gltf', bytes);
    }, duck.toString('base64'));
    await page.waitForFunction(() => window.gaborLab.get('mesh') === 'Duck.gltf');
    const duckPixels = await settledPixels(page);
    const duckCovered = duckPixels.values.filter(Number.isFinite).length;
    console.log(`duck: ${duckCovered} pixels on the surface`);
    assert.ok(duckCovered > 1000 && duckCovered !== covered, `${duckCovered}`);

    // A broken file: a message, and the duck stays.
    await page.evaluate(() => window.gaborLab.loadMesh('broken.glb', new Uint8Array([0x67, 0x6c, 0x54, 0x46, 2, 0, 0, 0, 255, 255, 0, 0])));
    await page.waitForFunction(() => document.getElementById('messages').textContent.includes('broken.glb'));
    assert.match(await page.textContent('#messages'), /broken\.glb not loaded: .*the previous mesh stays/);
    assert.equal(await page.evaluate(() => window.gaborLab.get('mesh')), 'Duck.gltf');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

// Issue 19: a table of lobes on a surface, drawn by the lobes' own pipeline, against the CLI's
// lavapipe render of the same state.
test('surface mode: a table of lobes draws every lobe, as the CLI does, with no note', async () => {
  const lobes = '1:0.0625:0.785:0.05;0.6:0.12:-0.6:0.04;0.3:0.09:2.2:0.07';
  const { context, page, errors } = await openPage(`?mode=surface&mesh=icosphere&lobes=${lobes}`, { viewport: { width: 400, height: 300 } });
  try {
    assert.equal(await waitReady(page), 'ready');
    // Every sample made (the view draws those made so far while the worker samples), and drawn.
    await surfaceDrawn(page, 180_000);
    const shown = await settledPixels(page);
    execFileSync(CLI, ['render', '--mode', 'surface', '--mesh', 'icosphere', '--set', `lobes=${lobes}`,
      '--size', `${shown.width}x${shown.height}`, '--raw', `${OUT}/surface-lobes.f32`, '--out', `${OUT}/surface-lobes-cli.png`]);
    const buffer = readFileSync(`${OUT}/surface-lobes.f32`);
    const cli = new Float32Array(buffer.buffer, buffer.byteOffset, buffer.length / 4);
    writeFileSync(`${OUT}/surface-lobes-page.f32`, Buffer.from(Float32Array.from(shown.values).buffer));
    // Where both show the surface (the silhouettes' pixels may differ by rasterizer), the values
    // agree: SwiftShader's exp and cos against lavapipe's, over the same samples. The same
    // samples needed the sampler's radius in the same bits in WASM and natively (libm's exp, not
    // the platform's: with glibc's, 0.6 % of the samples moved by an ulp and their hashed
    // weights changed their kernels whole, a 99th percentile of 0.55 here).
    const diffs = [];
    for (let k = 0; k < cli.length; k++) {
      if (Number.isFinite(cli[k]) && Number.isFinite(shown.values[k])) diffs.push(Math.abs(cli[k] - shown.values[k]));
    }
    diffs.sort((x, y) => x - y);
    let [lo, hi] = [Infinity, -Infinity];
    for (const v of shown.values) if (Number.isFinite(v)) [lo, hi] = [Math.min(lo, v), Math.max(hi, v)];
    const spread = hi - lo;
    const p99 = diffs[Math.floor(0.99 * diffs.length)];
    console.log(`surface lobes, page against CLI: ${diffs.length} pixels on both, median |difference| ${diffs[diffs.length >> 1].toExponential(2)}, 99th percentile ${p99.toExponential(2)}, value spread ${spread.toFixed(2)}`);
    assert.ok(diffs.length > 0.05 * cli.length, `${diffs.length} pixels`);
    assert.ok(spread > 1, `noise on the object (spread ${spread})`);
    assert.ok(p99 < 1e-2 * spread, `99th percentile ${p99} of a spread ${spread}`);
    await page.screenshot({ path: `${OUT}/surface-lobes.png` });
    // Every lobe is drawn: no note that the surface draws only the first.
    assert.ok(!(await page.evaluate(() => window.gaborLab.messages())).some(m => /lobe 1/.test(m)));
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('surface mode: the metaballs play (merging, splitting) at the page\'s frame rate, and a time from the link shows the same frame', async () => {
  const { context, page, errors } = await openPage('?mode=surface&mesh=metaballs&filtering=none', { viewport: SMALL });
  try {
    assert.equal(await waitReady(page), 'ready');
    await surfaceDrawn(page);
    // Playing: the time runs and the frames go on. SwiftShader draws the noised surface in about
    // half a second, so the frame rate here is the software GPU's; what the page adds per frame
    // is the polygonization, timed in this page's own module (the same call the view makes).
    const before = await page.evaluate(() => ({ time: window.gaborLab.get('time'), frames: window.gaborLab.frames(), at: performance.now() }));
    const first = await readPixels(page);
    // Three frames drawn while it plays (however long the machine takes to draw them).
    await page.waitForFunction(f => window.gaborLab.frames() >= f + 3, before.frames, { timeout: 120_000, polling: 100 });
    const after = await page.evaluate(() => ({ time: window.gaborLab.get('time'), frames: window.gaborLab.frames(), at: performance.now() }));
    const second = await readPixels(page);
    const frameMs = (after.at - before.at) / (after.frames - before.frames);
    const polygonizeMs = await page.evaluate(async () => {
      const glue = await import('./web/pkg/gabor_lab.js');
      const times = [];
      for (let k = 1; k <= 9; k++) {
        const start = performance.now();
        glue.polygonizeMetaballs(k / 60, 64);
        times.push(performance.now() - start);
      }
      return times.sort((a, b) => a - b)[4];
    });
    console.log(`metaballs playing: time ${before.time.toFixed(2)} -> ${after.time.toFixed(2)} s; a frame every ${frameMs.toFixed(0)} ms on SwiftShader, of which polygonizing (resolution 64, WASM in this page) takes ${polygonizeMs.toFixed(1)} ms`);
    assert.ok(after.time !== before.time, 'the time runs');
    const changed = first.values.filter((v, k) => !(v === second.values[k] || (Number.isNaN(v) && Number.isNaN(second.values[k])))).length;
    assert.ok(changed > 0.01 * first.values.length, `only ${changed} pixels changed while playing`);
    // Paused at a time from a link: the same frame each time it is asked for.
    await page.evaluate(() => { window.gaborLab.set('play', false); window.gaborLab.set('time', 1.5); });
    const a = await settledPixels(page);
    await page.evaluate(() => window.gaborLab.set('time', 3.5));
    const b = await settledPixels(page);
    await page.evaluate(() => window.gaborLab.set('time', 1.5));
    const c = await settledPixels(page);
    assert.ok(samePixels(a, c), 'time=1.5 shows the same pixels again');
    assert.ok(!samePixels(a, b), 'time=3.5 (merged) differs from time=1.5 (apart)');
    assert.match(await page.evaluate(() => window.gaborLab.query()), /time=1\.5/);
    assert.deepEqual(await page.evaluate(() => window.gaborLab.messages()), []);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a big model loads off the frame (in the worker), and a hostile file or query is refused while the page goes on', async () => {
  // Duck.gltf with its primitive repeated 200 times: 0.85 M triangles to decode.
  const duck = JSON.parse(readFileSync(`${ROOT}tests/data/gltf/Duck.gltf`, 'utf8'));
  duck.meshes[0].primitives = Array(200).fill(duck.meshes[0].primitives[0]);
  const big = Buffer.from(JSON.stringify(duck));
  // Far away, so SwiftShader draws the herd (200 ducks in one place) in little time: while the
  // software GPU is busy, Chromium holds the page's frames back, and the frames are what start
  // and finish a load.
  const query = '?mode=surface&mesh=icosphere&camera=0.6,0.35,20000';
  const longestWhileLoading = async (page) => page.evaluate(async (b64) => {
    // The first surface drawn (the GPU idle again) before the load.
    for (;;) {
      const p = await window.gaborLab.readPixels();
      if (p.values.some(v => Number.isFinite(v))) break;
      await new Promise(r => setTimeout(r, 200));
    }
    const first = window.__longTasks.length;
    const bytes = Uint8Array.from(atob(b64), c => c.charCodeAt(0));
    const started = performance.now();
    const framesBefore = window.gaborLab.frames();
    window.gaborLab.loadMesh('DuckHerd.gltf', bytes);
    while (window.gaborLab.get('mesh') !== 'DuckHerd.gltf') await new Promise(r => setTimeout(r, 20));
    const seconds = (performance.now() - started) / 1000;
    const frames = window.gaborLab.frames() - framesBefore;
    await new Promise(r => setTimeout(r, 300));
    return { seconds, frames, longest: Math.max(0, ...window.__longTasks.slice(first)) };
  }, big.toString('base64'));
  const viewport = { width: 640, height: 480 };
  const inWorker = await openPage(query, { viewport, longTasks: true });
  let inFrame;
  try {
    const { page, errors } = inWorker;
    assert.equal(await waitReady(page), 'ready');
    const worker = await longestWhileLoading(page);
    // The same load in a page without workers: decoded in the frame.
    inFrame = await openPage(query, { viewport, longTasks: true, init: () => { window.Worker = function () { throw new Error('no workers here'); }; } });
    assert.equal(await waitReady(inFrame.page), 'ready');
    const frame = await longestWhileLoading(inFrame.page);
    console.log(`0.85 M triangles: loaded in ${worker.seconds.toFixed(2)} s in the worker over ${worker.frames} frames, longest task ${worker.longest} ms; in the frame (no worker) ${frame.seconds.toFixed(2)} s over ${frame.frames} frames, longest task ${frame.longest} ms`);
    // Decoded in the worker, copied and uploaded 4 ms per frame: the page's frames go on while
    // it comes (the longest tasks are figures, printed above: they follow the machine's load).
    assert.ok(worker.frames >= 2, `${worker.frames} frames while the worker loaded it`);
    // The link's far camera stays (a file loaded under a camera the user gave is not framed):
    // its 200 ducks drawn over each other cover a few pixels.
    assert.equal(await page.evaluate(() => window.gaborLab.get('camera').join()), '0.6,0.35,20000');
    // Hostile files: a sparse accessor of 15 M vertices, a uri outside the folder, garbage; each
    // refused with its reason, and the herd stays.
    const sparse = JSON.stringify({ asset: { version: '2.0' }, scenes: [{ nodes: [0] }], nodes: [{ mesh: 0 }],
      meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }],
      accessors: [{ componentType: 5126, count: 15000000, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 1],
        sparse: { count: 1, indices: { bufferView: 0, componentType: 5125 }, values: { bufferView: 0 } } }],
      buffers: [{ byteLength: 16, uri: 'data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAA==' }],
      bufferViews: [{ buffer: 0, byteLength: 16 }] });
    const outside = JSON.stringify({ asset: { version: '2.0' }, scenes: [{ nodes: [0] }], nodes: [{ mesh: 0 }],
      meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }],
      accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 1] }],
      bufferViews: [{ buffer: 0, byteLength: 36 }], buffers: [{ byteLength: 4096, uri: '../../etc/shadow' }] });
    for (const [name, text, reason] of [['sparse.gltf', sparse, /15000000 vertices, more than the limit/], ['outside.gltf', outside, /not loaded: .*(uri|buffer)/], ['noise.glb', 'glTF\u0002garbage', /not loaded/]]) {
      await page.evaluate(([n, t]) => window.gaborLab.loadMesh(n, new TextEncoder().encode(t)), [name, text]);
      await page.waitForFunction(n => window.gaborLab.messages().some(m => m.includes(n)), name, { timeout: 30_000 })
        .catch(async e => { throw new Error(`${name}: no message; messages ${JSON.stringify(await page.evaluate(() => window.gaborLab.messages()))}`); });
      const message = await page.evaluate(n => window.gaborLab.messages().find(m => m.includes(n)), name);
      console.log(`${name}: ${message}`);
      assert.match(message, reason);
      assert.equal(await page.evaluate(() => window.gaborLab.get('mesh')), 'DuckHerd.gltf');
    }
    // Hostile queries through set(): refused with the allowed values, the state unchanged.
    for (const [name, value] of [['direction', '1e-30,0,0'], ['radius', 'NaN'], ['time', '-5'], ['resolution', 1e9], ['mesh', '../../x']]) {
      const before = await page.evaluate(n => JSON.stringify(window.gaborLab.get(n)), name);
      const refused = await page.evaluate(([n, v]) => { try { window.gaborLab.set(n, v); return null; } catch (e) { return e.message; } }, [name, value]);
      assert.match(refused ?? 'accepted', /allowed/, `${name}=${value}`);
      assert.equal(await page.evaluate(n => JSON.stringify(window.gaborLab.get(n)), name), before);
    }
    assert.ok(await page.evaluate(() => window.gaborLab.frames()) > 0);
    assert.deepEqual(errors, []);
  } finally {
    await inWorker.context.close();
    await inFrame?.context.close();
  }
});
