#!/usr/bin/env bash
# Total stream size with colours, salient --color rgb8 vs Draco -cl 10, at 10 and 14 bits, on the
# shared coloured meshes (issue 3's benchmark).
#
#   bash bench/color_vs_draco.sh [MESH_DIR]
#
# Both codecs read the same file: each mesh is rewritten by `salient convert --draco-compatible`
# (positions as float32; only nx ny nz and red green blue alpha kept, colours as uchar), which
# is what draco_encoder takes from a PLY. Draco then keeps less than that file holds: it drops
# unreferenced vertices, and it quantises nx ny nz as directions (-qn, 8 bits by default) even
# when they are not unit vectors. So two comparisons are printed:
#  - equal content (the headline): salient gets what Draco keeps, the file after
#    `convert --drop-unreferenced`, encoded with `--qn DRACO_QN --normals-as-directions`;
#  - salient's defaults on the file itself (every vertex kept, normals at 10 bits, non-unit
#    normals losslessly as scalars): more content than Draco's stream holds.
# bpv is over the vertices of the file for every column. Environment: SALIENT, DRACO_CL (10),
# DRACO_QN (8), OUT (out/bench/color), EXTRA (more salient encode flags, for both runs).
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

cd "$ROOT"
MESH_DIR=${1:-${MESH_DIR:-../shared/data/meshes}}
DRACO_CL=${DRACO_CL:-10}
DRACO_QN=${DRACO_QN:-8}
OUT=${OUT:-out/bench/color}
EXTRA=${EXTRA:-}
MODELS=(monkey2.obj frag_115.ply color.ply swirl_colorgradient.off colored_airplane.ply)

need_tools draco_encoder
[ -d "$MESH_DIR" ] || die "no mesh folder $MESH_DIR"
mkdir -p "$OUT"

table=$OUT/color_vs_draco.md
{
  echo "salient --color rgb8 $EXTRA vs draco_encoder -cl $DRACO_CL -qn $DRACO_QN, bits per vertex (8 × bytes / vertices of the file)"
  echo
  printf '| %-24s | %8s | %9s | %9s | %7s | %9s | %9s | %7s | %9s | %7s | %9s | %7s |\n' mesh vertices "s. 10" \
    "d. 10" "r. 10" "s. 14" "d. 14" "r. 14" "def. 10" "r. 10" "def. 14" "r. 14"
  printf '|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n' "$(printf -- '-%.0s' {1..26})" "---------:" "----------:" \
    "----------:" "--------:" "----------:" "----------:" "--------:" "----------:" "--------:" "----------:" "--------:"
} >"$table"

log_sum=0
log_sum_default=0
count=0
for name in "${MODELS[@]}"; do
  src=$MESH_DIR/$name
  if [ ! -f "$src" ]; then
    echo "skip $name: not in $MESH_DIR" >&2
    continue
  fi
  base=${name%.*}
  ply=$OUT/$base.ply
  same=$OUT/$base.equal.ply
  "$SALIENT" convert "$src" -o "$ply" --draco-compatible --quiet
  "$SALIENT" convert "$src" -o "$same" --draco-compatible --drop-unreferenced --quiet
  equal=()
  default=()
  for qp in 10 14; do
    # shellcheck disable=SC2086
    "$SALIENT" encode "$same" -o "$OUT/$base.$qp.spm" --qp "$qp" --color rgb8 --qn "$DRACO_QN" \
      --normals-as-directions $EXTRA --quiet --json >"$OUT/$base.$qp.json"
    # shellcheck disable=SC2086
    "$SALIENT" encode "$ply" -o "$OUT/$base.$qp.default.spm" --qp "$qp" --color rgb8 $EXTRA --quiet --json \
      >"$OUT/$base.$qp.default.json"
    draco_encoder -i "$ply" -o "$OUT/$base.$qp.drc" -qp "$qp" -qn "$DRACO_QN" -cl "$DRACO_CL" \
      >"$OUT/$base.$qp.draco.log" 2>&1 || die "draco_encoder failed on $ply (see $OUT/$base.$qp.draco.log)"
    vertices=$(field vertices "$OUT/$base.$qp.default.json")
    s_bytes=$(file_bytes "$OUT/$base.$qp.spm")
    f_bytes=$(file_bytes "$OUT/$base.$qp.default.spm")
    d_bytes=$(file_bytes "$OUT/$base.$qp.drc")
    equal+=("$(bpv "$((8 * s_bytes))" "$vertices")" "$(bpv "$((8 * d_bytes))" "$vertices")"
      "$(awk -v s="$s_bytes" -v d="$d_bytes" 'BEGIN { printf "%.3f", s / d }')")
    default+=("$(bpv "$((8 * f_bytes))" "$vertices")" "$(awk -v s="$f_bytes" -v d="$d_bytes" 'BEGIN { printf "%.3f", s / d }')")
    log_sum=$(awk -v a="$log_sum" -v s="$s_bytes" -v d="$d_bytes" 'BEGIN { printf "%.12f", a + log(s / d) }')
    log_sum_default=$(awk -v a="$log_sum_default" -v s="$f_bytes" -v d="$d_bytes" 'BEGIN { printf "%.12f", a + log(s / d) }')
    count=$((count + 1))
  done
  printf '| %-24s | %8s | %9s | %9s | %7s | %9s | %9s | %7s | %9s | %7s | %9s | %7s |\n' "$name" "$vertices" \
    "${equal[@]}" "${default[@]}" >>"$table"
done

[ "$count" -gt 0 ] || die "none of ${MODELS[*]} found in $MESH_DIR"
geomean=$(awk -v a="$log_sum" -v n="$count" 'BEGIN { printf "%.3f", exp(a / n) }')
geomean_default=$(awk -v a="$log_sum_default" -v n="$count" 'BEGIN { printf "%.3f", exp(a / n) }')
{
  echo
  echo "s. = salient on what Draco keeps (\`convert --drop-unreferenced\`, \`--qn $DRACO_QN --normals-as-directions\`),"
  echo "d. = Draco, r. = salient bytes / Draco bytes (< 1: smaller), at 10 and 14 bits;"
  echo "def. = salient's defaults on the whole file (unreferenced vertices kept, normals at 10 bits, non-unit"
  echo "normals kept as scalars), with its ratio to the same Draco stream."
  echo "Geometric mean of the ratio over $count (mesh, bits) cases, equal content: $geomean"
  echo "Geometric mean of the ratio over $count (mesh, bits) cases, salient's defaults: $geomean_default"
} >>"$table"
cat "$table"
echo
echo "(table saved as $table)"
