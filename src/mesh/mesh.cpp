#include "salient/mesh.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdio>
#include <limits>
#include <string>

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

const char* mesh_defect_name(MeshDefect defect) {
  switch (defect) {
    case MeshDefect::kNone: return "none";
    case MeshDefect::kTooManyVertices: return "too many vertices";
    case MeshDefect::kTooManyTriangles: return "too many triangles";
    case MeshDefect::kAttributeName: return "attribute name length";
    case MeshDefect::kAttributeLength: return "attribute length";
    case MeshDefect::kNonFinitePosition: return "non-finite coordinate";
    case MeshDefect::kNonFiniteAttribute: return "non-finite attribute value";
    case MeshDefect::kAttributeOutOfType: return "attribute value outside its type";
    case MeshDefect::kPositionSpanTooLarge: return "coordinate span too large";
    case MeshDefect::kAttributeSpanTooLarge: return "attribute span too large";
    case MeshDefect::kIndexOutOfRange: return "vertex index out of range";
  }
  return "unknown";
}

namespace {

MeshCheck defect(MeshDefect d, StatusCode code, const std::string& message) { return {d, Status(code, message)}; }

// Whether type `t` holds `v` as the PLY writer would store it: integers of the type's range,
// floats no larger than the largest float (a larger one would be written as infinity).
bool type_holds(ScalarType t, double v) {
  auto integer_in = [v](double lo, double hi) { return v >= lo && v <= hi && std::floor(v) == v; };
  switch (t) {
    case ScalarType::kInt8: return integer_in(-128, 127);
    case ScalarType::kUInt8: return integer_in(0, 255);
    case ScalarType::kInt16: return integer_in(-32768, 32767);
    case ScalarType::kUInt16: return integer_in(0, 65535);
    case ScalarType::kInt32: return integer_in(-2147483648.0, 2147483647.0);
    case ScalarType::kUInt32: return integer_in(0, 4294967295.0);
    case ScalarType::kFloat32: return std::fabs(v) <= std::numeric_limits<float>::max();
    case ScalarType::kFloat64: return true;
  }
  return false;
}

std::string vertex_name(size_t i) { return "vertex " + std::to_string(i); }

std::string number(double v) {  // short, unlike std::to_string's fixed notation
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

MeshCheck check_mesh(const Mesh& mesh, const MeshLimits& limits) {
  const size_t n = mesh.positions.size();
  if (n > limits.max_vertices)
    return defect(MeshDefect::kTooManyVertices, StatusCode::kLimitExceeded,
                  std::to_string(n) + " vertices, above the limit of " + std::to_string(limits.max_vertices));
  if (mesh.triangles.size() > limits.max_triangles)
    return defect(MeshDefect::kTooManyTriangles, StatusCode::kLimitExceeded,
                  std::to_string(mesh.triangles.size()) + " triangles, above the limit of " +
                      std::to_string(limits.max_triangles));
  // The stream names each attribute with 1 to 255 bytes (FORMAT.md §2.1, sources).
  for (const VertexAttribute& a : mesh.attributes)
    if (a.name.empty() || a.name.size() > 255)
      return defect(MeshDefect::kAttributeName, StatusCode::kLimitExceeded,
                    "attribute name '" + a.name.substr(0, 40) + (a.name.size() > 40 ? "...'" : "'") + " has " +
                        std::to_string(a.name.size()) + " bytes; 1 to 255 are supported");
  for (const VertexAttribute& a : mesh.attributes)
    if (a.values.size() != n)
      return defect(MeshDefect::kAttributeLength, StatusCode::kInvalidArgument,
                    "attribute '" + a.name + "' has " + std::to_string(a.values.size()) + " values for " +
                        std::to_string(n) + " vertices");
  for (size_t i = 0; i < n; ++i)
    for (int axis = 0; axis < 3; ++axis)
      if (!std::isfinite(mesh.positions[i][axis]))
        return defect(MeshDefect::kNonFinitePosition, StatusCode::kInvalidArgument,
                      vertex_name(i) + " has a non-finite coordinate " + "xyz"[axis]);
  for (const VertexAttribute& a : mesh.attributes)
    for (size_t i = 0; i < n; ++i) {
      const double v = a.values[i];
      if (!std::isfinite(v))
        return defect(MeshDefect::kNonFiniteAttribute, StatusCode::kInvalidArgument,
                      vertex_name(i) + " has a non-finite value of attribute '" + a.name + "'");
      if (!type_holds(a.type, v))
        return defect(MeshDefect::kAttributeOutOfType, StatusCode::kInvalidArgument,
                      vertex_name(i) + ": attribute '" + a.name + "' value " + number(v) +
                          " does not fit its type " + ply_type_name(a.type));
    }
  // The stream stores the bounding cube as an origin and a side (docs/FORMAT.md §2); both must
  // be finite doubles, so no axis may span more than the largest double (-1e308 to 1e308 does).
  if (n > 0) {
    for (int axis = 0; axis < 3; ++axis) {
      const auto [lo, hi] = std::minmax_element(mesh.positions.begin(), mesh.positions.end(),
                                                [axis](const Position& p, const Position& q) { return p[axis] < q[axis]; });
      if (!std::isfinite((*hi)[axis] - (*lo)[axis]))
        return defect(MeshDefect::kPositionSpanTooLarge, StatusCode::kLimitExceeded,
                      std::string("coordinates span more than the largest double along ") + "xyz"[axis] + " (" +
                          number((*lo)[axis]) + " to " + number((*hi)[axis]) +
                          "): the stream cannot represent them; scale the mesh down");
    }
  }
  // A scalar property's step is its span over the grid (FORMAT.md §2.1): it must be finite too.
  for (const VertexAttribute& a : mesh.attributes) {
    if (a.values.empty()) continue;
    const auto [lo, hi] = std::minmax_element(a.values.begin(), a.values.end());
    if (!std::isfinite(*hi - *lo))
      return defect(MeshDefect::kAttributeSpanTooLarge, StatusCode::kLimitExceeded,
                    "attribute '" + a.name + "' spans more than the largest double (" + number(*lo) + " to " +
                        number(*hi) + ")");
  }
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (uint32_t v : mesh.triangles[f])
      if (v >= n)
        return defect(MeshDefect::kIndexOutOfRange, StatusCode::kInvalidArgument,
                      "face " + std::to_string(f) + " references vertex " + std::to_string(v) + " of " +
                          std::to_string(n));
  return {};
}

Status validate(const Mesh& mesh, const MeshLimits& limits) { return check_mesh(mesh, limits).status; }

}  // namespace salient
