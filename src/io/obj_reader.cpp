// OBJ reader on top of tinyobjloader (Debian's libtinyobjloader-dev).
//
// The text is screened before tinyobjloader sees it, because the library trusts its input:
//  - only v / vt / vn / f statements are passed on. `l` lines make 2.0.0rc10 loop forever (its
//    line parser never skips the blank between indices), `mtllib` would open other files, and
//    `usemtl` / `g` / `o` would split the faces into shapes and lose the file's face order;
//  - face indices are checked to be non-zero 32-bit integers, since tinyobjloader reads them with
//    atoi (undefined on overflow), and a face may have at most 255 corners, because its
//    num_face_vertices is an unsigned char that would silently wrap.
// Faces are fan-triangulated by us (tinyobjloader's own triangulation splits quads along the
// shorter diagonal, which would make OBJ behave unlike PLY and OFF). Vertices stay in file
// order (but for the splits of CornerVertices): we use attrib.vertices and each corner's indices.
// Precision: we link tinyobjloader::tinyobjloader_double (real_t = double), so coordinates
// keep the precision of the file's text.
#include <tiny_obj_loader.h>

#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "io/text_util.h"
#include "salient/io.h"

namespace salient {
namespace {

struct Screened {
  std::string text;          // the statements tinyobjloader is given
  uint64_t vertices = 0;     // `v` lines
  uint64_t coloured = 0;     // `v` lines with at least six values (x y z r g b)
  uint64_t small_faces = 0;  // faces with fewer than three corners (tinyobjloader drops them)
  uint64_t skipped_prims = 0;  // `l` and `p` statements
};

// One face corner "v", "v/t", "v//n" or "v/t/n": every present part a non-zero int32.
bool valid_corner(std::string_view c) {
  size_t part = 0;
  while (true) {
    const size_t slash = c.find('/');
    const std::string_view s = c.substr(0, slash);
    int64_t v = 0;
    const bool empty_ok = part == 1 && slash != std::string_view::npos;  // the t in "v//n"
    if (!(s.empty() && empty_ok)) {
      if (!io_detail::parse_int64(s, &v) || v == 0 || v > INT32_MAX || v < -INT32_MAX) return false;
    }
    if (slash == std::string_view::npos) return part <= 2;
    c.remove_prefix(slash + 1);
    if (++part > 2) return false;
  }
}

// The numbers of a v, vt or vn statement must be finite numbers: tinyobjloader would read
// "inf", "nan" or "abc" as 0 without a word.
Status check_numbers(const std::vector<std::string_view>& tok, size_t line_no) {
  const std::string_view key = tok[0];
  const size_t need = key == "vt" ? 1 : 3;
  if (tok.size() - 1 < need)
    return Status(StatusCode::kCorruptData, "OBJ line " + std::to_string(line_no) + ": '" + std::string(key) +
                                                "' needs " + std::to_string(need) + " numbers");
  for (size_t i = 1; i < tok.size(); ++i) {
    double x = 0;
    if (!io_detail::parse_double(tok[i], &x))
      return Status(StatusCode::kCorruptData, "OBJ line " + std::to_string(line_no) + ": '" + std::string(tok[i]) +
                                                  "' is not a number");
    if (!std::isfinite(x))
      return Status(StatusCode::kCorruptData, "OBJ line " + std::to_string(line_no) + ": non-finite value '" +
                                                  std::string(tok[i]) + "' in a '" + std::string(key) + "' statement");
  }
  return Status::ok();
}

Expected<Screened> screen(const std::vector<uint8_t>& bytes) {
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  Screened out;
  out.text.reserve(bytes.size());
  std::vector<std::string_view> tok;
  io_detail::LineCursor lines(all);
  std::string_view line;
  while (lines.next(&line)) {
    const size_t line_no = lines.line_no();
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    io_detail::split_blanks_into(line, &tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "l" || key == "p") {
      ++out.skipped_prims;
      continue;
    }
    if (key != "v" && key != "vt" && key != "vn" && key != "f") continue;
    if (key != "f") SALIENT_RETURN_IF_ERROR(check_numbers(tok, line_no));
    if (key == "v") {
      ++out.vertices;
      if (tok.size() >= 7) ++out.coloured;
    } else if (key == "f") {
      if (tok.size() - 1 > 255)
        return Status(StatusCode::kLimitExceeded, "OBJ line " + std::to_string(line_no) + ": face has " +
                                                      std::to_string(tok.size() - 1) +
                                                      " vertices; at most 255 are supported");
      for (size_t i = 1; i < tok.size(); ++i)
        if (!valid_corner(tok[i]))
          return Status(StatusCode::kCorruptData, "OBJ line " + std::to_string(line_no) + ": bad face corner '" +
                                                      std::string(tok[i]) + "'");
      if (tok.size() - 1 < 3) {
        ++out.small_faces;
        continue;
      }
    }
    // Re-joined from the tokens: normalises blanks and drops '\r' and comments.
    for (size_t i = 0; i < tok.size(); ++i) {
      if (i) out.text += ' ';
      out.text.append(tok[i].data(), tok[i].size());
    }
    out.text += '\n';
  }
  return out;
}

// Per-corner normals (vn) and texture coordinates (vt) as per-vertex attributes: nx ny nz and
// texture_u texture_v. Each is kept only when every face corner names one (an attribute needs a
// value on every vertex); otherwise it is dropped with a note. A position whose corners carry
// different values is split into one vertex per distinct (normal, texture coordinate), as
// Draco's and glTF's loaders do, so nothing is lost; the copies follow the file's vertices.
class CornerVertices {
 public:
  CornerVertices(const tinyobj::attrib_t& attrib, const std::vector<tinyobj::shape_t>& shapes, size_t nv,
                 ReadReport* report)
      : attrib_(attrib), file_vertices_(nv), source_(nv), normal_(nv, -1), texcoord_(nv, -1), assigned_(nv, 0), next_copy_(nv, kNone) {
    for (size_t v = 0; v < nv; ++v) source_[v] = static_cast<uint32_t>(v);
    uint64_t corners = 0, with_normal = 0, with_texcoord = 0;
    for (const tinyobj::shape_t& shape : shapes)
      for (const tinyobj::index_t& c : shape.mesh.indices) {
        ++corners;
        with_normal += c.normal_index >= 0;
        with_texcoord += c.texcoord_index >= 0;
      }
    normals_ = corners > 0 && with_normal == corners;
    texcoords_ = corners > 0 && with_texcoord == corners;
    auto drop_note = [&](uint64_t with, const char* what, size_t statements) {
      if (!report || statements == 0 || (with == corners && corners > 0)) return;
      report->notes.push_back("dropped OBJ " + std::string(what) + ": " + std::to_string(with) + " of " +
                              std::to_string(corners) + " face corners name one (" + std::to_string(statements) +
                              " statements)");
    };
    drop_note(with_normal, "normals (vn)", attrib.normals.size() / 3);
    drop_note(with_texcoord, "texture coordinates (vt)", attrib.texcoords.size() / 2);
  }

