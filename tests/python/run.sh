#!/usr/bin/env bash
# CTest's python_test: builds the Python module in a build of its own (-DSALIENT_PYTHON=ON makes the
# libraries position-independent, which the main build's are not), then runs tests/python with
# Debian's python3 (numpy, meshio are its packages). Usage: run.sh SOURCE_DIR SALIENT WORK MESHES
set -euo pipefail
SRC=$1 SALIENT=$2 WORK=$3 MESHES=$4
mkdir -p "$WORK/files"
if [ ! -f "$WORK/build/CMakeCache.txt" ]; then
  cmake -S "$SRC" -B "$WORK/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSALIENT_PYTHON=ON \
    -DSALIENT_BUILD_TESTS=OFF -DSALIENT_BUILD_BENCH=OFF > "$WORK/configure.log"
fi
cmake --build "$WORK/build" --target salient_python > "$WORK/build.log"
module_dir=$(dirname "$(find "$WORK/build/bindings/python" -name 'salient*.so' | head -1)")
SALIENT=$SALIENT SALIENT_MESHES=$MESHES WORK="$WORK/files" PYTHONPATH="$module_dir" \
  exec /usr/bin/python3 "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/test_salient.py" -v
