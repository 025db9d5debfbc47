#!/bin/bash
# Writes the golden streams of one format version (tests/data/README.md):
#   bash tests/data/make_golden.sh COMMIT VERSION
# builds the salient CLI of COMMIT in a temporary worktree, and with it encodes the painted
# sample (asked for 300 vertices) with --split middle and --split data into
# tests/data/painted300_vVERSION_{middle,data}.spm, and an open 12 x 12 sheet with --qp 10 into
# tests/data/sheet144_vVERSION.spm. Then add the two painted lines to kGolden in
# tests/golden_stream_test.cpp, and name the new sheet in its open-sheet test (the old one goes).
set -euo pipefail
commit=${1:?usage: make_golden.sh COMMIT VERSION}
version=${2:?usage: make_golden.sh COMMIT VERSION}
repo=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
tmp=$(mktemp -d)
trap 'git -C "$repo" worktree remove --force "$tmp/src" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
git -C "$repo" worktree add --detach "$tmp/src" "$commit" >/dev/null
cmake -S "$tmp/src" -B "$tmp/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSALIENT_BUILD_TESTS=OFF \
  -DSALIENT_BUILD_BENCH=OFF >/dev/null
cmake --build "$tmp/build" --target salient >/dev/null
salient=$tmp/build/tools/salient/salient
"$salient" sample --kind painted --vertices 300 -o "$tmp/painted300.ply" -q
for split in middle data; do
  "$salient" encode -q -i "$tmp/painted300.ply" -o "$repo/tests/data/painted300_v${version}_${split}.spm" --split "$split"
done
# The open sheet (from version 14): outline points, which the closed painted sample has none of.
bash "$repo/tests/data/make_sheet.sh" >"$tmp/sheet.off"
"$salient" encode -q -i "$tmp/sheet.off" -o "$repo/tests/data/sheet144_v${version}.spm" --qp 10
ls -l "$repo"/tests/data/painted300_v"${version}"_*.spm "$repo/tests/data/sheet144_v${version}.spm"
