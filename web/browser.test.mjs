// The page in Debian's headless Chromium, served from localhost: WebGPU (SwiftShader) and the
// WebGL2 fallback, window.gaborLab's API, the URL query, and the pixels the renderer drew held
// to the CPU reference (the CLI's --backend cpu --raw).
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { chromium } from 'playwright-core';
import { ROOT, OUT, COMMON_FLAGS, WEBGPU_FLAGS, READY_TIMEOUT, serveDemo, decoded } from './harness.mjs';

const CLI = `${ROOT}target/debug/gabor-lab`;
// The demo's own server: `url('index.html')`.
const url = serveDemo();

before(() => mkdirSync(OUT, { recursive: true }));

async function openPage(query, flags, { width = 1280, height = 720, scale = 1 } = {}) {
  // A high-density screen: the emulated device scale alone leaves devicePixelContentBoxSize at
  // CSS size in headless Chromium; with the forced scale too the page sees what a real one shows.
  const scaleFlags = scale === 1 ? [] : [`--force-device-scale-factor=${scale}`];
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: [...COMMON_FLAGS, ...flags, ...scaleFlags] });
  const page = await browser.newPage({ viewport: { width, height }, deviceScaleFactor: scale });
  const errors = [];
  page.on('pageerror', e => errors.push(`pageerror: ${e.message}`));
  // Console errors, and wgpu's validation errors whatever level the logger gives them: both are bugs.
  page.on('console', m => {
    if (m.type() === 'error' || /wgpu error|Validation Error/.test(m.text())) errors.push(`console.${m.type()}: ${m.text()}`);
  });
  // Tasks that held the page's thread over 50 ms, from before its scripts run.
  await page.addInitScript(() => {
    window.__longTasks = [];
    new PerformanceObserver(list => {
      for (const e of list.getEntries()) window.__longTasks.push(Math.round(e.duration));
    }).observe({ type: 'longtask', buffered: true });
  });
  await page.goto(`${url('')}index.html${query}`);
  return { browser, page, errors };
}

// The longest task that held the page's thread so far, in ms.
async function longestTask(page) {
  return page.evaluate(() => Math.max(0, ...window.__longTasks));
}

async function waitReady(page) {
  await page.waitForFunction(() => window.gaborLab?.ready !== undefined);
  return page.evaluate(t => Promise.race([
    window.gaborLab.ready.then(() => 'ready', e => `failed: ${e.message}`),
    new Promise(r => setTimeout(() => r('timeout'), t)),
  ]), READY_TIMEOUT);
}

async function readPixels(page) {
  return page.evaluate(async () => {
    const p = await window.gaborLab.readPixels();
    return { width: p.width, height: p.height, values: Array.from(p.values) };
  });
}

// In-place radix-2 FFT of (re, im) with the given stride.
function fft(re, im, n, offset, stride) {
  for (let i = 1, j = 0; i < n; i++) {
    let bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      const a = offset + i * stride, b = offset + j * stride;
      [re[a], re[b]] = [re[b], re[a]];
      [im[a], im[b]] = [im[b], im[a]];
    }
  }
  for (let len = 2; len <= n; len <<= 1) {
    const ang = -2 * Math.PI / len;
    for (let i = 0; i < n; i += len) {
      for (let k = 0; k < len / 2; k++) {
        const wr = Math.cos(ang * k), wi = Math.sin(ang * k);
        const a = offset + (i + k) * stride, b = offset + (i + k + len / 2) * stride;
        const xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
        re[b] = re[a] - xr; im[b] = im[a] - xi;
        re[a] += xr; im[a] += xi;
      }
    }
  }
}

// Power-weighted centroid (cycles per pixel) of the Hann-windowed periodogram of the centred
// n × n crop, over the half-plane facing `dir`.
function spectrumCentroid({ width, height, values }, n, dir) {
  const x0 = (width - n) >> 1, y0 = (height - n) >> 1;
  const re = new Float64Array(n * n), im = new Float64Array(n * n);
  let mean = 0;
  for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) mean += values[(y0 + y) * width + x0 + x];
  mean /= n * n;
  const hann = i => 0.5 - 0.5 * Math.cos(2 * Math.PI * (i + 0.5) / n);
  for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) {
    re[y * n + x] = (values[(y0 + y) * width + x0 + x] - mean) * hann(x) * hann(y);
  }
  for (let y = 0; y < n; y++) fft(re, im, n, y * n, 1);
  for (let x = 0; x < n; x++) fft(re, im, n, x, n);
  let sx = 0, sy = 0, total = 0;
  for (let ky = 0; ky < n; ky++) for (let kx = 0; kx < n; kx++) {
    const fx = (kx < n / 2 ? kx : kx - n) / n, fy = (ky < n / 2 ? ky : ky - n) / n;
    if (fx * dir[0] + fy * dir[1] <= 0) continue;
    const p = re[ky * n + kx] ** 2 + im[ky * n + kx] ** 2;
    sx += fx * p; sy += fy * p; total += p;
  }
  return [sx / total, sy / total];
}

function assertPeakAt(pixels, f0, omega0) {
  const n = 256;
  const dir = [Math.cos(omega0), Math.sin(omega0)];
  const [cx, cy] = spectrumCentroid(pixels, n, dir);
  const error = Math.hypot(cx - f0 * dir[0], cy - f0 * dir[1]) * n;
  console.log(`spectrum centroid (${cx.toFixed(4)}, ${cy.toFixed(4)}) for F0 ${f0}, ω0 ${omega0}: ${error.toFixed(2)} bins off`);
  assert.ok(error < 2, `centroid ${error} bins from F0 (cos ω0, sin ω0)`);
}

