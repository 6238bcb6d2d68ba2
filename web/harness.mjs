// What the page tests share: the demo's own server (gzip-compressed, as users get it), Debian's
// headless Chromium with SwiftShader (WebGPU, or WebGL2 with `flags: []`), pages whose console
// errors and wgpu validation errors are collected (both are bugs), `ready`, the renderer's own
// pixels, the CLI's CPU reference to hold them to, and screenshots decoded by the page itself.
//
// One browser per set of flags for a test file (a launch costs a second or two and starts a GPU
// process), and a fresh context for each test (its own storage, cache, viewport and pages).
import { before, after } from 'node:test';
import { spawn, execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync } from 'node:fs';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

export const ROOT = new URL('..', import.meta.url).pathname;
export const OUT = `${ROOT}target/browser-test`;
export const CLI = `${ROOT}target/debug/gabor-lab`;
export const COMMON_FLAGS = ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--disable-quic', '--no-first-run', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'];
export const WEBGPU_FLAGS = ['--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader',
  '--use-webgpu-adapter=swiftshader'];
export const READY_TIMEOUT = 180_000;
// σ of the reference demo's noise with the 5 % cut: images are held to the CPU within 1e-3 · 3σ
// (SwiftShader's exp and cos are less exact than lavapipe's, though inside WGSL's bounds; the
// lavapipe tests hold 1e-4 · 3σ).
export const REFERENCE_SIGMA = 1.33287;

mkdirSync(OUT, { recursive: true });

let baseUrl;

/** Starts web/serve.py on a free port (the pages opened go there); resolves with its stop. */
export async function startServer() {
  const server = spawn('python3', ['-u', 'web/serve.py', '0'], { cwd: ROOT });
  baseUrl = await new Promise((resolve, reject) => {
    server.stdout.on('data', d => {
      const m = /127\.0\.0\.1:(\d+)/.exec(String(d));
      if (m) resolve(`http://127.0.0.1:${m[1]}`);
    });
    server.on('exit', code => reject(new Error(`web/serve.py exited with ${code}`)));
  });
  return () => server.kill();
}

// The file's browsers by their flags, launched on first use and closed after its tests.
const browsers = new Map();

async function browserWith(flags) {
  const key = flags.join(' ');
  if (!browsers.has(key)) {
    browsers.set(key, chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: [...COMMON_FLAGS, ...flags] }));
  }
  return browsers.get(key);
}

/** The address of `path` on the server started. */
export const url = path => `${baseUrl}/${path}`;

/** Closes the browsers openPath launched (serveDemo does after a test file's tests). */
export async function closeBrowsers() {
  if (browsers.size) console.log(`browsers launched for this file: ${browsers.size}`);
  for (const launched of browsers.values()) await (await launched).close();
  browsers.clear();
}

/** Serves the demo for the test file's tests; returns `url(path)`. */
export function serveDemo() {
  let stop;
  before(async () => { stop = await startServer(); });
  after(async () => {
    await closeBrowsers();
    stop?.();
  });
  return url;
}

/**
 * `path` (under the repository root) in a fresh context of the file's browser for `flags`:
 * { context, page, errors, warnings }; close `context` when done. `scale`: a high-density screen (the
 * emulated device scale alone leaves devicePixelContentBoxSize at CSS size in headless Chromium;
 * with the forced scale too the page sees what a real one shows). `init`: a script run in the
 * page before its own (to take something away from the browser); `longTasks`: record the tasks
 * that held the page's thread over 50 ms (`longestTask`). The rest: newContext's options.
 */
export async function openPath(path, { flags = WEBGPU_FLAGS, init, scale = 1, longTasks = false, ...options } = {}) {
  const scaleFlags = scale === 1 ? [] : [`--force-device-scale-factor=${scale}`];
  const browser = await browserWith([...flags, ...scaleFlags]);
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, deviceScaleFactor: scale, ...options });
  // Each step waits as long as SwiftShader may take to draw a frame on a busy machine (a
  // screenshot waits for one: at 30 s, Playwright's default, a loaded run failed one).
  context.setDefaultTimeout(180_000);
  const page = await context.newPage();
  await page.addInitScript(inPageBase64);
  if (init) await page.addInitScript(init);
  if (longTasks) {
    await page.addInitScript(() => {
      window.__longTasks = [];
      new PerformanceObserver(list => {
        for (const e of list.getEntries()) window.__longTasks.push(Math.round(e.duration));
      }).observe({ type: 'longtask', buffered: true });
    });
  }
  const errors = [], warnings = [];
  page.on('pageerror', e => errors.push(`pageerror: ${e.message}`));
  // Console errors, and wgpu's validation errors whatever level the logger gives them: both are bugs.
  page.on('console', m => {
    if (m.type() === 'error' || /wgpu error|Validation Error/.test(m.text())) errors.push(`console.${m.type()}: ${m.text()}`);
    else if (m.type() === 'warning') warnings.push(m.text());
  });
  await page.goto(`${baseUrl}/${path}`);
  return { context, page, errors, warnings };
}

/** index.html with `query` ('' or '?…') in a fresh context: openPath's options and result. */
export const openPage = (query, options) => openPath(`index.html${query}`, options);

/** index.html at `query` in a fresh context, `viewport` width × height (a phone's with `touch`), ready. */
export async function openReadyPage(query, { width = 1280, height = 720, touch = false } = {}) {
  const opened = await openPath(`index.html${query}`, { viewport: { width, height }, hasTouch: touch, isMobile: touch });
  assert.equal(await waitReady(opened.page), 'ready');
  return opened;
}

