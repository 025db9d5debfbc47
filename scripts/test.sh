#!/usr/bin/env bash
# Installs what is missing, builds build/ and runs every test; exits with CTest's status.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-build}
export BUILD_DIR

bash "$ROOT/scripts/setup.sh"
cd "$ROOT"
cmake --build "$BUILD_DIR" -j "${JOBS:-$(nproc 2>/dev/null || echo 2)}"
status=0
ctest --test-dir "$BUILD_DIR" --output-on-failure -j2 || status=$?
exit "$status"
