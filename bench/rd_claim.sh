#!/usr/bin/env bash
# The paper's claim, measured (issue 4, item 6): middle against data-driven cuts on the shared
# coloured meshes at 2, 3, 4 and 6 bits per vertex, with `salient rd`.
#
#   bash bench/rd_claim.sh [MESH_DIR]
#
# Writes out/bench/rd/<mesh>/ (rd.csv, rd.json, plots, side-by-side pictures) and a summary
# table; with PUBLISH=1 also copies the table and the plots into docs/results/ for RESULTS.md.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

cd "$ROOT"
MESH_DIR=${1:-${MESH_DIR:-../shared/data/meshes}}
OUT=${OUT:-out/bench/rd}
RATES=${RATES:-2,3,4,6}
MODELS=(monkey2.obj frag_115.ply color.ply swirl_colorgradient.off colored_airplane.ply)
[ -d "$MESH_DIR" ] || die "no mesh folder $MESH_DIR"
mkdir -p "$OUT"

for name in "${MODELS[@]}"; do
  [ -f "$MESH_DIR/$name" ] || { echo "skip $name: not in $MESH_DIR" >&2; continue; }
  echo "rd: $name" >&2
  # shellcheck disable=SC2086  # RD_ARGS is meant to split
  "$SALIENT" rd "$MESH_DIR/$name" --split middle,data --rates "$RATES" -o "$OUT/${name%.*}" --quiet ${RD_ARGS:-}
done

table=$OUT/rd_claim.md
# One row per (mesh, rate) with both modes side by side, then the claim's three figures.
awk -F, -v models="${MODELS[*]}" -v out="$OUT" '
  BEGIN {
    n = split(models, m, " ")
    printf "| mesh | bpv | ΔE middle | ΔE data | SSIM middle | SSIM data | Hausdorff middle | Hausdorff data |\n"
    printf "|---|---:|---:|---:|---:|---:|---:|---:|\n"
    for (i = 1; i <= n; i++) {
      base = m[i]; sub(/\.[a-z]+$/, "", base)
      file = out "/" base "/rd.csv"
      if ((getline line < file) <= 0) continue
      while ((getline line < file) > 0) {
        split(line, f, ",")
        if (f[2] == "full") continue
        key = base SUBSEP f[2]
        if (f[1] == "middle") { dm[key] = f[8]; sm[key] = f[10]; hm[key] = f[6] }
        else { dd[key] = f[8]; sd[key] = f[10]; hd[key] = f[6]; order[++rows] = key }
      }
      close(file)
    }
    for (r = 1; r <= rows; r++) {
      key = order[r]; split(key, k, SUBSEP)
      printf "| %s | %s | %.2f | %.2f | %.3f | %.3f | %.4f | %.4f |\n", k[1], k[2], dm[key], dd[key], sm[key], sd[key], hm[key], hd[key]
      if (dd[key] < dm[key]) better++
      ssim_m += sm[key]; ssim_d += sd[key]
      if (hm[key] > 0) { ratio += hd[key] / hm[key]; nr++ }
    }
    if (rows > 0) {
      printf "\nColour error lower with data-driven cuts in %d of %d (mesh, rate) cases (%.0f%%; target 70%%).\n", better, rows, 100 * better / rows
      printf "Mean SSIM: middle %.3f, data %.3f (target: data higher).\n", ssim_m / rows, ssim_d / rows
      printf "Mean Hausdorff ratio data / middle: %.2f (target: at most 1.5).\n", ratio / nr
    }
  }' >"$table"

# Lossless sizes of both modes, from the "full" rows.
{
  echo
  echo "| mesh | lossless bytes middle | lossless bytes data | data / middle |"
  echo "|---|---:|---:|---:|"
  for name in "${MODELS[@]}"; do
    csv=$OUT/${name%.*}/rd.csv
    [ -f "$csv" ] || continue
    awk -F, -v mesh="${name%.*}" '$2 == "full" { b[$1] = $3 }
      END { printf "| %s | %d | %d | %.3f |\n", mesh, b["middle"], b["data"], b["data"] / b["middle"] }' "$csv"
  done
} >>"$table"
cat "$table"

if [ "${PUBLISH:-0}" = 1 ]; then
  mkdir -p docs/results
  cp "$table" docs/results/rd_claim.md
  for name in "${MODELS[@]}"; do
    base=${name%.*}
    [ -d "$OUT/$base" ] || continue
    mkdir -p "docs/results/$base"
    cp "$OUT/$base"/rd.csv "$OUT/$base"/rd_*.png "$OUT/$base"/side_by_side_4.png "docs/results/$base/"
  done
  echo "(published to docs/results/)"
fi
