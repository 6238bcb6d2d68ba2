// The plane in the page (index.html, WebGPU on SwiftShader): the pixels the renderer drew held to
// the CPU reference (the CLI's --backend cpu --raw), per pixel and per frame, filtered at 1/16 and
// at device scale 2; set() moves the spectrum; the URL query and share links set and carry the
// state, and a reload shows the same pixels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { OUT, REFERENCE_SIGMA, serveDemo, openPage, waitReady, readPixels, cpuPlane, maxDiff } from './harness.mjs';

serveDemo();

// In-place radix-2 FFT of (re, im) with the given stride.
function fft(re, im, n, offset, stride) {
  for (let i = 1, j = 0; i < n; i++) {
    let bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      const a = offset + i * stride, b = offset + j * stride;
      [re[a], re[b]] = [re[b], re[a]];
      [im[a], im[b]] = [im[b], im[a]];
    }
  }
  for (let len = 2; len <= n; len <<= 1) {
    const ang = -2 * Math.PI / len;
    for (let i = 0; i < n; i += len) {
      for (let k = 0; k < len / 2; k++) {
        const wr = Math.cos(ang * k), wi = Math.sin(ang * k);
        const a = offset + (i + k) * stride, b = offset + (i + k + len / 2) * stride;
        const xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
        re[b] = re[a] - xr; im[b] = im[a] - xi;
        re[a] += xr; im[a] += xi;
      }
    }
  }
}

// Power-weighted centroid (cycles per pixel) of the Hann-windowed periodogram of the centred
// n × n crop, over the half-plane facing `dir`.
function spectrumCentroid({ width, height, values }, n, dir) {
  const x0 = (width - n) >> 1, y0 = (height - n) >> 1;
  const re = new Float64Array(n * n), im = new Float64Array(n * n);
  let mean = 0;
  for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) mean += values[(y0 + y) * width + x0 + x];
  mean /= n * n;
  const hann = i => 0.5 - 0.5 * Math.cos(2 * Math.PI * (i + 0.5) / n);
  for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) {
    re[y * n + x] = (values[(y0 + y) * width + x0 + x] - mean) * hann(x) * hann(y);
  }
  for (let y = 0; y < n; y++) fft(re, im, n, y * n, 1);
  for (let x = 0; x < n; x++) fft(re, im, n, x, n);
  let sx = 0, sy = 0, total = 0;
  for (let ky = 0; ky < n; ky++) for (let kx = 0; kx < n; kx++) {
    const fx = (kx < n / 2 ? kx : kx - n) / n, fy = (ky < n / 2 ? ky : ky - n) / n;
    if (fx * dir[0] + fy * dir[1] <= 0) continue;
    const p = re[ky * n + kx] ** 2 + im[ky * n + kx] ** 2;
    sx += fx * p; sy += fy * p; total += p;
  }
  return [sx / total, sy / total];
}

function assertPeakAt(pixels, f0, omega0) {
  const n = 256;
  const dir = [Math.cos(omega0), Math.sin(omega0)];
  const [cx, cy] = spectrumCentroid(pixels, n, dir);
  const error = Math.hypot(cx - f0 * dir[0], cy - f0 * dir[1]) * n;
  console.log(`spectrum centroid (${cx.toFixed(4)}, ${cy.toFixed(4)}) for F0 ${f0}, ω0 ${omega0}: ${error.toFixed(2)} bins off`);
  assert.ok(error < 2, `centroid ${error} bins from F0 (cos ω0, sin ω0)`);
}

