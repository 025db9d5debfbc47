// VTK XML PolyData writer (.vtp). Binary output is raw appended data (header_type UInt64,
// little-endian): every array's size is known before its values, so the XML head is written
// first and the values stream after it, block by block, never held whole. Every attribute is a
// PointData DataArray of its own name and type, so ParaView shows it by name and read_vtp gives
// it back unchanged. A point cloud gets one vertex per point (Verts) so that ParaView draws it.
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "io/mesh_writers.h"
#include "io/ply_header.h"

namespace salient::io {
namespace {

const char* xml_type_name(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8: return "Int8";
    case ScalarType::kUInt8: return "UInt8";
    case ScalarType::kInt16: return "Int16";
    case ScalarType::kUInt16: return "UInt16";
    case ScalarType::kInt32: return "Int32";
    case ScalarType::kUInt32: return "UInt32";
    case ScalarType::kFloat32: return "Float32";
    case ScalarType::kFloat64: return "Float64";
  }
  return "Float64";
}

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      default: r += c;
    }
  }
  return r.empty() ? std::string("unnamed") : r;
}

// One DataArray: its XML element, and in binary its place in the appended data.
struct ArrayPlan {
  std::string element;  // without the closing "/>" or the inline values
  ScalarType type;      // of the values (kFloat64 for Int64 indices, which ScalarType lacks)
  uint64_t values;
  size_t value_size;    // bytes per value in the appended data
};

class Writer {
 public:
  Writer(BlockSink& out, const MeshSource& mesh, const WriteOptions& options)
      : out_(out), mesh_(mesh), ascii_(options.ascii),
        pos_type_(options.double_positions ? ScalarType::kFloat64 : ScalarType::kFloat32),
        points_only_(mesh.triangle_count() == 0),
        cells_(points_only_ ? mesh.vertex_count() : mesh.triangle_count()),
        corners_(points_only_ ? 1 : 3),
        // Int32 indices while they fit (ParaView's own choice for small meshes), else Int64.
        wide_(cells_ * corners_ >= (uint64_t{1} << 31)) {}

  Status write() {
    const size_t n = mesh_.vertex_count();
    const std::vector<VertexAttribute>& attributes = mesh_.attributes();
    // The order of the arrays below is the order of their values in the appended data.
    std::vector<ArrayPlan> plans;
    plans.push_back(plan(pos_type_, "NumberOfComponents=\"3\"", 3 * n));
    for (const VertexAttribute& a : attributes) plans.push_back(plan(a.type, "Name=\"" + xml_escape(a.name) + "\"", n));
    plans.push_back(index_plan("Name=\"connectivity\"", cells_ * corners_));
    plans.push_back(index_plan("Name=\"offsets\"", cells_));

    out_.text("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
              "header_type=\"UInt64\">\n  <PolyData>\n");
    out_.text("    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" +
              std::to_string(points_only_ ? cells_ : 0) + "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
              std::to_string(points_only_ ? 0 : cells_) + "\">\n");
    size_t next = 0;
    out_.text("      <PointData>\n");
    for (size_t k = 0; k < attributes.size(); ++k)
      array(plans[1 + k], [&](size_t v) { return v < attributes[k].values.size() ? attributes[k].values[v] : 0.0; });
    next = 1 + attributes.size();
    out_.text("      </PointData>\n      <Points>\n");
    positions(plans[0]);
    out_.text(points_only_ ? "      </Points>\n      <Verts>\n" : "      </Points>\n      <Polys>\n");
    connectivity(plans[next]);
    array(plans[next + 1], [&](size_t c) { return static_cast<double>((c + 1) * corners_); });
    out_.text(points_only_ ? "      </Verts>\n" : "      </Polys>\n");
    out_.text("    </Piece>\n  </PolyData>\n");
    if (!ascii_) {
      out_.text("  <AppendedData encoding=\"raw\">\n   _");
      positions_data(plans[0]);
      for (size_t k = 0; k < attributes.size(); ++k) {
        size_header(plans[1 + k]);
        for (size_t v = 0; v < n; ++v)
          out_.binary_value(attributes[k].type, v < attributes[k].values.size() ? attributes[k].values[v] : 0.0,
                            std::endian::little);
      }
      connectivity_data(plans[next]);
      size_header(plans[next + 1]);
      for (size_t c = 0; c < cells_; ++c) index(static_cast<double>((c + 1) * corners_));
      out_.text("\n  </AppendedData>\n");
    }
    out_.text("</VTKFile>\n");
    return out_.flush();
  }

