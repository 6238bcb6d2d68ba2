#!/usr/bin/env bash
# Runs every test: formatting, the Rust tests (CPU reference against the formulas, GPU against
# CPU on the lavapipe software adapter, shaders through naga, bad input, the CLI), then the
# browser build and the page's tests in Debian's headless Chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export PATH="$HOME/.cargo/bin:$PATH"
# The software adapter: lavapipe through Vulkan. The tests render headless, so Mesa's
# device-select layer (which looks for a desktop session and says so on stderr) is off, as the
# CLI turns it off itself (src/main.rs).
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}" WGPU_ADAPTER_NAME="${WGPU_ADAPTER_NAME:-llvmpipe}"
export NODEVICE_SELECT="${NODEVICE_SELECT:-1}"

cargo fmt --check
cargo test --all-targets
web/build.sh
(cd web && npm test)
