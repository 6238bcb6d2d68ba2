#!/usr/bin/env bash
# Prints the benchmark figures (not a test): CPU reference evaluations per second, GPU time per
# 1024² frame on the software adapter (lavapipe; set WGPU_BACKEND/WGPU_ADAPTER_NAME for another),
# and the release WASM size, raw and gzipped.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export PATH="$HOME/.cargo/bin:$PATH"
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}" WGPU_ADAPTER_NAME="${WGPU_ADAPTER_NAME:-llvmpipe}"
cargo build --bin gabor-lab 2>&1 | tail -n 1
target/debug/gabor-lab bench --size 1024 --frames 5 2>&1 | grep -v XDG_RUNTIME_DIR
web/build.sh 2>&1 | tail -n 1
