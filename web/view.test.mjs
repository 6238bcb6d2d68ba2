// The view as a student meets it (index.html in Debian's headless Chromium, WebGPU on
// SwiftShader): links carry what it uses, the spectrum's lobe centre is right and the spectrum is
// a control, a photograph is fitted in the page's worker, the view's pixels land one to one on
// the screen at the display mapping's greys, and a browser without WebAssembly SIMD is told so.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { ROOT, OUT, CLI, serveDemo, openPath, openReadyPage, waitReady, panelShows, panelWaitsFor, decoded } from './harness.mjs';

serveDemo();

test("a link carries what its view uses, in short numbers", async () => {
  const { context, page, errors } = await openReadyPage('?pan_x=-6945.093811035156&time=3.3&camera=0.1,0.2,300');
  try {
    assert.equal(await page.evaluate(() => window.gaborLab.query()), 'pan_x=-6945.0938');
    await page.evaluate(() => window.gaborLab.set('mode', 'surface'));
    assert.equal(await page.evaluate(() => window.gaborLab.query()), 'mode=surface&camera=0.1,0.2,300.0');
    // The address bar follows the link.
    await page.waitForFunction(() => window.location.search === '?mode=surface&camera=0.1,0.2,300.0');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a browser without WebAssembly SIMD is told which browsers run gabor-lab, and ready settles', async () => {
  // As Safari before 16.4: the module's SIMD probe does not validate.
  const { context, page } = await openPath('index.html', { init: () => { WebAssembly.validate = () => false; } });
  try {
    const ready = await waitReady(page);
    assert.match(ready, /^failed: this browser does not run WebAssembly SIMD/);
    const status = await page.evaluate(() => ({
      className: document.getElementById('status').className,
      text: document.getElementById('status-text').textContent,
    }));
    console.log(`without SIMD: "${status.text}"`);
    assert.equal(status.className, 'error');
    assert.match(status.text, /Chrome or Edge 91, Firefox 89 or Safari 16\.4 or later/);
  } finally {
    await context.close();
  }
});

test("the spectrum's lobe centre measured is the analytic one within a bin", async () => {
  const { context, page, errors } = await openReadyPage('');
  try {
    const shows = await panelWaitsFor(page, s => s.lobe_measured && s.lobe_analytic, 'the lobe centres');
    const [[mx, my], [ex, ey]] = [shows.lobe_measured, shows.lobe_analytic];
    // F0 = 0.0625 at ω0 = π/4: (0.0442, 0.0442) cycles per pixel; the periodogram's bin is 1/256.
    console.log(`lobe centre: measured (${mx.toFixed(4)}, ${my.toFixed(4)}), analytic (${ex.toFixed(4)}, ${ey.toFixed(4)})`);
    assert.ok(Math.abs(ex - 0.0442) < 1e-3 && Math.abs(ey - 0.0442) < 1e-3, `${ex}, ${ey}`);
    assert.ok(Math.hypot(mx - ex, my - ey) < 1 / 256, `measured (${mx}, ${my}) against (${ex}, ${ey})`);
    // What the user sees of it: the inset in the view's bottom-right corner (a third of the
    // 920 x 720 view's height: 240 px, under a 22-px title) shows the red analytic lobes over
    // the measured grey.
    await page.waitForTimeout(1000);
    const shot = await page.screenshot({ clip: { x: 1032, y: 442, width: 240, height: 240 }, path: `${OUT}/spectrum-inset.png` });
    const { data } = await decoded(page, shot);
    let red = 0, grey = 0;
    for (let k = 0; k < data.length; k += 4) {
      const [r, g, b] = [data[k], data[k + 1], data[k + 2]];
      if (r > 200 && g < 130 && b < 130) red++;
      else if (Math.abs(r - g) < 8 && Math.abs(g - b) < 8 && r > 60) grey++;
    }
    console.log(`spectrum inset: ${red} red (lobe) pixels, ${grey} grey (measured) pixels of ${data.length / 4}`);
    assert.ok(red > 100 && grey > 1000, `the inset shows ${red} red, ${grey} grey pixels`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('the spectrum is the control: a lobe dragged, one added by a double click, one removed by a right click', async () => {
  // The inset at 1280 x 720: 240 px square, its centre at (1152, 562); zoomed to the half-extent
  // e of EXTENTS that holds 1.5 times the lobes' reach, so one cycle per pixel is 120 / e px.
  const { context, page, errors } = await openReadyPage('');
  try {
    await panelWaitsFor(page, s => s.lobe_analytic, 'the spectrum');
    await page.waitForTimeout(500);
    const [cx, cy] = [1152, 562];
    // The default lobe, F0 = 0.0625 at ω0 = π/4, at e = 1/8: 960 px per cycle.
    const at = (fx, fy, e) => [cx + fx * 120 / e, cy + fy * 120 / e];
    const [x0, y0] = at(0.0625 * Math.SQRT1_2, 0.0625 * Math.SQRT1_2, 1 / 8);
    const [x1, y1] = at(0.1, 0, 1 / 8);
    await page.mouse.move(x0, y0);
    await page.mouse.down();
    await page.mouse.move(x1, y1, { steps: 12 });
    await page.mouse.up();
    await page.waitForTimeout(1500);
    const [f0, omega0] = await page.evaluate(() => [window.gaborLab.get('f0'), window.gaborLab.get('omega0')]);
    console.log(`lobe dragged from (0.0442, 0.0442) to (0.1, 0): F0 ${f0}, ω0 ${omega0}`);
    // The inset's centre is known to a few pixels: 3 px at 96 px from it is 0.03 rad.
    assert.ok(Math.abs(f0 - 0.1) < 0.005 && Math.abs(omega0) < 0.06, `F0 ${f0}, ω0 ${omega0}`);
    // Now the reach is about 0.12: e = 1/4. A double click at (0, -0.15) adds a lobe there.
    await page.waitForTimeout(1500);
    const [x2, y2] = at(0, -0.15, 1 / 4);
    await page.mouse.dblclick(x2, y2);
    await page.waitForTimeout(1500);
    const lobes = await page.evaluate(() => window.gaborLab.get('lobes'));
    console.log(`after the double click: lobes=${lobes}`);
    const table = lobes.split(';').map(l => l.split(':').map(Number));
    assert.equal(table.length, 2, lobes);
    assert.ok(Math.abs(table[1][1] - 0.15) < 0.01 && Math.abs(table[1][2] + Math.PI / 2) < 0.06, lobes);
    // The link carries the table and reads back to it.
    const query = await page.evaluate(() => window.gaborLab.query());
    assert.match(query, /lobes=/);
    // Reach about 0.17: e = 1/2. A right click on the new lobe's centre removes it.
    await page.waitForTimeout(1500);
    const [x3, y3] = at(0, -table[1][1], 1 / 2);
    await page.screenshot({ path: `${OUT}/spectrum-control.png` });
    await page.mouse.click(x3, y3, { button: 'right' });
    await page.waitForTimeout(1500);
    const after = await page.evaluate(() => [window.gaborLab.get('lobes'), window.gaborLab.get('f0')]);
    console.log(`after the right click: lobes="${after[0]}", F0 ${after[1]}`);
    assert.equal(after[0], '');
    assert.ok(Math.abs(after[1] - f0) < 1e-6, `F0 ${after[1]} against ${f0}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a photograph opened in the page is fitted in the sampler worker: the native CLI\'s table, a progress line, a broken file refused', async () => {
  const photo = `${ROOT}tests/data/exemplars/grass.png`;
  const native = JSON.parse(execFileSync(`${ROOT}target/debug/gabor-lab`,
    ['fit', '--example', photo, '--out', `${OUT}/grass-fit.json`]).toString());
  // The panel open beside a small view: a 14-lobe table's plane costs SwiftShader seconds per
  // full frame at 1280 × 720.
  const { context, page, errors } = await openReadyPage('?zoom=2', { width: 1000, height: 560 });
  try {
    const bytes = [...readFileSync(photo)];
    // The progress lines the panel showed while the fit ran, gathered in the page (a fit takes
    // about a second), and the panel's figures once it is done.
    const seen = await page.evaluate(async (b) => {
      const lines = new Set();
      window.gaborLab.loadFile('grass.png', new Uint8Array(b));
      const deadline = performance.now() + 120_000;
      for (;;) {
        const fit = JSON.parse(window.gaborLab.panelShows() || 'null')?.fit;
        if (fit?.running) lines.add(fit.running);
        if (fit?.fitted) return { lines: [...lines], fit };
        if (performance.now() > deadline) return { lines: [...lines], fit };
        await new Promise(r => setTimeout(r, 10));
      }
    }, bytes);
    console.log(`progress lines: ${JSON.stringify(seen.lines)}; fitted: ${JSON.stringify(seen.fit)}`);
    assert.ok(seen.fit?.fitted, `no fit: ${JSON.stringify(seen)}`);
    assert.ok(seen.lines.length > 0, 'no progress line was shown');
    for (const line of seen.lines) {
      assert.match(line, /^fitting grass\.png: step [1-6] of 6, [0-9.]+ s, in the page's worker$/);
    }
    // The worker made the native table: the same lobes, the same agreement.
    const lobes = await page.evaluate(() => window.gaborLab.get('lobes'));
    const table = t => t.split(';').map(l => l.split(':').map(Number));
    const [ours, theirs] = [table(lobes), table(native.lobes)];
    assert.equal(ours.length, theirs.length, `${lobes} against ${native.lobes}`);
    ours.forEach((lobe, i) => lobe.forEach((v, k) =>
      assert.ok(Math.abs(v - theirs[i][k]) <= 1e-5 * Math.max(1, Math.abs(v)), `lobe ${i + 1}: ${lobe} against ${theirs[i]}`)));
    assert.ok(Math.abs(seen.fit.fitted.bhattacharyya - native.bhattacharyya) < 1e-6,
      `Bhattacharyya ${seen.fit.fitted.bhattacharyya} in the worker, ${native.bhattacharyya} natively`);
    assert.equal(seen.fit.fitted.lobes, native.count);
    assert.equal(seen.fit.inset, true);
    const [zoom, kernel] = await page.evaluate(() => [window.gaborLab.get('zoom'), window.gaborLab.get('kernel')]);
    assert.equal(zoom, 1, 'at zoom 1 one noise pixel is one exemplar pixel');
    assert.equal(kernel, 'gabor');
    const messages = await page.evaluate(() => window.gaborLab.messages());
    assert.ok(messages.some(m => /^grass\.png fitted by \d+ lobes .*zoom=1/.test(m)), messages.join(' | '));
    // The screenshot waits for a frame: on SwiftShader a 14-lobe table's full-resolution plane
    // takes many seconds (each pixel visits the widest lobe's cells for every impulse).
    await page.waitForTimeout(1000);
    await page.screenshot({ path: `${OUT}/fit-in-page.png`, timeout: 240_000 });
    // A file that is no image, and a truncated PNG: refused with a message, the noise stays.
    const png = readFileSync(photo);
    const refused = async (name, bytes) => {
      await page.evaluate(([n, b]) => window.gaborLab.loadFile(n, new Uint8Array(b)), [name, bytes]);
      const message = await page.waitForFunction(n => window.gaborLab.messages().find(m => m.startsWith(`${n} not fitted`)),
        name, { timeout: 60_000 });
      console.log(`refused: ${await message.jsonValue()}`);
    };
    await refused('notes.png', [...new TextEncoder().encode('not an image')]);
    await refused('cut.png', [...png.subarray(0, 2000)]);
    assert.equal(await page.evaluate(() => window.gaborLab.get('lobes')), lobes);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('the view maps its pixels one to one onto the screen, next to the panel too', async () => {
  // Fine stripes (the paper's Figure 2a): neighbouring columns are never the same at zoom 1,
  // unless a column of the image was drawn twice.
  const { context, page, errors } = await openReadyPage('?a=0.01&spectrum=false');
  try {
    await page.waitForTimeout(1500);
    const shot = await page.screenshot({ path: `${OUT}/one-to-one.png` });
    const { width, height, data } = await decoded(page, shot);
    const grey = (x, y) => data[4 * (y * width + x)];
    // Where the view starts: right of the panel's last flat column (its margin and its edge
    // line are one colour from top to bottom; the view is noise).
    const flat = x => { let same = 0; for (let y = 100; y < height - 100; y++) same += grey(x, y) === grey(x, 100) ? 1 : 0; return same === height - 200; };
    let left = Math.floor(width / 2);
    while (left > 0 && !flat(left - 1)) left--;
    assert.ok(left > 100 && left < width / 2, `the view starts at ${left}`);
    const repeats = (x0, x1) => {
      let same = 0, total = 0;
      for (let x = x0; x < x1; x++) for (let y = 100; y < height - 100; y++) {
        total++;
        if (grey(x, y) === grey(x + 1, y)) same++;
      }
      return same / total;
    };
    const next = repeats(left + 1, left + 25), elsewhere = repeats(left + 100, left + 400);
    console.log(`view from x = ${left}: neighbouring columns equal ${(next * 100).toFixed(2)} % next to the panel, ${(elsewhere * 100).toFixed(2)} % elsewhere`);
    assert.ok(next <= 2 * elsewhere + 0.01, `columns next to the panel repeat: ${next} against ${elsewhere}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test("the page shows the display mapping's greys: the noise's mean at mid-grey", async () => {
  // 0.5 + 0.5 n / (3σ) puts the mean at 128 of 255 (the CLI's PNG: 127.6); an sRGB texture that
  // egui took as encoded showed it at 64.
  const { context, page, errors } = await openReadyPage('?spectrum=false');
  try {
    await page.waitForTimeout(1500);
    const shot = await page.screenshot({ clip: { x: 500, y: 100, width: 600, height: 500 } });
    const { data } = await decoded(page, shot);
    let sum = 0;
    for (let k = 0; k < data.length; k += 4) sum += data[k];
    const mean = sum / (data.length / 4);
    console.log(`the plane's mean grey on screen: ${mean.toFixed(1)} of 255`);
    assert.ok(Math.abs(mean - 127.5) < 8, `mean grey ${mean}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
