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
# Every split mode this build knows: "data" joins "middle" once the library accepts it (probed on a
# tiny painted sample: the data-driven cut needs colours to drive it).
splits=middle
"$SALIENT" sample --kind painted --vertices 100 -o "$OUT/probe.ply" -q
if "$SALIENT" encode "$OUT/probe.ply" -o "$OUT/probe.spm" --split data -q 2>/dev/null; then splits=middle,data; fi
rm -f "$OUT/probe.ply" "$OUT/probe.spm"
echo "== rate-distortion: split modes $splits at 1, 2, 4, 8 bpv and in full, measured against the sample"
"$SALIENT" rd "$OUT/painted.ply" -o "$OUT/rd" --split "$splits" --rates 1,2,4,8 --qp 14
echo
# rd.csv as an aligned table: text columns to the left, numbers to the right.
awk -F, '{ for (i = 1; i <= NF; ++i) { cell[NR, i] = $i; if (length($i) > w[i]) w[i] = length($i) } n = NF }
  END { for (r = 1; r <= NR; ++r) { line = ""
          for (i = 1; i <= n; ++i) line = line sprintf(i <= 2 ? "%-*s  " : "%*s  ", w[i], cell[r, i])
          sub(/ +$/, "", line); print line } }' "$OUT/rd/rd.csv"
echo "(hausdorff and rms relative to the bounding-box diagonal; color_dE in CIE76 units; psnr in dB)"

echo
echo "Files are in $ROOT/$OUT:"
echo "  painted.ply            the generated sample (colours red, green, blue: coded in the stream)"
echo "  painted.spm            the progressive stream"
echo "  painted_<level>.ply    the decoded levels of detail (open them in MeshLab or Blender)"
echo "  decode_<level>.json    what each decode reported"
echo "  rd/rd.csv, rd/rd.json  the rate-distortion table above (and Draco's size, when draco_encoder is here)"
echo "  rd/rd_*.png            Hausdorff, colour error and SSIM against rate, one line per split mode"
echo "  rd/side_by_side_*.png  the original and each split mode's level at each rate, same viewpoint"
