#!/usr/bin/env bash
# Builds the browser app into web/pkg (ignored by git): cargo for wasm32 in release,
# wasm-bindgen for the JS glue, then wasm-opt. Prints the sizes. When cargo's output has not
# changed since the last build, web/pkg is kept as it is (wasm-opt takes minutes), so a second
# start of the demo serves within seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
target_dir="${CARGO_TARGET_DIR:-target}"

cargo rustc --lib --profile web --target wasm32-unknown-unknown --crate-type cdylib
built="$target_dir/wasm32-unknown-unknown/web/gabor_lab.wasm"
wasm=web/pkg/gabor_lab_bg.wasm
stamp=web/pkg/.built-from
# What web/pkg was made from: cargo's module, and whether wasm-opt ran.
source_id="$(sha256sum "$built" | cut -d' ' -f1) wasm-opt=${WASM_OPT:-1}"
if [ -f "$wasm" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$source_id" ]; then
  echo "web/build.sh: web/pkg is up to date ($(stat -c %s "$wasm") bytes served, $(gzip -9 -c "$wasm" | wc -c) bytes gzipped)"
  exit 0
fi
rm -rf web/pkg
wasm-bindgen "$built" --out-dir web/pkg --target web --no-typescript
raw_size=$(stat -c %s "$wasm")
# wasm-opt from npm's binaryen (web/package.json): Debian's (108) breaks modules that use
# reference types, as wasm-bindgen's output does. WASM_OPT=0 skips it (a faster, larger build).
if [ "${WASM_OPT:-1}" != 0 ]; then
  web/node_modules/.bin/wasm-opt -Oz --enable-bulk-memory --enable-nontrapping-float-to-int \
    --enable-sign-ext --enable-mutable-globals --enable-reference-types --enable-multivalue --enable-simd \
    -o "$wasm.opt" "$wasm"
  mv "$wasm.opt" "$wasm"
fi
echo "$source_id" > "$stamp"
size=$(stat -c %s "$wasm")
gz=$(gzip -9 -c "$wasm" | wc -c)
echo "web/build.sh: $wasm: $raw_size bytes from cargo, $size bytes served, $gz bytes gzipped"
