#!/usr/bin/env bash
# Stream size of salient vs Draco on the classic uncoloured models, same quantisation (-qp 14).
#
#   bash bench/size_vs_draco.sh [MESH_DIR]
#
# MESH_DIR defaults to ../shared/data/meshes (relative to the repository root). Environment:
# SALIENT (the CLI binary), QP (14), DRACO_CL (10), OUT (out/bench/size).
#
# Both codecs read the same file: each model is first rewritten by `salient convert
# --positions-only` as a binary PLY with float32 positions (draco_encoder reads PLY and OBJ, not
# OFF, and only float32 or int32 coordinates). The vertex and face counts are checked against
# the original; positions change only by float rounding, far below the 14-bit grid.
# bpv = 8 × bytes / vertices of the full mesh; ratio = salient bytes / Draco bytes (< 1: smaller).
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

cd "$ROOT"
MESH_DIR=${1:-${MESH_DIR:-../shared/data/meshes}}
QP=${QP:-14}
DRACO_CL=${DRACO_CL:-10}
OUT=${OUT:-out/bench/size}
MODELS=(fandisk horse armadillo ChineseDragon-10kv mannequin triceratops)

need_tools draco_encoder
[ -d "$MESH_DIR" ] || die "no mesh folder $MESH_DIR"
mkdir -p "$OUT"

# Vertex and face counts in an OFF header (the first line after "OFF" that is not a comment).
off_counts() {
  awk 'NR == 1 { sub(/^[A-Z]*OFF/, ""); if (NF >= 2) { print $1, $2; exit } next }
       /^[ \t]*(#|$)/ { next }
       { print $1, $2; exit }' "$1"
}

table=$OUT/size_vs_draco.md
{
  echo "salient $("$SALIENT" --version | sed 's/^salient //'), draco_encoder -qp $QP -cl $DRACO_CL, salient --qp $QP"
  echo
  printf '| %-20s | %9s | %9s | %9s | %9s | %9s | %9s | %7s |\n' model vertices faces salient geometry \
    connect. draco ratio
  printf '|%s|%s|%s|%s|%s|%s|%s|%s|\n' "$(printf -- '-%.0s' {1..22})" "----------:" "----------:" \
    "----------:" "----------:" "----------:" "----------:" "--------:"
} >"$table"

log_sum=0
count=0
for model in "${MODELS[@]}"; do
  src=""
  for ext in off ply obj; do
    if [ -f "$MESH_DIR/$model.$ext" ]; then src=$MESH_DIR/$model.$ext; break; fi
  done
  if [ -z "$src" ]; then
    echo "skip $model: not in $MESH_DIR" >&2
    continue
  fi

  ply=$OUT/$model.ply
  "$SALIENT" convert "$src" -o "$ply" --positions-only --quiet
  "$SALIENT" encode "$ply" -o "$OUT/$model.spm" --qp "$QP" --quiet --json >"$OUT/$model.encode.json"
  "$SALIENT" info --json "$OUT/$model.spm" >"$OUT/$model.info.json"
  draco_encoder -i "$ply" -o "$OUT/$model.drc" -qp "$QP" -cl "$DRACO_CL" >"$OUT/$model.draco.log" 2>&1 ||
    die "draco_encoder failed on $ply (see $OUT/$model.draco.log)"

  vertices=$(field vertices "$OUT/$model.encode.json")
  faces=$(field faces "$OUT/$model.encode.json")
  if [[ $src == *.off ]]; then
    read -r off_v off_f < <(off_counts "$src")
    if [ "$off_v" != "$vertices" ] || [ "$off_f" != "$faces" ]; then
      echo "note: $model: the file says $off_v vertices, $off_f faces; the reader gave $vertices, $faces" >&2
    fi
  fi
  s_bytes=$(file_bytes "$OUT/$model.spm")
  d_bytes=$(file_bytes "$OUT/$model.drc")
  s_bpv=$(bpv "$((8 * s_bytes))" "$vertices")
  d_bpv=$(bpv "$((8 * d_bytes))" "$vertices")
  g_bpv=$(bpv "$(field geometry_bits "$OUT/$model.info.json")" "$vertices")
  c_bpv=$(bpv "$(field connectivity_bits "$OUT/$model.info.json")" "$vertices")
  ratio=$(awk -v s="$s_bytes" -v d="$d_bytes" 'BEGIN { printf "%.3f", s / d }')
  log_sum=$(awk -v a="$log_sum" -v s="$s_bytes" -v d="$d_bytes" 'BEGIN { printf "%.12f", a + log(s / d) }')
  count=$((count + 1))
  printf '| %-20s | %9s | %9s | %9s | %9s | %9s | %9s | %7s |\n' "$model" "$vertices" "$faces" "$s_bpv" "$g_bpv" \
    "$c_bpv" "$d_bpv" "$ratio" >>"$table"
done

[ "$count" -gt 0 ] || die "none of ${MODELS[*]} found in $MESH_DIR"
geomean=$(awk -v a="$log_sum" -v n="$count" 'BEGIN { printf "%.3f", exp(a / n) }')
{
  echo
  echo "Columns: bits per vertex (8 × bytes / vertices of the full mesh); geometry and connect. are the"
  echo "information content salient reports for those parts (salient info); ratio = salient bytes / Draco bytes."
  echo "Geometric mean of the ratio over $count models: $geomean"
} >>"$table"
cat "$table"
echo
echo "(table saved as $table; streams and converted meshes in $OUT/)"
