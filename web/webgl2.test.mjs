// Without WebGPU (no adapter: Chromium without its WebGPU flags), wgpu's WebGL2 path: the plane
// as the CPU reference draws it (impulses per pixel where a compute pass is asked for, several
// anisotropic lobes in a uniform array), and the surfaces with the samples in data textures (no
// storage buffers there), the same images as WebGPU's (storage buffers) at the same size.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { OUT, REFERENCE_SIGMA, serveDemo, openPage, waitReady, readPixels, longestTask, surfaceDrawn, viewChanged,
  cpuPlane, maxDiff, decoded } from './harness.mjs';

serveDemo();

test('without WebGPU the WebGL2 path renders the plane as the CPU reference does', async () => {
  const { context, page, errors } = await openPage('?filtering=none&controls=compact',
    { flags: [], longTasks: true, viewport: { width: 640, height: 480 } });
  try {
    assert.equal(await page.evaluate(async () => !!(navigator.gpu && await navigator.gpu.requestAdapter())), false);
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.backend()), 'webgl2');
    // The start does not freeze the page. A figure, not a bound (it follows the machine's load):
    // a glyph missing from the fonts, drawn through a 2D canvas read back per glyph, took 2.6 s
    // on SwiftShader once; tests/it/ui_glyphs.rs holds the fonts to every string instead.
    console.log(`WebGL2 start: the longest task held the page for ${await longestTask(page)} ms`);
    // The noise area is not one flat colour: distinct grey levels in the PNG's pixels, decoded
    // through the page itself.
    const shot = await page.screenshot({ path: `${OUT}/webgl2.png`, clip: { x: 120, y: 40, width: 400, height: 400 } });
    const { data } = await decoded(page, shot);
    const seen = new Set();
    for (let k = 0; k < data.length; k += 4) seen.add(data[k]);
    assert.ok(seen.size > 64, `only ${seen.size} grey levels in the noise area`);
    // Impulses per frame need a compute pass, which WebGL2 lacks: the page says so (the message
    // strip takes its row under the view) and draws them per pixel: the CPU reference's noise.
    await page.evaluate(() => window.gaborLab.set('plane_impulses', 'per-frame'));
    await page.waitForFunction(() => window.gaborLab.messages().some(m => /plane_impulses=per-frame: .*per pixel: .*WebGL2/.test(m)),
      null, { timeout: 60_000 });
    const fallback = await readPixels(page);
    const planeDiff = maxDiff(cpuPlane(fallback.width, fallback.height, ['filtering=none'], 'webgl2-plane'), fallback.values);
    console.log(`WebGL2 plane, per-frame asked, drawn per pixel, vs CPU reference: max |difference| ${planeDiff.toExponential(3)}`);
    assert.ok(planeDiff <= 1e-3 * 3 * REFERENCE_SIGMA, `max difference ${planeDiff}`);
    // Several anisotropic lobes (the lobe table is a uniform array there too).
    const lobes = '1:0.0625:0.7853982:0.05:1;0.5:0.12:-0.9:0.05:2;0.25:0.03:2.2:0.08:0.5';
    await page.evaluate(l => {
      window.gaborLab.set('plane_impulses', 'per-pixel');
      window.gaborLab.set('kernel', 'anisotropic');
      window.gaborLab.set('lobes', l);
    }, lobes);
    assert.equal(await page.evaluate(() => window.gaborLab.get('lobes')), lobes);
    await viewChanged(page, fallback.values);
    const mixed = await readPixels(page);
    const cpu = cpuPlane(mixed.width, mixed.height, ['filtering=none', 'kernel=anisotropic', `lobes=${lobes}`], 'webgl2-lobes');
    const lobesDiff = maxDiff(cpu, mixed.values);
    console.log(`WebGL2 plane, three anisotropic lobes, vs CPU reference: max |difference| ${lobesDiff.toExponential(3)}`);
    assert.ok(lobesDiff <= 1e-3 * 3 * 1.33, `max difference ${lobesDiff}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

// Each method in turn: the setup-free noise on the bunny, then the solid and texture-coordinate
// noise on the sphere (it has texture coordinates). Point-sampled, so that the two back ends'
// screen derivatives (coarse or fine) do not enter.
const METHODS = [
  { name: 'setup-free', sigma: 1.122, settings: [] },
  { name: 'solid', sigma: 1.119, settings: [['mesh', 'icosphere'], ['method', 'solid']] },
  { name: 'uv', sigma: 1.334, settings: [['method', 'uv']] },
];

// The surface's raw values for each method, in a page of the given back end.
async function surfacesOn(flags, backend) {
  const { context, page, errors } = await openPage('?mode=surface&filtering=none&controls=compact',
    { flags, viewport: { width: 400, height: 300 } });
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.backend()), backend);
    const views = [];
    let previous = null;
    for (const { settings } of METHODS) {
      await page.evaluate(s => { for (const [k, v] of s) window.gaborLab.set(k, v); }, settings);
      if (previous) await viewChanged(page, previous.values);
      await surfaceDrawn(page);
      previous = await readPixels(page);
      views.push(previous);
    }
    if (backend === 'webgl2') await page.screenshot({ path: `${OUT}/webgl2-surface.png` });
    assert.deepEqual(errors, []);
    return views;
  } finally {
    await context.close();
  }
}

test('the surfaces on WebGL2 (data textures) are the ones on WebGPU (storage buffers), for each method', async () => {
  const surfaces = await surfacesOn([], 'webgl2');
  const references = await surfacesOn(undefined, 'webgpu');
  METHODS.forEach(({ name, sigma }, i) => {
    const [surface, reference] = [surfaces[i], references[i]];
    assert.deepEqual([surface.width, surface.height], [reference.width, reference.height]);
    let covered = 0, diff = 0, sameCoverage = true;
    for (let k = 0; k < surface.values.length; k++) {
      const [a, b] = [surface.values[k], reference.values[k]];
      if (Number.isFinite(a) !== Number.isFinite(b)) sameCoverage = false;
      if (Number.isFinite(a) && Number.isFinite(b)) { covered++; diff = Math.max(diff, Math.abs(a - b)); }
    }
    console.log(`${name} on WebGL2 (data textures) vs WebGPU (storage buffers): ${covered} covered pixels, max |difference| ${diff.toExponential(3)} (${(diff / (3 * sigma)).toExponential(2)} · 3σ)`);
    assert.ok(sameCoverage, `${name}: the same pixels are on the surface`);
    // A tenth of the view at least: the object, not a few pixels of it.
    assert.ok(covered > 0.1 * surface.values.length, `${name}: ${covered} covered pixels`);
    assert.ok(diff <= 1e-3 * 3 * sigma, `${name}: ${diff}`);
  });
  // The methods differ from each other (each step drew its own).
  assert.ok(surfaces[1].values.some((v, k) => Number.isFinite(v) && v !== surfaces[2].values[k]));
});