  /// The vertex of one corner (its position checked already), or an error for a vn or vt index
  /// outside the file's statements.
  Expected<uint32_t> vertex(const tinyobj::index_t& c, uint64_t face_no) {
    const auto v = static_cast<uint32_t>(c.vertex_index);
    if (!normals_ && !texcoords_) return v;
    const int n = normals_ ? c.normal_index : -1, t = texcoords_ ? c.texcoord_index : -1;
    if (n >= 0 && static_cast<size_t>(n) >= attrib_.normals.size() / 3)
      return Status(StatusCode::kCorruptData, "OBJ face " + std::to_string(face_no) + " references a normal outside 1.." +
                                                  std::to_string(attrib_.normals.size() / 3));
    if (t >= 0 && static_cast<size_t>(t) >= attrib_.texcoords.size() / 2)
      return Status(StatusCode::kCorruptData, "OBJ face " + std::to_string(face_no) +
                                                  " references a texture coordinate outside 1.." +
                                                  std::to_string(attrib_.texcoords.size() / 2));
    for (uint32_t u = v;; u = next_copy_[u]) {
      if (!assigned_[u]) {
        assigned_[u] = 1;
        normal_[u] = n;
        texcoord_[u] = t;
        return u;
      }
      if (same(attrib_.normals, 3, normal_[u], n) && same(attrib_.texcoords, 2, texcoord_[u], t)) return u;
      if (next_copy_[u] == kNone) {
        const auto copy = static_cast<uint32_t>(source_.size());
        if (next_copy_[v] == kNone && u == v) ++split_positions_;
        next_copy_[u] = copy;
        source_.push_back(v);
        normal_.push_back(n);
        texcoord_.push_back(t);
        assigned_.push_back(1);
        next_copy_.push_back(kNone);
        return copy;
      }
    }
  }

  /// File vertex of each vertex: itself, then the copies in order of their first corner.
  const std::vector<uint32_t>& sources() const { return source_; }

  /// Appends the kept attributes; vertices no face uses get zeros, with a note.
  void add_attributes(Mesh& mesh, ReadReport* report) const {
    const size_t n = source_.size();
    size_t unused = 0;
    for (uint8_t a : assigned_) unused += a == 0;
    auto add = [&](const std::vector<double>& from, int dims, const std::vector<int>& index, const char* const* names) {
      for (int k = 0; k < dims; ++k) {
        VertexAttribute a{names[k], ScalarType::kFloat64, std::vector<double>(n, 0.0)};
        for (size_t v = 0; v < n; ++v)
          if (index[v] >= 0) a.values[v] = from[static_cast<size_t>(index[v]) * dims + k];
        mesh.attributes.push_back(std::move(a));
      }
    };
    static const char* const kNormal[] = {"nx", "ny", "nz"};
    static const char* const kTexcoord[] = {"texture_u", "texture_v"};
    if (normals_) add(attrib_.normals, 3, normal_, kNormal);
    if (texcoords_) add(attrib_.texcoords, 2, texcoord_, kTexcoord);
    if (!report) return;
    if (split_positions_ > 0)
      report->notes.push_back("split " + std::to_string(split_positions_) +
                              " OBJ positions whose corners carry different normals or texture coordinates into " +
                              std::to_string(n - file_vertices_) + " more vertices");
    if ((normals_ || texcoords_) && unused > 0)
      report->notes.push_back(std::to_string(unused) + " OBJ vertices no face uses get zero normals and texture coordinates");
  }

