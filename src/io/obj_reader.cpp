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
// order: we use attrib.vertices and each corner's vertex_index, never the per-corner arrays.
// Precision: we link tinyobjloader::tinyobjloader_double (real_t = double), so coordinates
// keep the precision of the file's text.
#include <tiny_obj_loader.h>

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

Expected<Screened> screen(const std::vector<uint8_t>& bytes) {
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  Screened out;
  out.text.reserve(bytes.size());
  std::vector<std::string_view> tok;
  size_t pos = 0;
  for (size_t line_no = 1; pos < all.size(); ++line_no) {
    size_t nl = all.find('\n', pos);
    if (nl == std::string_view::npos) nl = all.size();
    std::string_view line = all.substr(pos, nl - pos);
    pos = nl + 1;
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
  mesh.positions.resize(nv);
  for (size_t i = 0; i < nv; ++i)
    for (size_t a = 0; a < 3; ++a) mesh.positions[i][a] = attrib.vertices[3 * i + a];
  // Colours only when the text really has them on every vertex (double check of the library).
  if (s.coloured == s.vertices && attrib.colors.size() == 3 * nv) {
    const char* names[] = {"red", "green", "blue"};
    for (size_t c = 0; c < 3; ++c) {
      VertexAttribute a{names[c], ScalarType::kFloat32, std::vector<double>(nv)};
      for (size_t i = 0; i < nv; ++i) a.values[i] = attrib.colors[3 * i + c];
      mesh.attributes.push_back(std::move(a));
    }
  } else if (s.coloured > 0 && report) {
    report->notes.push_back("ignored OBJ vertex colours: only " + std::to_string(s.coloured) + " of " +
                            std::to_string(s.vertices) + " vertices have them");
  }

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
        faces.corner(static_cast<uint32_t>(v));
      }
      at += n;
      ++face_no;
    }
  }
  faces.skipped_small += s.small_faces;
  faces.add_notes(report);
  if (s.skipped_prims > 0 && report)
    report->notes.push_back("skipped " + std::to_string(s.skipped_prims) + " OBJ line and point statements");
  SALIENT_RETURN_IF_ERROR(io_detail::check_finite_positions(mesh, "OBJ"));
  return mesh;
}

Expected<Mesh> read_obj(const std::string& path, ReadReport* report) {
  auto bytes = read_file(path);
  if (!bytes) return bytes.status();
  return read_obj_bytes(*bytes, report);
}

}  // namespace salient
