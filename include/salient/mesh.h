// The mesh model: positions, triangles, and named, typed per-vertex attributes.
#pragma once

#include <array>
#include <cstdint>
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

/// Checks indices are in range, attribute lengths match, coordinates are finite.
Status validate(const Mesh& mesh);

}  // namespace salient
