// The mesh of the current level of detail, from a complex (shared by decoder and encoder tests).
#pragma once

#include <algorithm>
#include <span>
#include <vector>

#include "complex/complex.h"
#include "salient/mesh.h"
#include "salient/stream_info.h"

namespace salient::codec {

// The codec works on the shared complex's cells, nodes and triangles throughout.
using namespace complex;

/// The level of detail of `cx` as a MeshSource, read straight from the complex: one vertex per
/// node, placed inside its cell (placement.h) in world coordinates; every triangle record once per
/// orientation it carries (kSame as stored, then kFlipped), except a coarse kBoth record, drawn once
/// (one_sided_pairs). Valid while `cx` and `header` live unchanged.
class LodSource final : public MeshSource {
 public:
  /// Computes the attributes (the cells' property means) and counts the triangles.
  LodSource(const Complex& cx, const StreamHeader& header);

  size_t vertex_count() const override { return cx_.node_count(); }
  size_t triangle_count() const override { return triangles_; }
  const std::vector<VertexAttribute>& attributes() const override { return attributes_; }
  void positions(size_t first, std::span<Position> out) const override;
  /// `cursor` counts triangle records; a record drawn in both orientations fills two places.
  size_t triangles(size_t& cursor, std::span<Triangle> out) const override;

  /// Gives the attributes away (for lod_mesh, which builds its Mesh from this source).
  std::vector<VertexAttribute> take_attributes() { return std::move(attributes_); }

 private:
  const Complex& cx_;
  const StreamHeader& header_;
  size_t triangles_ = 0;
  std::vector<VertexAttribute> attributes_;
  std::vector<int64_t> placed_;  // place_nodes(), empty when every node sits at its centre
  std::vector<size_t> pair_records_;  // the coarse kBoth records, ascending
  std::vector<Triangle> pair_drawn_;  // the one orientation each of them is drawn in
};

/// Coarse levels draw a triangle that carries both orientations once (docs/FORMAT.md §6.2): a
/// cell that swallowed a thin part of the surface leaves two coincident faces of opposite
/// winding, which render as a dark, flickering patch. `pairs` are such cycles (either
/// orientation); `for_each_one_sided(visit)` calls `visit(t)` for every triangle drawn in one
/// orientation only. Returns per pair the orientation whose edges agree with more of those
/// triangles' edges (a neighbour across an edge runs it the other way); a tie keeps the cycle
/// (a, b, c) with a the smallest index and b < c. Decoder and encoder (image_mesh) both call it.
template <class ForEachOneSided>
std::vector<Triangle> one_sided_pairs(std::span<const Triangle> pairs, ForEachOneSided&& for_each_one_sided);

/// Whether a record whose corners are `v` is drawn once when it carries both orientations: true
/// unless every corner is a grid point, where both are faces of the input itself (lossless).
inline bool coarse_pair(const Complex& cx, const std::array<NodeId, 3>& v) {
  return !(cx.cell(v[0]).box.is_unit() && cx.cell(v[1]).box.is_unit() && cx.cell(v[2]).box.is_unit());
}

/// The level of detail of `cx` as a Mesh, the same as LodSource hands out.
Mesh lod_mesh(const Complex& cx, const StreamHeader& header);

/// World coordinate of a position given in 2x grid units.
inline double world_coordinate(const StreamHeader& h, int axis, double center2) {
  const double step = h.cube_size / static_cast<double>(uint64_t{1} << h.params.position_bits);
  return h.origin[axis] + 0.5 * center2 * step;
}

template <class ForEachOneSided>
std::vector<Triangle> one_sided_pairs(std::span<const Triangle> pairs, ForEachOneSided&& for_each_one_sided) {
  // Canonical cycles, and their edges keyed by (low, high) with +1 where the cycle runs low -> high.
  struct Edge {
    uint64_t key;
    uint32_t pair;
    int8_t sign;
    bool operator<(const Edge& o) const { return key < o.key; }
  };
  auto key = [](uint32_t u, uint32_t v) { return u < v ? (uint64_t{u} << 32 | v) : (uint64_t{v} << 32 | u); };
  std::vector<Triangle> drawn(pairs.begin(), pairs.end());
  std::vector<Edge> edges;
  edges.reserve(3 * drawn.size());
  for (uint32_t i = 0; i < drawn.size(); ++i) {
    Triangle& t = drawn[i];
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    if (t[1] > t[2]) std::swap(t[1], t[2]);
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = t[e], v = t[(e + 1) % 3];
      edges.push_back({key(u, v), i, static_cast<int8_t>(u < v ? 1 : -1)});
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<int64_t> votes(drawn.size(), 0);
  for_each_one_sided([&](const Triangle& t) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = t[e], v = t[(e + 1) % 3];
      const int8_t sign = u < v ? 1 : -1;
      auto [lo, hi] = std::equal_range(edges.begin(), edges.end(), Edge{key(u, v), 0, 0});
      for (auto it = lo; it != hi; ++it) votes[it->pair] += it->sign == sign ? -1 : 1;
    }
  });
  for (size_t i = 0; i < drawn.size(); ++i)
    if (votes[i] < 0) std::swap(drawn[i][1], drawn[i][2]);
  return drawn;
}

}  // namespace salient::codec
