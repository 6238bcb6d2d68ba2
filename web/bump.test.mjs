// Noise as a material in the page (issue 20): a bump, a light and the shading output through the
// URL and set(), on WebGPU and on WebGL2, at a course page's embed size: the plane's shading is
// the native CPU reference's (`gabor-lab render --backend cpu`), the surface's is the same on
// both back ends, and the bump shows (the lit colours move).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { serveDemo, openPath, waitReady, WEBGPU_FLAGS, readPixels, surfaceDrawn, viewChanged, cpuPlane, maxDiff } from './harness.mjs';

serveDemo();
// A figure in a course page.
const EMBED = { width: 720, height: 480 };

const shading = ['bump=2', 'output=shading', 'light=-0.5,0.6,0.62', 'truncation=smooth'];

for (const [backend, flags] of [['webgpu', WEBGPU_FLAGS], ['webgl2', []]]) {
  test(`${backend}: the bump's shading in the plane is the CPU reference's, set() and the URL alike`, async () => {
    const query = `?${shading.join('&')}&filtering=none`;
    const { context, page, errors } = await openPath(`index.html${query}`, { flags, viewport: EMBED });
    try {
      assert.equal(await waitReady(page), 'ready');
      assert.equal(await page.evaluate(() => window.gaborLab.backend()), backend);
      assert.deepEqual(await page.evaluate(() => window.gaborLab.get('light')), [-0.5, 0.6, 0.62]);
      const lit = await readPixels(page);
      const cpu = cpuPlane(lit.width, lit.height, [...shading, 'filtering=none'], `bump-${backend}`);
      const diff = maxDiff(cpu, lit.values);
      const dark = lit.values.filter(v => v < 0.5).length / lit.values.length;
      console.log(`${backend} plane shading (${lit.width}x${lit.height}) vs CPU reference: max |difference| ${diff.toExponential(3)}; ${(100 * dark).toFixed(1)} % of pixels below 0.5`);
      // SwiftShader's exp and cos are less exact than lavapipe's (tests/it/gpu/plane_bump.rs: 1e-4).
      assert.ok(diff <= 1e-3, `max difference ${diff}`);
      assert.ok(dark > 0.01 && lit.values.every(v => v >= 0 && v <= 1), `the bump does not show: ${dark}`);
      // Through set(): bump 0 is the flat plane, Lambert's term l̂_z everywhere.
      await page.evaluate(() => window.gaborLab.set('bump', 0));
      await viewChanged(page, lit.values);
      const flat = await readPixels(page);
      const lz = 0.62 / Math.hypot(-0.5, 0.6, 0.62);
      assert.ok(flat.values.every(v => Math.abs(v - lz) < 1e-5), `flat: ${flat.values.slice(0, 4)} against ${lz}`);
      const refused = await page.evaluate(() => {
        try { window.gaborLab.set('light', '0,0,0'); return 'accepted'; } catch (e) { return e.message; }
      });
      assert.match(refused, /light: .*allowed: X,Y,Z/);
      assert.deepEqual(await page.evaluate(() => window.gaborLab.get('light')), [-0.5, 0.6, 0.62]);
      assert.deepEqual(errors, []);
    } finally {
      await context.close();
    }
  });
}

// The surface's bump on WebGPU (the samples in storage buffers) and on WebGL2 (in data
// textures): the same shading, point-sampled so that the back ends' screen derivatives (coarse
// or fine) do not enter, for the paper's method on the bunny and the texture coordinates' on the
// sphere.
test('surfaces: the bump\'s shading is the same on WebGPU and WebGL2, and the bump shows', async () => {
  const query = `?mode=surface&filtering=none&${shading.join('&')}`;
  const steps = [
    { name: 'setup-free, bunny', settings: [] },
    { name: 'uv, icosphere', settings: [['mesh', 'icosphere'], ['method', 'uv']] },
  ];
  const shadingOf = async (flags, backend) => {
    const { context, page, errors } = await openPath(`index.html${query}`, { flags, viewport: EMBED });
    try {
      assert.equal(await waitReady(page), 'ready');
      assert.equal(await page.evaluate(() => window.gaborLab.backend()), backend);
      const views = [];
      for (const { settings } of steps) {
        await page.evaluate(s => { for (const [k, v] of s) window.gaborLab.set(k, v); }, settings);
        await surfaceDrawn(page);
        views.push(await readPixels(page));
      }
      assert.deepEqual(errors, []);
      return views;
    } finally {
      await context.close();
    }
  };
  const webgpu = await shadingOf(WEBGPU_FLAGS, 'webgpu');
  const webgl2 = await shadingOf([], 'webgl2');
  steps.forEach(({ name }, i) => {
    const [a, b] = [webgl2[i], webgpu[i]];
    assert.deepEqual([a.width, a.height], [b.width, b.height]);
    let covered = 0, diff = 0, sameCoverage = true, dark = 0;
    for (let k = 0; k < a.values.length; k++) {
      const [x, y] = [a.values[k], b.values[k]];
      if (Number.isFinite(x) !== Number.isFinite(y)) sameCoverage = false;
      if (Number.isFinite(x) && Number.isFinite(y)) {
        covered++;
        diff = Math.max(diff, Math.abs(x - y));
        if (y < 0.3) dark++;
      }
    }
    console.log(`${name}: shading on WebGL2 vs WebGPU: ${covered} covered pixels, max |difference| ${diff.toExponential(3)}; ${(100 * dark / covered).toFixed(1)} % below 0.3`);
    assert.ok(sameCoverage, `${name}: the same pixels are on the surface`);
    assert.ok(covered > 20_000, `${name}: ${covered} covered pixels`);
    assert.ok(diff <= 1e-3, `${name}: ${diff}`);
    assert.ok(dark > 0.01 * covered, `${name}: the bump does not show`);
  });
});
