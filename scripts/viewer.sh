#!/usr/bin/env bash
# Opens the browser viewer (web/viewer) on a local Vite server: installs what is missing
# (scripts/setup.sh with WEB=1), builds the CLI and the WebAssembly decoder, encodes a painted
# sample twice (data-driven and middle cuts) and its Draco file, and prints the URLs.
#
#   bash scripts/viewer.sh [STREAM.spm]     # a .spm of your own is served as samples/yours.spm
#
# Environment: PORT (5173), VERTICES of the sample (200000).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PORT=${PORT:-5173}
VERTICES=${VERTICES:-200000}
WEB=1 BUILD_TARGETS=salient bash "$ROOT/scripts/setup.sh"
SALIENT=$ROOT/${BUILD_DIR:-build}/tools/salient/salient

cd "$ROOT/web"
[ -d node_modules ] || npm ci --no-audit --no-fund --loglevel=error
[ -f dist/salient_wasm.js ] || npm run build --silent
samples=viewer/public/samples
mkdir -p "$samples"
if [ ! -f "$samples/painted-data.spm" ]; then
  "$SALIENT" sample --kind painted --vertices "$VERTICES" -o "$samples/painted.ply" --quiet
  "$SALIENT" encode "$samples/painted.ply" -o "$samples/painted-data.spm" --split data --quiet
  "$SALIENT" encode "$samples/painted.ply" -o "$samples/painted-middle.spm" --quiet
  draco_encoder -i "$samples/painted.ply" -o "$samples/painted.drc" -qp 14 -cl 7 >/dev/null
fi
[ $# -ge 1 ] && cp "$1" "$samples/yours.spm"
base="http://127.0.0.1:$PORT/"
echo "viewer: ${base}?src=samples/painted-data.spm"
echo "viewer: ${base}?src=samples/painted-data.spm&src2=samples/painted-middle.spm   (data-driven | middle cuts)"
echo "viewer: ${base}?src=samples/painted-data.spm&src2=samples/painted.drc          (salient | Draco)"
[ $# -ge 1 ] && echo "viewer: ${base}?src=samples/yours.spm"
echo "viewer: or drop .spm files on the page; Ctrl-C stops the server"
exec npx vite viewer --host 127.0.0.1 --port "$PORT" --strictPort
