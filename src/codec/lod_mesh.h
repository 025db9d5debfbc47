// The mesh of the current level of detail, from a complex (shared by decoder and encoder tests).
#pragma once

#include "complex/complex.h"
#include "salient/mesh.h"
#include "salient/stream_info.h"

namespace salient::codec {

// The codec works on the shared complex's cells, nodes and triangles throughout.
using namespace complex;

/// The level of detail of `cx` as a MeshSource, read straight from the complex: one vertex per
/// node, placed inside its cell (placement.h) in world coordinates; every triangle record once per orientation it
/// carries (kSame as stored, then kFlipped). Valid while `cx` and `header` live unchanged.
class LodSource final : public MeshSource {
 public:
  /// Computes the attributes (the cells' property means) and counts the triangles.
  LodSource(const Complex& cx, const StreamHeader& header);

  size_t vertex_count() const override { return cx_.node_count(); }
  size_t triangle_count() const override { return triangles_; }
  const std::vector<VertexAttribute>& attributes() const override { return attributes_; }
  void positions(size_t first, std::span<Position> out) const override;
  /// `cursor` counts triangle records; a record with both orientations fills two places.
  size_t triangles(size_t& cursor, std::span<Triangle> out) const override;

  /// Gives the attributes away (for lod_mesh, which builds its Mesh from this source).
  std::vector<VertexAttribute> take_attributes() { return std::move(attributes_); }

 private:
  const Complex& cx_;
  const StreamHeader& header_;
  size_t triangles_ = 0;
  std::vector<VertexAttribute> attributes_;
  std::vector<int64_t> placed_;  // place_nodes(), empty when every node sits at its centre
};

/// The level of detail of `cx` as a Mesh, the same as LodSource hands out.
Mesh lod_mesh(const Complex& cx, const StreamHeader& header);

/// World coordinate of a position given in 2x grid units.
inline double world_coordinate(const StreamHeader& h, int axis, double center2) {
  const double step = h.cube_size / static_cast<double>(uint64_t{1} << h.params.position_bits);
  return h.origin[axis] + 0.5 * center2 * step;
}

}  // namespace salient::codec
