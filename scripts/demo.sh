#!/usr/bin/env bash
# The main job on a generated sample: make a painted mesh, encode it, decode it at a few rates,
# and print what each level holds. Files go to out/demo/.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-build}
export BUILD_DIR
OUT=out/demo
VERTICES=${VERTICES:-20000}

# The demo needs only the CLI; scripts/test.sh builds everything.
BUILD_TARGETS=salient bash "$ROOT/scripts/setup.sh"
cd "$ROOT"
SALIENT=$BUILD_DIR/tools/salient/salient
mkdir -p "$OUT"

# field KEY FILE: a number or word from the CLI's flat --json output (one key per line).
field() { sed -n "s/^ *\"$1\": *\"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}$/\1/p" "$2" | head -n 1; }

echo
echo "== sample"
"$SALIENT" sample --kind painted --vertices "$VERTICES" -o "$OUT/painted.ply"

echo
echo "== encode"
"$SALIENT" encode "$OUT/painted.ply" -o "$OUT/painted.spm" --qp 14

echo
echo "== decode at a few rates (bpv = 8 x bytes / vertices of the full mesh)"
levels=(1 2 4 8 full)
rows=()
for level in "${levels[@]}"; do
  if [ "$level" = full ]; then
    name=full
    rate=()
  else
    name=${level}bpv
    rate=(--bpv "$level")
  fi
  "$SALIENT" decode "$OUT/painted.spm" -o "$OUT/painted_$name.ply" "${rate[@]}" --json >"$OUT/decode_$name.json"
  j=$OUT/decode_$name.json
  rows+=("$(printf '%-6s %10s %8.3f %10s %10s %9s  %s' "$name" "$(field bytes_used "$j")" "$(field bpv "$j")" \
    "$(field vertices "$j")" "$(field faces "$j")" "$(field complete "$j")" "$OUT/painted_$name.ply")")
done

printf '%-6s %10s %8s %10s %10s %9s  %s\n' level bytes bpv vertices faces complete file
for r in "${rows[@]}"; do echo "$r"; done

echo
echo "== stream"
"$SALIENT" info "$OUT/painted.spm"

echo
echo "Files are in $ROOT/$OUT:"
echo "  painted.ply            the generated sample (colours red, green, blue; not coded yet)"
echo "  painted.spm            the progressive stream"
echo "  painted_<level>.ply    the decoded levels of detail (open them in MeshLab or Blender)"
echo "  decode_<level>.json    what each decode reported"
