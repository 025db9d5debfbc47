#!/usr/bin/env bash
# Whole-process speed and peak memory of salient vs Draco on a generated ~1M-vertex sphere,
# both measured in the same run on the same machine.
#
#   bash bench/speed_vs_draco.sh
#
# Environment: SALIENT (the CLI binary), VERTICES (1000000), RUNS (3, best of), QP (14),
# DRACO_CL (7, draco_encoder's default), OUT (out/bench/speed).
# Times are wall-clock seconds of the whole process (reading, coding, writing), best of RUNS;
# ratio = salient time / Draco time (< 1: salient faster). Peak RSS is /usr/bin/time's
# "Maximum resident set size" (the largest over the runs), divided by the vertex count.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

cd "$ROOT"
VERTICES=${VERTICES:-1000000}
RUNS=${RUNS:-3}
QP=${QP:-14}
DRACO_CL=${DRACO_CL:-7}
OUT=${OUT:-out/bench/speed}
TIME=/usr/bin/time

need_tools draco_encoder draco_decoder
[ -x "$TIME" ] || die "$TIME not found (Debian package time; scripts/setup.sh installs it)"
mkdir -p "$OUT"

# measure NAME CMD...: runs CMD RUNS times; sets best_s (seconds) and peak_kb (KiB).
measure() {
  local name=$1; shift
  local i start end s kb
  best_s=""
  peak_kb=0
  for ((i = 1; i <= RUNS; i++)); do
    start=$(date +%s%N)
    if ! "$TIME" -f '%M' -o "$OUT/$name.time" "$@" >"$OUT/$name.log" 2>&1; then
      die "$name failed: $* (see $OUT/$name.log)"
    fi
    end=$(date +%s%N)
    s=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')
    kb=$(tail -n 1 "$OUT/$name.time")
    if [ -z "$best_s" ] || awk -v a="$s" -v b="$best_s" 'BEGIN { exit !(a < b) }'; then best_s=$s; fi
    if [ "$kb" -gt "$peak_kb" ]; then peak_kb=$kb; fi
  done
}

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "n/a" }'; }
per_vertex() { awk -v kb="$1" -v v="$2" 'BEGIN { printf "%.0f", kb * 1024 / v }'; }

mesh=$OUT/sphere.ply
echo "generating $mesh"
"$SALIENT" sample --kind sphere --vertices "$VERTICES" -o "$mesh"
"$SALIENT" encode "$mesh" -o "$OUT/sphere.spm" --qp "$QP" --quiet --json >"$OUT/encode.json"
vertices=$(field vertices "$OUT/encode.json")

measure salient_encode "$SALIENT" encode "$mesh" -o "$OUT/sphere.spm" --qp "$QP" --quiet
se_s=$best_s; se_kb=$peak_kb
measure draco_encode draco_encoder -i "$mesh" -o "$OUT/sphere.drc" -qp "$QP" -cl "$DRACO_CL"
de_s=$best_s; de_kb=$peak_kb
measure salient_decode "$SALIENT" decode "$OUT/sphere.spm" -o "$OUT/sphere_salient.ply" --quiet
sd_s=$best_s; sd_kb=$peak_kb
measure draco_decode draco_decoder -i "$OUT/sphere.drc" -o "$OUT/sphere_draco.ply"
dd_s=$best_s; dd_kb=$peak_kb

s_bytes=$(file_bytes "$OUT/sphere.spm")
d_bytes=$(file_bytes "$OUT/sphere.drc")

table=$OUT/speed_vs_draco.md
{
  echo "sphere sample, $vertices vertices; salient --qp $QP; draco -qp $QP -cl $DRACO_CL; best of $RUNS; $(nproc) cores"
  echo
  printf '| %-7s | %10s | %10s | %7s | %15s | %15s |\n' step "salient s" "draco s" ratio "salient B/vert" \
    "draco B/vert"
  printf '|%s|%s|%s|%s|%s|%s|\n' "---------" "-----------:" "-----------:" "--------:" "----------------:" \
    "----------------:"
  printf '| %-7s | %10s | %10s | %7s | %15s | %15s |\n' encode "$se_s" "$de_s" "$(ratio "$se_s" "$de_s")" \
    "$(per_vertex "$se_kb" "$vertices")" "$(per_vertex "$de_kb" "$vertices")"
  printf '| %-7s | %10s | %10s | %7s | %15s | %15s |\n' decode "$sd_s" "$dd_s" "$(ratio "$sd_s" "$dd_s")" \
    "$(per_vertex "$sd_kb" "$vertices")" "$(per_vertex "$dd_kb" "$vertices")"
  echo
  echo "Seconds: whole process, wall clock. ratio = salient / Draco (< 1: salient faster)."
  echo "B/vert: peak resident set size / vertices."
  echo "Stream sizes: salient $s_bytes bytes ($(bpv "$((8 * s_bytes))" "$vertices") bpv)," \
    "Draco $d_bytes bytes ($(bpv "$((8 * d_bytes))" "$vertices") bpv)."
} >"$table"
cat "$table"
echo
echo "(table saved as $table)"
