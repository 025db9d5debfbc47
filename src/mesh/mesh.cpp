#include "salient/mesh.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace salient {

const char* ply_type_name(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8: return "char";
    case ScalarType::kUInt8: return "uchar";
    case ScalarType::kInt16: return "short";
    case ScalarType::kUInt16: return "ushort";
    case ScalarType::kInt32: return "int";
    case ScalarType::kUInt32: return "uint";
    case ScalarType::kFloat32: return "float";
    case ScalarType::kFloat64: return "double";
  }
  return "double";
}

const VertexAttribute* Mesh::find_attribute(const std::string& name) const {
  for (const auto& a : attributes)
    if (a.name == name) return &a;
  return nullptr;
}

namespace {

class MeshAsSource final : public MeshSource {
 public:
  explicit MeshAsSource(const Mesh& mesh) : mesh_(mesh) {}
  size_t vertex_count() const override { return mesh_.positions.size(); }
  size_t triangle_count() const override { return mesh_.triangles.size(); }
  const std::vector<VertexAttribute>& attributes() const override { return mesh_.attributes; }
  void positions(size_t first, std::span<Position> out) const override {
    std::copy_n(mesh_.positions.begin() + static_cast<ptrdiff_t>(first), out.size(), out.begin());
  }
  size_t triangles(size_t& cursor, std::span<Triangle> out) const override {
    const size_t n = std::min(out.size(), mesh_.triangles.size() - cursor);
    std::copy_n(mesh_.triangles.begin() + static_cast<ptrdiff_t>(cursor), n, out.begin());
    cursor += n;
    return n;
  }

 private:
  const Mesh& mesh_;
};

}  // namespace

std::unique_ptr<MeshSource> as_source(const Mesh& mesh) { return std::make_unique<MeshAsSource>(mesh); }

Status validate(const Mesh& mesh) {
  const size_t n = mesh.positions.size();
  for (size_t i = 0; i < n; ++i)
    for (double c : mesh.positions[i])
      if (!std::isfinite(c))
        return {StatusCode::kInvalidArgument, "vertex " + std::to_string(i) + " has a non-finite coordinate"};
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (uint32_t v : mesh.triangles[f])
      if (v >= n)
        return {StatusCode::kInvalidArgument,
                "face " + std::to_string(f) + " references vertex " + std::to_string(v) + " of " + std::to_string(n)};
  for (const auto& a : mesh.attributes)
    if (a.values.size() != n)
      return {StatusCode::kInvalidArgument, "attribute '" + a.name + "' has " + std::to_string(a.values.size()) +
                                                " values for " + std::to_string(n) + " vertices"};
  return Status::ok();
}

}  // namespace salient
