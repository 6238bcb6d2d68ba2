#!/usr/bin/env bash
# Runs every test: formatting; the Rust tests (CPU reference against the formulas, GPU against
# CPU on the lavapipe software adapter, shaders through naga, bad input, the CLI: one binary,
# tests/it; the fuzzers; the desktop window); then the page's tests in Debian's headless Chromium
# on the browser build. The browser build runs beside the native build and the Rust tests (its
# long single-threaded step, whole-program optimization, leaves a core free), in a
# target folder of its own so that the two cargo runs do not wait for each other's lock.
# Each step's time is printed at the end; docs/testing.md says where the time goes.
set -euo pipefail
again=0
case "${1:-}" in
  --again) again=1 ;;
  "") ;;
  *)
    echo "usage: scripts/test.sh [--again]   (--again: run every test even if nothing changed)" >&2
    exit 2
    ;;
esac
cd "$(dirname "$0")/.."
scripts/setup.sh
export PATH="$HOME/.cargo/bin:$PATH"
# The software adapter: lavapipe through Vulkan. The tests render headless, so Mesa's
# device-select layer (which looks for a desktop session and says so on stderr) is off, as the
# CLI turns it off itself (src/main.rs).
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}" WGPU_ADAPTER_NAME="${WGPU_ADAPTER_NAME:-llvmpipe}"
export NODEVICE_SELECT="${NODEVICE_SELECT:-1}"

# A second run with nothing changed: every input of the tests (each file git sees, with its
# content; the tools' versions; the settings in the environment) goes into one key, written when
# every test has passed. When the key is the same as the last pass's, nothing the tests read has
# changed since, and the run says so instead of repeating them; `scripts/test.sh --again` (or a
# clean clone, as CI's) runs them all.
inputs_key() {
  # Outside a git checkout there is no list of inputs: a key that never matches.
  git rev-parse --is-inside-work-tree >/dev/null 2>&1 || { date +%s%N; return; }
  git ls-files -z -co --exclude-standard | sort -z | while IFS= read -r -d '' f; do
    if [ -f "$f" ]; then printf '%s\n' "$f"; fi
  done >target/test-inputs.list
  git hash-object --stdin-paths <target/test-inputs.list | paste -d' ' target/test-inputs.list -
  rustc -vV
  cargo -V
  node --version
  wasm-bindgen --version
  dpkg-query -W mesa-vulkan-drivers chromium xvfb || true
  env | grep -E '^(RUST|CARGO|WGPU|MESA|VK_|NODEVICE|LIBGL)' | sort || true
}
mkdir -p target
passed_stamp=target/test-passed
key="$(inputs_key | sha256sum | cut -d' ' -f1)"
if [ $again = 0 ] && [ -f "$passed_stamp" ] && [ "$(head -n 1 "$passed_stamp")" = "$key" ]; then
  echo "scripts/test.sh: nothing the tests read has changed since every test passed on" \
    "$(sed -n 2p "$passed_stamp") (inputs $key)."
  echo "  $(sed -n 3p "$passed_stamp")"
  echo "  scripts/test.sh --again runs them all again."
  exit 0
fi
rm -f "$passed_stamp"

started=$SECONDS
steps=()
step() { steps+=("$(printf '%-28s %5d s' "$1" $((SECONDS - $2)))"); }

t=$SECONDS
cargo fmt --check
step "formatting" "$t"

web_log=target/web-build.log
t_web=$SECONDS
web/build.sh >"$web_log" 2>&1 &
web_build=$!
# On any failure from here, the work in the background stops too.
trap 'kill $web_build 2>/dev/null || true' EXIT

t=$SECONDS
# What the steps below run, and the CLI they call, built once: the library's unit tests, the
# integration tests, the fuzzers and the desktop self-test (the sampling benchmark's example needs
# the feature bench-baseline: scripts/bench.sh builds it). --timings writes
# target/cargo-timings/cargo-timing.html, each crate's build time (docs/testing.md).
tested=(--lib --test it --test fuzz --test desktop)
cargo test "${tested[@]}" --no-run --timings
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
summary="every test passed in $((SECONDS - started)) s"
echo "scripts/test.sh: $summary"
printf '  %s\n' "${steps[@]}"
# Written whole (beside, then moved), and only when the inputs did not change during the run.
if [ "$(inputs_key | sha256sum | cut -d' ' -f1)" = "$key" ]; then
  printf '%s\n%s\n%s\n' "$key" "$(date -u '+%Y-%m-%d %H:%M UTC')" "$summary" >"$passed_stamp.new"
  mv "$passed_stamp.new" "$passed_stamp"
fi
