#!/usr/bin/env bash
# CTest's consumer_test: installs this build into WORK/prefix (cmake --install), configures and
# builds tests/consumer against it with find_package(salient), and checks that the consumer
# decodes a stream to the vertex and triangle counts `salient info` gives.
# Usage: run.sh BUILD_DIR SALIENT WORK
set -euo pipefail
BUILD=$1 SALIENT=$2 WORK=$3
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rm -rf "$WORK"
mkdir -p "$WORK"
cmake --install "$BUILD" --prefix "$WORK/prefix" > "$WORK/install.log"
test -f "$WORK/prefix/include/salient/decoder.h"
cmake -S "$HERE" -B "$WORK/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$WORK/prefix" > "$WORK/configure.log"
cmake --build "$WORK/build" > "$WORK/build.log"
"$SALIENT" sample --kind painted --vertices 2000 -o "$WORK/sample.ply" -q
"$SALIENT" encode "$WORK/sample.ply" -o "$WORK/sample.spm" -q
got=$("$WORK/build/consumer" "$WORK/sample.spm")
want="$("$SALIENT" info "$WORK/sample.spm" | awk '$1 == "vertex_count" {v = $2} $1 == "triangle_count" {t = $2} END {print v " " t}') complete"
if [ "$got" != "$want" ]; then
  echo "consumer_test: the installed decoder gives '$got', salient info '$want'"
  exit 1
fi
echo "consumer_test: the installed package builds a consumer that decodes $got"
