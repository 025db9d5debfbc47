// OFF reader: OFF, COFF, NOFF, CNOFF (Geomview's letter order, and NCOFF as some tools write
// it). Line-based, as the format is in practice: one vertex or face per line, '#' comments
// anywhere, the counts either on the keyword line or on the next non-empty line.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "io/text_util.h"
#include "salient/io.h"

namespace salient {
namespace {

using io_detail::parse_double;
using io_detail::parse_int64;

// Non-empty lines (after their comment is stripped) as tokens; any of LF, CRLF or CR ends a line.
class Lines {
 public:
  explicit Lines(const std::vector<uint8_t>& bytes)
      : all_(reinterpret_cast<const char*>(bytes.data()), bytes.size()), cursor_(all_) {}

  // Next line with something left after its comment is stripped; false at the end.
  bool next(std::vector<std::string_view>* tokens) {
    std::string_view line;
    while (cursor_.next(&line)) {
      const size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      io_detail::split_blanks_into(line, tokens);
      if (!tokens->empty()) return true;
    }
    return false;
  }
  size_t line_no() const { return cursor_.line_no(); }
  size_t remaining() const { return all_.size() - cursor_.position(); }

 private:
  std::string_view all_;
  io_detail::LineCursor cursor_;
};

Status off_error(StatusCode code, size_t line, const std::string& what) {
  return {code, "OFF line " + std::to_string(line) + ": " + what};
}

// A colour token written with a decimal point or exponent marks the file as float colours.
bool looks_fractional(std::string_view s) { return s.find_first_of(".eE") != std::string_view::npos; }

}  // namespace

Expected<Mesh> read_off(const std::vector<uint8_t>& bytes, ReadReport* report) {
  if (bytes.empty()) return Status(StatusCode::kTruncated, "OFF input is empty");
  Lines lines(bytes);
  std::vector<std::string_view> tok;
  if (!lines.next(&tok)) return Status(StatusCode::kTruncated, "OFF input has no header");

  // Header keyword: [C][N]OFF. The letters say what follows x y z on each vertex line.
  const std::string_view key = tok[0];
  bool has_colour = false, has_normal = false;
  if (key == "OFF") {
  } else if (key == "COFF") {
    has_colour = true;
  } else if (key == "NOFF") {
    has_normal = true;
  } else if (key == "CNOFF" || key == "NCOFF") {
    has_colour = has_normal = true;
  } else if (key.size() >= 3 && key.substr(key.size() - 3) == "OFF") {
    return Status(StatusCode::kCorruptData, "OFF variant '" + std::string(key) + "' is not supported");
  } else {
    return Status(StatusCode::kCorruptData, "not an OFF file: it does not start with OFF or COFF");
  }
  size_t first = 1;  // counts on the keyword line, else on the next line
  if (tok.size() > 1 && tok[1] == "BINARY") return Status(StatusCode::kCorruptData, "binary OFF is not supported");
  if (tok.size() == 1) {
    if (!lines.next(&tok)) return Status(StatusCode::kTruncated, "OFF header ends before the vertex and face counts");
    first = 0;
  }
  int64_t nv = 0, nf = 0;
  if (tok.size() < first + 2 || !parse_int64(tok[first], &nv) || !parse_int64(tok[first + 1], &nf) || nv < 0 || nf < 0)
    return off_error(StatusCode::kCorruptData, lines.line_no(), "expected vertex, face and edge counts");
  SALIENT_RETURN_IF_ERROR(io_detail::check_claimed_vertices(static_cast<uint64_t>(nv), "OFF"));
  // Each vertex line takes at least "0 0 0\n", each face line "0\n": refuse counts the bytes
  // cannot hold before allocating anything for them.
  const uint64_t need = io_detail::add_sat(io_detail::mul_sat(static_cast<uint64_t>(nv), 6),
                                           io_detail::mul_sat(static_cast<uint64_t>(nf), 2));
  if (need > lines.remaining() + 1)
    return Status(StatusCode::kTruncated, "OFF header declares " + std::to_string(nv) + " vertices and " +
                                              std::to_string(nf) + " faces but only " +
                                              std::to_string(lines.remaining()) + " bytes follow");

  Mesh mesh;
  mesh.positions.resize(static_cast<size_t>(nv));
  const size_t extra_normal = has_normal ? 3 : 0;
  if (has_normal)
    for (const char* n : {"nx", "ny", "nz"}) mesh.attributes.push_back({n, ScalarType::kFloat32, {}});
  std::vector<std::vector<double>> colour;  // channels, decided after the first vertex
  bool fractional = false;
  double max_colour = 0;
  uint64_t extra_ignored = 0;
  for (int64_t i = 0; i < nv; ++i) {
    if (!lines.next(&tok))
      return Status(StatusCode::kTruncated,
                    "OFF ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    const std::string vname = "vertex " + std::to_string(i);
    if (tok.size() < 3 + extra_normal)
      return off_error(StatusCode::kCorruptData, lines.line_no(),
                       vname + " has " + std::to_string(tok.size()) + " values, expected at least " +
                           std::to_string(3 + extra_normal));
    for (size_t a = 0; a < 3; ++a)
      if (!parse_double(tok[a], &mesh.positions[i][a]))
        return off_error(StatusCode::kCorruptData, lines.line_no(), vname + " has a bad coordinate");
    for (size_t a = 0; a < extra_normal; ++a) {
      double v;
      if (!parse_double(tok[3 + a], &v))
        return off_error(StatusCode::kCorruptData, lines.line_no(), vname + " has a bad normal");
      if (i == 0) mesh.attributes[a].values.reserve(static_cast<size_t>(nv));
      mesh.attributes[a].values.push_back(v);
    }
    const size_t rest = tok.size() - 3 - extra_normal;
    if (!has_colour) {
      if (rest > 0) ++extra_ignored;
      continue;
    }
    if (i == 0) {
      if (rest != 3 && rest != 4)
        return off_error(StatusCode::kCorruptData, lines.line_no(),
                         vname + " has " + std::to_string(rest) + " colour values, expected 3 or 4");
      colour.resize(rest);
      for (auto& c : colour) c.reserve(static_cast<size_t>(nv));
    } else if (rest != colour.size()) {
      return off_error(StatusCode::kCorruptData, lines.line_no(),
                       vname + " has " + std::to_string(rest) + " colour values but vertex 0 has " +
                           std::to_string(colour.size()));
    }
    for (size_t c = 0; c < rest; ++c) {
      const std::string_view s = tok[3 + extra_normal + c];
      double v;
      if (!parse_double(s, &v) || !std::isfinite(v) || v < 0)
        return off_error(StatusCode::kCorruptData, lines.line_no(), vname + " has a bad colour value");
      fractional = fractional || looks_fractional(s) || std::floor(v) != v;
      max_colour = std::max(max_colour, v);
      colour[c].push_back(v);
    }
  }
  if (!colour.empty()) {
    // Integers above 1 are 0..255 colours, kept as uchar; anything else is float in [0,1],
    // kept as float with the values as written (lossless either way).
    const bool as_float = fractional || max_colour <= 1;
    if (!as_float && max_colour > 255) {
      // Printed as a double: the value may be far beyond any integer type (found by read_fuzzer).
      char text[32];
      std::snprintf(text, sizeof text, "%.17g", max_colour);
      return Status(StatusCode::kCorruptData, std::string("OFF integer colour value ") + text + " is above 255");
    }
    const char* names[] = {"red", "green", "blue", "alpha"};
    for (size_t c = 0; c < colour.size(); ++c)
      mesh.attributes.push_back({names[c], as_float ? ScalarType::kFloat32 : ScalarType::kUInt8, std::move(colour[c])});
  }
  // Values of a float attribute are floats (as a binary file would hold them), so that the mesh
  // reads the same after a trip through a binary PLY.
  for (auto& attr : mesh.attributes)
    if (attr.type == ScalarType::kFloat32)
      for (double& v : attr.values) v = static_cast<double>(static_cast<float>(std::clamp(v, -3.4e38, 3.4e38)));
  if (extra_ignored > 0 && report)
    report->notes.push_back("ignored extra values on " + std::to_string(extra_ignored) + " OFF vertex lines");

  mesh.triangles.reserve(std::min<uint64_t>(static_cast<uint64_t>(nf), lines.remaining() / 8));
  io_detail::FaceBuilder faces(&mesh.triangles);
  uint64_t face_extras = 0;
  for (int64_t f = 0; f < nf; ++f) {
    if (!lines.next(&tok))
      return Status(StatusCode::kTruncated, "OFF ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const std::string fname = "face " + std::to_string(f);
    int64_t n = 0;
    if (!parse_int64(tok[0], &n) || n < 0)
      return off_error(StatusCode::kCorruptData, lines.line_no(), fname + " has a bad vertex count");
    if (static_cast<uint64_t>(n) > tok.size() - 1)
      return off_error(StatusCode::kCorruptData, lines.line_no(),
                       fname + " lists " + std::to_string(n) + " vertices but its line has " +
                           std::to_string(tok.size() - 1) + " values");
    faces.begin(static_cast<uint64_t>(n));
    for (int64_t c = 0; c < n; ++c) {
      int64_t v = 0;
      if (!parse_int64(tok[1 + c], &v))
        return off_error(StatusCode::kCorruptData, lines.line_no(), fname + " has a bad vertex index");
      if (v < 0 || v >= nv)
        return off_error(StatusCode::kCorruptData, lines.line_no(),
                         fname + " references vertex " + std::to_string(v) + " but there are " +
                             std::to_string(nv) + " vertices");
      faces.corner(static_cast<uint32_t>(v));
    }
    if (tok.size() > static_cast<size_t>(n) + 1) ++face_extras;  // per-face colours: not carried
  }
  faces.add_notes(report);
  if (face_extras > 0 && report)
    report->notes.push_back("ignored per-face values (colours) on " + std::to_string(face_extras) + " OFF faces");
  SALIENT_RETURN_IF_ERROR(io_detail::check_read_mesh(mesh, "OFF"));
  return mesh;
}

}  // namespace salient
