// The page as a student meets it, in Debian's headless Chromium: figures in a course page that
// let the page scroll until they are activated (web/gestures.js), labelled HTML controls for
// assistive technology (web/accessible-controls.js), and the surface panel's "Open file…".
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { ROOT, READY_TIMEOUT, serveDemo, openPath as openPage, waitReady } from './harness.mjs';

// Scrolling and frames are slow on SwiftShader on a busy machine: waits, not sleeps.
const WAIT = { timeout: 30_000, polling: 100 };

serveDemo();

// The course page's six figures, ready: their back ends.
async function waitLabs(page) {
  await page.waitForFunction(() => window.labsReady !== undefined);
  return page.evaluate(t => Promise.race([
    window.labsReady.then(labs => labs.map(l => l.backend()).join(','), e => `failed: ${e.message}`),
    new Promise(r => setTimeout(() => r('timeout'), t)),
  ]), READY_TIMEOUT);
}

// Figure `i` of the course page: { query, zoom, active } and the page's scrollY.
const figure = (page, i) => page.evaluate(async i => {
  const lab = (await window.labsReady)[i];
  return { query: lab.query(), zoom: lab.get('zoom'), active: lab.active(), scrollY: window.scrollY };
}, i);

// The middle of an element's box in the viewport.
async function middle(page, selector) {
  const box = await page.locator(selector).boundingBox();
  return [box.x + box.width / 2, box.y + box.height / 2];
}

// egui learns where the pointer is from mousemove: a wheel zooms about a hovered point only.
async function hover(page, [x, y]) {
  await page.mouse.move(x - 4, y);
  await page.mouse.move(x, y);
}

test('course page: the wheel scrolls the page over a figure until a click activates it; a click elsewhere, Escape give it back; ctrl+wheel always zooms', async () => {
  const { context, page, errors } = await openPage('web/course-example.html');
  try {
    assert.equal(await waitLabs(page), Array(6).fill('webgpu').join(','));
    const start = await figure(page, 0);
    assert.equal(start.active, false);
    assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector('#fig-noise')).touchAction), 'pan-y');
    // No figure holds the keyboard at the start (eframe focuses each as it starts); Tab brings
    // the keyboard's focus to Figure 1, and that activates it.
    assert.equal(await page.evaluate(() => document.activeElement === document.body), true);
    await page.keyboard.press('Tab');
    await page.waitForFunction(async () => (await window.labsReady)[0].active(), null, WAIT);
    await page.keyboard.press('Escape');
    await page.waitForFunction(async () => !(await window.labsReady)[0].active(), null, WAIT);
    // (a) Inactive: the page scrolls, the figure's view stays, and a hint says how to zoom (for
    // 1.5 s: recorded as it comes, since a wheel can take longer than that here).
    await page.evaluate(() => {
      window.__hints = [];
      new MutationObserver(records => records.forEach(r => r.addedNodes.forEach(n => {
        if (n.classList?.contains('gabor-lab-hint')) window.__hints.push(n.textContent);
      }))).observe(document.body, { childList: true, subtree: true });
    });
    const top = (await figure(page, 0)).scrollY;
    await hover(page, await middle(page, '#fig-noise'));
    await page.mouse.wheel(0, 200);
    await page.waitForFunction(y => window.scrollY > y, top, WAIT);
    assert.deepEqual(await page.evaluate(() => window.__hints), ['Click the figure to zoom and drag · or hold Ctrl and scroll']);
    let now = await figure(page, 0);
    assert.equal(now.query, start.query);
    assert.equal(now.zoom, start.zoom);
    // (b) A click activates it: the wheel zooms the figure and the page stays where it is.
    const at = await middle(page, '#fig-noise');
    await page.mouse.click(...at);
    await page.waitForFunction(async () => (await window.labsReady)[0].active(), null, WAIT);
    assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector('#fig-noise')).touchAction), 'none');
    assert.match(await page.evaluate(() => getComputedStyle(document.querySelector('#fig-noise')).outlineStyle), /solid/);
    const scrolled = (await figure(page, 0)).scrollY;
    await hover(page, at);
    await page.mouse.wheel(0, 200);
    await page.waitForFunction(async z => (await window.labsReady)[0].get('zoom') !== z, start.zoom, WAIT);
    await page.waitForTimeout(1500); // a scroll, were there one, would have come by now
    now = await figure(page, 0);
    assert.match(now.query, /zoom=/);
    assert.ok(now.zoom < start.zoom, `zoom ${now.zoom}`);
    assert.equal(now.scrollY, scrolled);
    // (c) A click outside the figure gives the wheel back to the page.
    await page.mouse.click(8, 8);
    await page.waitForFunction(async () => !(await window.labsReady)[0].active(), null, WAIT);
    const zoomed = now.zoom;
    await hover(page, await middle(page, '#fig-noise'));
    await page.mouse.wheel(0, 100);
    await page.waitForFunction(y => window.scrollY > y, scrolled, WAIT);
    assert.equal((await figure(page, 0)).zoom, zoomed);
    // (d) Ctrl+wheel zooms the inactive figure, and does not activate it.
    await page.waitForTimeout(1500);
    const before = await figure(page, 0);
    await hover(page, await middle(page, '#fig-noise'));
    await page.keyboard.down('Control');
    await page.mouse.wheel(0, -100);
    await page.keyboard.up('Control');
    await page.waitForFunction(async z => (await window.labsReady)[0].get('zoom') > z, zoomed, WAIT);
    now = await figure(page, 0);
    assert.equal(now.active, false);
    assert.equal(now.scrollY, before.scrollY);
    // Escape deactivates too; a figure's activation leaves the others inactive.
    await page.mouse.click(...await middle(page, '#fig-noise'));
    await page.waitForFunction(async () => (await window.labsReady)[0].active(), null, WAIT);
    assert.deepEqual(await page.evaluate(async () => (await window.labsReady).map(l => l.active())),
      [true, false, false, false, false, false]);
    await page.keyboard.press('Escape');
    await page.waitForFunction(async () => !(await window.labsReady)[0].active(), null, WAIT);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

