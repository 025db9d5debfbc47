#!/usr/bin/env bash
# Levels of detail against their targets (issue 10, item 6; issue 4, item 6 before it): middle
# against data-driven cuts on the shared coloured meshes at 2, 3, 4 and 6 bits per vertex with
# `salient rd --qp 10` (the setting of the Lee–Lavoué–Dupont comparison), each level beside the
# simplifier's reference at its vertex count, and a generated scalar field (heat on horse.off,
# bench/heat_field.cpp) driven by `--drive scalar:temperature` against middle cuts at 1–4 bpv.
#
#   bash bench/rd_claim.sh [MESH_DIR]
#
# Writes out/bench/rd/<mesh>/ (rd.csv, rd.json, plots, side-by-side pictures) and the report
# out/bench/rd/rd_claim.md; with PUBLISH=1 also copies the report, each mesh's rd.csv, plots and
# side-by-side pictures at 2 and 4 bpv into docs/results/ for docs/RESULTS.md §4. Not run in CI:
# 3 to 4 minutes on 2 shared cores (173 and 224 s measured; frag_115, 64k vertices, a third),
# each level's reference doubling the measuring of the sweep. Environment: RATES,
# HEAT_RATES, QP, RD_ARGS (more `salient rd` flags), OUT, SALIENT, HEAT_FIELD.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

cd "$ROOT"
MESH_DIR=${1:-${MESH_DIR:-../shared/data/meshes}}
OUT=${OUT:-out/bench/rd}
RATES=${RATES:-2,3,4,6}
HEAT_RATES=${HEAT_RATES:-1,2,3,4}
QP=${QP:-10}
HEAT_FIELD=${HEAT_FIELD:-$ROOT/build/bench/heat_field}
MODELS=(swirl_colorgradient.off monkey2.obj colored_airplane.ply frag_115.ply color.ply)
HEAT_BASE=horse.off
[ -d "$MESH_DIR" ] || die "no mesh folder $MESH_DIR"
need_tools
[ -x "$HEAT_FIELD" ] || die "no heat_field at $HEAT_FIELD (cmake --build build --target heat_field)"
mkdir -p "$OUT"
start=$(date +%s)

meshes=()
for name in "${MODELS[@]}"; do
  [ -f "$MESH_DIR/$name" ] || { echo "skip $name: not in $MESH_DIR" >&2; continue; }
  echo "rd: $name" >&2
  # shellcheck disable=SC2086  # RD_ARGS is meant to split
  "$SALIENT" rd "$MESH_DIR/$name" --qp "$QP" --split middle,data --drive color --rates "$RATES" \
    -o "$OUT/${name%.*}" --quiet ${RD_ARGS:-}
  meshes+=("${name%.*}")
done
heat=
if [ -f "$MESH_DIR/$HEAT_BASE" ]; then
  heat=heat_${HEAT_BASE%.*}
  echo "rd: $heat (temperature from bench/heat_field on $HEAT_BASE)" >&2
  mkdir -p "$OUT/$heat"
  "$HEAT_FIELD" "$MESH_DIR/$HEAT_BASE" "$OUT/$heat/input.ply"
  # shellcheck disable=SC2086
  "$SALIENT" rd "$OUT/$heat/input.ply" --qp "$QP" --split middle,data --drive scalar:temperature \
    --rates "$HEAT_RATES" -o "$OUT/$heat" --quiet ${RD_ARGS:-}
else
  echo "skip the heat field: no $HEAT_BASE in $MESH_DIR" >&2
fi
seconds=$(($(date +%s) - start))

csvs=()
for m in "${meshes[@]}"; do csvs+=("$OUT/$m/rd.csv"); done
[ -n "$heat" ] && csvs+=("$OUT/$heat/rd.csv")
[ "${#csvs[@]}" -gt 0 ] || die "no mesh measured"
table=$OUT/rd_claim.md
awk -F, -v meshes="${meshes[*]}" -v heat="$heat" -v qp="$QP" -v rates="$RATES" -v heat_rates="$HEAT_RATES" \
  -v seconds="$seconds" -f bench/rd_claim_report.awk "${csvs[@]}" >"$table"
cat "$table"

if [ "${PUBLISH:-0}" = 1 ]; then
  mkdir -p docs/results
  cp "$table" docs/results/rd_claim.md
  for base in "${meshes[@]}" $heat; do
    mkdir -p "docs/results/$base"
    cp "$OUT/$base"/rd.csv "$OUT/$base"/rd_*.png "docs/results/$base/"
    [ "$base" = "$heat" ] && rm -f "docs/results/$base/rd_color_dE.png"  # "no colours: nothing to plot"
    for f in "$OUT/$base"/side_by_side_4.png "$OUT/$base"/side_by_side_2.png; do
      [ -f "$f" ] && cp "$f" "docs/results/$base/"
    done
  done
  echo "(published to docs/results/)"
fi
