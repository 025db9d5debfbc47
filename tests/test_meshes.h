// Small generated meshes for edge cases (docs/style.md §11: prefer generated cases to files).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "salient/mesh.h"

namespace salient::testing {

/// An open, consistently oriented grid of (nx+1) x (ny+1) vertices on a wavy sheet.
inline Mesh grid_mesh(int nx, int ny, double wave = 0.1) {
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = double(i) / nx, y = double(j) / ny;
      m.positions.push_back({x, y, wave * std::sin(6 * x) * std::cos(5 * y)});
    }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// A closed octahedron-based sphere, subdivided `levels` times, outward oriented.
inline Mesh sphere_mesh(int levels) {
  Mesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::vector<Triangle> next;
    std::vector<std::pair<uint64_t, uint32_t>> mids;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const uint64_t key = (uint64_t{std::min(a, b)} << 32) | std::max(a, b);
      for (auto& [k, v] : mids)
        if (k == key) return v;
      Position p;
      for (int k = 0; k < 3; ++k) p[k] = 0.5 * (m.positions[a][k] + m.positions[b][k]);
      const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      for (auto& c : p) c /= len;
      m.positions.push_back(p);
      mids.push_back({key, static_cast<uint32_t>(m.positions.size() - 1)});
      return mids.back().second;
    };
    for (const Triangle& t : m.triangles) {
      const uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({ab, t[1], bc});
      next.push_back({ca, bc, t[2]});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  return m;
}

inline Mesh random_points(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Mesh m;
  for (size_t i = 0; i < n; ++i) m.positions.push_back({u(rng), u(rng), u(rng)});
  return m;
}

/// Three triangles sharing one edge (a non-manifold edge) plus a fan around a vertex.
inline Mesh nonmanifold_fan() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}, {2, 1, 0}, {2, -1, 0}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {1, 5, 2}, {1, 6, 5}, {1, 3, 6}};
  return m;
}

/// Append `b` to `a` as a second component.
inline Mesh merge(Mesh a, const Mesh& b, double shift) {
  const auto base = static_cast<uint32_t>(a.positions.size());
  for (Position p : b.positions) {
    p[0] += shift;
    a.positions.push_back(p);
  }
  for (Triangle t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return a;
}

}  // namespace salient::testing