// A one-finger swipe by CDP touch events, from (x, y) by dy; the finger rests before it lifts,
// so that no fling goes on scrolling afterwards.
async function swipe(page, x, y, dy) {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x, y }] });
  for (let k = 1; k <= 10; k++) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x, y: y + (dy * k) / 10 }] });
  }
  await page.waitForTimeout(300);
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x, y: y + dy }] });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

// Scrolls Figure 1 to 100 px from the top of the screen, once a swipe's fling has stopped.
async function showFigure(page) {
  await page.waitForFunction(async () => {
    const y = window.scrollY;
    await new Promise(r => setTimeout(r, 500));
    return window.scrollY === y;
  }, null, WAIT);
  await page.evaluate(() => window.scrollTo({ top: document.querySelector('#fig-noise').offsetTop - 100, behavior: 'instant' }));
  await page.waitForFunction(() => Math.abs(window.scrollY - (document.querySelector('#fig-noise').offsetTop - 100)) < 1, null, WAIT);
}

// On WebGL2, as many phones have it: every figure runs there (surfaces through data textures).
test('course page on a phone, WebGL2: a one-finger swipe over a figure scrolls the page; after a tap it pans the figure', async () => {
  const { context, page, errors } = await openPage('web/course-example.html',
    { flags: [], viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
  try {
    assert.equal(await waitLabs(page), Array(6).fill('webgl2').join(','));
    // Figure 1 in the top half of the screen, then a swipe up over it.
    await showFigure(page);
    const start = await figure(page, 0);
    const [x, y] = await middle(page, '#fig-noise');
    await swipe(page, x, y, -250);
    await page.waitForFunction(y => window.scrollY > y + 150, start.scrollY, WAIT);
    let now = await figure(page, 0);
    assert.equal(now.query, start.query);
    assert.equal(now.active, false);
    // A tap activates the figure; then a swipe pans it and the page stays.
    await showFigure(page);
    const [x2, y2] = await middle(page, '#fig-noise');
    await page.touchscreen.tap(x2, y2);
    await page.waitForFunction(async () => (await window.labsReady)[0].active(), null, WAIT);
    const scrolled = (await figure(page, 0)).scrollY;
    await swipe(page, x2, y2, -150);
    await page.waitForFunction(async () => /pan_y=/.test((await window.labsReady)[0].query()), null, WAIT);
    await page.waitForTimeout(1000);
    assert.equal((await figure(page, 0)).scrollY, scrolled, `the figure was at ${y2} and is at ${(await middle(page, '#fig-noise'))[1]}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('index.html (the full page): the wheel zooms without an activation', async () => {
  const { context, page, errors } = await openPage('index.html');
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.active()), true);
    const zoom = await page.evaluate(() => window.gaborLab.get('zoom'));
    await hover(page, [500, 360]);
    await page.mouse.wheel(0, -200);
    await page.waitForFunction(z => window.gaborLab.get('zoom') > z, zoom, WAIT);
    assert.match(await page.evaluate(() => window.gaborLab.query()), /zoom=/);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('assistive technology: labelled HTML controls for the settings, following the app both ways, with controls=none too', async () => {
  const { context, page, errors } = await openPage('index.html');
  try {
    assert.equal(await waitReady(page), 'ready');
    const a = page.getByRole('slider', { name: /Gaussian width/ });
    assert.equal(await a.count(), 1);
    assert.equal(await a.getAttribute('aria-valuetext'), '0.05');
    assert.equal(await a.inputValue(), '0.05');
    const kernel = page.getByRole('combobox', { name: 'kernel' });
    assert.equal(await kernel.inputValue(), 'gabor');
    assert.deepEqual(await kernel.locator('option').allTextContents(), ['gabor', 'isotropic', 'cosine', 'anisotropic']);
    // Hidden from the eye until a control in it has keyboard focus.
    const form = page.locator('form.gabor-lab-controls');
    assert.ok((await form.boundingBox()).width <= 1);
    await a.focus();
    assert.ok((await form.boundingBox()).width > 200, 'the form shows while it has focus');
    // The keyboard sets the app's value: one step of 0.001.
    await page.keyboard.press('ArrowRight');
    await page.waitForFunction(() => Math.abs(window.gaborLab.get('a') - 0.051) < 1e-6, null, WAIT);
    assert.match(await page.evaluate(() => window.gaborLab.query()), /(^|&)a=0\.051(&|$)/);
    // The app's value sets the control's.
    await page.evaluate(() => window.gaborLab.set('a', 0.2));
    await page.waitForFunction(() => document.querySelector('input[name=a]').getAttribute('aria-valuetext') === '0.2', null, WAIT);
    assert.equal(await a.inputValue(), '0.2');
    await kernel.selectOption('cosine');
    assert.equal(await page.evaluate(() => window.gaborLab.get('kernel')), 'cosine');
    await page.getByRole('checkbox', { name: 'compare' }).check();
    assert.equal(await page.evaluate(() => window.gaborLab.get('compare')), true);
    // Another mode, other controls; with no panel drawn, the controls are still there.
    await page.evaluate(() => { window.gaborLab.set('mode', 'surface'); window.gaborLab.set('controls', 'none'); });
    await page.getByRole('combobox', { name: 'mesh' }).waitFor(WAIT);
    assert.equal(await page.getByRole('combobox', { name: 'mode' }).inputValue(), 'surface');
    assert.equal(await page.getByRole('slider', { name: /Gaussian width/ }).getAttribute('aria-valuetext'), '0.2');
    assert.equal(await page.getByRole('checkbox', { name: 'spectrum' }).count(), 0); // the plane's
    assert.equal(await page.getByRole('slider', { name: /^zoom/ }).count(), 0);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

// The panel is drawn by egui: its widgets have no DOM; these are where index.html's panel puts
// them at 1280x720 (see the screenshot the test saves when they are not).
const SURFACE_TAB = [223, 54];
const OPEN_FILE = [195, 86];

test('surface panel: the first click on "Open file…" opens the file chooser, and the file chosen is loaded', async () => {
  const { context, page, errors } = await openPage('index.html');
  try {
    // Playwright intercepts file choosers only once it has told the browser to: a listener added
    // just before the click can be too late (the chooser then opens unseen and the click looks
    // lost), so it is added with the page, long before.
    const choosers = [];
    page.on('filechooser', chooser => choosers.push(chooser));
    assert.equal(await waitReady(page), 'ready');
    await page.mouse.click(...SURFACE_TAB);
    await page.waitForFunction(() => window.gaborLab.get('mode') === 'surface', null, WAIT);
    await page.waitForFunction(() => window.gaborLab.get('mesh') === 'bunny', null, WAIT);
    await page.waitForTimeout(500); // the panel laid out for the surface
    await page.mouse.click(...OPEN_FILE);
    for (const t = Date.now(); choosers.length === 0 && Date.now() - t < 5000;) await page.waitForTimeout(100);
    if (choosers.length === 0) await page.screenshot({ path: `${ROOT}target/student-open-file.png` });
    assert.equal(choosers.length, 1, 'the first click opened one file chooser');
    assert.equal(choosers[0].isMultiple(), false);
    await choosers[0].setFiles({ name: 'rabbit.glb', mimeType: 'model/gltf-binary', buffer: readFileSync(`${ROOT}assets/bunny.glb`) });
    await page.waitForFunction(() => window.gaborLab.get('mesh') === 'rabbit.glb', null, WAIT);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
