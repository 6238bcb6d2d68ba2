// The page as course pages embed it: the view gets most of the canvas at every embed size and
// device scale, a drag on a slow GPU draws at a lower resolution and rest brings full resolution
// back, the demo server sends the module compressed (and small), and one module runs six
// independent figures of the course example.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { OUT, CLI, READY_TIMEOUT, serveDemo, openPage, openPath, waitReady, readPixels, viewSize } from './harness.mjs';

const url = serveDemo();

test('dynamic resolution: a drag draws at a lower resolution where frames are slow, rest brings full resolution back, readPixels is always full', async () => {
  // A small figure: every frame drawn at full resolution costs SwiftShader its pixels, and at
  // 480 × 360 a frame still takes far longer than the 1/8 s that keeps the scale at 1.
  const { context, page, errors } = await openPage('?mode=surface&controls=compact', { viewport: { width: 480, height: 360 } });
  try {
    assert.equal(await waitReady(page), 'ready');
    await page.waitForFunction(async () => (await window.gaborLab.readPixels()).values.some(v => Number.isFinite(v) && v !== 0),
      null, { timeout: 120_000, polling: 500 });
    const full = await readPixels(page);
    const dragFor = async (moves) => {
      await page.mouse.move(240, 180);
      await page.mouse.down();
      const start = await page.evaluate(() => ({ frames: window.gaborLab.frames(), at: performance.now() }));
      const scales = [];
      for (let k = 0; k < moves; k++) {
        await page.mouse.move(240 + 150 * Math.sin(k / 10), 180 + 40 * Math.cos(k / 12));
        await page.waitForTimeout(50);
        scales.push(await page.evaluate(() => window.gaborLab.renderScale()));
      }
      // Asked for during the drag, readPixels still gets the whole view at full resolution.
      const during = await readPixels(page);
      const end = await page.evaluate(() => ({ frames: window.gaborLab.frames(), at: performance.now() }));
      await page.mouse.up();
      return { scales, during, fps: (end.frames - start.frames) / ((end.at - start.at) / 1000) };
    };
    const cameraBefore = JSON.stringify(await page.evaluate(() => window.gaborLab.get('camera')));
    const drawsBefore = await page.evaluate(() => window.gaborLab.viewDraws());
    const on = await dragFor(60);
    const lowest = Math.min(...on.scales);
    // The drag moved the camera and the view drew it (draws are paced by the GPU, never more
    // than the frames).
    const cameraAfter = JSON.stringify(await page.evaluate(() => window.gaborLab.get('camera')));
    assert.notEqual(cameraAfter, cameraBefore);
    assert.ok(await page.evaluate(() => window.gaborLab.viewDraws()) > drawsBefore);
    console.log(`dynamic resolution, surface 480x360 on SwiftShader: ${on.fps.toFixed(1)} frames per second during the drag, scales ${[...new Set(on.scales)].join(', ')}`);
    // Where frames were slow the scale came down (only a GPU fast enough for 8 frames a second at
    // full resolution keeps it at 1).
    assert.ok(lowest < 1 || on.fps >= 8, `scale ${lowest} at ${on.fps} frames per second`);
    assert.deepEqual([on.during.width, on.during.height], [full.width, full.height]);
    assert.ok(on.during.values.some(v => Number.isFinite(v)));
    // At rest, full resolution again.
    await page.waitForFunction(() => window.gaborLab.renderScale() === 1, null, { timeout: 120_000, polling: 50 });
    // The setting off: a drag keeps full resolution.
    await page.evaluate(() => window.gaborLab.set('dynamic_resolution', false));
    const off = await dragFor(10);
    assert.ok(off.scales.every(s => s === 1), `${off.scales}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('layout: the noise view gets most of the canvas at every embed size and device scale', async () => {
  const sizes = [[390, 844], [640, 480], [800, 600], [1280, 720], [1920, 1080]];
  for (const scale of [1, 2]) {
    for (const [width, height] of sizes) {
      for (const controls of ['full', 'compact']) {
        // One impulse per kernel: the layout is what is measured, and SwiftShader draws the
        // views (up to 3840 × 2160 pixels) 64 times as fast as with the default 64.
        const query = `?controls=${controls}&impulses=1`;
        const { context, page, errors } = await openPage(query, { viewport: { width, height }, scale });
        try {
          assert.equal(await waitReady(page), 'ready');
          const [w, h] = await viewSize(page);
          const fraction = (w * h) / (width * height * scale * scale);
          console.log(`${width}x${height} at scale ${scale}, controls=${controls}: view ${w}x${h} px, ${(100 * fraction).toFixed(0)} % of the canvas`);
          assert.ok(fraction >= 0.5, `${width}x${height}@${scale} ${controls}: ${fraction}`);
          if (controls === 'compact' || width < 960) assert.ok(fraction >= 0.85, `collapsed: ${fraction}`);
          assert.deepEqual(errors, []);
        } finally {
          await context.close();
        }
      }
    }
  }
});

test('the demo server sends the module compressed, and the page shows its download in bytes', async () => {
  const response = await fetch(`${url('')}web/pkg/gabor_lab_bg.wasm`, { headers: { 'Accept-Encoding': 'gzip' } });
  assert.equal(response.headers.get('content-encoding'), 'gzip');
  const sent = Number(response.headers.get('content-length'));
  const bytes = (await response.arrayBuffer()).byteLength;
  console.log(`demo server: the WASM module is ${bytes} bytes, ${sent} sent gzip-compressed`);
  assert.ok(sent < 0.5 * bytes, `${sent} of ${bytes}`);
  // What a visitor waits for: at most 2.5 MB on the wire (2.44 MB: the text font cut down to the
  // characters the app draws, the spectrum's FFT without rustfft's planner, no function names).
  assert.ok(sent <= 2_500_000, `the module is ${sent} bytes gzipped, over 2.5 MB`);
  // Every text the loading line shows, recorded from before the page's own scripts run.
  const { context, page, errors } = await openPage('', {
    viewport: { width: 800, height: 600 },
    init: () => {
      window.__statusTexts = [];
      document.addEventListener('DOMContentLoaded', () => {
        const text = document.getElementById('status-text');
        new MutationObserver(() => window.__statusTexts.push(text.textContent))
          .observe(text, { childList: true, characterData: true, subtree: true });
      });
    },
  });
  try {
    assert.equal(await waitReady(page), 'ready');
    const texts = await page.evaluate(() => window.__statusTexts);
    const seen = texts.filter(t => /Loading gabor-lab… [0-9.]+( of [0-9.]+)? MB/.test(t)).pop() ?? texts.join(' | ');
    console.log(`loading text: ${seen}`);
    assert.match(seen, /Loading gabor-lab… [0-9.]+/);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('module API: the course example runs six independent instances of one module', async () => {
  const started = Date.now();
  const { context, page, errors } = await openPath('web/course-example.html', { viewport: { width: 1000, height: 900 } });
  try {
    await page.waitForFunction(() => window.labsReady !== undefined);
    const outcome = await page.evaluate(t => Promise.race([
      window.labsReady.then(labs => labs.map(l => l.backend()).join(','), e => `failed: ${e.message}`),
      new Promise(r => setTimeout(() => r('timeout'), t)),
    ]), READY_TIMEOUT);
    console.log(`course example: six figures ready in ${Date.now() - started} ms (${outcome})`);
    assert.equal(outcome, Array(6).fill('webgpu').join(','));
    // Figure 4 shows uv beside setup-free; Figure 5 the same box by both strategies.
    const why = await page.evaluate(async () => {
      const labs = await window.labsReady;
      return [labs[3].get('versus'), labs[3].get('method'), labs[4].get('strategy'), labs[5].get('strategy')];
    });
    assert.deepEqual(why, ['uv', 'setup-free', 'random', 'sphere']);
    await page.screenshot({ path: `${OUT}/course-example.png`, fullPage: true });
    // Figure 1 against the CPU reference at its own size.
    const p = await page.evaluate(async () => {
      const [lab] = await window.labsReady;
      const r = await lab.readPixels();
      return { width: r.width, height: r.height, values: Array.from(r.values) };
    });
    assert.ok(p.width > 600 && p.width < 720 && p.height === 380, `${p.width}x${p.height}`);
    execFileSync(CLI, ['render', '--mode', 'plane', '--backend', 'cpu', '--size', `${p.width}x${p.height}`,
      '--set', 'kernel=isotropic', '--set', 'a=0.03', '--set', 'f0=0.08', '--raw', `${OUT}/cpu-course.f32`]);
    const buffer = readFileSync(`${OUT}/cpu-course.f32`);
    const cpu = new Float32Array(buffer.buffer, buffer.byteOffset, buffer.length / 4);
    let maxDiff = 0;
    for (let k = 0; k < cpu.length; k++) maxDiff = Math.max(maxDiff, Math.abs(cpu[k] - p.values[k]));
    const sigma = Number(execFileSync(CLI, ['render', '--mode', 'plane', '--backend', 'cpu', '--size', '1',
      '--set', 'kernel=isotropic', '--set', 'a=0.03', '--set', 'f0=0.08', '--raw', `${OUT}/sigma.f32`]).toString().match(/"sigma":([0-9.]+)/)[1]);
    console.log(`course figure 1 vs CPU: max |difference| ${maxDiff.toExponential(3)} (3σ = ${(3 * sigma).toFixed(3)})`);
    assert.ok(maxDiff <= 1e-3 * 3 * sigma, `${maxDiff}`);
    // Independent instances: a change in one is not seen by another; on('change') reports it;
    // destroying one leaves the others running.
    const checks = await page.evaluate(async () => {
      const [noise, samples, surface] = await window.labsReady;
      const changes = [];
      noise.on('change', q => changes.push(q));
      noise.set('seed', 7);
      await new Promise(r => setTimeout(r, 300));
      const other = surface.get('seed');
      samples.destroy();
      let refused = '';
      try { samples.set('seed', 1); } catch (e) { refused = e.message; }
      const framesBefore = noise.frames();
      noise.set('a', 0.04);
      await new Promise(r => setTimeout(r, 500));
      const after = await noise.readPixels();
      return { changes, other, refused, framesBefore, framesAfter: noise.frames(), width: after.width,
               surfaceMode: surface.get('mode'), surfaceMesh: surface.get('mesh') };
    });
    console.log(`module API: ${JSON.stringify({ ...checks, changes: checks.changes.length })}`);
    assert.ok(checks.changes.some(q => q.includes('seed=7')), `${checks.changes}`);
    assert.equal(checks.other, 0);
    assert.match(checks.refused, /destroyed/);
    assert.ok(checks.framesAfter > checks.framesBefore);
    assert.equal(checks.width, p.width);
    assert.equal(checks.surfaceMode, 'surface');
    assert.equal(checks.surfaceMesh, 'torus');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
