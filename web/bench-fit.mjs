// A photograph's fit natively (`gabor-lab fit`, the release build unless GABOR_LAB_CLI names
// another) against the same fit in the page's sampler worker (index.html in Debian's headless
// Chromium: `loadFile`, then the fit's own seconds from `panelShows().fit`), the three
// photographs of tests/data/exemplars side by side in one run, best of three each. Each fit in a
// page of its own, before the page draws any fitted table: on SwiftShader that draw runs on the
// same CPU cores as the worker and would be measured with it. Beside them the module's fit in
// node (the same WASM and V8, with no page drawing beside it). Prints a table; asserts nothing
// (timings follow the machine's load). Run by scripts/bench.sh after web/build.sh.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { ROOT, startServer, openPath, waitReady, closeBrowsers } from './harness.mjs';
import { initSync, FitInWorker } from './pkg/gabor_lab.js';

initSync({ module: readFileSync(new URL('./pkg/gabor_lab_bg.wasm', import.meta.url)) });

// The module's fit in node, the worker's steps in one go: its own seconds.
function fitInNode(name, bytes) {
  const fit = new FitInWorker(name, bytes, JSON.stringify({}));
  try {
    while (!fit.step()) { /* the next step */ }
    return JSON.parse(fit.outcome()).seconds;
  } finally {
    fit.free();
  }
}

const CLI = process.env.GABOR_LAB_CLI ?? `${ROOT}target/release/gabor-lab`;
const PHOTOS = ['brick.png', 'grass.png', 'gravel.png'];
const RUNS = 3;

const stopServer = await startServer();

// The fit's own seconds in the worker of a fresh page.
async function fitInPage(name, bytes) {
  const { context, page } = await openPath('index.html', { viewport: { width: 1280, height: 720 } });
  try {
    if (await waitReady(page) !== 'ready') throw new Error('the page did not start');
    // The page at rest first (no view drawn for a second): its first draws, at the lowered and
    // then the full resolution, would run on the cores the worker uses.
    for (let last = -1; ;) {
      const draws = await page.evaluate(() => window.gaborLab.viewDraws());
      if (draws === last) break;
      last = draws;
      await page.waitForTimeout(1000);
    }
    return await page.evaluate(async ([n, b]) => {
      const [frames, draws] = [window.gaborLab.frames(), window.gaborLab.viewDraws()];
      window.gaborLab.loadFile(n, new Uint8Array(b));
      for (;;) {
        const fit = JSON.parse(window.gaborLab.panelShows() || 'null')?.fit;
        if (fit?.fitted) {
          return { ...fit.fitted, frames: window.gaborLab.frames() - frames, draws: window.gaborLab.viewDraws() - draws };
        }
        await new Promise(r => setTimeout(r, 20));
      }
    }, [name, bytes]);
  } finally {
    await context.close();
  }
}

try {
  console.log(`native: ${CLI}`);
  console.log('| photograph | pixels | lobes | native s | WASM in node s | worker s | worker / native | page frames, view draws during the fit |');
  console.log('| --- | --- | --- | --- | --- | --- | --- | --- |');
  for (const name of PHOTOS) {
    const path = `${ROOT}tests/data/exemplars/${name}`;
    let native = Infinity, node = Infinity, worker = Infinity, line = null, lobes = 0, page = '';
    for (let run = 0; run < RUNS; run++) {
      line = JSON.parse(execFileSync(CLI, ['fit', '--example', path, '--out', '/dev/null']).toString());
      native = Math.min(native, line.seconds);
      node = Math.min(node, fitInNode(name, readFileSync(path)));
      const fitted = await fitInPage(name, [...readFileSync(path)]);
      if (fitted.seconds < worker) page = `${fitted.frames}, ${fitted.draws}`;
      worker = Math.min(worker, fitted.seconds);
      lobes = fitted.lobes;
    }
    const [w, h] = line.size;
    console.log(`| ${name} | ${w} × ${h} | ${lobes} | ${native.toFixed(3)} | ${node.toFixed(3)} | ${worker.toFixed(3)} | ${(worker / native).toFixed(2)} | ${page} |`);
  }
} finally {
  await closeBrowsers();
  stopServer();
}
