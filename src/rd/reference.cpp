// simplify_to_vertex_count(): meshoptimizer (libmeshoptimizer-dev) does the simplification;
// this file only turns a vertex-count target into the index-count target it takes, and keeps
// the vertices the result uses.
#include "rd/reference.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <meshoptimizer.h>

namespace salient::rd {
namespace {

// No error bound: only the index count limits the simplification (meshopt's target_error is
// relative to the mesh's extent, so 1e6 never binds).
constexpr float kNoErrorLimit = 1e6f;
constexpr int kMaxAttempts = 14;

struct Attempt {
  std::vector<uint32_t> indices;
  size_t vertices = 0;
};

// Signed distance of a vertex count from the target.
double miss_of(size_t vertices, size_t target) { return static_cast<double>(vertices) - static_cast<double>(target); }

// How many vertices `indices` use, via meshopt's own remap (first-use order; ~0u for unused).
size_t used_vertices(const std::vector<uint32_t>& indices, size_t vertex_count, std::vector<uint32_t>& remap) {
  remap.resize(vertex_count);
  return meshopt_optimizeVertexFetchRemap(remap.data(), indices.data(), indices.size(), vertex_count);
}

// meshopt_simplify and meshopt_simplifySloppy take a target *index* count and may stop short of
// it (topology, or the sloppy grid's resolution), so the vertex count is reached by iteration:
// a proportional step on index_target (vertices grow about linearly with indices), kept inside
// the bracket of index targets known to fall below and above, halving it when a step leaves it.
template <typename Simplify>
Attempt search_vertex_count(const std::vector<uint32_t>& indices, size_t vertex_count, size_t used, size_t target,
                            Simplify simplify, int& attempts, bool& stalled) {
  const double tolerance = std::max(2.0, kReferenceTolerance * static_cast<double>(target));
  std::vector<uint32_t> remap;
  std::optional<Attempt> best;
  double index_target = static_cast<double>(indices.size()) * static_cast<double>(target) / static_cast<double>(used);
  double below = 0, above = static_cast<double>(indices.size());  // index targets: too few / too many vertices
  stalled = false;
  for (int i = 0; i < kMaxAttempts; ++i) {
    const size_t t = std::clamp<size_t>(static_cast<size_t>(std::llround(index_target / 3)) * 3, 3, indices.size());
    Attempt a;
    a.indices.resize(indices.size());
    a.indices.resize(simplify(a.indices.data(), t));
    a.vertices = used_vertices(a.indices, vertex_count, remap);
    ++attempts;
    const size_t reached = a.vertices, returned = a.indices.size();
    const double miss = miss_of(reached, target);
    if (!best || std::abs(miss) < std::abs(miss_of(best->vertices, target))) best = std::move(a);
    if (std::abs(miss) <= tolerance) break;
    if (miss > 0 && static_cast<double>(returned) > 1.05 * static_cast<double>(t) + 3) {
      stalled = true;  // it stopped above the index target: asking for fewer will not help
      break;
    }
    (miss > 0 ? above : below) = static_cast<double>(t);
    if (above - below <= 3) break;
    const double scaled = static_cast<double>(t) * static_cast<double>(target);  // vertices ∝ indices
    index_target = scaled / static_cast<double>(std::max<size_t>(reached, 1));
    if (index_target <= below || index_target >= above) index_target = (below + above) / 2;
  }
  return std::move(*best);
}

SimplifiedMesh compact(const Mesh& mesh, const std::vector<uint32_t>& indices) {
  std::vector<uint32_t> remap;
  const size_t kept = used_vertices(indices, mesh.vertex_count(), remap);
  SimplifiedMesh s;
  s.original_vertex.resize(kept);
  for (size_t v = 0; v < remap.size(); ++v)
    if (remap[v] != ~0u) s.original_vertex[remap[v]] = static_cast<uint32_t>(v);
  // Back into the original's order, so that the kept vertices read as a subsequence of it.
  std::sort(s.original_vertex.begin(), s.original_vertex.end());
  for (size_t k = 0; k < kept; ++k) remap[s.original_vertex[k]] = static_cast<uint32_t>(k);

  s.mesh.positions.reserve(kept);
  for (uint32_t v : s.original_vertex) s.mesh.positions.push_back(mesh.positions[v]);
  for (const VertexAttribute& a : mesh.attributes) {
    VertexAttribute b{a.name, a.type, {}};
    b.values.reserve(kept);
    for (uint32_t v : s.original_vertex) b.values.push_back(a.values[v]);
    s.mesh.attributes.push_back(std::move(b));
  }
  s.mesh.triangles.reserve(indices.size() / 3);
  for (size_t i = 0; i + 2 < indices.size(); i += 3)
    s.mesh.triangles.push_back({remap[indices[i]], remap[indices[i + 1]], remap[indices[i + 2]]});
  return s;
}

}  // namespace

Expected<SimplifiedMesh> simplify_to_vertex_count(const Mesh& mesh, uint64_t target_vertices) {
  if (mesh.triangles.empty())
    return Status(StatusCode::kInvalidArgument, "reference: the mesh has no triangles to simplify");
  if (target_vertices < 3)
    return Status(StatusCode::kInvalidArgument,
                  fmt::format("reference: cannot simplify to {} vertices", target_vertices));
  if (mesh.vertex_count() >= std::numeric_limits<uint32_t>::max())
    return Status(StatusCode::kInvalidArgument, "reference: more than 2^32 - 1 vertices");

  std::vector<uint32_t> indices;
  indices.reserve(mesh.triangles.size() * 3);
  for (const Triangle& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  std::vector<uint32_t> remap;
  const size_t used = used_vertices(indices, mesh.vertex_count(), remap);
  if (target_vertices >= used) return compact(mesh, indices);

  // meshoptimizer reads float positions; centred on the bounding box so float keeps precision.
  Position lo = mesh.positions[indices[0]], hi = lo;
  for (uint32_t v : indices)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], mesh.positions[v][k]);
      hi[k] = std::max(hi[k], mesh.positions[v][k]);
    }
  std::vector<float> xyz(mesh.vertex_count() * 3);
  for (size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k) xyz[v * 3 + k] = static_cast<float>(mesh.positions[v][k] - 0.5 * (lo[k] + hi[k]));

  const size_t n = mesh.vertex_count(), target = static_cast<size_t>(target_vertices);
  int attempts = 0;
  bool stalled = false;
  Attempt a = search_vertex_count(
      indices, n, used, target,
      [&](uint32_t* out, size_t t) {
        return meshopt_simplify(out, indices.data(), indices.size(), xyz.data(), n, sizeof(float) * 3, t,
                                kNoErrorLimit, 0, nullptr);
      },
      attempts, stalled);
  bool sloppy = false;
  if (stalled) {
    // Edge collapse keeps the topology (and so, e.g., many small parts) and stops above the
    // target; the sloppy simplifier (vertex clustering on a grid) ignores topology and still
    // keeps original vertices. Used only when it comes nearer.
    bool unused = false;
    Attempt b = search_vertex_count(
        indices, n, used, target,
        [&](uint32_t* out, size_t t) {
          return meshopt_simplifySloppy(out, indices.data(), indices.size(), xyz.data(), n, sizeof(float) * 3, t,
                                        kNoErrorLimit, nullptr);
        },
        attempts, unused);
    if (!b.indices.empty() && std::abs(miss_of(b.vertices, target)) < std::abs(miss_of(a.vertices, target)))
      a = std::move(b), sloppy = true;
  }
  SimplifiedMesh s = compact(mesh, a.indices);
  s.sloppy = sloppy;
  s.attempts = attempts;
  return s;
}

}  // namespace salient::rd
