// The mesh of the current level of detail, from a complex (shared by decoder and encoder tests).
#pragma once

#include <span>
#include <utility>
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
/// (one_sided_pairs); on a coarse level, those triangles with their diagonals flipped
/// (level_flips.h), in the flips' order. Valid while `cx` and `header` live unchanged.
class LodSource final : public MeshSource {
 public:
  /// Computes the attributes (the cells' property means) and counts the triangles.
  LodSource(const Complex& cx, const StreamHeader& header);

  size_t vertex_count() const override { return cx_.node_count(); }
  size_t triangle_count() const override { return triangles_; }
  const std::vector<VertexAttribute>& attributes() const override { return attributes_; }
  void positions(size_t first, std::span<Position> out) const override;
  /// `cursor` counts triangle records (a record drawn in both orientations fills two places), or
  /// on a coarse level the flipped triangles.
  size_t triangles(size_t& cursor, std::span<Triangle> out) const override;

  /// Gives the attributes away (for lod_mesh, which builds its Mesh from this source).
  std::vector<VertexAttribute> take_attributes() { return std::move(attributes_); }

  /// Flips the diagonals of a coarse level's drawn `triangles` (in any order) as the decoder
  /// draws them (docs/FORMAT.md §6.4), leaving them in §6.4's order; nothing on a level without
  /// a node of kFlipMinCount vertices. The encoder's reconstruction (image_mesh) calls it on its
  /// own list.
  void flip_edges(std::vector<Triangle>& triangles) const;

 private:
  const Complex& cx_;
  const StreamHeader& header_;
  size_t triangles_ = 0;
  std::vector<VertexAttribute> attributes_;
  std::vector<int64_t> placed_;  // place_nodes(), empty when every node sits at its centre
  std::vector<size_t> pair_records_;  // the coarse kBoth records, ascending
  std::vector<Triangle> pair_drawn_;  // the one orientation each of them is drawn in
  std::vector<double> flip_data_;     // the colour and scalar values flip_edges weighs, per node
  size_t flip_components_ = 0;
  bool coarse_ = false;            // some node stands for kFlipMinCount vertices or more
  std::vector<Triangle> flipped_;  // a coarse level's triangles after flip_edges, else empty
};

/// Coarse levels draw a triangle that carries both orientations once (docs/FORMAT.md §6.2): a
/// cell that swallowed a thin part of the surface leaves two coincident faces of opposite
/// winding, which render as a dark, flickering patch. `pairs` are such cycles (either
/// orientation) among nodes below `node_count`; `for_each_one_sided(visit)` calls `visit(t)`
/// for every triangle drawn in one orientation only. Returns per pair the orientation whose
/// edges agree with more of those triangles' edges (a neighbour across an edge runs it the
/// other way); a tie keeps the cycle (a, b, c) with a the smallest index and b < c. Decoder and
/// encoder (image_mesh) both call it.
template <class ForEachOneSided>
std::vector<Triangle> one_sided_pairs(std::span<const Triangle> pairs, size_t node_count,
                                      ForEachOneSided&& for_each_one_sided);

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

/// The cycle of `t` that starts at its smallest index, in either direction: (a, b, c), b < c.
inline Triangle canonical_pair(Triangle t) {
  while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
  if (t[1] > t[2]) std::swap(t[1], t[2]);
  return t;
}

template <class ForEachOneSided>
std::vector<Triangle> one_sided_pairs(std::span<const Triangle> pairs, size_t node_count,
                                      ForEachOneSided&& for_each_one_sided) {
  // The pairs at each node, by a counting sort (node u's are pairs_at[start[u]] up to
  // pairs_at[start[u + 1] - 1]), so a triangle's edge finds the pairs that share it. Plain loops
  // rather than a sorted edge index or a hash map: this is cold code, and the WebAssembly
  // package is counted in bytes.
  std::vector<Triangle> drawn(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) drawn[i] = canonical_pair(pairs[i]);
  std::vector<uint32_t> start(node_count + 1, 0), pairs_at(3 * drawn.size());
  for (const Triangle& t : drawn)
    for (uint32_t u : t) ++start[u];
  uint32_t total = 0;
  for (uint32_t& s : start) s = total += s;  // one past u's last slot
  for (uint32_t i = 0; i < drawn.size(); ++i)
    for (uint32_t u : drawn[i]) pairs_at[--start[u]] = i;  // down to u's first slot
  std::vector<int64_t> votes(drawn.size(), 0);
  for_each_one_sided([&](const Triangle& t) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = t[e], v = t[(e + 1) % 3];
      for (uint32_t k = start[u]; k < start[u + 1]; ++k) {
        const Triangle& f = drawn[pairs_at[k]];
        const int j = f[0] == u ? 0 : (f[1] == u ? 1 : 2);
        if (f[(j + 1) % 3] == v) --votes[pairs_at[k]];  // runs u -> v as t does: disagrees
        if (f[(j + 2) % 3] == v) ++votes[pairs_at[k]];  // runs v -> u: a consistent neighbour
      }
    }
  });
  for (size_t i = 0; i < drawn.size(); ++i)
    if (votes[i] < 0) std::swap(drawn[i][1], drawn[i][2]);
  return drawn;
}

}  // namespace salient::codec
