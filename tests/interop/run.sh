#!/usr/bin/env bash
# CTest's interop_test: installs the glTF-Validator from package-lock.json (npm ci, into the build
# folder, again only when the lock file changed), then checks every output format of every shared
# mesh with independent readers (check_outputs.py). Exits 77 (skipped) without the shared meshes.
# Usage: run.sh SALIENT WORK_DIR MESH_DIR
set -euo pipefail
SALIENT=$1 WORK=$2 MESHES=$3
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

if [ ! -d "$MESHES" ]; then
  echo "interop_test: skipped, no shared meshes at $MESHES"
  exit 77
fi
mkdir -p "$WORK/npm"
if ! cmp -s "$HERE/package-lock.json" "$WORK/npm/package-lock.json" || [ ! -d "$WORK/npm/node_modules" ]; then
  cp "$HERE/package.json" "$HERE/package-lock.json" "$WORK/npm/"
  (cd "$WORK/npm" && npm ci --no-audit --no-fund --loglevel=error)
fi
shopt -s nullglob
meshes=("$MESHES"/*.ply "$MESHES"/*.off "$MESHES"/*.obj "$MESHES"/*.vtk "$MESHES"/*.vtp)
# Debian's python3, where python3-meshio, python3-numpy and python3-vtk9 are installed.
exec /usr/bin/python3 "$HERE/check_outputs.py" "$SALIENT" "$HERE/validate.mjs" "$WORK/npm" "$WORK/files" "${meshes[@]}"
