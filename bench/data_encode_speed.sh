#!/usr/bin/env bash
# Encode time of the data-driven cut against the middle cut (issue 4, item 5: within 3×), on a
# generated painted sample, all in the same run on the same machine.
#
#   bash bench/data_encode_speed.sh
#
# Environment: SALIENT (the CLI binary), VERTICES (1000000), RUNS (3, best of), OUT
# (out/bench/data_speed). Times are wall-clock seconds of the whole process, best of RUNS;
# ratio = time / middle-cut time. "every cell" sets --data-share 65536, so that every cell of 16
# or more vertices runs the saliency search (the paper's setting), as a worst case; "curvature"
# drives by curvature (computed by the encoder, on all cores) instead of colour.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

cd "$ROOT"
VERTICES=${VERTICES:-1000000}
RUNS=${RUNS:-3}
OUT=${OUT:-out/bench/data_speed}
need_tools
mkdir -p "$OUT"

mesh=$OUT/painted_$VERTICES.ply
[ -f "$mesh" ] || "$SALIENT" sample --kind painted --vertices "$VERTICES" -o "$mesh" -q

# best NAME ARGS...: best-of-RUNS seconds of `salient encode` with ARGS, into best_s.
best() {
  local name=$1; shift
  local i start end s
  best_s=""
  for ((i = 1; i <= RUNS; i++)); do
    start=$(date +%s%N)
    "$SALIENT" encode "$mesh" -o "$OUT/$name.spm" -q "$@" || die "encode $name failed"
    end=$(date +%s%N)
    s=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')
    if [ -z "$best_s" ] || awk -v s="$s" -v b="$best_s" 'BEGIN { exit !(s < b) }'; then best_s=$s; fi
  done
}

best middle --split middle
middle_s=$best_s
printf '| encode | seconds (best of %d) | ratio to middle | bytes |\n|---|---:|---:|---:|\n' "$RUNS"
printf '| middle | %s | 1.00 | %s |\n' "$middle_s" "$(file_bytes "$OUT/middle.spm")"
for config in "data:--split data" "data, every cell:--split data --data-share 65536" \
  "curvature:--split data --drive curvature" "curvature, every cell:--split data --drive curvature --data-share 65536"; do
  name=${config%%:*}
  # shellcheck disable=SC2086  # the arguments are meant to split
  best "${name//[ ,]/_}" ${config#*:}
  printf '| %s | %s | %s | %s |\n' "$name" "$best_s" "$(awk -v a="$best_s" -v b="$middle_s" 'BEGIN { printf "%.2f", a / b }')" \
    "$(file_bytes "$OUT/${name//[ ,]/_}.spm")"
done
