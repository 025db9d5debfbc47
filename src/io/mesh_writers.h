// The mesh writers behind write_mesh_file (salient/io.h), one file per format, each streaming a
// MeshSource into a BlockSink. Shared here: which attributes are a colour or a normal.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "io/block_sink.h"
#include "salient/io.h"
#include "salient/mesh.h"
#include "salient/status.h"

namespace salient::io {

/// What each attribute is to a format that gives colours and normals their own slots (OBJ,
/// glTF): the first colour triple (with its alpha) and the first normal triple, by the names the
/// property coder claims (red/green/blue/alpha, r/g/b/a, diffuse_*; nx/ny/nz, normal_x/y/z).
struct AttributeRoles {
  std::array<int, 4> color = {-1, -1, -1, -1};  // indices into attributes(); alpha -1 if none
  std::array<int, 3> normal = {-1, -1, -1};
  std::vector<int> others;  // every other attribute, in order

  bool has_color() const { return color[0] >= 0; }
  bool has_normal() const { return normal[0] >= 0; }
};
AttributeRoles attribute_roles(const std::vector<VertexAttribute>& attributes);

/// A colour channel's value on 0..1: integer types over their largest value, floats as they are.
double color_unit(const VertexAttribute& channel, size_t vertex);

/// Positions in blocks of this many vertices, triangles in blocks of this many.
inline constexpr size_t kWriteBlock = 4096;

Status write_obj(BlockSink& out, const MeshSource& mesh, const WriteOptions& options, WriteReport* report);
Status write_gltf(BlockSink& out, const MeshSource& mesh, const WriteOptions& options, WriteReport* report);
Status write_vtk(BlockSink& out, const MeshSource& mesh, const WriteOptions& options, WriteReport* report);
Status write_vtp(BlockSink& out, const MeshSource& mesh, const WriteOptions& options, WriteReport* report);

inline void add_note(WriteReport* report, std::string note) {
  if (report) report->notes.push_back(std::move(note));
}

}  // namespace salient::io
