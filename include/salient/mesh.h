// The mesh model: positions, triangles, and named, typed per-vertex attributes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "salient/status.h"

namespace salient {

/// Storage type of an attribute as it was read (and as it will be written back).
enum class ScalarType : uint8_t { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

const char* ply_type_name(ScalarType t);  // "char", "uchar", ..., "double"

/// One named per-vertex scalar channel (PLY "quality", "red", "nx", ...). Values are held as
/// double, which represents every int32 and float value exactly, so carrying is lossless.
struct VertexAttribute {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  std::vector<double> values;  // one per vertex
};

using Position = std::array<double, 3>;
using Triangle = std::array<uint32_t, 3>;  // vertex indices, counter-clockwise as read

struct Mesh {
  std::vector<Position> positions;
  std::vector<Triangle> triangles;  // may be empty: a point cloud
  std::vector<VertexAttribute> attributes;

  size_t vertex_count() const { return positions.size(); }
  const VertexAttribute* find_attribute(const std::string& name) const;
};

/// A mesh handed out block by block, for writers that stream it to a file (write_ply_file).
/// A decoded level of detail is written this way straight from the decoder's state: building a
/// Mesh of it, then the file's bytes, was a third of a 1M-vertex decode's memory and a tenth of
/// its time. The blocks together are exactly the Mesh the source stands for.
class MeshSource {
 public:
  virtual ~MeshSource() = default;
  virtual size_t vertex_count() const = 0;
  virtual size_t triangle_count() const = 0;
  /// The per-vertex attributes, whole (vertex_count() values each).
  virtual const std::vector<VertexAttribute>& attributes() const = 0;
  /// Positions of the vertices first, first + 1, ..., first + out.size() - 1; requires
  /// first + out.size() <= vertex_count().
  virtual void positions(size_t first, std::span<Position> out) const = 0;
  /// The next triangles in order into `out` (at least 2 long), from `cursor`, an opaque place
  /// that starts at 0 and that this advances; returns how many it wrote, 0 once all are out.
  virtual size_t triangles(size_t& cursor, std::span<Triangle> out) const = 0;
};

/// `mesh` as a MeshSource, valid while `mesh` lives and is not changed.
std::unique_ptr<MeshSource> as_source(const Mesh& mesh);

/// Checks indices are in range, attribute lengths match, coordinates are finite.
Status validate(const Mesh& mesh);

}  // namespace salient
