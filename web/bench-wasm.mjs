// The sampler in WASM (node) against the native release build, side by side in one run.
// Run by scripts/bench.sh after web/build.sh; prints a table.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { initSync, poissonSample, polygonizeMetaballs } from './pkg/gabor_lab.js';

const ROOT = new URL('..', import.meta.url).pathname;
initSync({ module: readFileSync(new URL('./pkg/gabor_lab_bg.wasm', import.meta.url)) });
console.log('| radius | strategy | points | WASM s | native s | WASM / native |');
console.log('| --- | --- | --- | --- | --- | --- |');
for (const radius of [0.02, 0.01]) {
  for (const [strategy, k] of [['annulus', 30], ['sphere', 12]]) {
    let wasmBest = Infinity, nativeBest = Infinity, points = 0;
    for (let run = 0; run < 3; run++) {
      const start = performance.now();
      points = poissonSample(radius, k, strategy, 1, 1, 1, 0).length / 3;
      wasmBest = Math.min(wasmBest, (performance.now() - start) / 1000);
      const out = execFileSync(`${ROOT}target/release/gabor-lab`, ['sample', '--radius', String(radius),
        '--strategy', strategy, '--candidates', String(k)]).toString().trim().split('\n').pop();
      nativeBest = Math.min(nativeBest, JSON.parse(out).seconds);
    }
    console.log(`| ${radius} | ${strategy} | ${points} | ${wasmBest.toFixed(3)} | ${nativeBest.toFixed(3)} | ${(wasmBest / nativeBest).toFixed(2)} |`);
  }
}

// The metaballs' polygonization per frame (field, marching cubes, normals, curvature field): WASM
// against native (`gabor-lab bench polygonize`), median of 9 frames 1/60 s apart each.
const native = execFileSync(`${ROOT}target/release/gabor-lab`, ['bench', 'polygonize']).toString()
  .trim().split('\n').map(line => JSON.parse(line));
console.log('| metaballs resolution | triangles | WASM ms | native ms | WASM / native |');
console.log('| --- | --- | --- | --- | --- |');
for (const { resolution, triangles, ms } of native) {
  const times = [];
  for (let k = 1; k <= 9; k++) {
    const start = performance.now();
    polygonizeMetaballs(k / 60, resolution);
    times.push(performance.now() - start);
  }
  times.sort((a, b) => a - b);
  console.log(`| ${resolution} | ${triangles} | ${times[4].toFixed(2)} | ${ms.toFixed(2)} | ${(times[4] / ms).toFixed(2)} |`);
}
