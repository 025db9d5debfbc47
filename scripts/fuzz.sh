#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan into build-fuzz/, seeds their
# corpora with generated meshes and streams, and runs each for FUZZ_SECONDS (default 120).
# Not part of the tests: a fuzzing run is open-ended. Crashes land in out/fuzz/<target>/.
#
#   bash scripts/fuzz.sh                 # both targets
#   FUZZ_SECONDS=600 bash scripts/fuzz.sh decode_fuzzer
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
EXTRA_PACKAGES="clang libclang-rt-14-dev" SETUP_ONLY=1 bash scripts/setup.sh

BUILD=build-fuzz
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DSALIENT_FUZZ=ON -DSALIENT_BUILD_TESTS=OFF -DSALIENT_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j "${JOBS:-$(nproc)}" --target decode_fuzzer read_fuzzer salient

SALIENT=$BUILD/tools/salient/salient
OUT=out/fuzz
SEEDS=$OUT/seeds
mkdir -p "$SEEDS/decode" "$SEEDS/read"
# Seeds: small generated meshes of each kind, as streams of both split modes and as files of
# each format the readers take (the first byte of a read seed picks the reader).
for kind in painted scalar sphere; do
  "$SALIENT" sample --kind "$kind" --vertices 300 -o "$SEEDS/$kind.ply" -q
  "$SALIENT" sample --kind "$kind" --vertices 300 -o "$SEEDS/$kind.ascii.ply" --ascii -q
  "$SALIENT" encode "$SEEDS/$kind.ply" -o "$SEEDS/decode/$kind.middle.spm" -q
done
"$SALIENT" encode "$SEEDS/painted.ply" -o "$SEEDS/decode/painted.data.spm" --split data --data-share 64 -q
"$SALIENT" encode "$SEEDS/scalar.ply" -o "$SEEDS/decode/scalar.data.spm" --split data --drive scalar:temperature -q
for kind in painted scalar sphere; do
  for f in "$SEEDS/$kind.ply" "$SEEDS/$kind.ascii.ply"; do
    { printf '\000'; cat "$f"; } >"$SEEDS/read/$(basename "$f")"
  done
done

targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(decode_fuzzer read_fuzzer)
for t in "${targets[@]}"; do
  corpus=$OUT/$t/corpus
  mkdir -p "$corpus"
  seeds=$SEEDS/decode
  [ "$t" = read_fuzzer ] && seeds=$SEEDS/read
  echo "fuzz: $t for ${FUZZ_SECONDS:-120} s" >&2
  "$BUILD/fuzz/$t" "$corpus" "$seeds" -max_total_time="${FUZZ_SECONDS:-120}" -max_len=65536 -rss_limit_mb=2048 \
    -timeout=10 -artifact_prefix="$OUT/$t/" -print_final_stats=1 2>"$OUT/$t.log" ||
    { echo "fuzz: $t found a problem; see $OUT/$t.log and $OUT/$t/crash-*" >&2; exit 1; }
  tail -n 12 "$OUT/$t.log" >&2
done
