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


/// Sizes a mesh may have; checked by validate() before any encoder work or allocation.
struct MeshLimits {
  uint64_t max_vertices = 1ull << 28;   // the encoder's and decoder's vertex limit
  uint64_t max_triangles = 1ull << 29;  // the decoder's default triangle limit
};

/// What validate() found wrong, one value per kind of defect, each with its own message (and
/// the StatusCode in brackets). Every reader and the encoder go through this one check.
enum class MeshDefect : uint8_t {
  kNone,
  kTooManyVertices,       // [limit exceeded] more than MeshLimits::max_vertices
  kTooManyTriangles,      // [limit exceeded] more than MeshLimits::max_triangles
  kAttributeName,         // [limit exceeded] a name of 0 or more than 255 bytes (FORMAT.md §2.1)
  kAttributeLength,       // [invalid argument] an attribute without one value per vertex
  kNonFinitePosition,     // [invalid argument] NaN or infinity in x, y or z
  kNonFiniteAttribute,    // [invalid argument] NaN or infinity in an attribute
  kAttributeOutOfType,    // [invalid argument] a value its type cannot hold (1e39 as float, 2.5 as int)
  kPositionSpanTooLarge,  // [limit exceeded] max - min of an axis overflows a double: no cube_size
  kAttributeSpanTooLarge, // [limit exceeded] max - min of an attribute overflows a double
  kIndexOutOfRange,       // [invalid argument] a triangle naming a vertex that does not exist
};
const char* mesh_defect_name(MeshDefect defect);

struct MeshCheck {
  MeshDefect defect = MeshDefect::kNone;
  Status status;  // ok exactly when defect == kNone
};

/// The first defect of `mesh`, checked in the order of MeshDefect. A mesh that passes can be
/// encoded: every coordinate and value is finite and the stream's bounding cube and scalar
/// steps are finite positive doubles (docs/FORMAT.md §2). Extremely small spans are not a
/// defect: the encoder widens the cube to a representable size (FORMAT.md §2, cube_size).
MeshCheck check_mesh(const Mesh& mesh, const MeshLimits& limits = {});
/// check_mesh(mesh, limits).status.
Status validate(const Mesh& mesh, const MeshLimits& limits = {});

}  // namespace salient
