#!/usr/bin/env bash
# Prints the benchmark figures (not a test), from release builds:
# - the 2D noise: CPU reference evaluations per second, GPU time per 1024² frame on the software
#   adapter (lavapipe; set WGPU_BACKEND / WGPU_ADAPTER_NAME for another);
# - the surface noise's frame time against the total number of samples, and against brute force;
# - what filtering and the anisotropic kernel cost (plane 1024², bunny 1280×720 and 320×180);
# - the metaballs' polygonization and upload per frame, the animated scene's frame, the lookup's
#   samples per fragment and what visiting only the support saves;
# - the Poisson-disk sampler against the fast_poisson crate, natively, then in WASM (node)
#   against native in the same run, and the metaballs' polygonization in WASM against native;
# - the release WASM size, raw and gzipped;
# - a photograph's fit natively against the page's sampler worker (Chromium), side by side;
# - the page on SwiftShader: frames per second during a scripted drag, with and without dynamic
#   resolution, and the scales chosen.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export PATH="$HOME/.cargo/bin:$PATH"
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}" WGPU_ADAPTER_NAME="${WGPU_ADAPTER_NAME:-llvmpipe}"
cargo build --release --features bench-baseline --bin gabor-lab --example bench_sampling 2>&1 | tail -n 1
echo "== 2D noise"
target/release/gabor-lab bench --size 1024 --frames 5
echo "== Surface noise: the bunny at 1280x720 for about 10 k, 100 k and 1 M samples"
target/release/gabor-lab bench surface
echo "== Filtering and the anisotropic kernel: frame-time ratios side by side"
target/release/gabor-lab bench filtering
echo "== The evolving surface (metaballs) and the lookup per fragment"
target/release/gabor-lab bench evolution
echo "== Poisson-disk sampling, unit cube, native"
target/release/examples/bench_sampling
echo "== WASM build"
web/build.sh 2>&1 | tail -n 1
echo "== Poisson-disk sampling and the metaballs' polygonization, WASM (node) against native"
(cd web && node bench-wasm.mjs)
echo "== Noise by example: a photograph's fit natively against the page's worker"
(cd web && node bench-fit.mjs)
echo "== The page (SwiftShader): frames per second during a 5-second drag"
(cd web && node bench-page.mjs)
