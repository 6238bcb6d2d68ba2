// The samples view (the paper's Figure 6): Bridson's sampler runs in the page's worker while the
// frames go on, with progress; without workers it runs in the frames; a run over the budget is
// refused with a message.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { OUT, CLI, serveDemo, openPage, waitReady } from './harness.mjs';

serveDemo();

test('samples mode: Bridson runs in the sampler worker, with progress, and the page keeps its frames', async () => {
  const { context, page, errors, warnings } = await openPage('?mode=samples&radius=0.16&box=6');
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('mode')), 'samples');
    assert.deepEqual(await page.evaluate(() => window.gaborLab.get('box')), [6, 6, 6]);
    await page.screenshot({ path: `${OUT}/samples.png` });
    // About 440 000 samples. In the page's frames (8 ms each) SwiftShader's slow frames made
    // 200 000 take 16.7 s against 0.3 s natively; in the worker it takes what the sampler needs.
    // Follow the frames and the progress from set() to the first frame after the run.
    await page.evaluate(() => window.gaborLab.set('radius', 0.07));
    const run = await page.evaluate(() => new Promise(resolve => {
      const start = performance.now();
      let last = start, maxGap = 0, frames = 0, busy = 0;
      const counts = [];
      // The progress is also read between frames: while SwiftShader is busy Chromium may hold
      // the frames back for most of the run (2 frames in 1 s seen once).
      const timer = setInterval(() => {
        if (window.gaborLab.sampling()) counts.push(window.gaborLab.sampledSoFar());
      }, 20);
      const tick = now => {
        maxGap = Math.max(maxGap, now - last);
        busy = now - start;
        if (window.gaborLab.sampling()) {
          frames++;
          counts.push(window.gaborLab.sampledSoFar());
        }
        last = now;
        if (now - start < 30000 && (window.gaborLab.sampling() || now - start < 300)) requestAnimationFrame(tick);
        else {
          clearInterval(timer);
          resolve({ maxGap, frames, busy, counts, done: !window.gaborLab.sampling() });
        }
      };
      requestAnimationFrame(tick);
    }));
    const native = JSON.parse(execFileSync(CLI, ['sample', '--radius', '0.07', '--box', '6,6,6'])
      .toString().trim().split('\n').pop());
    const progress = [...new Set(run.counts)];
    console.log(`sampling ${native.points} samples: ${(run.busy / 1000).toFixed(2)} s in the page (worker), `
      + `${native.seconds.toFixed(2)} s natively (the CLI, same run); ${run.frames} frames meanwhile, `
      + `longest gap ${run.maxGap.toFixed(0)} ms; progress ${progress.length} distinct counts`);
    assert.ok(run.done, 'the run finished');
    assert.ok(native.points > 400000, `${native.points} samples`);
    // The run went to the worker: the page never fell back to sampling in its frames (it says so
    // when it does), and its frames went on meanwhile. The times are figures (printed above,
    // and in web/bench-page.mjs), not bounds: they follow the machine's load.
    assert.ok(!warnings.some(w => /sampling in the page/.test(w)), warnings.join('\n'));
    // The page's progress comes from the worker: it rises during the run, and never past the end.
    assert.ok(progress.length >= 2, `progress seen: ${progress}`);
    assert.ok(progress.every((c, i) => i === 0 || c >= progress[i - 1]), `progress went back: ${progress}`);
    assert.ok(Math.max(...progress) <= native.points);
    // The page stays live: no frame waits on the sampler.
    assert.ok(run.frames >= 2, `only ${run.frames} frames during the run`);
    // A radius that would make a billion samples is refused with a message; the page goes on.
    // The refusal shows within a frame or two; drawing the 438 000 samples on SwiftShader can
    // make a frame take many seconds (once over 30 s in a full run), so the wait is long and
    // the time it took is printed, not bounded.
    const refusedAt = Date.now();
    await page.evaluate(() => window.gaborLab.set('radius', 0.0001));
    await page.waitForFunction(() => document.getElementById('messages').textContent.includes("app's limit"),
      null, { timeout: 180_000 });
    console.log(`the refusal showed ${Date.now() - refusedAt} ms after set()`);
    assert.match(await page.textContent('#messages'), /more than the app's limit of 4000000/);
    assert.equal(await page.evaluate(() => window.gaborLab.sampling()), false);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('samples mode without workers: the page samples in its frames instead, and says nothing is wrong', async () => {
  // A page whose Worker cannot start (a strict CSP, an old embed): the run's error sends it
  // back to the page's frames.
  const { context, page, errors, warnings } = await openPage('?mode=samples&radius=0.3&box=6', {
    viewport: { width: 800, height: 600 },
    init: () => { window.Worker = function () { throw new Error('no workers here'); }; },
  });
  try {
    assert.equal(await waitReady(page), 'ready');
    await page.waitForFunction(() => !window.gaborLab.sampling(), null, { timeout: 60_000 });
    await page.evaluate(() => window.gaborLab.set('radius', 0.25));
    await page.waitForFunction(() => window.gaborLab.sampling(), null, { timeout: 10_000 }).catch(() => {});
    await page.waitForFunction(() => !window.gaborLab.sampling(), null, { timeout: 60_000 });
    assert.deepEqual(await page.evaluate(() => window.gaborLab.messages()), []);
    assert.ok(warnings.some(w => /sampler worker could not start.*sampling in the page/.test(w)), warnings.join('\n'));
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
