#include "codec/lod_mesh.h"

#include "properties/property.h"

namespace salient {

Mesh codec::lod_mesh(const Complex& cx, const StreamHeader& header) {
  Mesh mesh;
  mesh.positions.reserve(cx.node_count());
  for (const Cell& n : cx.cells()) {
    Position p;
    for (int a = 0; a < 3; ++a) p[a] = world_coordinate(header, a, static_cast<double>(n.box.center2(a)));
    mesh.positions.push_back(p);
  }
  mesh.triangles.reserve(cx.tri_count());
  for (const Tri& t : cx.tris()) {
    const uint32_t a = t.v[0].value, b = t.v[1].value, c = t.v[2].value;
    if (t.orient & kSame) mesh.triangles.push_back({a, b, c});
    if (t.orient & kFlipped) mesh.triangles.push_back({a, c, b});
  }
  // Each vertex carries its cell's averages: the count-weighted means of the input values.
  const auto& props = header.properties;
  size_t k = 0;
  for (const PropertyDescriptor& p : props) {
    const size_t comps = p.components();
    std::vector<double> means(cx.node_count() * comps);
    for (size_t i = 0; i < cx.node_count(); ++i) {
      const auto id = NodeId(static_cast<uint32_t>(i));
      const double count = cx.cell(id).count;
      for (size_t j = 0; j < comps; ++j) means[i * comps + j] = static_cast<double>(cx.sums(id)[k + j]) / count;
    }
    properties::property_type(p.kind)->dequantize(p, means, mesh.attributes);
    k += comps;
  }
  return mesh;
}


}  // namespace salient