 private:
  static constexpr uint32_t kNone = UINT32_MAX;
  // Whether statements a and b (indices into `values`, dims numbers each; -1 for none) agree.
  static bool same(const std::vector<double>& values, int dims, int a, int b) {
    if (a == b) return true;
    if (a < 0 || b < 0) return false;
    for (int k = 0; k < dims; ++k)
      if (values[static_cast<size_t>(a) * dims + k] != values[static_cast<size_t>(b) * dims + k]) return false;
    return true;
  }

  const tinyobj::attrib_t& attrib_;
  size_t file_vertices_;
  bool normals_ = false, texcoords_ = false;
  std::vector<uint32_t> source_;
  std::vector<int> normal_, texcoord_;
  std::vector<uint8_t> assigned_;
  std::vector<uint32_t> next_copy_;
  uint64_t split_positions_ = 0;
};

}  // namespace

Expected<Mesh> read_obj_bytes(const std::vector<uint8_t>& bytes, ReadReport* report) {
  if (bytes.empty()) return Status(StatusCode::kTruncated, "OBJ input is empty");
  auto screened = screen(bytes);
  if (!screened) return screened.status();
  const Screened& s = *screened;
  if (s.vertices == 0) return Status(StatusCode::kCorruptData, "OBJ input has no vertices ('v' lines)");

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::istringstream in(s.text);
  // triangulate = false: we fan ourselves. default_vcols_fallback = false: no invented white
  // colours when a file has none; tinyobjloader then keeps colours only if every `v` has them.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr, false, false)) {
    const std::string first = err.substr(0, err.find('\n'));
    return Status(StatusCode::kCorruptData, "OBJ: " + (first.empty() ? std::string("tinyobjloader failed") : first));
  }

  const size_t nv = attrib.vertices.size() / 3;
  if (nv != s.vertices)
    return Status(StatusCode::kCorruptData, "OBJ: read " + std::to_string(nv) + " of " +
                                                std::to_string(s.vertices) + " vertices");
  Mesh mesh;
  CornerVertices corners(attrib, shapes, nv, report);
  io_detail::FaceBuilder faces(&mesh.triangles);
  uint64_t face_no = 0;
  for (const tinyobj::shape_t& shape : shapes) {
    const auto& idx = shape.mesh.indices;
    size_t at = 0;
    for (unsigned char n : shape.mesh.num_face_vertices) {
      if (idx.size() - at < n) return Status(StatusCode::kCorruptData, "OBJ: face index lists are inconsistent");
      faces.begin(n);
      for (size_t c = 0; c < n; ++c) {
        const int v = idx[at + c].vertex_index;
        if (v < 0 || static_cast<size_t>(v) >= nv)
          return Status(StatusCode::kCorruptData, "OBJ face " + std::to_string(face_no) +
                                                      " references a vertex outside 1.." + std::to_string(nv));
        Expected<uint32_t> vertex = corners.vertex(idx[at + c], face_no);
        if (!vertex) return vertex.status();
        faces.corner(*vertex);
      }
      at += n;
      ++face_no;
    }
  }
  const std::vector<uint32_t>& source = corners.sources();
  mesh.positions.resize(source.size());
  for (size_t i = 0; i < source.size(); ++i)
    for (size_t a = 0; a < 3; ++a) mesh.positions[i][a] = attrib.vertices[3 * size_t{source[i]} + a];
  // Colours only when the text really has them on every vertex (double check of the library).
  if (s.coloured == s.vertices && attrib.colors.size() == 3 * nv) {
    const char* names[] = {"red", "green", "blue"};
    for (size_t c = 0; c < 3; ++c) {
      VertexAttribute a{names[c], ScalarType::kFloat32, std::vector<double>(source.size())};
      for (size_t i = 0; i < source.size(); ++i) a.values[i] = attrib.colors[3 * size_t{source[i]} + c];
      mesh.attributes.push_back(std::move(a));
    }
  } else if (s.coloured > 0 && report) {
    report->notes.push_back("ignored OBJ vertex colours: only " + std::to_string(s.coloured) + " of " +
                            std::to_string(s.vertices) + " vertices have them");
  }
  corners.add_attributes(mesh, report);
  faces.skipped_small += s.small_faces;
  faces.add_notes(report);
  if (s.skipped_prims > 0 && report)
    report->notes.push_back("skipped " + std::to_string(s.skipped_prims) + " OBJ line and point statements");
  SALIENT_RETURN_IF_ERROR(io_detail::check_read_mesh(mesh, "OBJ"));
  return mesh;
}

Expected<Mesh> read_obj(const std::string& path, ReadReport* report) {
  auto bytes = read_file(path);
  if (!bytes) return bytes.status();
  return read_obj_bytes(*bytes, report);
}

}  // namespace salient
