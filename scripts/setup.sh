#!/usr/bin/env bash
# Installs what building, testing and serving gabor-lab need on Debian 12, idempotently: quick
# when everything is there already. Needs root (or sudo) for apt, and rustup's cargo on PATH.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

WASM_BINDGEN_VERSION=0.2.130 # must equal the wasm-bindgen crate pinned in Cargo.toml

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

# Debian packages: lavapipe (the software Vulkan adapter the GPU tests run on), Chromium (the
# browser tests, WebGPU through SwiftShader), Node.js (the browser tests), Xvfb and the
# X libraries winit opens (the desktop window's test, tests/desktop.rs).
apt_packages=(mesa-vulkan-drivers libvulkan1 chromium xvfb xauth libxkbcommon0 libxkbcommon-x11-0
  libxcursor1 libxi6 libxrandr2 libx11-xcb1)
command -v node >/dev/null && command -v npm >/dev/null || apt_packages+=(nodejs npm)
missing=()
for p in "${apt_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  as_root apt-get update -q
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

command -v cargo >/dev/null || { echo "setup: cargo not found; install Rust with rustup (https://rustup.rs)" >&2; exit 1; }
rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown

if [ "$(wasm-bindgen --version 2>/dev/null)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
  echo "setup: building wasm-bindgen-cli $WASM_BINDGEN_VERSION (about a minute, once)"
  # Not --locked: its lock file pins a webpki-roots release the registry no longer serves.
  # Unoptimized: measured here, it builds in 59 s instead of 158 s at the release profile's
  # opt-level 3, and then takes 4.4 s instead of 0.8 s on this module, writing the same bytes.
  CARGO_PROFILE_RELEASE_OPT_LEVEL=0 CARGO_PROFILE_RELEASE_DEBUG=false \
    cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force
fi

# npm: playwright-core drives Debian's Chromium (it downloads no browser of its own).
if [ ! -d web/node_modules/playwright-core ] || [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
  (cd web && npm ci --no-audit --no-fund)
fi
