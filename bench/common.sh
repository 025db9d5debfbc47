# shellcheck shell=bash
# Shared by the bench/*.sh scripts (sourced, not run).
# Sets ROOT, SALIENT; provides die, field, file_bytes, bpv.

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SALIENT=${SALIENT:-$ROOT/build/tools/salient/salient}

die() { echo "$(basename "$0"): error: $*" >&2; exit 1; }

need_tools() {
  [ -x "$SALIENT" ] || die "no salient binary at $SALIENT (run scripts/setup.sh, or set SALIENT=path)"
  local t
  for t in "$@"; do
    command -v "$t" >/dev/null 2>&1 || die "$t not found (scripts/setup.sh installs it)"
  done
}

# field KEY FILE: a value of the CLI's flat --json output (one "key": value per line).
field() {
  local v
  v=$(sed -n "s/^ *\"$1\": *\"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}$/\1/p" "$2" | head -n 1)
  [ -n "$v" ] || die "no field $1 in $2"
  printf '%s\n' "$v"
}

file_bytes() { stat -c %s "$1"; }

# bpv BITS VERTICES: bits per vertex with three decimals.
bpv() { awk -v b="$1" -v v="$2" 'BEGIN { printf "%.3f", b / v }'; }
