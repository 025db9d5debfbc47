// Legacy VTK writer. An UNSTRUCTURED_GRID of triangles (cell type 5; a point cloud gets one
// vertex cell, type 1, per point so that ParaView draws it) rather than POLYDATA: both are what
// ParaView reads, and meshio, the usual Python reader, reads only the unstructured grid. Every
// attribute is a point-data array of its own name and type, so ParaView shows it by
// name and read_vtk gives it back unchanged. Binary data is big-endian, as the format requires.
#include <bit>
#include <string>
#include <vector>

#include "io/mesh_writers.h"

namespace salient::io {
namespace {

const char* legacy_type_name(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8: return "char";
    case ScalarType::kUInt8: return "unsigned_char";
    case ScalarType::kInt16: return "short";
    case ScalarType::kUInt16: return "unsigned_short";
    case ScalarType::kInt32: return "int";
    case ScalarType::kUInt32: return "unsigned_int";
    case ScalarType::kFloat32: return "float";
    case ScalarType::kFloat64: return "double";
  }
  return "double";
}

// A legacy header token cannot hold blanks; they become '_' (as in the PLY writer).
std::string token(const std::string& name) {
  std::string s = name.empty() ? std::string("unnamed") : name;
  for (char& c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  return s;
}

// Values one after another: binary big-endian, or text with `per_line` values a line.
class Values {
 public:
  Values(BlockSink& out, bool ascii, size_t per_line) : out_(out), ascii_(ascii), per_line_(per_line) {}
  void add(ScalarType t, double v) {
    if (!ascii_) {
      out_.binary_value(t, v, std::endian::big);
      return;
    }
    out_.number(t, v);
    out_.text(++on_line_ == per_line_ ? "\n" : " ");
    if (on_line_ == per_line_) on_line_ = 0;
  }
  void end() {
    if (!ascii_ || on_line_ != 0) out_.text("\n");
    on_line_ = 0;
  }

 private:
  BlockSink& out_;
  bool ascii_;
  size_t per_line_, on_line_ = 0;
};

}  // namespace

Status write_vtk(BlockSink& out, const MeshSource& mesh, const WriteOptions& options, WriteReport*) {
  const bool ascii = options.ascii;
  const size_t n = mesh.vertex_count(), t = mesh.triangle_count();
  const ScalarType pos_type = options.double_positions ? ScalarType::kFloat64 : ScalarType::kFloat32;
  out.text("# vtk DataFile Version 4.2\nwritten by salient\n");
  out.text(ascii ? "ASCII\n" : "BINARY\n");
  out.text("DATASET UNSTRUCTURED_GRID\n");
  out.text("POINTS " + std::to_string(n) + " " + legacy_type_name(pos_type) + "\n");
  Values values(out, ascii, 3);
  std::vector<Position> block(std::min(n, kWriteBlock));
  for (size_t first = 0; first < n; first += block.size()) {
    const std::span<Position> part = std::span(block).first(std::min(block.size(), n - first));
    mesh.positions(first, part);
    for (const Position& p : part)
      for (double c : p) values.add(pos_type, c);
  }
  values.end();

  // Cells: the triangles, or for a point cloud one vertex cell per point.
  const bool points = t == 0;
  const size_t cells = points ? n : t, corners = points ? 1 : 3;
  out.text("CELLS " + std::to_string(cells) + " " + std::to_string(cells * (corners + 1)) + "\n");
  Values cell_values(out, ascii, corners + 1);
  if (points) {
    for (size_t v = 0; v < n; ++v) {
      cell_values.add(ScalarType::kInt32, 1);
      cell_values.add(ScalarType::kInt32, static_cast<double>(v));
    }
  } else {
    std::vector<Triangle> triangles(kWriteBlock);
    size_t cursor = 0;
    for (size_t got; (got = mesh.triangles(cursor, triangles)) > 0;)
      for (size_t i = 0; i < got; ++i) {
        cell_values.add(ScalarType::kInt32, 3);
        for (uint32_t v : triangles[i]) cell_values.add(ScalarType::kUInt32, v);
      }
  }
  cell_values.end();
  out.text("CELL_TYPES " + std::to_string(cells) + "\n");
  Values types(out, ascii, 1);
  for (size_t c = 0; c < cells; ++c) types.add(ScalarType::kInt32, points ? 1 : 5);
  types.end();

  // Point data as one FIELD of single-component arrays: VTK's readers load every FIELD array,
  // while of several SCALARS they load only the first unless asked (vtkDataReader::ReadAllScalars).
  const std::vector<VertexAttribute>& attributes = mesh.attributes();
  if (!attributes.empty())
    out.text("POINT_DATA " + std::to_string(n) + "\nFIELD FieldData " + std::to_string(attributes.size()) + "\n");
  for (const VertexAttribute& a : attributes) {
    out.text(token(a.name) + " 1 " + std::to_string(n) + " " + legacy_type_name(a.type) + "\n");
    Values column(out, ascii, 9);
    for (size_t v = 0; v < n; ++v) column.add(a.type, v < a.values.size() ? a.values[v] : 0.0);
    column.end();
  }
  return out.flush();
}

}  // namespace salient::io
