// Comparing a decoded mesh with its input (independently of the codec's own bookkeeping):
// vertices are matched by their grid points, faces by the grid points of their corners.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "salient/mesh.h"

namespace salient::testing {

using GridPoint = std::array<int64_t, 3>;

/// Grid point of a world position on the grid of a stream with this origin and step.
inline GridPoint grid_point(const Position& p, const std::array<double, 3>& origin, double step, int64_t cells) {
  GridPoint g;
  for (int a = 0; a < 3; ++a)
    g[a] = std::clamp<int64_t>(static_cast<int64_t>(std::floor((p[a] - origin[a]) / step)), 0, cells - 1);
  return g;
}

/// Faces as sorted multisets of corner grid points, each rotated to start at its smallest
/// corner (orientation kept).
inline std::vector<std::array<GridPoint, 3>> face_keys(const Mesh& m, const std::vector<GridPoint>& g) {
  std::vector<std::array<GridPoint, 3>> keys;
  for (const Triangle& t : m.triangles) {
    // The smallest of the three rotations: unique even when corners share a grid point.
    std::array<GridPoint, 3> k = {g[t[0]], g[t[1]], g[t[2]]}, best = k;
    for (int r = 0; r < 2; ++r) {
      std::rotate(k.begin(), k.begin() + 1, k.end());
      best = std::min(best, k);
    }
    keys.push_back(best);
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

/// Faces of the input the codec keeps: no repeated index, no exact duplicate.
inline Mesh without_degenerate_faces(Mesh m) {
  std::vector<Triangle> kept;
  std::set<Triangle> seen;
  for (Triangle t : m.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    Triangle r = t;
    std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());
    if (!seen.insert(r).second) continue;
    kept.push_back(t);
  }
  m.triangles = kept;
  return m;
}

}  // namespace salient::testing
