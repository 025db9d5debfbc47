#!/bin/bash
# Prints the open sheet of the golden streams and the fuzz seeds as OFF (tests/data/README.md):
# a 12 x 12 grid at heights (i x j) mod 5, two triangles a square. Its outline gives a stream
# outline points (docs/FORMAT.md §5.8).
set -euo pipefail
awk 'BEGIN { n = 12; print "OFF"; print n * n, 2 * (n - 1) * (n - 1), 0
  for (j = 0; j < n; ++j) for (i = 0; i < n; ++i) print i, j, (i * j) % 5
  for (j = 0; j + 1 < n; ++j) for (i = 0; i + 1 < n; ++i) { v = j * n + i; print 3, v, v + 1, v + n + 1; print 3, v, v + n + 1, v + n } }'