/** What the panel showed when it was last drawn (its figures of the work done off the frame). */
export const panelShows = page => page.evaluate(() => JSON.parse(window.gaborLab.panelShows() || 'null'));

/** Waits, with no input at all, until the panel drawn shows what `ok` wants. */
export async function panelWaitsFor(page, ok, what) {
  const deadline = Date.now() + 120_000;
  for (;;) {
    const shows = await panelShows(page);
    if (shows && ok(shows)) return shows;
    if (Date.now() > deadline) assert.fail(`the panel never showed ${what}; it shows ${JSON.stringify(shows)}`);
    await page.waitForTimeout(250);
  }
}


/** index.html's window.gaborLab, ready: 'ready', 'failed: …' or 'timeout'. */
export async function waitReady(page) {
  await page.waitForFunction(() => window.gaborLab?.ready !== undefined);
  return page.evaluate(t => Promise.race([
    window.gaborLab.ready.then(() => 'ready', e => `failed: ${e.message}`),
    new Promise(r => setTimeout(() => r('timeout'), t)),
  ]), READY_TIMEOUT);
}

/** The longest task that held the page's thread so far, in ms (opened with `longTasks`). */
export const longestTask = page => page.evaluate(() => Math.max(0, ...window.__longTasks));

// Bytes out of the page as base64 (a view's values as a JSON array of numbers took seconds to
// send at 1280 × 720, and most of a test's time at 3840 × 2160), and back into typed arrays.
// `window.__base64` is defined in every page openPath opens.
const inPageBase64 = () => {
  window.__base64 = bytes => {
    let text = '';
    for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
    return btoa(text);
  };
};
const fromBase64 = text => {
  const bytes = Buffer.from(text, 'base64');
  return bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length);
};

/** The view's raw noise values as the renderer drew them: { width, height, values: Float32Array }. */
export async function readPixels(page) {
  const { width, height, data } = await page.evaluate(async () => {
    const p = await window.gaborLab.readPixels();
    const bytes = new Uint8Array(p.values.buffer, p.values.byteOffset, p.values.byteLength);
    return { width: p.width, height: p.height, data: window.__base64(bytes) };
  });
  return { width, height, values: new Float32Array(fromBase64(data)) };
}

/** The view's size in pixels, [width, height], as readPixels reads it. */
export const viewSize = page => page.evaluate(async () => {
  const p = await window.gaborLab.readPixels();
  return [p.width, p.height];
});

/**
 * Waits until the view has drawn something on the surface (a finite value other than 0), its
 * samples all made. The cheap signals first: a read draws the view at full resolution, which on
 * SwiftShader takes seconds for a surface, and reads while the samples still came drew it again
 * and again.
 */
export async function surfaceDrawn(page, timeout = 120_000) {
  await page.waitForFunction(() => window.gaborLab.viewDraws() > 0 && !window.gaborLab.sampling(),
    null, { timeout, polling: 100 });
  await page.waitForFunction(async () => {
    const p = await window.gaborLab.readPixels();
    return p.values.some(v => Number.isFinite(v) && v !== 0);
  }, null, { timeout, polling: 500 });
}

/** Waits until the view drew something other than `previous` (its first 4096 values). */
export const viewChanged = (page, previous, timeout = 120_000) => page.waitForFunction(async p => {
  const r = await window.gaborLab.readPixels();
  return p.some((v, k) => !Object.is(r.values[k], v));
}, Array.from(previous.slice(0, 4096)), { timeout, polling: 500 });

/** Whether two reads show the same values (NaN where no surface is, in both). */
export const samePixels = (a, b) => a.width === b.width && a.height === b.height
  && a.values.every((v, k) => v === b.values[k] || (Number.isNaN(v) && Number.isNaN(b.values[k])));

/**
 * The view once it has settled: no sampling run going, and two reads in a row the same (a mesh
 * or samples still uploading over frames change what a read shows).
 */
export async function settledPixels(page, timeout = 120_000) {
  await page.waitForFunction(() => !window.gaborLab.sampling(), null, { timeout, polling: 100 });
  const deadline = Date.now() + timeout;
  let last = await readPixels(page);
  for (;;) {
    const next = await readPixels(page);
    if (samePixels(next, last)) return next;
    if (Date.now() > deadline) throw new Error('the view never settled');
    last = next;
  }
}

/** The CLI's render with `args` (after `render`), its raw values as a Float32Array. */
export function cliRaw(args, name) {
  execFileSync(CLI, ['render', ...args, '--raw', `${OUT}/${name}.f32`]);
  const bytes = readFileSync(`${OUT}/${name}.f32`);
  return new Float32Array(bytes.buffer, bytes.byteOffset, bytes.length / 4);
}

/** The CLI's CPU reference of the plane at width × height with the `settings` given. */
export const cpuPlane = (width, height, settings, name) =>
  cliRaw(['--mode', 'plane', '--backend', 'cpu', '--size', `${width}x${height}`, ...settings.flatMap(s => ['--set', s])], name);

/** max |a_k − b_k|. */
export const maxDiff = (a, b) => a.reduce((m, v, k) => Math.max(m, Math.abs(v - b[k])), 0);

/** The RGBA pixels of a PNG screenshot, decoded by the page itself: { width, height, data: Uint8Array }. */
export async function decoded(page, png) {
  const { width, height, data } = await page.evaluate(async b64 => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const rgba = g.getImageData(0, 0, c.width, c.height).data;
    return { width: c.width, height: c.height, data: window.__base64(new Uint8Array(rgba.buffer)) };
  }, png.toString('base64'));
  return { width, height, data: new Uint8Array(fromBase64(data)) };
}
