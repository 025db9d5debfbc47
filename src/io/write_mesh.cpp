// write_mesh_file: the output format by name or extension, the colour conversion of
// WriteOptions::colors_as_uchar, and the atomic file (or memory) every writer streams into.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "io/atomic_file.h"
#include "io/block_sink.h"
#include "io/mesh_writers.h"
#include "properties/property.h"
#include "salient/io.h"

namespace salient {
namespace {

struct FormatName {
  MeshFormat format;
  const char* name;
};
constexpr FormatName kFormats[] = {{MeshFormat::kPly, "ply"},   {MeshFormat::kObj, "obj"}, {MeshFormat::kGltf, "gltf"},
                                   {MeshFormat::kGlb, "glb"},   {MeshFormat::kVtp, "vtp"}, {MeshFormat::kVtk, "vtk"}};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The source with its colour channels as uchar 0..255 (WriteOptions::colors_as_uchar): readers
// such as Open3D take any PLY colour as 0..255, so float colours on 0..1 would show black.
class UcharColors final : public MeshSource {
 public:
  explicit UcharColors(const MeshSource& base) : base_(base), attributes_(base.attributes()) {
    for (int k : io::attribute_roles(attributes_).color) {
      if (k < 0) continue;
      VertexAttribute& a = attributes_[static_cast<size_t>(k)];
      if (a.type == ScalarType::kUInt8) continue;
      for (size_t v = 0; v < a.values.size(); ++v)
        a.values[v] = std::round(std::clamp(io::color_unit(a, v), 0.0, 1.0) * 255.0);
      a.type = ScalarType::kUInt8;
    }
  }
  size_t vertex_count() const override { return base_.vertex_count(); }
  size_t triangle_count() const override { return base_.triangle_count(); }
  const std::vector<VertexAttribute>& attributes() const override { return attributes_; }
  void positions(size_t first, std::span<Position> out) const override { base_.positions(first, out); }
  size_t triangles(size_t& cursor, std::span<Triangle> out) const override { return base_.triangles(cursor, out); }

 private:
  const MeshSource& base_;
  std::vector<VertexAttribute> attributes_;
};

Status write_to(io::BlockSink& out, const MeshSource& mesh, const WriteOptions& options, WriteReport* report) {
  switch (options.format) {
    case MeshFormat::kObj: return io::write_obj(out, mesh, options, report);
    case MeshFormat::kGltf:
    case MeshFormat::kGlb: return io::write_gltf(out, mesh, options, report);
    case MeshFormat::kVtk: return io::write_vtk(out, mesh, options, report);
    case MeshFormat::kVtp: return io::write_vtp(out, mesh, options, report);
    case MeshFormat::kPly: break;  // written by the PLY writer's own buffer (ply_writer.cpp)
  }
  return {StatusCode::kInvalidArgument, "unknown output format"};
}

PlyEncoding ply_encoding(const WriteOptions& options) {
  return options.ascii ? PlyEncoding::kAscii : PlyEncoding::kBinaryLittleEndian;
}

}  // namespace

const char* mesh_format_name(MeshFormat format) {
  for (const FormatName& f : kFormats)
    if (f.format == format) return f.name;
  return "unknown";
}

Expected<MeshFormat> parse_mesh_format(const std::string& name) {
  const std::string n = lower(name);
  for (const FormatName& f : kFormats)
    if (n == f.name) return f.format;
  return Status(StatusCode::kInvalidArgument,
                "unknown mesh format '" + name + "' (ply, obj, gltf, glb, vtp or vtk)");
}

Expected<MeshFormat> mesh_format_for_path(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext.size() > 1) {
    Expected<MeshFormat> f = parse_mesh_format(ext.substr(1));
    if (f) return f;
  }
  return Status(StatusCode::kInvalidArgument,
                "'" + path + "': cannot tell the output format from its extension (.ply, .obj, .gltf, .glb, .vtp, .vtk)");
}

Status write_mesh_file(const std::string& path, const MeshSource& mesh, const WriteOptions& options,
                       WriteReport* report) {
  std::unique_ptr<MeshSource> converted;
  if (options.colors_as_uchar) converted = std::make_unique<UcharColors>(mesh);
  const MeshSource& source = converted ? *converted : mesh;
  if (options.format == MeshFormat::kPly) return write_ply_file(path, source, ply_encoding(options), options.double_positions);
  AtomicFile file;
  SALIENT_RETURN_IF_ERROR(file.open(path));
  io::BlockSink out(&file);
  SALIENT_RETURN_IF_ERROR(write_to(out, source, options, report));
  SALIENT_RETURN_IF_ERROR(out.flush());
  return file.commit();
}

Expected<std::vector<uint8_t>> write_mesh_bytes(const MeshSource& mesh, const WriteOptions& options,
                                                WriteReport* report) {
  std::unique_ptr<MeshSource> converted;
  if (options.colors_as_uchar) converted = std::make_unique<UcharColors>(mesh);
  const MeshSource& source = converted ? *converted : mesh;
  if (options.format == MeshFormat::kPly) return write_ply(source, ply_encoding(options), options.double_positions);
  io::BlockSink out(nullptr);
  SALIENT_RETURN_IF_ERROR(write_to(out, source, options, report));
  return out.take();
}

namespace io {

AttributeRoles attribute_roles(const std::vector<VertexAttribute>& attributes) {
  AttributeRoles roles;
  auto find = [&](const char* name) {
    for (size_t i = 0; i < attributes.size(); ++i)
      if (attributes[i].name == name) return static_cast<int>(i);
    return -1;
  };
  const char* const colors[][4] = {{"red", "green", "blue", "alpha"},
                                   {"r", "g", "b", "a"},
                                   {"diffuse_red", "diffuse_green", "diffuse_blue", "diffuse_alpha"}};
  for (const auto& names : colors) {
    const std::array<int, 4> idx = {find(names[0]), find(names[1]), find(names[2]), find(names[3])};
    if (idx[0] >= 0 && idx[1] >= 0 && idx[2] >= 0) {
      roles.color = idx;
      break;
    }
  }
  for (const auto& names : {std::array{"nx", "ny", "nz"}, std::array{"normal_x", "normal_y", "normal_z"}}) {
    const std::array<int, 3> idx = {find(names[0]), find(names[1]), find(names[2])};
    if (idx[0] >= 0 && idx[1] >= 0 && idx[2] >= 0) {
      roles.normal = idx;
      break;
    }
  }
  for (size_t i = 0; i < attributes.size(); ++i) {
    const int k = static_cast<int>(i);
    if (std::find(roles.color.begin(), roles.color.end(), k) == roles.color.end() &&
        std::find(roles.normal.begin(), roles.normal.end(), k) == roles.normal.end())
      roles.others.push_back(k);
  }
  return roles;
}

double color_unit(const VertexAttribute& channel, size_t vertex) {
  const double v = vertex < channel.values.size() ? channel.values[vertex] : 0.0;
  return v / properties::type_max(channel.type);
}

}  // namespace io
}  // namespace salient
