// glTF 2.0 writer through tinygltf (Debian libtinygltf-dev): one mesh with one primitive, its
// attributes in one buffer, each in its own bufferView. .gltf embeds the buffer as a base64 data
// URI, .glb is the binary container. tinygltf serialises the whole model at once, so unlike the
// other writers this one holds the file's bytes in memory before they go to the sink.
//
// What glTF allows (glTF 2.0 §3.7.2.1, "Meshes"), and so what is written:
// - POSITION: float VEC3 with min and max (required).
// - NORMAL: float VEC3 of unit length; nx ny nz that are not unit vectors go as custom ones.
// - COLOR_0: VEC3 or VEC4 (with alpha), unsigned byte or short normalized when read so, else float
//   on 0..1. Values are written as read, without a conversion from sRGB.
// - every other attribute: `_NAME` (application-specific semantics start with an underscore),
//   SCALAR of its own type for 8- and 16-bit integers and floats; 32-bit integers and doubles,
//   which glTF vertex attributes cannot hold, as float, with a note when a value changes.
// Each bufferView starts on 4 bytes and strides of 1- or 2-byte elements are padded to 4, as
// the specification requires of vertex attributes.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "io/mesh_writers.h"

namespace salient::io {
namespace {

static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian; this writer copies bytes");

struct Component {
  int type;     // TINYGLTF_COMPONENT_TYPE_*
  size_t size;  // bytes
};

constexpr Component kFloat{TINYGLTF_COMPONENT_TYPE_FLOAT, 4};

Component component_of(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8: return {TINYGLTF_COMPONENT_TYPE_BYTE, 1};
    case ScalarType::kUInt8: return {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, 1};
    case ScalarType::kInt16: return {TINYGLTF_COMPONENT_TYPE_SHORT, 2};
    case ScalarType::kUInt16: return {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, 2};
    default: return kFloat;
  }
}

// Appends one value of the component type; integers rounded and clamped (BlockSink::to_int).
void put(std::vector<unsigned char>& data, const Component& c, double v) {
  unsigned char b[4];
  switch (c.type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: b[0] = static_cast<unsigned char>(BlockSink::to_int<int8_t>(v)); break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: b[0] = BlockSink::to_int<uint8_t>(v); break;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const int16_t x = BlockSink::to_int<int16_t>(v);
      std::memcpy(b, &x, 2);
      break;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const uint16_t x = BlockSink::to_int<uint16_t>(v);
      std::memcpy(b, &x, 2);
      break;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      const uint32_t x = BlockSink::to_int<uint32_t>(v);
      std::memcpy(b, &x, 4);
      break;
    }
    default: {
      const auto x = static_cast<float>(v);
      std::memcpy(b, &x, 4);
    }
  }
  data.insert(data.end(), b, b + c.size);
}

class Builder {
 public:
  Builder() {
    model_.asset.version = "2.0";
    model_.asset.generator = "salient";
    model_.buffers.emplace_back();
  }

  /// A bufferView and accessor of `count` elements of `components` values, value(i, k) each;
  /// returns the accessor's index.
  template <typename Value>
  int add(const Component& c, int components, size_t count, bool normalized, int target, Value value) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    data.resize((data.size() + 3) / 4 * 4, 0);
    const size_t element = c.size * static_cast<size_t>(components);
    const size_t stride = target == TINYGLTF_TARGET_ARRAY_BUFFER ? (element + 3) / 4 * 4 : element;
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = stride * count;
    if (stride != element) view.byteStride = stride;
    view.target = target;
    data.reserve(data.size() + view.byteLength);
    for (size_t i = 0; i < count; ++i) {
      for (int k = 0; k < components; ++k) put(data, c, value(i, k));
      data.resize(data.size() + stride - element, 0);
    }
    model_.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model_.bufferViews.size() - 1);
    accessor.byteOffset = 0;
    accessor.componentType = c.type;
    accessor.normalized = normalized;
    accessor.count = count;
    accessor.type = components == 1 ? TINYGLTF_TYPE_SCALAR : components == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size() - 1);
  }

  tinygltf::Accessor& accessor(int index) { return model_.accessors[static_cast<size_t>(index)]; }
  tinygltf::Model& model() { return model_; }

 private:
  tinygltf::Model model_;
};

// Whether every (x, y, z) is a unit vector up to the precision of the stream's normals.
bool unit_normals(const std::vector<VertexAttribute>& a, const AttributeRoles& roles, size_t n) {
  for (size_t v = 0; v < n; ++v) {
    double s = 0;
    for (int k : roles.normal) s += a[k].values[v] * a[k].values[v];
    if (!(std::abs(std::sqrt(s) - 1) < 0.01)) return false;
  }
  return true;
}

}  // namespace

