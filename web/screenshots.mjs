// The README's screenshots, taken from the page itself in Debian's headless Chromium (WebGPU on
// SwiftShader): `node web/screenshots.mjs` (after web/build.sh) writes docs/*.png; with file names
// (`node web/screenshots.mjs why.png`), only those.
import { ROOT, startServer, openPath, waitReady, closeBrowsers } from './harness.mjs';

// [file, query, viewport, what the panel must show (a predicate's source), a step before that
// (the phone's tap that opens the sheet)]
const shots = [
  ['screenshot.png', '', [1280, 720], 's => s.lobe_measured'],
  ['samples.png', '?mode=samples&radius=0.2', [1280, 720], 's => s.samples > 10000'],
  ['surface.png', '?mode=surface', [1280, 720], 's => s.samples > 0 && s.sigma'],
  ['why.png', '?mode=surface&mesh=icosphere&versus=uv&direction=1,0,0&camera=0.3,1.25,440', [1280, 720], 's => s.samples > 0'],
  ['filtering.png', '?zoom=0.0625&compare=true', [1280, 720], 's => s.sigma_measured'],
  ['bump.png', '?mode=surface&mesh=torus&camera=0.6,0.75,380&orientation=curvature&omega0=1.5707964&a=0.03&f0=0.1&bump=2&truncation=smooth&light=-0.5,0.6,0.62', [1280, 720], 's => s.samples > 0'],
  ['phone.png', '?controls=full', [390, 844], 's => s.sigma_measured', page => page.touchscreen.tap(390 - 150, 20)],
];

const stop = await startServer();
try {
  const only = process.argv.slice(2);
  for (const [file, query, [width, height], ready, step] of shots.filter(s => only.length === 0 || only.includes(s[0]))) {
    const phone = width < 600;
    const { context, page } = await openPath(`index.html${query}`, { viewport: { width, height }, hasTouch: phone, isMobile: phone });
    try {
      if (await waitReady(page) !== 'ready') throw new Error(`${file}: the page did not start`);
      if (step) await step(page);
      await page.waitForFunction(source => {
        const shows = JSON.parse(window.gaborLab.panelShows() || 'null');
        return shows && (0, eval)(source)(shows);
      }, ready, { timeout: 180_000, polling: 250 });
      // The view at rest, at full resolution, no run going.
      await page.waitForFunction(() => window.gaborLab.renderScale() === 1 && !window.gaborLab.sampling(), null, { timeout: 180_000 });
      await page.waitForTimeout(3000);
      await page.screenshot({ path: `${ROOT}docs/${file}` });
      console.log(`docs/${file}`);
    } finally {
      await context.close();
    }
  }
} finally {
  await closeBrowsers();
  stop();
}