test('WebGPU: the page renders, readPixels matches the CPU reference, set() moves the spectrum', async () => {
  const { context, page, errors } = await openPage('');
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.backend()), 'webgpu');
    await page.screenshot({ path: `${OUT}/webgpu.png` });

    // The renderer's own target against the CPU reference at the same size and view.
    const pixels = await readPixels(page);
    assert.ok(pixels.width > 256 && pixels.height > 256, `view ${pixels.width}x${pixels.height}`);
    const cpu = cpuPlane(pixels.width, pixels.height, [], 'cpu');
    const diff = maxDiff(cpu, pixels.values);
    console.log(`browser WebGPU vs CPU reference: max |difference| ${diff.toExponential(3)} over ${cpu.length} pixels`);
    assert.ok(diff <= 1e-3 * 3 * REFERENCE_SIGMA, `max difference ${diff}`);

    // The impulses made once per frame by a compute pass: the same pixels.
    await page.evaluate(() => window.gaborLab.set('plane_impulses', 'per-frame'));
    const perFrameDiff = maxDiff(cpu, (await readPixels(page)).values);
    console.log(`browser WebGPU, impulses per frame, vs CPU reference: max |difference| ${perFrameDiff.toExponential(3)}`);
    assert.ok(perFrameDiff <= 1e-3 * 3 * REFERENCE_SIGMA, `max difference ${perFrameDiff}`);
    assert.ok(!(await page.evaluate(() => window.gaborLab.messages())).some(m => /plane_impulses/.test(m)));
    await page.evaluate(() => window.gaborLab.set('plane_impulses', 'per-pixel'));

    await page.evaluate(() => window.gaborLab.set('a', 0.02));
    assertPeakAt(await readPixels(page), 0.0625, Math.PI / 4);
    await page.evaluate(() => { window.gaborLab.set('omega0', -1.2); window.gaborLab.set('f0', 0.1); });
    assert.equal(await page.evaluate(() => window.gaborLab.get('omega0')), -1.2);
    assertPeakAt(await readPixels(page), 0.1, -1.2);

    const refused = await page.evaluate(() => {
      try { window.gaborLab.set('a', NaN); return 'accepted'; } catch (e) { return e.message; }
    });
    assert.match(refused, /a: .*allowed: 0\.005 to 1/);
    assert.equal(await page.evaluate(() => window.gaborLab.get('a')), 0.02);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('filtering: zoomed out to 1/16 with compare, the page matches the CPU reference and the filtered half fades', async () => {
  const query = '?zoom=0.0625&kernel=anisotropic&aspect=3&compare=true';
  const { context, page, errors } = await openPage(query);
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('filtering')), 'anisotropic');
    assert.equal(await page.evaluate(() => window.gaborLab.get('aspect')), 3);
    const pixels = await readPixels(page);
    const cpu = cpuPlane(pixels.width, pixels.height, ['zoom=0.0625', 'kernel=anisotropic', 'aspect=3', 'compare=true'], 'cpu-filtered');
    const diff = maxDiff(cpu, pixels.values);
    console.log(`browser WebGPU vs CPU, zoom 1/16, anisotropic kernel, compare: max |difference| ${diff.toExponential(3)}`);
    assert.ok(diff <= 1e-3 * 3 * REFERENCE_SIGMA, `max difference ${diff}`);
    // Left half point-sampled (full contrast, aliased), right half filtered (faded toward 0).
    const rms = (from, to) => {
      let sum = 0, n = 0;
      for (let j = 0; j < pixels.height; j++) {
        for (let i = from; i < to; i++) { sum += pixels.values[j * pixels.width + i] ** 2; n++; }
      }
      return Math.sqrt(sum / n);
    };
    const half = Math.floor(pixels.width / 2);
    const [left, right] = [rms(0, half), rms(half, pixels.width)];
    console.log(`zoom 1/16: RMS of the point-sampled half ${left.toFixed(3)}, of the filtered half ${right.toFixed(3)}`);
    assert.ok(right < 0.5 * left, `filtered ${right} vs point-sampled ${left}`);
    await page.screenshot({ path: `${OUT}/compare.png` });
    // The outputs by name, and a value out of range refused with the allowed one.
    await page.evaluate(() => window.gaborLab.set('output', 'phase'));
    assert.equal(await page.evaluate(() => window.gaborLab.get('output')), 'phase');
    const refused = await page.evaluate(() => {
      try { window.gaborLab.set('filter_width', 9); return 'accepted'; } catch (e) { return e.message; }
    });
    assert.match(refused, /filter_width: .*allowed: 0\.1 to 4/);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('the URL query sets the initial state and a bad value shows a message', async () => {
  const { context, page, errors } = await openPage('?kernel=isotropic&a=0.03&f0=NaN&colormap=viridis');
  try {
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('kernel')), 'isotropic');
    assert.equal(await page.evaluate(() => window.gaborLab.get('a')), 0.03);
    assert.equal(await page.evaluate(() => window.gaborLab.get('f0')), 0.0625);
    await page.waitForFunction(() => document.getElementById('messages').textContent.includes('f0'));
    const shown = await page.textContent('#messages');
    assert.match(shown, /f0: .*allowed: 0 to 0\.5/);
    await page.screenshot({ path: `${OUT}/query.png` });
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('zoom is per CSS pixel: at device scale 2 the view is the CLI image at twice the zoom', async () => {
  const { context, page, errors } = await openPage('?zoom=0.5&controls=compact&spectrum=false', { viewport: { width: 400, height: 300 }, scale: 2 });
  try {
    assert.equal(await waitReady(page), 'ready');
    const p = await readPixels(page);
    const diff = maxDiff(cpuPlane(p.width, p.height, ['zoom=1'], 'cpu-scale2'), p.values);
    console.log(`device scale 2, zoom 0.5: ${p.width}x${p.height} px, max |page - CLI at zoom 1| ${diff.toExponential(3)}`);
    assert.equal(p.width, 800);
    assert.ok(diff <= 1e-3 * 3 * REFERENCE_SIGMA, `${diff}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('share links: the address bar follows the state, a reload shows the same pixels, every name round-trips', async () => {
  const { context, page, errors } = await openPage('?controls=compact', { viewport: { width: 640, height: 480 } });
  try {
    assert.equal(await waitReady(page), 'ready');
    await page.evaluate(() => { window.gaborLab.set('a', 0.03); window.gaborLab.set('kernel', 'isotropic'); window.gaborLab.set('pan_x', 1234.5); });
    await page.waitForFunction(() => window.location.search.includes('a=0.03') && window.location.search.includes('pan_x=1234.5'));
    const search = await page.evaluate(() => window.location.search);
    assert.equal(search, `?${await page.evaluate(() => window.gaborLab.query())}`);
    const before = await readPixels(page);
    await page.reload();
    assert.equal(await waitReady(page), 'ready');
    assert.equal(await page.evaluate(() => window.gaborLab.get('kernel')), 'isotropic');
    const after = await readPixels(page);
    assert.deepEqual([after.width, after.height], [before.width, before.height]);
    assert.ok(after.values.every((v, k) => v === before.values[k]), 'the reloaded view differs');
    // Every name: set(name, get(name)) changes nothing (the names from the unknown-name message).
    const known = await page.evaluate(() => {
      try { window.gaborLab.set('no_such_name', 1); return ''; } catch (e) { return e.message; }
    });
    const names = known.split('known: ')[1].split(', ');
    assert.ok(names.length >= 25, `${names.length} names: ${names}`);
    const failures = await page.evaluate(names => {
      const out = [];
      const query = window.gaborLab.query();
      for (const name of names) {
        try { window.gaborLab.set(name, window.gaborLab.get(name)); } catch (e) { out.push(`${name}: ${e.message}`); }
      }
      if (window.gaborLab.query() !== query) out.push(`query changed: ${query} -> ${window.gaborLab.query()}`);
      return out;
    }, names);
    assert.deepEqual(failures, []);
    // Scroll to zoom, then double-click to reset: nothing keeps moving after the reset.
    await page.mouse.move(320, 240);
    await page.mouse.wheel(0, -300);
    await page.waitForTimeout(200);
    assert.notEqual(await page.evaluate(() => window.gaborLab.get('zoom')), 1);
    await page.mouse.dblclick(320, 240);
    await page.waitForTimeout(600);
    assert.deepEqual(await page.evaluate(() => [window.gaborLab.get('zoom'), window.gaborLab.get('pan_x'), window.gaborLab.get('pan_y')]), [1, 0, 0]);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
