// What the page tests share: the demo's own server (gzip-compressed, as users get it), Debian's
// headless Chromium with SwiftShader (WebGPU, or WebGL2 with `flags: []`), pages whose console
// errors and wgpu validation errors are collected (both are bugs), `ready`, and screenshots
// decoded by the page itself.
import { before, after } from 'node:test';
import { spawn } from 'node:child_process';
import { chromium } from 'playwright-core';

export const ROOT = new URL('..', import.meta.url).pathname;
export const OUT = `${ROOT}target/browser-test`;
export const COMMON_FLAGS = ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--disable-quic', '--no-first-run', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'];
export const WEBGPU_FLAGS = ['--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader',
  '--use-webgpu-adapter=swiftshader'];
export const READY_TIMEOUT = 180_000;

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

/** Serves the demo for the test file's tests; returns `url(path)`. */
export function serveDemo() {
  let stop;
  before(async () => { stop = await startServer(); });
  after(() => stop?.());
  return path => `${baseUrl}/${path}`;
}

/** `path` (under the repository root) in a fresh browser; `context`: newPage's options. */
export async function openPath(path, { flags = WEBGPU_FLAGS, init, ...context } = {}) {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: [...COMMON_FLAGS, ...flags] });
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 }, ...context });
  // A script run in the page before its own (to take something away from the browser).
  if (init) await page.addInitScript(init);
  const errors = [];
  page.on('pageerror', e => errors.push(`pageerror: ${e.message}`));
  page.on('console', m => {
    if (m.type() === 'error' || /wgpu error|Validation Error/.test(m.text())) errors.push(`console.${m.type()}: ${m.text()}`);
  });
  await page.goto(`${baseUrl}/${path}`);
  return { browser, page, errors };
}

/** index.html's window.gaborLab, ready: 'ready', 'failed: …' or 'timeout'. */
export async function waitReady(page) {
  await page.waitForFunction(() => window.gaborLab?.ready !== undefined);
  return page.evaluate(t => Promise.race([
    window.gaborLab.ready.then(() => 'ready', e => `failed: ${e.message}`),
    new Promise(r => setTimeout(() => r('timeout'), t)),
  ]), READY_TIMEOUT);
}

/** The RGBA pixels of a PNG screenshot, decoded by the page itself. */
export async function decoded(page, png) {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return { width: c.width, height: c.height, data: Array.from(g.getImageData(0, 0, c.width, c.height).data) };
  }, png.toString('base64'));
}
