#!/usr/bin/env bash
# Runs every test: formatting, the Rust tests (CPU reference against the formulas, GPU against
# CPU on the lavapipe software adapter, shaders through naga, bad input, the CLI), then the
# browser build and the page's tests in Debian's headless Chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export PATH="$HOME/.cargo/bin:$PATH"
# The software adapter: lavapipe through Vulkan.
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}" WGPU_ADAPTER_NAME="${WGPU_ADAPTER_NAME:-llvmpipe}"

cargo fmt --check
cargo test --all-targets 2>&1 | grep -v "XDG_RUNTIME_DIR"
web/build.sh
(cd web && npm test)
