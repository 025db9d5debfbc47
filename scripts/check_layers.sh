#!/bin/bash
# Checks that includes run down the rooms of src/ (README, "Layout"):
#   core < entropy < bitstream < complex < kdtree, properties < codec
# and that include/salient/ includes only include/salient/. Prints every include that runs up
# or sideways and exits 1 if there is one.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
declare -A rank=([core]=0 [entropy]=1 [bitstream]=2 [complex]=3 [kdtree]=4 [properties]=4 [codec]=5)
bad=0
while IFS=: read -r file _ line; do
  room=${file#src/}; room=${room%%/*}
  inc=$(sed -n 's/^#include "\([a-z_]*\)\/.*/\1/p' <<<"$line")
  [ -n "$inc" ] || continue
  if [ "${file%%/*}" = include ]; then
    [ "$inc" = salient ] || { echo "up: $file: $line"; bad=1; }
    continue
  fi
  [ -n "${rank[$room]:-}" ] && [ -n "${rank[$inc]:-}" ] || continue
  if [ "$inc" != "$room" ] && [ "${rank[$inc]}" -ge "${rank[$room]}" ]; then
    echo "up: $file: $line"
    bad=1
  fi
done < <(grep -rn '^#include "' src include)
[ "$bad" = 0 ] && echo "layers: every include runs down"
exit "$bad"
