#!/usr/bin/env bash
# Runs every test: formatting; the Rust tests (CPU reference against the formulas, GPU against
# CPU on the lavapipe software adapter, shaders through naga, bad input, the CLI: one binary,
# tests/it; the fuzzers; the desktop window); then the page's tests in Debian's headless Chromium
# on the browser build. The browser build runs beside the native build and the Rust tests (its
# long single-threaded step, whole-program optimization, leaves a core free), in a
# target folder of its own so that the two cargo runs do not wait for each other's lock.
# Each step's time is printed at the end; docs/testing.md says where the time goes.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export PATH="$HOME/.cargo/bin:$PATH"
# The software adapter: lavapipe through Vulkan. The tests render headless, so Mesa's
# device-select layer (which looks for a desktop session and says so on stderr) is off, as the
# CLI turns it off itself (src/main.rs).
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}" WGPU_ADAPTER_NAME="${WGPU_ADAPTER_NAME:-llvmpipe}"
export NODEVICE_SELECT="${NODEVICE_SELECT:-1}"

started=$SECONDS
steps=()
step() { steps+=("$(printf '%-28s %5d s' "$1" $((SECONDS - $2)))"); }

t=$SECONDS
cargo fmt --check
step "formatting" "$t"

mkdir -p target
web_log=target/web-build.log
t_web=$SECONDS
web/build.sh >"$web_log" 2>&1 &
web_build=$!
# On any failure from here, the work in the background stops too.
trap 'kill $web_build 2>/dev/null || true' EXIT

t=$SECONDS
# --timings: target/cargo-timings/cargo-timing.html, each crate's build time (docs/testing.md).
cargo test --all-targets --no-run --timings
step "native build" "$t"
# The fuzzers (one harness at a time, each on one core: tests/fuzz/main.rs) beside the rest.
t=$SECONDS
fuzz_log=target/fuzz.log
cargo test --test fuzz >"$fuzz_log" 2>&1 &
fuzz=$!
trap 'kill $web_build $fuzz 2>/dev/null || true' EXIT
cargo test --lib --test it --test desktop
fuzzed=0
wait $fuzz || fuzzed=$?
cat "$fuzz_log"
if [ $fuzzed != 0 ]; then
  echo "scripts/test.sh: the fuzzers failed (above)" >&2
  exit 1
fi
step "Rust tests" "$t"

t=$SECONDS
if ! wait $web_build; then
  cat "$web_log"
  echo "scripts/test.sh: the browser build failed (above)" >&2
  exit 1
fi
trap - EXIT
tail -n 1 "$web_log"
step "browser build (beside)" "$t_web"

t=$SECONDS
(cd web && npm test)
step "browser tests" "$t"

echo
echo "scripts/test.sh: every test passed in $((SECONDS - started)) s"
printf '  %s\n' "${steps[@]}"
