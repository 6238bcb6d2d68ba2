// The page when things go wrong: a GPU error shows in the messages; a lost device brings the app
// back with the same settings, file and pixels, or, with no GPU left, a notice over the canvas
// whose button tries again; `ready` settles and readPixels answers in a mode that cannot draw.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { ROOT, serveDemo, openPage, waitReady, readPixels, settledPixels } from './harness.mjs';

serveDemo();

test('a GPU error shows in the messages; a lost device: the page starts the app again with the same settings, file and pixels', async () => {
  // Duck.gltf embeds its buffer (the page has no folder to read one from).
  const duck = JSON.parse(readFileSync(`${ROOT}tests/data/gltf/Duck.gltf`, 'utf8'));
  // A small figure: the duck is drawn at full resolution before and after the loss.
  const { context, page, errors } = await openPage('?mode=surface&seed=5&colormap=viridis', { viewport: { width: 320, height: 240 } });
  try {
    assert.equal(await waitReady(page), 'ready');
    await page.evaluate((text) => window.gaborLab.loadMesh('Duck.gltf', new TextEncoder().encode(text)), JSON.stringify(duck));
    await page.waitForFunction(() => window.gaborLab.get('mesh') === 'Duck.gltf', null, { timeout: 60_000 });
    // The duck drawn, every sample uploaded.
    const drawn = async () => {
      await page.waitForFunction(async () => (await window.gaborLab.readPixels()).values.some(Number.isFinite),
        null, { timeout: 120_000, polling: 200 });
      return settledPixels(page);
    };
    const before = await drawn();
    assert.equal(before.height, 240, 'no message strip over the view');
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
    await context.close();
  }
});

test('a lost device where no GPU is left: a notice over the canvas, and its button starts the app again', async () => {
  const { context, page, errors } = await openPage('?seed=5&colormap=viridis', { viewport: { width: 640, height: 480 } });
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
    await context.close();
  }
});

test('ready settles and readPixels answers in a mode that cannot draw and with a refused value', async () => {
  // A surface whose samples are refused (a = 1 with 256 impulses per kernel would take billions):
  // ready resolves, no spinner, the reason is shown, and readPixels rejects with a reason.
  {
    const { context, page, errors } = await openPage('?mode=surface&a=1&impulses=256');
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
      await context.close();
    }
  }
  // A radius that would make billions of samples: refused with a message, the page is ready,
  // readPixels in the samples mode says why it has nothing to read, and the slider left the
  // value alone.
  {
    const { context, page, errors } = await openPage('?mode=samples&radius=0.00001&candidates=500');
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
      await context.close();
    }
  }
});
