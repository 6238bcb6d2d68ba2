#!/usr/bin/env bash
# Builds the browser app into web/pkg (ignored by git): cargo for wasm32 in release,
# wasm-bindgen for the JS glue, then wasm-opt. Prints the sizes.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

cargo rustc --lib --release --target wasm32-unknown-unknown --crate-type cdylib
rm -rf web/pkg
wasm-bindgen target/wasm32-unknown-unknown/release/gabor_lab.wasm --out-dir web/pkg --target web --no-typescript
wasm=web/pkg/gabor_lab_bg.wasm
raw_size=$(stat -c %s "$wasm")
# wasm-opt from npm's binaryen (web/package.json): Debian's (108) breaks modules that use
# reference types, as wasm-bindgen's output does. WASM_OPT=0 skips it (a faster, larger build).
if [ "${WASM_OPT:-1}" != 0 ]; then
  web/node_modules/.bin/wasm-opt -Oz --enable-bulk-memory --enable-nontrapping-float-to-int \
    --enable-sign-ext --enable-mutable-globals --enable-reference-types --enable-multivalue \
    -o "$wasm.opt" "$wasm"
  mv "$wasm.opt" "$wasm"
fi
size=$(stat -c %s "$wasm")
gz=$(gzip -9 -c "$wasm" | wc -c)
echo "web/build.sh: $wasm: $raw_size bytes from cargo, $size bytes served, $gz bytes gzipped"
