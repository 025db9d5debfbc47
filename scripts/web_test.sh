#!/usr/bin/env bash
# The browser decoder's tests (web/): installs what they need (scripts/setup.sh with WEB=1:
# emscripten, chromium, node), builds the native CLI that makes the reference streams, the
# WebAssembly package (npm ci && npm run build) and the viewer, then runs the Node tests
# (byte-identical to the native decoder, hostile streams) and the tests in headless chromium.
# Exits non-zero on any failure. Prints the package's gzipped size.
#
# Environment: BUILD_DIR (native build, default build), JOBS.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-build}
export BUILD_DIR

WEB=1 BUILD_TARGETS=salient bash "$ROOT/scripts/setup.sh"
export SALIENT="$ROOT/$BUILD_DIR/tools/salient/salient"
[[ "$BUILD_DIR" = /* ]] && SALIENT="$BUILD_DIR/tools/salient/salient"

cd "$ROOT/web"
echo "web_test: npm ci"
npm ci --no-audit --no-fund --loglevel=error
echo "web_test: npm run build"
npm run build --silent
wasm_gz=$(gzip -9 < dist/salient_wasm.wasm | wc -c)
js_gz=$(cat dist/salient_wasm.js src/decoder.js src/ply.js src/index.js | gzip -9 | wc -c)
echo "web_test: package size $((wasm_gz + js_gz)) bytes gzipped (gzip -9 of the .wasm $wasm_gz + of the JS files together $js_gz)"
echo "web_test: node tests"
npm test --silent
echo "web_test: browser tests"
npm run test:browser --silent
echo "web_test: all passed"
