// The WASM build of the sampler gives the same samples as the native CLI, bit for bit.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, mkdirSync } from 'node:fs';
import { initSync, poissonSample } from './pkg/gabor_lab.js';

const ROOT = new URL('..', import.meta.url).pathname;
const OUT = `${ROOT}target/browser-test`;
initSync({ module: readFileSync(new URL('./pkg/gabor_lab_bg.wasm', import.meta.url)) });

test('WASM and native sample the same points for the same seed', () => {
  mkdirSync(OUT, { recursive: true });
  for (const [strategy, k, box, seed] of [['sphere', 12, [1, 1, 1], 3], ['annulus', 30, [2, 1, 0.5], 8]]) {
    const wasm = poissonSample(0.04, k, strategy, ...box, seed);
    execFileSync(`${ROOT}target/debug/gabor-lab`, ['sample', '--radius', '0.04', '--candidates', String(k),
      '--strategy', strategy, '--box', box.join(','), '--seed', String(seed), '--out', `${OUT}/native.f32`]);
    const bytes = readFileSync(`${OUT}/native.f32`);
    const native = new Float32Array(bytes.buffer, bytes.byteOffset, bytes.length / 4);
    console.log(`${strategy}: ${wasm.length / 3} samples in WASM, ${native.length / 3} native`);
    assert.ok(wasm.length > 3000);
    assert.equal(wasm.length, native.length);
    assert.deepEqual(Array.from(wasm), Array.from(native));
  }
});

test('WASM refuses bad input with a message', () => {
  assert.throws(() => poissonSample(-1, 12, 'sphere', 1, 1, 1, 0), /radius -1 must be/);
  assert.throws(() => poissonSample(0.0005, 12, 'sphere', 1, 1, 1, 0), /budget/);
  assert.throws(() => poissonSample(0.1, 12, 'spiral', 1, 1, 1, 0), /allowed annulus, sphere/);
});
