#include "codec/lod_mesh.h"

#include <algorithm>

#include "codec/drawn_means.h"
#include "codec/placement.h"
#include "properties/property.h"

namespace salient::codec {

namespace {
// Images a record stands for: one per orientation bit. (Not std::popcount: without -mpopcnt
// that is a libgcc call per triangle.)
size_t images(uint8_t orient) { return (orient & kSame ? 1 : 0) + (orient & kFlipped ? 1 : 0); }
}  // namespace

LodSource::LodSource(const Complex& cx, const StreamHeader& header)
    : cx_(cx),
      header_(header),
      placed_(place_nodes(cx, header.params.placement, header.params.outline, header.params.position_bits)) {
  const BigVector<Tri>& tris = cx.tris();
  std::vector<Triangle> pairs;
  for (size_t i = 0; i < tris.size(); ++i) {
    triangles_ += images(tris[i].orient);
    if (tris[i].orient == kBoth && coarse_pair(cx, tris[i].v)) {
      pair_records_.push_back(i);
      pairs.push_back({tris[i].v[0].value, tris[i].v[1].value, tris[i].v[2].value});
    }
  }
  triangles_ -= pairs.size();
  if (!pairs.empty())
    pair_drawn_ = one_sided_pairs(pairs, cx.node_count(), [&](auto&& visit) {
      for (const Tri& t : tris)
        if (t.orient == kSame) visit({t.v[0].value, t.v[1].value, t.v[2].value});
        else if (t.orient == kFlipped) visit({t.v[0].value, t.v[2].value, t.v[1].value});
    });
  // Each vertex carries its cell's averages: the count-weighted means of the input values.
  size_t k = 0;
  for (const PropertyDescriptor& p : header.properties) {
    const size_t comps = p.components();
    std::vector<double> means(cx.node_count() * comps);
    for (size_t i = 0; i < cx.node_count(); ++i) {
      const auto id = NodeId(static_cast<uint32_t>(i));
      const double count = cx.cell(id).count;
      for (size_t j = 0; j < comps; ++j) means[i * comps + j] = static_cast<double>(cx.sums(id)[k + j]) / count;
    }
    if (header.params.drawn_means == DrawnMeans::kAtPlace && !placed_.empty())
      draw_means_at_place(cx, placed_, comps, means);
    properties::property_type(p.kind)->dequantize(p, means, attributes_);
    k += comps;
  }
}

void LodSource::positions(size_t first, std::span<Position> out) const {
  const BigVector<Cell>& cells = cx_.cells();
  for (size_t i = 0; i < out.size(); ++i) {
    const size_t node = first + i;
    for (int a = 0; a < 3; ++a) {
      const double center2 = placed_.empty() ? static_cast<double>(cells[node].box.center2(a))
                                             : static_cast<double>(placed_[3 * node + a]) / kPlacementScale;
      out[i][a] = world_coordinate(header_, a, center2);
    }
  }
}

size_t LodSource::triangles(size_t& cursor, std::span<Triangle> out) const {
  const BigVector<Tri>& tris = cx_.tris();
  size_t n = 0;
  for (; cursor < tris.size(); ++cursor) {
    const Tri& t = tris[cursor];
    if (t.orient == kBoth && !pair_records_.empty()) {
      const auto it = std::lower_bound(pair_records_.begin(), pair_records_.end(), cursor);
      if (it != pair_records_.end() && *it == cursor) {
        if (n + 1 > out.size()) break;
        out[n++] = pair_drawn_[it - pair_records_.begin()];
        continue;
      }
    }
    if (n + images(t.orient) > out.size()) break;
    const uint32_t a = t.v[0].value, b = t.v[1].value, c = t.v[2].value;
    if (t.orient & kSame) out[n++] = {a, b, c};
    if (t.orient & kFlipped) out[n++] = {a, c, b};
  }
  return n;
}

Mesh lod_mesh(const Complex& cx, const StreamHeader& header) {
  LodSource source(cx, header);
  Mesh mesh;
  mesh.positions.resize(source.vertex_count());
  source.positions(0, mesh.positions);
  mesh.triangles.resize(source.triangle_count());
  size_t cursor = 0;
  source.triangles(cursor, mesh.triangles);
  mesh.attributes = source.take_attributes();
  return mesh;
}

}  // namespace salient::codec
