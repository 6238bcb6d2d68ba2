// The page in Debian's headless Chromium on SwiftShader (WebGPU), as a student meets it: frames
// per second during a scripted 5-second drag of the surface view at 1280×720 (controls=compact),
// with dynamic resolution and without, and the scales it chose. Prints figures; asserts nothing
// (timings follow the machine's load: they live here, not in the tests). Run by scripts/bench.sh
// after web/build.sh.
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

// Drags the view for `seconds` with 60 mouse moves a second (as a hand does); returns the frames
// drawn per second and the scales seen.
async function drag(page, seconds) {
  const [x, y] = [640, 360];
  await page.mouse.move(x, y);
  await page.mouse.down();
  const start = await page.evaluate(() => ({ frames: window.gaborLab.frames(), at: performance.now() }));
  const scales = new Set();
  const moves = Math.round(60 * seconds);
  for (let k = 0; k < moves; k++) {
    await page.mouse.move(x + 200 * Math.sin(k / 20), y + 60 * Math.cos(k / 25));
    await page.waitForTimeout(1000 / 60);
    if (k % 6 === 0) scales.add(await page.evaluate(() => window.gaborLab.renderScale()));
  }
  const end = await page.evaluate(() => ({ frames: window.gaborLab.frames(), at: performance.now(), camera: window.gaborLab.get('camera') }));
  await page.mouse.up();
  const settled = performance.now();
  await page.waitForFunction(() => window.gaborLab.renderScale() === 1, null, { timeout: 120_000, polling: 20 });
  return {
    fps: (end.frames - start.frames) / ((end.at - start.at) / 1000),
    scales: [...scales].sort((a, b) => a - b),
    fullAfterMs: performance.now() - settled,
    camera: end.camera,
  };
}

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: FLAGS });
try {
  console.log('| view | dynamic resolution | frames per second during the drag | scales chosen | full resolution again after (ms) |');
  console.log('| --- | --- | --- | --- | --- |');
  for (const [mode, query] of [['surface (bunny)', 'mode=surface'], ['plane', 'mode=plane']]) {
    for (const dynamic of [true, false]) {
      const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
      await page.goto(`${base}/index.html?${query}&controls=compact&dynamic_resolution=${dynamic}`);
      await page.waitForFunction(() => window.gaborLab?.ready !== undefined);
      await page.evaluate(() => window.gaborLab.ready);
      await page.waitForFunction(async () => (await window.gaborLab.readPixels()).values.some(v => Number.isFinite(v) && v !== 0),
        null, { timeout: 240_000, polling: 500 });
      const r = await drag(page, 5);
      console.log(`| ${mode} 1280x720 | ${dynamic} | ${r.fps.toFixed(1)} | ${r.scales.join(', ')} | ${r.fullAfterMs.toFixed(0)} |`);
      await page.close();
    }
  }
} finally {
  await browser.close();
  server.kill();
}