test('WebGPU: the page renders, readPixels matches the CPU reference, set() moves the spectrum', async () => {
  const { browser, page, errors } = await openPage('', WEBGPU_FLAGS);
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.backend()), 'webgpu');
    await page.screenshot({ path: `${OUT}/webgpu.png` });

    // The renderer's own target against the CPU reference at the same size and view.
    const pixels = await readPixels(page);
    assert.ok(pixels.width > 256 && pixels.height > 256, `view ${pixels.width}x${pixels.height}`);
    execFileSync(CLI, ['render', '--mode', 'plane', '--backend', 'cpu', '--size', `${pixels.width}x${pixels.height}`,
      '--raw', `${OUT}/cpu.f32`]);
    const buffer = readFileSync(`${OUT}/cpu.f32`);
    const cpu = new Float32Array(buffer.buffer, buffer.byteOffset, buffer.length / 4);
    let maxDiff = 0;
    for (let k = 0; k < cpu.length; k++) maxDiff = Math.max(maxDiff, Math.abs(cpu[k] - pixels.values[k]));
    // SwiftShader's exp and cos are less exact than lavapipe's (though inside WGSL's bounds), so
    // the browser is held to 1e-3 · 3σ; the lavapipe test (tests/gpu_plane.rs) to 1e-4 · 3σ.
    const threeSigma = 3 * 1.33287; // σ of the reference demo with the 5 % cut
    console.log(`browser WebGPU vs CPU reference: max |difference| ${maxDiff.toExponential(3)} over ${cpu.length} pixels`);
    assert.ok(maxDiff <= 1e-3 * threeSigma, `max difference ${maxDiff}`);

    // The impulses made once per frame by a compute pass: the same pixels.
    await page.evaluate(() => window.gaborLab.set('plane_impulses', 'per-frame'));
    const perFrame = await readPixels(page);
    let perFrameDiff = 0;
    for (let k = 0; k < cpu.length; k++) perFrameDiff = Math.max(perFrameDiff, Math.abs(cpu[k] - perFrame.values[k]));
    console.log(`browser WebGPU, impulses per frame, vs CPU reference: max |difference| ${perFrameDiff.toExponential(3)}`);
    assert.ok(perFrameDiff <= 1e-3 * threeSigma, `max difference ${perFrameDiff}`);
    assert.ok(!(await page.evaluate(() => window.gaborLab.messages())).some(m => /plane_impulses/.test(m)));
    await page.evaluate(() => window.gaborLab.set('plane_impulses', 'per-pixel'));

    await page.evaluate(() => window.gaborLab.set('a', 0.02));
    assertPeakAt(await readPixels(page), 0.0625, Math.PI / 4);
    await page.evaluate(() => { window.gaborLab.set('omega0', -1.2); window.gaborLab.set('f0', 0.1); });
    assert.equal(await page.evaluate(() => window.gaborLab.get('omega0')), -1.2);
    assertPeakAt(await readPixels(page), 0.1, -1.2);

    const refused = await page.evaluate(() => {
      try { window.gaborLab.set('a', NaN); return 'accepted'; } catch (e) { return e.message; }
    });
    assert.match(refused, /a: .*allowed: 0\.005 to 1/);
    assert.equal(await page.evaluate(() => window.gaborLab.get('a')), 0.02);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('filtering: zoomed out to 1/16 with compare, the page matches the CPU reference and the filtered half fades', async () => {
  const query = '?zoom=0.0625&kernel=anisotropic&aspect=3&compare=true';
  const { browser, page, errors } = await openPage(query, WEBGPU_FLAGS);
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('filtering')), 'anisotropic');
    assert.equal(await page.evaluate(() => window.gaborLab.get('aspect')), 3);
    const pixels = await readPixels(page);
    execFileSync(CLI, ['render', '--mode', 'plane', '--backend', 'cpu', '--size', `${pixels.width}x${pixels.height}`,
      '--set', 'zoom=0.0625', '--set', 'kernel=anisotropic', '--set', 'aspect=3', '--set', 'compare=true',
      '--raw', `${OUT}/cpu-filtered.f32`]);
    const buffer = readFileSync(`${OUT}/cpu-filtered.f32`);
    const cpu = new Float32Array(buffer.buffer, buffer.byteOffset, buffer.length / 4);
    let maxDiff = 0;
    for (let k = 0; k < cpu.length; k++) maxDiff = Math.max(maxDiff, Math.abs(cpu[k] - pixels.values[k]));
    const threeSigma = 3 * 1.33287;
    console.log(`browser WebGPU vs CPU, zoom 1/16, anisotropic kernel, compare: max |difference| ${maxDiff.toExponential(3)}`);
    assert.ok(maxDiff <= 1e-3 * threeSigma, `max difference ${maxDiff}`);
    // Left half point-sampled (full contrast, aliased), right half filtered (faded toward 0).
    const rms = (from, to) => {
      let sum = 0, n = 0;
      for (let j = 0; j < pixels.height; j++) {
        for (let i = from; i < to; i++) { sum += pixels.values[j * pixels.width + i] ** 2; n++; }
      }
      return Math.sqrt(sum / n);
    };
    const half = Math.floor(pixels.width / 2);
    const [left, right] = [rms(0, half), rms(half, pixels.width)];
    console.log(`zoom 1/16: RMS of the point-sampled half ${left.toFixed(3)}, of the filtered half ${right.toFixed(3)}`);
    assert.ok(right < 0.5 * left, `filtered ${right} vs point-sampled ${left}`);
    await page.screenshot({ path: `${OUT}/compare.png` });
    // The outputs by name, and a value out of range refused with the allowed one.
    await page.evaluate(() => window.gaborLab.set('output', 'phase'));
    assert.equal(await page.evaluate(() => window.gaborLab.get('output')), 'phase');
    const refused = await page.evaluate(() => {
      try { window.gaborLab.set('filter_width', 9); return 'accepted'; } catch (e) { return e.message; }
    });
    assert.match(refused, /filter_width: .*allowed: 0\.1 to 4/);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('the URL query sets the initial state and a bad value shows a message', async () => {
  const { browser, page, errors } = await openPage('?kernel=isotropic&a=0.03&f0=NaN&colormap=viridis', WEBGPU_FLAGS);
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('kernel')), 'isotropic');
    assert.equal(await page.evaluate(() => window.gaborLab.get('a')), 0.03);
    assert.equal(await page.evaluate(() => window.gaborLab.get('f0')), 0.0625);
    await page.waitForFunction(() => document.getElementById('messages').textContent.includes('f0'));
    const shown = await page.textContent('#messages');
    assert.match(shown, /f0: .*allowed: 0 to 0\.5/);
    await page.screenshot({ path: `${OUT}/query.png` });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('without WebGPU the WebGL2 path renders', async () => {
  const { browser, page, errors } = await openPage('', []);
  try {
    assert.equal(await page.evaluate(async () => !!(navigator.gpu && await navigator.gpu.requestAdapter())), false);
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.backend()), 'webgl2');
    // The start does not freeze the page: a glyph missing from the fonts was drawn through a 2D
    // canvas read back per glyph, a 2.6 s task on SwiftShader (tests/ui_glyphs.rs holds the fonts).
    // A figure, not a bound (it follows the machine's load): a glyph missing from the fonts took
    // 2.6 s here once; tests/ui_glyphs.rs holds the fonts to every string instead.
    const longest = await longestTask(page);
    console.log(`WebGL2 start: the longest task held the page for ${longest} ms`);
    const shot = await page.screenshot({ path: `${OUT}/webgl2.png`, clip: { x: 400, y: 100, width: 400, height: 400 } });
    // The noise area is not one flat colour: count distinct grey levels in the PNG's pixels
    // through the page itself (decode via an <img> and a 2D canvas).
    const { data } = await decoded(page, shot);
    const seen = new Set();
    for (let k = 0; k < data.length; k += 4) seen.add(data[k]);
    const levels = seen.size;
    assert.ok(levels > 64, `only ${levels} grey levels in the noise area`);
    // The surface mode on WebGL2: the samples in data textures (no storage buffers there), the
    // same images as on WebGPU (storage buffers) in the same page at the same size, for each
    // method: the setup-free noise on the bunny, then the solid and texture-coordinate noise on
    // the sphere (it has texture coordinates). Point-sampled, so that the two back ends' screen
    // derivatives (coarse or fine) do not enter.
    const steps = [
      { name: 'setup-free', sigma: 1.122, settings: [['filtering', 'none'], ['mode', 'surface']] },
      { name: 'solid', sigma: 1.119, settings: [['mesh', 'icosphere'], ['method', 'solid']] },
      { name: 'uv', sigma: 1.334, settings: [['method', 'uv']] },
    ];
    const surfacesOf = async p => {
      const views = [];
      for (const { settings } of steps) {
        await p.evaluate(s => { for (const [k, v] of s) window.gaborLab.set(k, v); }, settings);
        await p.waitForFunction(async () => {
          const r = await window.gaborLab.readPixels();
          return r.values.some(v => Number.isFinite(v) && v !== 0);
        }, null, { timeout: 120_000, polling: 500 });
        views.push(await readPixels(p));
      }
      return views;
    };
    const surfaces = await surfacesOf(page);
    await page.screenshot({ path: `${OUT}/webgl2-surface.png` });
    const webgpu = await openPage('', WEBGPU_FLAGS);
    let references;
    try {
      assert.equal(await waitReady(webgpu.page), 'ready');
      references = await surfacesOf(webgpu.page);
      assert.deepEqual(webgpu.errors, []);
    } finally {
      await webgpu.browser.close();
    }
    steps.forEach(({ name, sigma }, i) => {
      const [surface, reference] = [surfaces[i], references[i]];
      assert.deepEqual([surface.width, surface.height], [reference.width, reference.height]);
      let covered = 0, maxDiff = 0, sameCoverage = true;
      for (let k = 0; k < surface.values.length; k++) {
        const [a, b] = [surface.values[k], reference.values[k]];
        if (Number.isFinite(a) !== Number.isFinite(b)) sameCoverage = false;
        if (Number.isFinite(a) && Number.isFinite(b)) { covered++; maxDiff = Math.max(maxDiff, Math.abs(a - b)); }
      }
      console.log(`${name} on WebGL2 (data textures) vs WebGPU (storage buffers): ${covered} covered pixels, max |difference| ${maxDiff.toExponential(3)} (${(maxDiff / (3 * sigma)).toExponential(2)} · 3σ)`);
      assert.ok(sameCoverage, `${name}: the same pixels are on the surface`);
      assert.ok(covered > 50_000, `${name}: ${covered} covered pixels`);
      assert.ok(maxDiff <= 1e-3 * 3 * sigma, `${name}: ${maxDiff}`);
    });
    // The methods differ from each other (each step drew its own).
    assert.ok(surfaces[1].values.some((v, k) => Number.isFinite(v) && v !== surfaces[2].values[k]));
    await page.evaluate(() => window.gaborLab.set('mode', 'plane'));
    assert.equal(await page.evaluate(() => window.gaborLab.get('mode')), 'plane');
    // Impulses per frame need a compute pass, which WebGL2 lacks: the page says so (the message
    // strip takes its row under the view) and draws them per pixel: the CPU reference's noise.
    await page.evaluate(() => window.gaborLab.set('plane_impulses', 'per-frame'));
    await page.waitForFunction(() => window.gaborLab.messages().some(m => /plane_impulses=per-frame: .*per pixel: .*WebGL2/.test(m)),
      null, { timeout: 60_000 });
    const fallback = await readPixels(page);
    execFileSync(CLI, ['render', '--mode', 'plane', '--backend', 'cpu', '--size', `${fallback.width}x${fallback.height}`,
      '--set', 'filtering=none', '--raw', `${OUT}/webgl2-plane.f32`]);
    const planeCpu = readFileSync(`${OUT}/webgl2-plane.f32`);
    const planeRef = new Float32Array(planeCpu.buffer, planeCpu.byteOffset, planeCpu.length / 4);
    let planeDiff = 0;
    for (let k = 0; k < planeRef.length; k++) planeDiff = Math.max(planeDiff, Math.abs(planeRef[k] - fallback.values[k]));
    console.log(`WebGL2 plane, per-frame asked, drawn per pixel, vs CPU reference: max |difference| ${planeDiff.toExponential(3)}`);
    assert.ok(planeDiff <= 1e-3 * 3 * 1.33287, `max difference ${planeDiff}`);
    // Several anisotropic lobes on WebGL2 (the lobe table is a uniform array there too), against
    // the CPU reference.
    const lobes = '1:0.0625:0.7853982:0.05:1;0.5:0.12:-0.9:0.05:2;0.25:0.03:2.2:0.08:0.5';
    await page.evaluate(l => {
      window.gaborLab.set('plane_impulses', 'per-pixel');
      window.gaborLab.set('kernel', 'anisotropic');
      window.gaborLab.set('lobes', l);
    }, lobes);
    assert.equal(await page.evaluate(() => window.gaborLab.get('lobes')), lobes);
    await page.waitForFunction(async previous => {
      const r = await window.gaborLab.readPixels();
      return previous.some((v, k) => r.values[k] !== v);
    }, fallback.values.slice(0, 4096), { timeout: 120_000, polling: 1000 });
    const mixed = await readPixels(page);
    execFileSync(CLI, ['render', '--mode', 'plane', '--backend', 'cpu', '--size', `${mixed.width}x${mixed.height}`,
      '--set', 'filtering=none', '--set', 'kernel=anisotropic', '--set', `lobes=${lobes}`, '--raw', `${OUT}/webgl2-lobes.f32`]);
    const lobesCpu = readFileSync(`${OUT}/webgl2-lobes.f32`);
    const lobesRef = new Float32Array(lobesCpu.buffer, lobesCpu.byteOffset, lobesCpu.length / 4);
    let lobesDiff = 0;
    for (let k = 0; k < lobesRef.length; k++) lobesDiff = Math.max(lobesDiff, Math.abs(lobesRef[k] - mixed.values[k]));
    console.log(`WebGL2 plane, three anisotropic lobes, vs CPU reference: max |difference| ${lobesDiff.toExponential(3)}`);
    assert.ok(lobesDiff <= 1e-3 * 3 * 1.33, `max difference ${lobesDiff}`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('samples mode: Bridson runs in the sampler worker, with progress, and the page keeps its frames', async () => {
  const { browser, page, errors } = await openPage('?mode=samples&radius=0.16&box=6', WEBGPU_FLAGS);
  const warnings = [];
  page.on('console', m => { if (m.type() === 'warning') warnings.push(m.text()); });
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('mode')), 'samples');
    assert.deepEqual(await page.evaluate(() => window.gaborLab.get('box')), [6, 6, 6]);
    await page.screenshot({ path: `${OUT}/samples.png` });
    // About 440 000 samples. In the page's frames (8 ms each) SwiftShader's slow frames made
    // 200 000 take 16.7 s against 0.3 s natively; in the worker it takes what the sampler needs.
    // Follow the frames and the progress from set() to the first frame after the run.
    await page.evaluate(() => window.gaborLab.set('radius', 0.07));
    const run = await page.evaluate(() => new Promise(resolve => {
      const start = performance.now();
      let last = start, maxGap = 0, frames = 0, busy = 0;
      const counts = [];
      // The progress is also read between frames: while SwiftShader is busy Chromium may hold
      // the frames back for most of the run (2 frames in 1 s seen once).
      const timer = setInterval(() => {
        if (window.gaborLab.sampling()) counts.push(window.gaborLab.sampledSoFar());
      }, 20);
      const tick = now => {
        maxGap = Math.max(maxGap, now - last);
        busy = now - start;
        if (window.gaborLab.sampling()) {
          frames++;
          counts.push(window.gaborLab.sampledSoFar());
        }
        last = now;
        if (now - start < 30000 && (window.gaborLab.sampling() || now - start < 300)) requestAnimationFrame(tick);
        else {
          clearInterval(timer);
          resolve({ maxGap, frames, busy, counts, done: !window.gaborLab.sampling() });
        }
      };
      requestAnimationFrame(tick);
    }));
    const native = JSON.parse(execFileSync(CLI, ['sample', '--radius', '0.07', '--box', '6,6,6'])
      .toString().trim().split('\n').pop());
    const progress = [...new Set(run.counts)];
    console.log(`sampling ${native.points} samples: ${(run.busy / 1000).toFixed(2)} s in the page (worker), `
      + `${native.seconds.toFixed(2)} s natively (the CLI, same run); ${run.frames} frames meanwhile, `
      + `longest gap ${run.maxGap.toFixed(0)} ms; progress ${progress.length} distinct counts`);
    assert.ok(run.done, 'the run finished');
    assert.ok(native.points > 400000, `${native.points} samples`);
    // The run went to the worker: the page never fell back to sampling in its frames (it says so
    // when it does), and its frames went on meanwhile. The times are figures (printed above,
    // and in web/bench-page.mjs), not bounds: they follow the machine's load.
    assert.ok(!warnings.some(w => /sampling in the page/.test(w)), warnings.join('\n'));
    // The page's progress comes from the worker: it rises during the run, and never past the end.
    assert.ok(progress.length >= 2, `progress seen: ${progress}`);
    assert.ok(progress.every((c, i) => i === 0 || c >= progress[i - 1]), `progress went back: ${progress}`);
    assert.ok(Math.max(...progress) <= native.points);
    // The page stays live: no frame waits on the sampler.
    assert.ok(run.frames >= 2, `only ${run.frames} frames during the run`);
    // A radius that would make a billion samples is refused with a message; the page goes on.
    // The refusal shows within a frame or two; drawing the 438 000 samples on SwiftShader can
    // make a frame take many seconds (once over 30 s in a full run), so the wait is long and
    // the time it took is printed, not bounded.
    const refusedAt = Date.now();
    await page.evaluate(() => window.gaborLab.set('radius', 0.0001));
    await page.waitForFunction(() => document.getElementById('messages').textContent.includes("app's limit"),
      null, { timeout: 180_000 });
    console.log(`the refusal showed ${Date.now() - refusedAt} ms after set()`);
    assert.match(await page.textContent('#messages'), /more than the app's limit of 4000000/);
    assert.equal(await page.evaluate(() => window.gaborLab.sampling()), false);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('samples mode without workers: the page samples in its frames instead, and says nothing is wrong', async () => {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: [...COMMON_FLAGS, ...WEBGPU_FLAGS] });
  try {
    const page = await browser.newPage({ viewport: { width: 800, height: 600 } });
    const errors = [];
    page.on('pageerror', e => errors.push(`pageerror: ${e.message}`));
    const warnings = [];
    page.on('console', m => {
      if (m.type() === 'error') errors.push(`console.error: ${m.text()}`);
      if (m.type() === 'warning') warnings.push(m.text());
    });
    // A page whose Worker cannot start (a strict CSP, an old embed): the run's error sends it
    // back to the page's frames.
    await page.addInitScript(() => { window.Worker = function () { throw new Error('no workers here'); }; });
    await page.goto(`${url('')}index.html?mode=samples&radius=0.3&box=6`);
    assert.equal(await waitReady(page), 'ready');
    await page.waitForFunction(() => !window.gaborLab.sampling(), null, { timeout: 60_000 });
    await page.evaluate(() => window.gaborLab.set('radius', 0.25));
    await page.waitForFunction(() => window.gaborLab.sampling(), null, { timeout: 10_000 }).catch(() => {});
    await page.waitForFunction(() => !window.gaborLab.sampling(), null, { timeout: 60_000 });
    assert.deepEqual(await page.evaluate(() => window.gaborLab.messages()), []);
    assert.ok(warnings.some(w => /sampler worker could not start.*sampling in the page/.test(w)), warnings.join('\n'));
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('surface mode: the bunny renders, NaN around it, a glTF replaces the mesh, a broken file is refused', async () => {
  const { browser, page, errors } = await openPage('?mode=surface&mesh=bunny', WEBGPU_FLAGS);
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('mode')), 'surface');
    // Wait for the samples, then read the surface's raw values.
    await page.waitForFunction(async () => {
      const p = await window.gaborLab.readPixels();
      return p.values.some(v => Number.isFinite(v) && v !== 0);
    }, null, { timeout: 120_000, polling: 500 });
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
    const duck = readFileSync(`${ROOT}../shared/data/gltf/Duck.gltf`);
    await page.evaluate(b64 => {
      const bytes = Uint8Array.from(atob(b64), c => c.charCodeAt(0));
      window.gaborLab.loadMesh('Duck.gltf', bytes);
    }, duck.toString('base64'));
    await page.waitForFunction(() => window.gaborLab.get('mesh') === 'Duck.gltf');
    await page.waitForTimeout(300);
    const duckPixels = await readPixels(page);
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
    await browser.close();
  }
});

// Issue 19: a table of lobes on a surface, drawn by the lobes' own pipeline, against the CLI's
// lavapipe render of the same state.
test('surface mode: a table of lobes draws every lobe, as the CLI does, with no note', async () => {
  const lobes = '1:0.0625:0.785:0.05;0.6:0.12:-0.6:0.04;0.3:0.09:2.2:0.07';
  const { browser, page, errors } = await openPage(`?mode=surface&mesh=icosphere&lobes=${lobes}`, WEBGPU_FLAGS);
  try {
    assert.equal(await waitReady(page), 'ready');
    // Every sample made (the view draws those made so far while the worker samples), and drawn.
    await page.waitForFunction(async () => {
      if (window.gaborLab.sampling()) return false;
      const p = await window.gaborLab.readPixels();
      return p.values.some(v => Number.isFinite(v) && v !== 0);
    }, null, { timeout: 180_000, polling: 500 });
    await page.waitForTimeout(500);
    const shown = await readPixels(page);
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
    await browser.close();
  }
});

// Issue 8: the page as course pages embed it.

test('surface mode: the metaballs play (merging, splitting) at the page\'s frame rate, and a time from the link shows the same frame', async () => {
  const { browser, page, errors } = await openPage('?mode=surface&mesh=metaballs&filtering=none', WEBGPU_FLAGS, { width: 800, height: 600 });
  try {
    assert.equal(await waitReady(page), 'ready');
    await page.waitForFunction(async () => {
      const p = await window.gaborLab.readPixels();
      return p.values.some(v => Number.isFinite(v) && v !== 0);
    }, null, { timeout: 120_000, polling: 500 });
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
    await page.waitForTimeout(300);
    const a = await readPixels(page);
    await page.evaluate(() => window.gaborLab.set('time', 3.5));
    await page.waitForTimeout(300);
    const b = await readPixels(page);
    await page.evaluate(() => window.gaborLab.set('time', 1.5));
    await page.waitForTimeout(300);
    const c = await readPixels(page);
    const same = (x, y) => x.values.every((v, k) => v === y.values[k] || (Number.isNaN(v) && Number.isNaN(y.values[k])));
    assert.ok(same(a, c), 'time=1.5 shows the same pixels again');
    assert.ok(!same(a, b), 'time=3.5 (merged) differs from time=1.5 (apart)');
    assert.match(await page.evaluate(() => window.gaborLab.query()), /time=1\.5/);
    assert.deepEqual(await page.evaluate(() => window.gaborLab.messages()), []);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('a GPU error shows in the messages; a lost device: the page starts the app again with the same settings, file and pixels', async () => {
  // Duck.gltf embeds its buffer (the page has no folder to read one from).
  const duck = JSON.parse(readFileSync(`${ROOT}../shared/data/gltf/Duck.gltf`, 'utf8'));
  const { browser, page, errors } = await openPage('?mode=surface&seed=5&colormap=viridis', WEBGPU_FLAGS, { width: 640, height: 480 });
  try {
    assert.equal(await waitReady(page), 'ready');
    await page.evaluate((text) => window.gaborLab.loadMesh('Duck.gltf', new TextEncoder().encode(text)), JSON.stringify(duck));
    await page.waitForFunction(() => window.gaborLab.get('mesh') === 'Duck.gltf', null, { timeout: 60_000 });
    const drawn = async () => {
      for (;;) {
        const p = await readPixels(page);
        if (p.values.some(v => Number.isFinite(v))) return p;
        await page.waitForTimeout(200);
      }
    };
    const before = await drawn();
    assert.equal(before.height, 480, 'no message strip over the view');
    // The app's own device reports a validation error: it shows, with its cause.
    await page.evaluate(() => window.gaborLab.provokeGpuErrorForTest());
    await page.waitForFunction(() => window.gaborLab.messages().some(m => m.startsWith('GPU error:')), null, { timeout: 30_000 });
    const shown = await page.evaluate(() => window.gaborLab.messages().find(m => m.startsWith('GPU error:')));
    console.log(`provoked: ${shown}`);
    assert.match(shown, /^GPU error: .*(MAP_READ|MapRead)/);
    const query = await page.evaluate(() => window.gaborLab.query());
    const lostAt = errors.length;
    await page.evaluate(() => window.gaborLab.loseDeviceForTest());
    await page.waitForFunction(() => window.gaborLab.restarts() === 1, null, { timeout: 60_000 });
    await page.waitForFunction(() => window.gaborLab.get('mesh') === 'Duck.gltf', null, { timeout: 60_000 });
    const after = await drawn();
    console.log(`device lost and made again: ${after.width}x${after.height}, settings ${await page.evaluate(() => window.gaborLab.query())}`);
    assert.equal(await page.evaluate(() => window.gaborLab.query()), query);
    assert.equal(after.width, before.width);
    assert.equal(after.height, before.height);
    const same = (v, k) => v === before.values[k] || (Number.isNaN(v) && Number.isNaN(before.values[k]));
    const differing = after.values.filter((v, k) => !same(v, k)).length;
    assert.equal(differing, 0, 'the same pixels as before the loss');
    // The provoked error logged itself, as every wgpu error does.
    assert.ok(errors.slice(0, lostAt).every(e => /wgpu error: .*(MAP_READ|MapRead)/.test(e)), JSON.stringify(errors.slice(0, lostAt)));
    assert.ok(lostAt > 0, 'the provoked error was logged');
    // The loss itself is no error (wgpu logs it as a warning): the console holds nothing else.
    assert.deepEqual(errors.slice(lostAt), []);
  } finally {
    await browser.close();
  }
});

test('a lost device where no GPU is left: a notice over the canvas, and its button starts the app again', async () => {
  const { browser, page, errors } = await openPage('?seed=5&colormap=viridis', WEBGPU_FLAGS, { width: 640, height: 480 });
  try {
    assert.equal(await waitReady(page), 'ready');
    const before = await readPixels(page);
    const query = await page.evaluate(() => window.gaborLab.query());
    // The next start finds neither WebGPU nor WebGL2 (as after a GPU process that keeps failing).
    await page.evaluate(() => {
      const gpu = navigator.gpu;
      const getContext = HTMLCanvasElement.prototype.getContext;
      const requestAdapter = gpu.requestAdapter;
      window.__restoreGpu = () => { gpu.requestAdapter = requestAdapter; HTMLCanvasElement.prototype.getContext = getContext; };
      gpu.requestAdapter = async () => null;
      HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
        return kind === 'webgpu' ? getContext.call(this, kind, ...rest) : null;
      };
      window.gaborLab.loseDeviceForTest();
    });
    await page.waitForFunction(() => window.gaborLab.notice() !== null, null, { timeout: 60_000 });
    const notice = await page.evaluate(() => {
      const box = document.querySelector('.gabor-lab-notice').getBoundingClientRect();
      const canvas = document.querySelector('canvas').getBoundingClientRect();
      return { text: window.gaborLab.notice(), box: [box.x, box.y, box.width, box.height], canvas: [canvas.x, canvas.y, canvas.width, canvas.height],
        button: document.querySelector('.gabor-lab-notice button')?.textContent };
    });
    console.log(`no GPU left: "${notice.text}"`);
    assert.match(notice.text, /could not start again/);
    assert.equal(notice.button, 'Start again');
    assert.deepEqual(notice.box, notice.canvas, 'the notice covers the canvas');
    assert.equal(await page.evaluate(() => window.gaborLab.restarts()), 0);
    // The GPU back, the button starts the app again: the same settings and pixels.
    const failedAt = errors.length;
    await page.evaluate(() => window.__restoreGpu());
    await page.click('.gabor-lab-notice button');
    await page.waitForFunction(() => window.gaborLab.restarts() === 1 && window.gaborLab.frames() > 0, null, { timeout: 60_000 });
    assert.equal(await page.evaluate(() => window.gaborLab.notice()), null);
    assert.equal(await page.evaluate(() => document.querySelector('.gabor-lab-notice')), null);
    const after = await readPixels(page);
    assert.equal(await page.evaluate(() => window.gaborLab.query()), query);
    assert.equal(after.width, before.width);
    assert.equal(after.height, before.height);
    assert.ok(after.values.every((v, k) => v === before.values[k]), 'the same pixels as before the loss');
    assert.deepEqual(errors.slice(failedAt), []);
  } finally {
    await browser.close();
  }
});

test('a big model loads off the frame (in the worker), and a hostile file or query is refused while the page goes on', async () => {
  // Duck.gltf with its primitive repeated 200 times: 0.85 M triangles to decode.
  const duck = JSON.parse(readFileSync(`${ROOT}../shared/data/gltf/Duck.gltf`, 'utf8'));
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
  const inWorker = await openPage(query, WEBGPU_FLAGS, { width: 640, height: 480 });
  const inPage = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: [...COMMON_FLAGS, ...WEBGPU_FLAGS] });
  try {
    const { page, errors } = inWorker;
    assert.equal(await waitReady(page), 'ready');
    const worker = await longestWhileLoading(page);
    // The same load in a page without workers: decoded in the frame.
    const other = await inPage.newPage({ viewport: { width: 640, height: 480 } });
    await other.addInitScript(() => {
      window.Worker = function () { throw new Error('no workers here'); };
      window.__longTasks = [];
      new PerformanceObserver(list => { for (const e of list.getEntries()) window.__longTasks.push(Math.round(e.duration)); }).observe({ type: 'longtask', buffered: true });
    });
    await other.goto(`${url('')}index.html${query}`);
    assert.equal(await waitReady(other), 'ready');
    const frame = await longestWhileLoading(other);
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
    await inWorker.browser.close();
    await inPage.close();
  }
});

test('dynamic resolution: a drag draws at a lower resolution where frames are slow, rest brings full resolution back, readPixels is always full', async () => {
  const { browser, page, errors } = await openPage('?mode=surface&controls=compact', WEBGPU_FLAGS, { width: 800, height: 600 });
  try {
    assert.equal(await waitReady(page), 'ready');
    await page.waitForFunction(async () => (await window.gaborLab.readPixels()).values.some(v => Number.isFinite(v) && v !== 0),
      null, { timeout: 120_000, polling: 500 });
    const full = await readPixels(page);
    const dragFor = async (moves) => {
      await page.mouse.move(400, 300);
      await page.mouse.down();
      const start = await page.evaluate(() => ({ frames: window.gaborLab.frames(), at: performance.now() }));
      const scales = [];
      for (let k = 0; k < moves; k++) {
        await page.mouse.move(400 + 150 * Math.sin(k / 10), 300 + 40 * Math.cos(k / 12));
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
    console.log(`dynamic resolution, surface 800x600 on SwiftShader: ${on.fps.toFixed(1)} frames per second during the drag, scales ${[...new Set(on.scales)].join(', ')}`);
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
    await browser.close();
  }
});

test('layout: the noise view gets most of the canvas at every embed size and device scale', async () => {
  const sizes = [[390, 844], [640, 480], [800, 600], [1280, 720], [1920, 1080]];
  for (const scale of [1, 2]) {
    for (const [width, height] of sizes) {
      for (const controls of ['full', 'compact']) {
        const { browser, page, errors } = await openPage(`?controls=${controls}`, WEBGPU_FLAGS, { width, height, scale });
        try {
          assert.equal(await waitReady(page), 'ready');
          const p = await readPixels(page);
          const fraction = (p.width * p.height) / (width * height * scale * scale);
          console.log(`${width}x${height} at scale ${scale}, controls=${controls}: view ${p.width}x${p.height} px, ${(100 * fraction).toFixed(0)} % of the canvas`);
          assert.ok(fraction >= 0.5, `${width}x${height}@${scale} ${controls}: ${fraction}`);
          if (controls === 'compact' || width < 960) assert.ok(fraction >= 0.85, `collapsed: ${fraction}`);
          assert.deepEqual(errors, []);
        } finally {
          await browser.close();
        }
      }
    }
  }
});

test('zoom is per CSS pixel: at device scale 2 the view is the CLI image at twice the zoom', async () => {
  const { browser, page, errors } = await openPage('?zoom=0.5&controls=compact&spectrum=false', WEBGPU_FLAGS, { width: 400, height: 300, scale: 2 });
  try {
    assert.equal(await waitReady(page), 'ready');
    const p = await readPixels(page);
    execFileSync(CLI, ['render', '--mode', 'plane', '--backend', 'cpu', '--size', `${p.width}x${p.height}`,
      '--set', 'zoom=1', '--raw', `${OUT}/cpu-scale2.f32`]);
    const buffer = readFileSync(`${OUT}/cpu-scale2.f32`);
    const cpu = new Float32Array(buffer.buffer, buffer.byteOffset, buffer.length / 4);
    let maxDiff = 0;
    for (let k = 0; k < cpu.length; k++) maxDiff = Math.max(maxDiff, Math.abs(cpu[k] - p.values[k]));
    console.log(`device scale 2, zoom 0.5: ${p.width}x${p.height} px, max |page - CLI at zoom 1| ${maxDiff.toExponential(3)}`);
    assert.equal(p.width, 800);
    assert.ok(maxDiff <= 1e-3 * 3 * 1.33287, `${maxDiff}`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('ready settles and readPixels answers in a mode that cannot draw and with a refused value', async () => {
  // A surface whose samples are refused (a = 1 with 256 impulses per kernel would take billions):
  // ready resolves, no spinner, the reason is shown, and readPixels rejects with a reason.
  {
    const { browser, page, errors } = await openPage('?mode=surface&a=1&impulses=256', WEBGPU_FLAGS);
    try {
      const started = Date.now();
      assert.equal(await waitReady(page), 'ready');
      console.log(`surface with refused samples: ready in ${Date.now() - started} ms`);
      assert.equal(await page.evaluate(() => document.getElementById('status').className), 'hidden');
      await page.waitForFunction(() => window.gaborLab.messages().some(m => m.includes('Sampling refused')));
      const answer = await page.evaluate(() => window.gaborLab.readPixels().then(() => 'resolved', e => e.message));
      assert.match(answer, /nothing to show/);
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  }
  // A radius that would make billions of samples: refused with a message, the page is ready,
  // readPixels in the samples mode says why it has nothing to read, and the slider left the
  // value alone.
  {
    const { browser, page, errors } = await openPage('?mode=samples&radius=0.00001&candidates=500', WEBGPU_FLAGS);
    try {
      assert.equal(await waitReady(page), 'ready');
      await page.waitForFunction(() => window.gaborLab.messages().some(m => /refused|budget|samples/i.test(m)));
      // Values beyond the sliders' ranges but allowed stay as given (the sliders never change a
      // value they did not edit).
      assert.equal(await page.evaluate(() => window.gaborLab.get('radius')), 0.00001);
      assert.equal(await page.evaluate(() => window.gaborLab.get('candidates')), 500);
      const answer = await page.evaluate(() => window.gaborLab.readPixels().then(() => 'resolved', e => e.message));
      assert.match(answer, /samples view has none/);
      const messages = await page.evaluate(() => window.gaborLab.messages());
      assert.equal(new Set(messages).size, messages.length, `a message shown twice: ${messages}`);
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  }
});

test('share links: the address bar follows the state, a reload shows the same pixels, every name round-trips', async () => {
  const { browser, page, errors } = await openPage('?controls=compact', WEBGPU_FLAGS, { width: 640, height: 480 });
  try {
    assert.equal(await waitReady(page), 'ready');
    await page.evaluate(() => { window.gaborLab.set('a', 0.03); window.gaborLab.set('kernel', 'isotropic'); window.gaborLab.set('pan_x', 1234.5); });
    await page.waitForFunction(() => window.location.search.includes('a=0.03') && window.location.search.includes('pan_x=1234.5'));
    const search = await page.evaluate(() => window.location.search);
    assert.equal(search, `?${await page.evaluate(() => window.gaborLab.query())}`);
    const before = await readPixels(page);
    await page.reload();
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('kernel')), 'isotropic');
    const after = await readPixels(page);
    assert.deepEqual([after.width, after.height], [before.width, before.height]);
    assert.ok(after.values.every((v, k) => v === before.values[k]), 'the reloaded view differs');
    // Every name: set(name, get(name)) changes nothing (the names from the unknown-name message).
    const known = await page.evaluate(() => {
      try { window.gaborLab.set('no_such_name', 1); return ''; } catch (e) { return e.message; }
    });
    const names = known.split('known: ')[1].split(', ');
    assert.ok(names.length >= 25, `${names.length} names: ${names}`);
    const failures = await page.evaluate(names => {
      const out = [];
      const query = window.gaborLab.query();
      for (const name of names) {
        try { window.gaborLab.set(name, window.gaborLab.get(name)); } catch (e) { out.push(`${name}: ${e.message}`); }
      }
      if (window.gaborLab.query() !== query) out.push(`query changed: ${query} -> ${window.gaborLab.query()}`);
      return out;
    }, names);
    assert.deepEqual(failures, []);
    // Scroll to zoom, then double-click to reset: nothing keeps moving after the reset.
    await page.mouse.move(320, 240);
    await page.mouse.wheel(0, -300);
    await page.waitForTimeout(200);
    assert.notEqual(await page.evaluate(() => window.gaborLab.get('zoom')), 1);
    await page.mouse.dblclick(320, 240);
    await page.waitForTimeout(600);
    assert.deepEqual(await page.evaluate(() => [window.gaborLab.get('zoom'), window.gaborLab.get('pan_x'), window.gaborLab.get('pan_y')]), [1, 0, 0]);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('the demo server sends the module compressed, and the page shows its download in bytes', async () => {
  const response = await fetch(`${url('')}web/pkg/gabor_lab_bg.wasm`, { headers: { 'Accept-Encoding': 'gzip' } });
  assert.equal(response.headers.get('content-encoding'), 'gzip');
  const sent = Number(response.headers.get('content-length'));
  const bytes = (await response.arrayBuffer()).byteLength;
  console.log(`demo server: the WASM module is ${bytes} bytes, ${sent} sent gzip-compressed`);
  assert.ok(sent < 0.5 * bytes, `${sent} of ${bytes}`);
  // What a visitor waits for: under 2.75 MB on the wire (web/build.sh's size-optimized build;
  // a WASM_OPT=0 build is larger). It was 2.5 MB until the page fitted photographs itself: the
  // PNG and JPEG decoders and the fit added about 130 kB gzipped.
  assert.ok(sent < 2_750_000, `the module is ${sent} bytes gzipped, over 2.75 MB`);
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: [...COMMON_FLAGS, ...WEBGPU_FLAGS] });
  const page = await browser.newPage({ viewport: { width: 800, height: 600 } });
  const errors = [];
  page.on('pageerror', e => errors.push(`pageerror: ${e.message}`));
  // Every text the loading line shows, recorded from before the page's own scripts run.
  await page.addInitScript(() => {
    window.__statusTexts = [];
    document.addEventListener('DOMContentLoaded', () => {
      const text = document.getElementById('status-text');
      new MutationObserver(() => window.__statusTexts.push(text.textContent))
        .observe(text, { childList: true, characterData: true, subtree: true });
    });
  });
  await page.goto(`${url('')}index.html`);
  try {
    assert.equal(await waitReady(page), 'ready');
    const texts = await page.evaluate(() => window.__statusTexts);
    const seen = texts.filter(t => /Loading gabor-lab… [0-9.]+( of [0-9.]+)? MB/.test(t)).pop() ?? texts.join(' | ');
    console.log(`loading text: ${seen}`);
    assert.match(seen, /Loading gabor-lab… [0-9.]+/);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('module API: the course example runs six independent instances of one module', async () => {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: [...COMMON_FLAGS, ...WEBGPU_FLAGS] });
  const page = await browser.newPage({ viewport: { width: 1000, height: 900 } });
  const errors = [];
  page.on('pageerror', e => errors.push(`pageerror: ${e.message}`));
  page.on('console', m => {
    if (m.type() === 'error' || /wgpu error|Validation Error/.test(m.text())) errors.push(`console.${m.type()}: ${m.text()}`);
  });
  try {
    const started = Date.now();
    await page.goto(`${url('')}web/course-example.html`);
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
    await browser.close();
  }
});
