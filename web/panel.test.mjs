// The panel as a student meets it (index.html in Debian's headless Chromium, WebGPU on
// SwiftShader): it keeps up with work done off the frame, a refused radius goes back and says
// why, its width stays from mode to mode, and a phone gets it as a sheet under the view.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { ROOT, OUT, serveDemo, openReadyPage, panelShows, panelWaitsFor, decoded } from './harness.mjs';

serveDemo();

test('the panel shows what sampling and loading made, with no input after they finish', async () => {
  // The panel open (a canvas wider than 960 px) beside a small view: SwiftShader draws only it.
  const { context, page, errors } = await openReadyPage('?mode=samples', { width: 1000, height: 560 });
  try {
    // The paper's Figure 6: a 6 × 6 × 6 box at r = 1 holds a few hundred samples.
    const samples = await panelWaitsFor(page, s => s.mode === 'samples' && s.samples > 100, 'the finished samples');
    console.log(`samples panel: ${JSON.stringify(samples)}`);
    await page.evaluate(() => { window.gaborLab.set('mode', 'surface'); window.gaborLab.set('mesh', 'torus'); });
    const torus = await panelWaitsFor(page, s => s.mesh === 'torus' && s.samples > 0 && s.sigma > 0, "the torus' figures");
    console.log(`surface panel: ${JSON.stringify(torus)}`);
    // A model file: the panel names it once it is shown.
    const bytes = [...readFileSync(`${ROOT}assets/bunny.glb`)];
    await page.evaluate(b => window.gaborLab.loadMesh('model.glb', new Uint8Array(b)), bytes);
    const file = await panelWaitsFor(page, s => s.mesh === 'model.glb' && s.triangles > 1000, 'the loaded file');
    console.log(`file panel: ${JSON.stringify(file)}`);
    // The link cannot carry the file: it leaves the mesh out (the panel says so beside it). The
    // camera framed the file as it came.
    const query = await page.evaluate(() => window.gaborLab.query());
    console.log(`the file's link: ${query}`);
    assert.match(query, /^mode=surface&camera=0\.6,0\.35,[0-9.]+$/);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a refused radius goes back to the set shown, says why in words the page can follow, and leaves', async () => {
  const { context, page, errors } = await openReadyPage('?mode=samples');
  try {
    await panelWaitsFor(page, s => s.samples > 100 && s.radius === 1, 'the samples at r = 1');
    await page.evaluate(() => window.gaborLab.set('radius', '0.04'));
    await page.waitForFunction(() => window.gaborLab.messages().some(m => m.startsWith('Sampling refused: r = 0.04')));
    const messages = await page.evaluate(() => window.gaborLab.messages());
    console.log(`refusal: ${messages.join(' | ')}`);
    assert.ok(messages.some(m => /r stays at 1/.test(m)), messages.join(' | '));
    assert.ok(!messages.some(m => /budget/.test(m)), `advice the page cannot follow: ${messages.join(' | ')}`);
    // The slider (the setting) is back at the r of the set shown.
    await page.waitForFunction(() => window.gaborLab.get('radius') === 1);
    assert.equal((await panelShows(page)).radius, 1);
    // Another mode: the refusal no longer applies.
    await page.evaluate(() => window.gaborLab.set('mode', 'plane'));
    await page.waitForFunction(() => !window.gaborLab.messages().some(m => m.startsWith('Sampling refused')));
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('on a phone the panel is a sheet under the view, with room for a finger', async () => {
  const { context, page, errors } = await openReadyPage('?controls=full', { width: 390, height: 844, touch: true });
  try {
    await page.waitForTimeout(1000);
    // The narrow canvas starts with the panel closed: its toggle sits in the view's top-right
    // corner.
    await page.touchscreen.tap(390 - 150, 20);
    await page.waitForTimeout(1500);
    const shot = await page.screenshot({ path: `${OUT}/phone-panel.png` });
    const { width, height, data } = await decoded(page, shot);
    // Distinct grey levels in a band: the noise has many, the panel few.
    const levels = (y0, y1) => {
      const seen = new Set();
      for (let y = y0; y < y1; y++) for (let x = 0; x < width; x++) seen.add(data[4 * (y * width + x)]);
      return seen.size;
    };
    const top = levels(60, Math.round(height * 0.45)), bottom = levels(Math.round(height * 0.55), height - 10);
    console.log(`phone: ${top} grey levels in the view above, ${bottom} in the sheet below`);
    assert.ok(top > 100, `the view above the sheet shows ${top} grey levels`);
    assert.ok(bottom < top, `the lower half is not the panel (${bottom} levels)`);
    // The mode picker's lit button ("2D noise", egui's light blue) is as tall as a finger needs.
    const blue = (x, y) => { const k = 4 * (y * width + x); return data[k + 2] > 200 && data[k] < 190 && data[k + 1] > 150; };
    let button = null;
    for (let y = Math.round(height * 0.5); y < height && !button; y++) {
      for (let x = 0; x < width; x++) if (blue(x, y)) { button = [x + 4, y]; break; }
    }
    assert.ok(button, 'no lit button in the sheet');
    let tall = 0;
    while (blue(button[0], button[1] + tall)) tall++;
    console.log(`phone: the lit mode button is ${tall} px tall`);
    assert.ok(tall >= 38, `a touch target of ${tall} px`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('the panel keeps its width from mode to mode, so the view does not shift', async () => {
  // The first release's panel grew 334 -> 380 -> 387 px from plane to samples to surface.
  // One impulse per kernel: the panel's edge is what is measured, and SwiftShader draws the views
  // 64 times as fast.
  const { context, page, errors } = await openReadyPage('?impulses=1', { width: 1280, height: 800 });
  try {
    const edges = {};
    for (const mode of ['plane', 'samples', 'surface', 'plane']) {
      await page.evaluate(m => window.gaborLab.set('mode', m), mode);
      await panelWaitsFor(page, s => s.mode === mode, `mode ${mode}`);
      await page.waitForTimeout(1000);
      const { width, height, data } = await decoded(page, await page.screenshot());
      const at = (x, y) => data.slice(4 * (y * width + x), 4 * (y * width + x) + 3).join();
      const fill = at(4, height >> 1);
      // The panel's edge: the first column past its content that is one colour from top to
      // bottom and not the panel's own fill (its edge line, or the view's first column).
      const uniform = x => { const c = at(x, 0); for (let y = 1; y < height; y++) if (at(x, y) !== c) return false; return c !== fill; };
      let edge = 200;
      while (edge < width / 2 && !uniform(edge)) edge++;
      edges[mode] = edge;
    }
    console.log(`panel edge by mode at 1280x800: ${JSON.stringify(edges)}`);
    assert.equal(new Set(Object.values(edges)).size, 1, JSON.stringify(edges));
    assert.ok(edges.plane > 300 && edges.plane < 400, JSON.stringify(edges));
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
