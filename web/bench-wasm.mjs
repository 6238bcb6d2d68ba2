// The sampler in WASM (node) against the native release build, side by side in one run.
// Run by scripts/bench.sh after web/build.sh; prints a table.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { initSync, poissonSample } from './pkg/gabor_lab.js';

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
