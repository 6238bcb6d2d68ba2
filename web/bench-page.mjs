// The page in Debian's headless Chromium on SwiftShader (WebGPU), as a student meets it: frames
// per second during a scripted 5-second drag of the surface and plane views (controls=compact) at
// 1280×720 and at an embed's 640×360, with dynamic resolution and without, and the scales it
// chose, with the view's draws per second (a view draws only once its last draw has left the GPU,
// so frames may come faster than draws); and, as the floor under every row, the frames per second of the page when the mouse only
// hovers (egui repaints, no view redraws). Prints figures; asserts nothing (timings follow the
// machine's load: they live here, not in the tests). Run by scripts/bench.sh after web/build.sh.
import { spawn } from 'node:child_process';
import { chromium } from 'playwright-core';

const ROOT = new URL('..', import.meta.url).pathname;
const FLAGS = ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--disable-quic', '--no-first-run', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader', '--use-webgpu-adapter=swiftshader'];

const server = spawn('python3', ['-u', 'web/serve.py', '0'], { cwd: ROOT });
const base = await new Promise((resolve, reject) => {
  server.stdout.on('data', d => { const m = /127\.0\.0\.1:(\d+)/.exec(String(d)); if (m) resolve(`http://127.0.0.1:${m[1]}`); });
  server.on('exit', code => reject(new Error(`the server exited with ${code}`)));
});

// Drags the view (or, with `hover`, only moves the mouse over it) for `seconds` of wall time with up
// to 60 mouse moves a second (as a hand does; a page that is slower takes fewer); returns the
// frames drawn per second and the scales seen, and how long after the last move full resolution
// was asked for again.
async function drag(page, seconds, [width, height], hover = false) {
  const [x, y] = [width / 2, height / 2];
  await page.mouse.move(x, y);
  if (!hover) await page.mouse.down();
  const start = await page.evaluate(() => ({ frames: window.gaborLab.frames(), draws: window.gaborLab.viewDraws(), at: performance.now() }));
  const scales = new Set();
  const began = Date.now();
  for (let k = 0; Date.now() - began < seconds * 1000; k++) {
    await page.mouse.move(x + width / 6 * Math.sin(k / 20), y + height / 12 * Math.cos(k / 25));
    await page.waitForTimeout(1000 / 60);
    if (k % 6 === 0) scales.add(await page.evaluate(() => window.gaborLab.renderScale()));
  }
  const end = await page.evaluate(() => ({ frames: window.gaborLab.frames(), draws: window.gaborLab.viewDraws(), at: performance.now() }));
  if (!hover) await page.mouse.up();
  const settled = performance.now();
  await page.waitForFunction(() => window.gaborLab.renderScale() === 1, null, { timeout: 120_000, polling: 20 });
  return {
    fps: (end.frames - start.frames) / ((end.at - start.at) / 1000),
    dps: (end.draws - start.draws) / ((end.at - start.at) / 1000),
    scales: [...scales].sort((a, b) => a - b),
    fullAfterMs: performance.now() - settled,
  };
}

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: FLAGS });
try {
  console.log('| view | dynamic resolution | frames per second during the drag | view draws per second | scales chosen | full resolution again after (ms) |');
  console.log('| --- | --- | --- | --- | --- | --- |');
  for (const size of [[1280, 720], [640, 360]]) {
    for (const [mode, query] of [['surface (bunny)', 'mode=surface'], ['plane', 'mode=plane']]) {
      for (const [dynamic, hover] of [[true, true], [true, false], [false, false]]) {
        const what = hover ? 'hover only (no redraw)' : String(dynamic);
        const page = await browser.newPage({ viewport: { width: size[0], height: size[1] } });
        try {
          await page.goto(`${base}/index.html?${query}&controls=compact&dynamic_resolution=${dynamic}`);
          await page.waitForFunction(() => window.gaborLab?.ready !== undefined);
          await page.evaluate(() => window.gaborLab.ready);
          await page.waitForFunction(async () => (await window.gaborLab.readPixels()).values.some(v => Number.isFinite(v) && v !== 0),
            null, { timeout: 240_000, polling: 500 });
          // A first drag lets the governor measure this GPU (it keeps the scale it learnt, as for a
          // user's second drag); then the full-resolution frame at rest; then the measured drag.
          if (!hover) {
            await page.mouse.move(size[0] / 2, size[1] / 2);
            await page.mouse.down();
            const first = await page.evaluate(() => window.gaborLab.frames());
            for (let k = 0; await page.evaluate(() => window.gaborLab.frames()) < first + 4; k++) {
              await page.mouse.move(size[0] / 2 + 30 * Math.sin(k), size[1] / 2);
            }
            await page.mouse.up();
            await page.waitForFunction(() => window.gaborLab.renderScale() === 1, null, { timeout: 120_000 });
            await page.evaluate(() => window.gaborLab.readPixels());
          }
          const r = await drag(page, 5, size, hover);
          console.log(`| ${mode} ${size.join('x')} | ${what} | ${r.fps.toFixed(1)} | ${r.dps.toFixed(1)} | ${r.scales.map(x => +x.toFixed(4)).join(', ')} | ${r.fullAfterMs.toFixed(0)} |`);
        } catch (e) {
          // A frame of many seconds can make the browser give the page up: say so in the row.
          console.log(`| ${mode} ${size.join('x')} | ${what} | the page was lost: ${String(e.message).split('\n')[0]} | | | |`);
        } finally {
          await page.close().catch(() => {});
        }
      }
    }
  }
} finally {
  await browser.close();
  server.kill();
}