 private:
  ArrayPlan plan(ScalarType t, const std::string& what, uint64_t values) {
    return plan(t, xml_type_name(t), io_detail::scalar_size(t), what, values);
  }
  ArrayPlan index_plan(const std::string& what, uint64_t values) {
    return wide_ ? plan(ScalarType::kFloat64, "Int64", 8, what, values) : plan(ScalarType::kInt32, "Int32", 4, what, values);
  }
  ArrayPlan plan(ScalarType t, const char* type_name, size_t value_size, const std::string& what, uint64_t values) {
    ArrayPlan p{std::string("        <DataArray type=\"") + type_name + "\" " + what, t, values, value_size};
    if (!ascii_) {
      p.element += " format=\"appended\" offset=\"" + std::to_string(offset_) + "\"";
      offset_ += 8 + values * value_size;
    } else {
      p.element += " format=\"ascii\"";
    }
    return p;
  }

  template <typename Value>
  void array(const ArrayPlan& p, Value value) {
    if (!ascii_) {
      out_.text(p.element + "/>\n");
      return;
    }
    out_.text(p.element + ">\n");
    for (uint64_t i = 0; i < p.values; ++i) {
      out_.number(p.type, value(static_cast<size_t>(i)));
      out_.text((i + 1) % 9 == 0 || i + 1 == p.values ? "\n" : " ");
    }
    out_.text("        </DataArray>\n");
  }

  void size_header(const ArrayPlan& p) { out_.binary<uint64_t>(p.values * p.value_size, std::endian::little); }
  void index(double v) {
    if (wide_) {
      out_.binary(static_cast<int64_t>(v), std::endian::little);
    } else {
      out_.binary(static_cast<int32_t>(v), std::endian::little);
    }
  }

  template <typename Each>
  void each_position(Each each) {
    const size_t n = mesh_.vertex_count();
    std::vector<Position> block(std::min(n, kWriteBlock));
    for (size_t first = 0; first < n; first += block.size()) {
      const std::span<Position> part = std::span(block).first(std::min(block.size(), n - first));
      mesh_.positions(first, part);
      for (const Position& p : part) each(p);
    }
  }
  template <typename Each>
  void each_index(Each each) {
    if (points_only_) {
      for (size_t v = 0; v < cells_; ++v) each(static_cast<double>(v));
      return;
    }
    std::vector<Triangle> triangles(kWriteBlock);
    size_t cursor = 0;
    for (size_t got; (got = mesh_.triangles(cursor, triangles)) > 0;)
      for (size_t i = 0; i < got; ++i)
        for (uint32_t v : triangles[i]) each(static_cast<double>(v));
  }

  void positions(const ArrayPlan& p) {
    if (!ascii_) {
      out_.text(p.element + "/>\n");
      return;
    }
    out_.text(p.element + ">\n");
    each_position([&](const Position& q) {
      for (int k = 0; k < 3; ++k) {
        out_.number(pos_type_, q[k]);
        out_.text(k == 2 ? "\n" : " ");
      }
    });
    out_.text("        </DataArray>\n");
  }
  void positions_data(const ArrayPlan& p) {
    size_header(p);
    each_position([&](const Position& q) {
      for (double c : q) out_.binary_value(pos_type_, c, std::endian::little);
    });
  }
  void connectivity(const ArrayPlan& p) {
    if (!ascii_) {
      out_.text(p.element + "/>\n");
      return;
    }
    out_.text(p.element + ">\n");
    size_t i = 0;
    each_index([&](double v) {
      out_.number(ScalarType::kUInt32, v);
      out_.text(++i % corners_ == 0 ? "\n" : " ");
    });
    out_.text("        </DataArray>\n");
  }
  void connectivity_data(const ArrayPlan& p) {
    size_header(p);
    each_index([&](double v) { index(v); });
  }

  BlockSink& out_;
  const MeshSource& mesh_;
  bool ascii_;
  ScalarType pos_type_;
  bool points_only_;
  uint64_t cells_, corners_;
  bool wide_;  // Int64 indices
  uint64_t offset_ = 0;
};

}  // namespace

Status write_vtp(BlockSink& out, const MeshSource& mesh, const WriteOptions& options, WriteReport*) {
  return Writer(out, mesh, options).write();
}

}  // namespace salient::io
