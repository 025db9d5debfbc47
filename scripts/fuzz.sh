#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan into build-fuzz/, seeds their
# corpora with generated meshes and streams, and runs each for FUZZ_SECONDS (default 120).
# Not part of the tests: a fuzzing run is open-ended. Crashes land in out/fuzz/<target>/.
#
#   bash scripts/fuzz.sh                 # every target
#   FUZZ_SECONDS=600 bash scripts/fuzz.sh decode_fuzzer
#   SALIENT=build/tools/salient/salient bash scripts/fuzz.sh   # seeds from a CLI already built
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
EXTRA_PACKAGES="clang libclang-rt-14-dev" SETUP_ONLY=1 bash scripts/setup.sh

BUILD=build-fuzz
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DSALIENT_FUZZ=ON -DSALIENT_BUILD_TESTS=OFF -DSALIENT_BUILD_BENCH=OFF >/dev/null
FUZZERS=(decode_fuzzer read_fuzzer encode_fuzzer)
# The seeds need a CLI; one built without sanitizers (the tests' build) does as well and saves
# building it again here.
build_targets=()
for t in "${FUZZERS[@]}"; do build_targets+=(--target "$t"); done
if [ -z "${SALIENT:-}" ]; then
  build_targets+=(--target salient)
  SALIENT=$BUILD/tools/salient/salient
fi
cmake --build "$BUILD" -j "${JOBS:-$(nproc)}" "${build_targets[@]}"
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
# A stream with an isolated tree (docs/FORMAT.md §3.2): two red vertices that no face uses.
printf 'COFF\n6 2 0\n0 0 0 9 9 9\n1 0 0 9 9 9\n9 9 9 255 0 0\n0 1 0 9 9 9\n8 8 8 255 0 0\n1 1 0 9 9 9\n3 0 1 3\n3 1 5 3\n' \
  >"$SEEDS/loose.off"
"$SALIENT" encode "$SEEDS/loose.off" -o "$SEEDS/decode/loose.middle.spm" --qp 8 -q
# An open sheet, whose stream carries outline points (docs/FORMAT.md §5.8).
bash tests/data/make_sheet.sh >"$SEEDS/sheet.off"
"$SALIENT" encode "$SEEDS/sheet.off" -o "$SEEDS/decode/sheet.middle.spm" --qp 8 -q
# Means drawn at the node's place (docs/FORMAT.md §6.3), which the painted sample's streams do not take.
"$SALIENT" encode "$SEEDS/painted.ply" -o "$SEEDS/decode/painted.at-place.spm" --drawn-means at-place -q
for kind in painted scalar sphere; do
  for f in "$SEEDS/$kind.ply" "$SEEDS/$kind.ascii.ply"; do
    { printf '\000'; cat "$f"; } >"$SEEDS/read/$(basename "$f")"
  done
done
# Small text files of the other readers (first byte: 1 OFF, 2 OBJ, 3 VTK), with the quirks the
# readers must take: CR line ends, polygons, OBJ normals and texture coordinates per corner.
printf '\001COFF\r4 2 0\r0 0 0 255 0 0\r1 0 0 0 255 0\r1 1 0 0 0 255\r0 1 0 9 9 9\r4 0 1 2 3\r3 0 2 1\r' \
  >"$SEEDS/read/quad.off"
printf '\002v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 1\nvn 0 0 1\nvn 1 0 0\nvt 0 0\nvt 1 1\nf 1/1/1 2/2/1 3/1/1\nf 1/1/2 3/2/2 -1/1/2\nl 1 2\n' \
  >"$SEEDS/read/corners.obj"
printf '\003# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 1 1 1\nPOLYGONS 2 8\n3 0 1 2\n3 1 3 2\nPOINT_DATA 4\nSCALARS t float 1\nLOOKUP_TABLE default\n1 2 3 4\n' \
  >"$SEEDS/read/tri.vtk"

targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${FUZZERS[@]}")
# The targets run side by side (CI's time limit): each for FUZZ_SECONDS of wall time.
pids=()
for t in "${targets[@]}"; do
  corpus=$OUT/$t/corpus
  mkdir -p "$corpus"
  seeds=$SEEDS/decode
  # The encoder fuzzer reads its input as the read fuzzer does (first byte: reader and parameters).
  [ "$t" = read_fuzzer ] || [ "$t" = encode_fuzzer ] && seeds=$SEEDS/read
  echo "fuzz: $t for ${FUZZ_SECONDS:-120} s" >&2
  "$BUILD/fuzz/$t" "$corpus" "$seeds" -max_total_time="${FUZZ_SECONDS:-120}" -max_len=65536 -rss_limit_mb=2048 \
    -timeout=10 -artifact_prefix="$OUT/$t/" -print_final_stats=1 2>"$OUT/$t.log" &
  pids+=($!)
done
failed=0
for i in "${!targets[@]}"; do
  t=${targets[$i]}
  if wait "${pids[$i]}"; then
    tail -n 12 "$OUT/$t.log" >&2
  else
    echo "fuzz: $t found a problem; see $OUT/$t.log and $OUT/$t/crash-*" >&2
    failed=1
  fi
done
exit "$failed"
