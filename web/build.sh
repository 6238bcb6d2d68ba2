#!/usr/bin/env bash
# Builds the browser app into web/pkg (ignored by git): cargo for wasm32 (the `web` profile:
# optimized for size, whole-program LTO), then wasm-bindgen for the JS glue, without the function
# names (0.9 MB of the module, 270 kB gzipped). Prints the sizes. When cargo's output has not
# changed since the last build, web/pkg is kept as it is, so a second start of the demo serves
# within seconds. Its cargo output goes to a target folder of its own (target/web-build), so that
# it can run beside the native build (scripts/test.sh does).
#
# No wasm-opt: measured on this module, `wasm-opt -Oz` takes 108 s for 0.4 % less gzipped
# (2 441 191 -> 2 430 300 bytes) and `-O1` 30 s for 0.6 %; the names were most of what it removed.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target/web-build}"

cargo rustc --lib --profile web --target wasm32-unknown-unknown --crate-type cdylib
built="$CARGO_TARGET_DIR/wasm32-unknown-unknown/web/gabor_lab.wasm"
wasm=web/pkg/gabor_lab_bg.wasm
stamp=web/pkg/.built-from
# What web/pkg was made from: cargo's module and the glue's version.
source_id="$(sha256sum "$built" | cut -d' ' -f1) $(wasm-bindgen --version)"
if [ -f "$wasm" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$source_id" ]; then
  echo "web/build.sh: web/pkg is up to date ($(stat -c %s "$wasm") bytes, $(gzip -9 -c "$wasm" | wc -c) bytes gzipped)"
  exit 0
fi
# Made beside web/pkg and moved into place whole, so that an interrupted build leaves no half.
rm -rf web/pkg.new
wasm-bindgen "$built" --out-dir web/pkg.new --target web --no-typescript --remove-name-section
echo "$source_id" > web/pkg.new/.built-from
rm -rf web/pkg
mv web/pkg.new web/pkg
echo "web/build.sh: $wasm: $(stat -c %s "$wasm") bytes, $(gzip -9 -c "$wasm" | wc -c) bytes gzipped"
