// heat_field: a scalar field of our own making on a shared mesh, for bench/rd_claim.sh (issue 10:
// "a scalar field of your own making, for instance heat diffusing from hot and cold patches").
//
//   heat_field IN OUT.ply [STEPS]
//
// Writes IN's positions and triangles (no other attribute) with a float "temperature" per vertex:
// a hot patch (1) around the vertex farthest along IN's longest bounding-box axis and a cold one
// (0) around the nearest, each the ~2% of vertices closest to it by edge hops, held fixed; every
// other vertex starts at 0.5 and takes STEPS (default 2000) Jacobi steps of the uniform graph
// Laplacian, T(v) <- mean of T over v's neighbours. On horse.off (19,851 vertices) 2000 steps
// leave fronts spread some 40 edges from each patch and an even field elsewhere: isotherms for a
// data-driven cut to find, and flat regions where it should spend nothing.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <string>
#include <vector>

#include "salient/io.h"
#include "salient/mesh.h"

namespace {

using salient::Mesh;

std::vector<std::vector<uint32_t>> neighbours(const Mesh& m) {
  std::vector<std::vector<uint32_t>> n(m.vertex_count());
  for (const salient::Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      n[t[k]].push_back(t[(k + 1) % 3]);
      n[t[k]].push_back(t[(k + 2) % 3]);
    }
  for (auto& list : n) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return n;
}

// The first `count` vertices reached from `seed` breadth-first (fewer if its component is smaller).
std::vector<uint32_t> patch(const std::vector<std::vector<uint32_t>>& n, uint32_t seed, size_t count) {
  std::vector<bool> seen(n.size(), false);
  std::vector<uint32_t> out;
  std::deque<uint32_t> queue{seed};
  seen[seed] = true;
  while (!queue.empty() && out.size() < count) {
    const uint32_t v = queue.front();
    queue.pop_front();
    out.push_back(v);
    for (uint32_t w : n[v])
      if (!seen[w]) seen[w] = true, queue.push_back(w);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: heat_field IN OUT.ply [STEPS]\n");
    return 2;
  }
  const int steps = argc == 4 ? std::atoi(argv[3]) : 2000;
  if (steps < 1 || steps > 100000) {
    std::fprintf(stderr, "heat_field: error: STEPS must be in 1..100000, not '%s'\n", argv[3]);
    return 2;
  }
  salient::Expected<Mesh> in = salient::read_mesh(argv[1]);
  if (!in) {
    std::fprintf(stderr, "heat_field: error: %s\n", in.status().to_string().c_str());
    return 1;
  }
  if (in->triangles.empty()) {
    std::fprintf(stderr, "heat_field: error: %s has no triangles to diffuse over\n", argv[1]);
    return 1;
  }
  Mesh m;
  m.positions = std::move(in->positions);
  m.triangles = std::move(in->triangles);

  int axis = 0;
  salient::Position lo = m.positions[0], hi = lo;
  for (const salient::Position& p : m.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  for (int k = 1; k < 3; ++k)
    if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
  const auto n = neighbours(m);
  uint32_t coldest = 0, hottest = 0;
  for (uint32_t v = 0; v < m.vertex_count(); ++v) {
    if (n[v].empty()) continue;  // unused vertices stay at 0.5
    if (n[coldest].empty() || m.positions[v][axis] < m.positions[coldest][axis]) coldest = v;
    if (n[hottest].empty() || m.positions[v][axis] > m.positions[hottest][axis]) hottest = v;
  }

  std::vector<double> t(m.vertex_count(), 0.5), next;
  std::vector<bool> fixed(m.vertex_count(), false);
  const size_t patch_size = std::max<size_t>(8, m.vertex_count() / 50);
  for (uint32_t v : patch(n, hottest, patch_size)) t[v] = 1, fixed[v] = true;
  for (uint32_t v : patch(n, coldest, patch_size)) t[v] = 0, fixed[v] = true;
  for (int s = 0; s < steps; ++s) {
    next = t;
    for (size_t v = 0; v < t.size(); ++v) {
      if (fixed[v] || n[v].empty()) continue;
      double sum = 0;
      for (uint32_t w : n[v]) sum += t[w];
      next[v] = sum / static_cast<double>(n[v].size());
    }
    t.swap(next);
  }
  m.attributes.push_back({"temperature", salient::ScalarType::kFloat32, t});

  const salient::Status written = salient::write_file_atomic(argv[2], salient::write_ply(m));
  if (!written) {
    std::fprintf(stderr, "heat_field: error: %s\n", written.to_string().c_str());
    return 1;
  }
  return 0;
}