Status write_gltf(BlockSink& out, const MeshSource& mesh, const WriteOptions& options, WriteReport* report) {
  const size_t n = mesh.vertex_count();
  const std::vector<VertexAttribute>& attributes = mesh.attributes();
  for (const VertexAttribute& a : attributes)
    if (a.values.size() != n) return {StatusCode::kInvalidArgument, "attribute '" + a.name + "' has the wrong length"};
  AttributeRoles roles = attribute_roles(attributes);
  Builder b;
  tinygltf::Model& model = b.model();
  model.scenes.emplace_back();
  model.defaultScene = 0;
  model.nodes.emplace_back();
  model.scenes[0].nodes.push_back(0);
  if (n == 0) {  // an accessor cannot be empty: a scene without a mesh
    add_note(report, "no vertices: the glTF scene is empty");
  } else {
    tinygltf::Primitive primitive;
    std::vector<Position> positions(n);
    mesh.positions(0, positions);
    const int pos = b.add(kFloat, 3, n, false, TINYGLTF_TARGET_ARRAY_BUFFER,
                          [&](size_t i, int k) { return positions[i][static_cast<size_t>(k)]; });
    // min and max of the values as stored (floats), as the validator checks them.
    std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
    for (const Position& p : positions)
      for (size_t k = 0; k < 3; ++k) {
        const double f = static_cast<float>(p[k]);
        lo[k] = std::min(lo[k], f);
        hi[k] = std::max(hi[k], f);
      }
    b.accessor(pos).minValues = lo;
    b.accessor(pos).maxValues = hi;
    primitive.attributes["POSITION"] = pos;
    positions = {};

    if (roles.has_normal() && unit_normals(attributes, roles, n)) {
      primitive.attributes["NORMAL"] = b.add(kFloat, 3, n, false, TINYGLTF_TARGET_ARRAY_BUFFER, [&](size_t i, int k) {
        double s = 0;
        for (int j : roles.normal) s += attributes[j].values[i] * attributes[j].values[i];
        return attributes[roles.normal[k]].values[i] / std::sqrt(s);
      });
    } else if (roles.has_normal()) {
      for (int k : roles.normal) roles.others.push_back(k);
    }

    if (roles.has_color()) {
      const int channels = roles.color[3] >= 0 ? 4 : 3;
      ScalarType common = attributes[roles.color[0]].type;
      for (int k = 0; k < channels; ++k)
        if (attributes[roles.color[k]].type != common) common = ScalarType::kFloat32;
      const bool integer = common == ScalarType::kUInt8 || common == ScalarType::kUInt16;
      const Component c = integer ? component_of(common) : kFloat;
      primitive.attributes["COLOR_0"] =
          b.add(c, channels, n, integer, TINYGLTF_TARGET_ARRAY_BUFFER, [&](size_t i, int k) {
            const VertexAttribute& a = attributes[roles.color[k]];
            return integer ? a.values[i] : std::clamp(color_unit(a, i), 0.0, 1.0);
          });
    }

    for (int k : roles.others) {
      const VertexAttribute& a = attributes[k];
      const Component c = component_of(a.type);
      if (c.type == TINYGLTF_COMPONENT_TYPE_FLOAT && a.type != ScalarType::kFloat32) {
        bool changed = false;
        for (double v : a.values) changed |= static_cast<double>(static_cast<float>(v)) != v;
        if (changed)
          add_note(report, "glTF attributes hold at most 32-bit floats: '" + a.name + "' (" + ply_type_name(a.type) +
                               ") written as float, some values rounded");
      }
      primitive.attributes["_" + a.name] = b.add(c, 1, n, false, TINYGLTF_TARGET_ARRAY_BUFFER,
                                                 [&](size_t i, int) { return a.values[i]; });
    }

    if (mesh.triangle_count() > 0) {
      std::vector<uint32_t> indices;
      indices.reserve(3 * mesh.triangle_count());
      std::vector<Triangle> block(kWriteBlock);
      size_t cursor = 0;
      for (size_t got; (got = mesh.triangles(cursor, block)) > 0;)
        for (size_t i = 0; i < got; ++i) indices.insert(indices.end(), block[i].begin(), block[i].end());
      const Component u32{TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, 4};
      primitive.indices = b.add(u32, 1, indices.size(), false, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER,
                                [&](size_t i, int) { return static_cast<double>(indices[i]); });
      primitive.mode = TINYGLTF_MODE_TRIANGLES;
    } else {
      primitive.mode = TINYGLTF_MODE_POINTS;
    }
    tinygltf::Mesh gmesh;
    gmesh.primitives.push_back(std::move(primitive));
    model.meshes.push_back(std::move(gmesh));
    model.nodes[0].mesh = 0;
  }
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4, 0);
  if (model.buffers[0].data.empty()) model.buffers.clear();

  std::ostringstream stream;
  tinygltf::TinyGLTF gltf;
  const bool binary = options.format == MeshFormat::kGlb;
  if (!gltf.WriteGltfSceneToStream(&model, stream, /*prettyPrint=*/!binary, binary))
    return {StatusCode::kIo, "tinygltf could not serialise the glTF model"};
  const std::string bytes = stream.str();
  out.bytes(bytes.data(), bytes.size());
  return out.flush();
}

}  // namespace salient::io
