// OBJ writer: `v x y z [r g b]`, `vn` per vertex, `f` with 1-based indices. Vertex colours follow
// the common extension tinyobjloader, Blender and MeshLab read (three floats on 0..1 after the
// position); OBJ has no slot for alpha or other per-vertex values, so those are left out, noted.
#include <string>
#include <vector>

#include "io/mesh_writers.h"

namespace salient::io {

Status write_obj(BlockSink& out, const MeshSource& mesh, const WriteOptions& options, WriteReport* report) {
  const std::vector<VertexAttribute>& attributes = mesh.attributes();
  const AttributeRoles roles = attribute_roles(attributes);
  if (roles.color[3] >= 0) add_note(report, "OBJ has no alpha channel: '" + attributes[roles.color[3]].name + "' not written");
  for (int k : roles.others) add_note(report, "OBJ has no slot for '" + attributes[k].name + "': not written");

  const ScalarType pos_type = options.double_positions ? ScalarType::kFloat64 : ScalarType::kFloat32;
  out.text("# written by salient\n");
  const size_t n = mesh.vertex_count();
  std::vector<Position> block(std::min(n, kWriteBlock));
  for (size_t first = 0; first < n; first += block.size()) {
    const std::span<Position> part = std::span(block).first(std::min(block.size(), n - first));
    mesh.positions(first, part);
    for (size_t i = 0; i < part.size(); ++i) {
      out.text("v");
      for (double c : part[i]) {
        out.text(" ");
        out.number(pos_type, c);
      }
      if (roles.has_color())
        for (int k = 0; k < 3; ++k) {
          out.text(" ");
          out.number(ScalarType::kFloat32, color_unit(attributes[roles.color[k]], first + i));
        }
      out.text("\n");
    }
  }
  if (roles.has_normal()) {
    for (size_t v = 0; v < n; ++v) {
      out.text("vn");
      for (int k : roles.normal) {
        out.text(" ");
        const VertexAttribute& a = attributes[k];
        out.number(ScalarType::kFloat32, v < a.values.size() ? a.values[v] : 0.0);
      }
      out.text("\n");
    }
  }
  std::vector<Triangle> triangles(kWriteBlock);
  size_t cursor = 0;
  for (size_t got; (got = mesh.triangles(cursor, triangles)) > 0;) {
    for (size_t i = 0; i < got; ++i) {
      out.text("f");
      for (uint32_t v : triangles[i]) {
        const std::string index = std::to_string(uint64_t{v} + 1);
        out.text(" ");
        out.text(index);
        if (roles.has_normal()) {
          out.text("//");
          out.text(index);
        }
      }
      out.text("\n");
    }
  }
  return out.flush();
}

}  // namespace salient::io
