#!/usr/bin/env bash
# Installs every Debian package salient needs (only when one is missing), then configures and
# builds the project into build/ (Release). Safe to run again: a no-op when all is in place.
#
# Environment: BUILD_DIR (default build), BUILD_TYPE (default Release), JOBS (default nproc),
# BUILD_TARGETS (space-separated; default: everything), EXTRA_PACKAGES (more Debian packages,
# as scripts/fuzz.sh asks for clang), WEB=1 (also what web/ needs: emscripten, node, npm and
# chromium; scripts/web_test.sh asks for it), SETUP_ONLY=1 (install, do not build).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-build}
BUILD_TYPE=${BUILD_TYPE:-Release}
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}

PACKAGES=(
  build-essential cmake ninja-build
  libcli11-dev libfmt-dev libtinyobjloader-dev nlohmann-json3-dev libtinyxml2-dev zlib1g-dev
  libembree-dev libtbb-dev libstb-dev libeigen3-dev libmeshoptimizer-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtinygltf-dev
  python3-meshio python3-numpy python3-vtk9 pybind11-dev python3-dev python3-matplotlib
  draco time
  clang-format clang-tidy
)
# Node and npm run the glTF-Validator in tests/interop; a machine with its own Node keeps it.
command -v npm >/dev/null 2>&1 || PACKAGES+=(nodejs npm)
# The browser decoder (web/): the WebAssembly build, Vite and the tests in headless chromium.
# Installed only on request: the first README command stays quick.
if [ "${WEB:-0}" = 1 ]; then
  PACKAGES+=(emscripten chromium)
  # node and npm: Debian's, unless a node of 20 or later is already there.
  if ! command -v node >/dev/null 2>&1 || [ "$(node -p 'process.versions.node.split(".")[0]' 2>/dev/null || echo 0)" -lt 20 ]; then
    PACKAGES+=(nodejs)
  fi
  # npm: added above whenever it is missing
fi
# shellcheck disable=SC2206  # a space-separated list
PACKAGES+=(${EXTRA_PACKAGES:-})

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed'; }

missing=()
for p in "${PACKAGES[@]}"; do
  installed "$p" || missing+=("$p")
done

if [ "${#missing[@]}" -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    as_root=()
  elif command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "setup: error: packages missing (${missing[*]}); run as root or install them with apt-get" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "setup: all ${#PACKAGES[@]} Debian packages present"
fi

[ "${SETUP_ONLY:-0}" = 1 ] && exit 0

cd "$ROOT"
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  echo "setup: configuring $BUILD_DIR ($BUILD_TYPE)"
  log=$(mktemp)
  if ! cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" >"$log" 2>&1; then
    cat "$log" >&2
    rm -f "$log"
    echo "setup: error: cmake configure failed" >&2
    exit 1
  fi
  rm -f "$log"
fi
targets=()
for t in ${BUILD_TARGETS:-}; do targets+=(--target "$t"); done
echo "setup: building $BUILD_DIR${BUILD_TARGETS:+ ($BUILD_TARGETS)}"
cmake --build "$BUILD_DIR" -j "$JOBS" "${targets[@]}"
echo "setup: done; the CLI is $BUILD_DIR/tools/salient/salient"
