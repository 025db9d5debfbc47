// Legacy VTK reader (.vtk): ASCII and binary, POLYDATA and UNSTRUCTURED_GRID, both cell layouts
// (the classic "n i j k" lists and version 5's OFFSETS / CONNECTIVITY blocks).
//
// Why our own reader: VTK's library (Debian's libvtk9-dev) reads this and every other VTK format,
// but it is very large and would slow the project's two-command setup a lot, while a surface
// with its point data needs only a small part of the format: points, 2D cells, point arrays.
// Nothing smaller is packaged. The format is a token stream (binary data follows its header line
// in big-endian order), so this is a checked tokenizer and a loop over keywords. Every declared
// count is weighed against the bytes left before anything is allocated for it, and every read is
// bounds-checked, so a hostile file fails with a Status.
//
// Mapping (see io.h): POINTS -> positions; triangles, quads, pixels, polygons and triangle strips
// -> triangles; other cells are skipped with a note; point arrays (SCALARS, VECTORS, NORMALS,
// TEXTURE_COORDINATES, TENSORS, COLOR_SCALARS, GLOBAL_IDS, PEDIGREE_IDS, FIELD arrays) ->
// attributes; cell data, dataset field data and lookup tables are read past with a note.
#include <algorithm>
#include <cctype>
#include <map>
#include <string>
#include <string_view>

#include "io/text_util.h"
#include "io/vtk_common.h"
#include "salient/io.h"

namespace salient {
namespace {

using io_detail::VtkCells;
using io_detail::VtkType;

constexpr const char* kFormat = "VTK";
// An array becomes one attribute per component; this bounds what one header line can ask for.
constexpr uint64_t kMaxComponents = 4096;

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

// A token quoted in a message: at most 40 characters, non-printable bytes as '?'.
std::string quoted(std::string_view s) {
  std::string q = "'";
  for (size_t i = 0; i < s.size() && i < 40; ++i) q += std::isprint(static_cast<unsigned char>(s[i])) ? s[i] : '?';
  return q + (s.size() > 40 ? "...'" : "'");
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// VTK writes array names with %XX escapes for blanks and other special characters.
std::string decode_name(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    const int hi = i + 2 < s.size() ? hex_digit(s[i + 1]) : -1, lo = i + 2 < s.size() ? hex_digit(s[i + 2]) : -1;
    if (s[i] == '%' && hi >= 0 && lo >= 0) {
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// A legacy type name: numeric, a string type (skipped), or one of the platform-sized longs.
struct LegacyType {
  VtkType type = VtkType::kFloat32;
  bool is_string = false;
  bool platform_long = false;  // "long": its binary size depends on the writer's platform
  bool id_type = false;        // "vtkIdType": 4 bytes in binary files, any integer in ASCII ones
};

bool legacy_type(std::string_view name, LegacyType* t) {
  std::string s(name);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const std::map<std::string, VtkType, std::less<>> kTypes = {
      {"bit", VtkType::kBit},
      {"unsigned_char", VtkType::kUInt8},
      {"char", VtkType::kInt8},
      {"signed_char", VtkType::kInt8},
      {"unsigned_short", VtkType::kUInt16},
      {"short", VtkType::kInt16},
      {"unsigned_int", VtkType::kUInt32},
      {"int", VtkType::kInt32},
      {"float", VtkType::kFloat32},
      {"double", VtkType::kFloat64},
      {"vtktypeint8", VtkType::kInt8},
      {"vtktypeuint8", VtkType::kUInt8},
      {"vtktypeint16", VtkType::kInt16},
      {"vtktypeuint16", VtkType::kUInt16},
      {"vtktypeint32", VtkType::kInt32},
      {"vtktypeuint32", VtkType::kUInt32},
      {"vtktypeint64", VtkType::kInt64},
      {"vtktypeuint64", VtkType::kUInt64},
      {"vtktypefloat32", VtkType::kFloat32},
      {"vtktypefloat64", VtkType::kFloat64},
  };
  *t = LegacyType{};
  if (const auto it = kTypes.find(s); it != kTypes.end()) {
    t->type = it->second;
  } else if (s == "long" || s == "unsigned_long") {
    t->type = s == "long" ? VtkType::kInt64 : VtkType::kUInt64;
    t->platform_long = true;
  } else if (s == "vtkidtype") {
    t->type = VtkType::kInt64;
    t->id_type = true;
  } else if (s == "string" || s == "utf8_string" || s == "unicode_string") {
    t->is_string = true;
  } else {
    return false;
  }
  return true;
}

struct CellKind {
  const char* name;
  int dimension;  // 0, 1, 2 or 3; cells of dimension 3 make a volume grid
};

// VTK's cell type numbers (vtkCellType.h), for the notes and the "no surface" error.
CellKind cell_kind(int64_t type) {
  switch (type) {
    case 0: return {"empty", 0};
    case 1: return {"vertex", 0};
    case 2: return {"poly_vertex", 0};
    case 3: return {"line", 1};
    case 4: return {"poly_line", 1};
    case 10: return {"tetra", 3};
    case 11: return {"voxel", 3};
    case 12: return {"hexahedron", 3};
    case 13: return {"wedge", 3};
    case 14: return {"pyramid", 3};
    case 15: return {"pentagonal_prism", 3};
    case 16: return {"hexagonal_prism", 3};
    case 21: return {"quadratic_edge", 1};
    case 22: return {"quadratic_triangle", 2};
    case 23: return {"quadratic_quad", 2};
    case 24: return {"quadratic_tetra", 3};
    case 25: return {"quadratic_hexahedron", 3};
    case 26: return {"quadratic_wedge", 3};
    case 27: return {"quadratic_pyramid", 3};
    case 28: return {"biquadratic_quad", 2};
    case 29: return {"triquadratic_hexahedron", 3};
    case 30: return {"quadratic_linear_quad", 2};
    case 31: return {"quadratic_linear_wedge", 3};
    case 32: return {"biquadratic_quadratic_wedge", 3};
    case 33: return {"biquadratic_quadratic_hexahedron", 3};
    case 34: return {"biquadratic_triangle", 2};
    case 35: return {"cubic_line", 1};
    case 36: return {"quadratic_polygon", 2};
    case 37: return {"triquadratic_pyramid", 3};
    case 42: return {"polyhedron", 3};
    case 68: return {"lagrange_curve", 1};
    case 69: return {"lagrange_triangle", 2};
    case 70: return {"lagrange_quadrilateral", 2};
    case 71: return {"lagrange_tetrahedron", 3};
    case 72: return {"lagrange_hexahedron", 3};
    case 73: return {"lagrange_wedge", 3};
    case 74: return {"lagrange_pyramid", 3};
    case 75: return {"bezier_curve", 1};
    case 76: return {"bezier_triangle", 2};
    case 77: return {"bezier_quadrilateral", 2};
    case 78: return {"bezier_tetrahedron", 3};
    case 79: return {"bezier_hexahedron", 3};
    case 80: return {"bezier_wedge", 3};
    case 81: return {"bezier_pyramid", 3};
    default: return {nullptr, -1};
  }
}

// Blank-separated tokens over the whole file, plus the line and raw-byte access binary data needs.
class Cursor {
 public:
  explicit Cursor(const std::vector<uint8_t>& bytes)
      : begin_(reinterpret_cast<const char*>(bytes.data())), p_(begin_), end_(begin_ + bytes.size()) {}

  std::string_view token() {
    while (p_ < end_ && io_detail::is_space(*p_)) ++p_;
    const char* s = p_;
    while (p_ < end_ && !io_detail::is_space(*p_)) ++p_;
    at_line_start_ = false;
    return {s, static_cast<size_t>(p_ - s)};
  }
  std::string_view peek() {
    const char* p = p_;
    const bool a = at_line_start_;
    const std::string_view t = token();
    p_ = p;
    at_line_start_ = a;
    return t;
  }
  /// The rest of the current line, without its line end, which is consumed too.
  std::string_view line() {
    const char* s = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    std::string_view l(s, static_cast<size_t>(p_ - s));
    if (p_ < end_) ++p_;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    at_line_start_ = true;
    return l;
  }
  /// True when the next line (blanks skipped, for the binary case) starts with `word`.
  bool next_line_starts_with(std::string_view word) const {
    const char* p = p_;
    while (p < end_ && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) ++p;
    if (static_cast<size_t>(end_ - p) < word.size()) return false;
    for (size_t i = 0; i < word.size(); ++i)
      if (std::toupper(static_cast<unsigned char>(p[i])) != word[i]) return false;
    return true;
  }
  bool at_line_start() const { return at_line_start_; }
  bool at_end() const { return p_ == end_; }
  const uint8_t* here() const { return reinterpret_cast<const uint8_t*>(p_); }
  void advance(size_t n) { p_ += n; }
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  bool at_line_start_ = false;
};

class LegacyReader {
 public:
  LegacyReader(const std::vector<uint8_t>& bytes, ReadReport* report) : cur_(bytes), report_(report) {}

  Expected<Mesh> run() {
    SALIENT_RETURN_IF_ERROR(header());
    for (std::string_view tok = cur_.token(); !tok.empty(); tok = cur_.token())
      SALIENT_RETURN_IF_ERROR(keyword(upper(tok)));
    return finish();
  }

 private:
  enum class Section : uint8_t { kDataset, kPoint, kCell };

  // ---- messages -------------------------------------------------------------------------------
  Status error(StatusCode code, const std::string& what) const {
    return {code, std::string(kFormat) + " " + what, static_cast<int64_t>(cur_.offset())};
  }
  Status truncated(const std::string& what) const { return error(StatusCode::kTruncated, what); }
  Status corrupt(const std::string& what) const { return error(StatusCode::kCorruptData, what); }
  void note(std::string s) {
    if (report_) report_->notes.push_back(std::move(s));
  }

  // ---- tokens ---------------------------------------------------------------------------------
  Status need_token(const std::string& what, std::string_view* out) {
    *out = cur_.token();
    if (out->empty()) return truncated("file ends inside " + what);
    return Status::ok();
  }
  Status need_count(const std::string& what, uint64_t* out) {
    std::string_view t;
    SALIENT_RETURN_IF_ERROR(need_token(what, &t));
    if (!io_detail::parse_uint64(t, out)) return corrupt(what + ": " + quoted(t) + " is not a count");
    return Status::ok();
  }
  Status need_type(const std::string& what, LegacyType* out) {
    std::string_view t;
    SALIENT_RETURN_IF_ERROR(need_token(what, &t));
    if (!legacy_type(t, out)) return corrupt(what + ": unknown data type " + quoted(t));
    return Status::ok();
  }

  // ---- header ---------------------------------------------------------------------------------
  Status header() {
    if (cur_.at_end()) return truncated("file is empty");
    const std::string first = upper(cur_.line());
    const std::string_view sig = "# VTK DATAFILE VERSION";
    if (first.compare(0, sig.size(), sig) != 0)
      return error(StatusCode::kCorruptData, "file does not start with '# vtk DataFile Version'");
    double version = 0;
    const auto vt = io_detail::split_blanks(std::string_view(first).substr(sig.size()));
    if (vt.empty() || !io_detail::parse_double(vt[0], &version) || !(version > 0))
      return corrupt("header has no valid version number");
    new_cells_ = version >= 5.0;
    if (cur_.at_end()) return truncated("file ends after its first line");
    (void)cur_.line();  // the title
    std::string_view t;
    SALIENT_RETURN_IF_ERROR(need_token("the header (ASCII or BINARY)", &t));
    const std::string enc = upper(t);
    if (enc != "ASCII" && enc != "BINARY") return corrupt("file type " + quoted(t) + " is neither ASCII nor BINARY");
    binary_ = enc == "BINARY";
    SALIENT_RETURN_IF_ERROR(need_token("the header (DATASET)", &t));
    if (upper(t) != "DATASET") return corrupt("header has " + quoted(t) + " where DATASET belongs");
    SALIENT_RETURN_IF_ERROR(need_token("the header (dataset type)", &t));
    const std::string ds = upper(t);
    if (ds == "POLYDATA") {
      polydata_ = true;
    } else if (ds != "UNSTRUCTURED_GRID") {
      return corrupt("dataset " + quoted(t) + " is not supported; only POLYDATA and UNSTRUCTURED_GRID are read");
    }
    return Status::ok();
  }

  // ---- values ---------------------------------------------------------------------------------
  // Binary data begins on the line after its header line; anything else on that line is wrong.
  Status begin_binary(const std::string& what) {
    if (!cur_.at_line_start()) {
      const std::string_view rest = cur_.line();
      for (char c : rest)
        if (!io_detail::is_space(c)) return corrupt(what + ": unexpected text before its binary data");
    }
    return Status::ok();
  }

  // Reads `count` values of type t into `out` (null: checked and skipped). The count is weighed
  // against the bytes left before `out` grows: one character and a separator per ASCII value.
  Status read_values(const LegacyType& t, uint64_t count, const std::string& what, std::vector<double>* out) {
    if (out) out->clear();
    if (binary_) {
      SALIENT_RETURN_IF_ERROR(begin_binary(what));
      if (t.platform_long) return corrupt(what + ": binary 'long' data has a platform-dependent size; not supported");
      const uint64_t size = t.id_type ? 4 : io_detail::vtk_type_size(t.type);
      const VtkType type = t.id_type ? VtkType::kInt32 : t.type;
      const uint64_t need = t.type == VtkType::kBit ? count / 8 + (count % 8 != 0) : io_detail::mul_sat(count, size);
      if (need > cur_.remaining())
        return truncated(what + " needs " + std::to_string(need) + " bytes of binary data but only " +
                         std::to_string(cur_.remaining()) + " remain");
      if (out) {
        out->resize(count);
        const uint8_t* p = cur_.here();
        const bool swap = std::endian::native != std::endian::big;  // legacy binary is big-endian
        for (uint64_t i = 0; i < count; ++i)
          (*out)[i] = t.type == VtkType::kBit ? (p[i / 8] >> (7 - i % 8)) & 1
                                              : io_detail::load_vtk_value(p + i * size, type, swap);
      }
      cur_.advance(need);
      return Status::ok();
    }
    if (io_detail::mul_sat(count, 2) > io_detail::add_sat(cur_.remaining(), 1))
      return truncated(what + " declares " + std::to_string(count) + " values but only " +
                       std::to_string(cur_.remaining()) + " bytes remain");
    if (out) out->reserve(count);
    const VtkType type = t.id_type ? VtkType::kInt64 : t.type;
    for (uint64_t i = 0; i < count; ++i) {
      const std::string_view tok = cur_.token();
      if (tok.empty())
        return truncated(what + " ends after " + std::to_string(i) + " of " + std::to_string(count) + " values");
      double v = 0;
      if (!io_detail::parse_vtk_value(tok, type, &v))
        return corrupt(what + " value " + std::to_string(i) + " " + quoted(tok) + " is not a valid " +
                       io_detail::vtk_type_name(type));
      if (out) out->push_back(v);
    }
    return Status::ok();
  }

  // Integers for cells, offsets and cell types, read exactly (64-bit offsets do not pass through
  // double). Classic cell lists and CELL_TYPES are 4-byte ints in binary files.
  Status read_indices(const LegacyType& t, uint64_t count, const std::string& what, std::vector<int64_t>* out) {
    out->clear();
    if (binary_) {
      SALIENT_RETURN_IF_ERROR(begin_binary(what));
      if (t.platform_long) return corrupt(what + ": binary 'long' data has a platform-dependent size; not supported");
      const VtkType type = t.id_type ? VtkType::kInt32 : t.type;
      const uint64_t size = io_detail::vtk_type_size(type);
      if (io_detail::vtk_is_float(type) || type == VtkType::kBit)
        return corrupt(what + " has type " + io_detail::vtk_type_name(type) + "; integers are needed");
      const uint64_t need = io_detail::mul_sat(count, size);
      if (need > cur_.remaining())
        return truncated(what + " needs " + std::to_string(need) + " bytes of binary data but only " +
                         std::to_string(cur_.remaining()) + " remain");
      out->resize(count);
      const uint8_t* p = cur_.here();
      const bool swap = std::endian::native != std::endian::big;
      for (uint64_t i = 0; i < count; ++i)
        if (!io_detail::load_vtk_index(p + i * size, type, swap, &(*out)[i]))
          return corrupt(what + " value " + std::to_string(i) + " is out of range");
      cur_.advance(need);
      return Status::ok();
    }
    if (io_detail::mul_sat(count, 2) > io_detail::add_sat(cur_.remaining(), 1))
      return truncated(what + " declares " + std::to_string(count) + " values but only " +
                       std::to_string(cur_.remaining()) + " bytes remain");
    out->reserve(count);
    for (uint64_t i = 0; i < count; ++i) {
      const std::string_view tok = cur_.token();
      if (tok.empty())
        return truncated(what + " ends after " + std::to_string(i) + " of " + std::to_string(count) + " values");
      int64_t v = 0;
      if (!io_detail::parse_vtk_index(tok, &v))
        return corrupt(what + " value " + std::to_string(i) + " " + quoted(tok) + " is not an integer");
      out->push_back(v);
    }
    return Status::ok();
  }

  // ASCII string arrays hold one (escaped) value per line; they are only ever skipped.
  Status skip_strings(uint64_t count, const std::string& what) {
    if (binary_) return corrupt(what + ": binary string arrays are not supported");
    if (!cur_.at_line_start()) (void)cur_.line();
    if (count > cur_.remaining())
      return truncated(what + " declares " + std::to_string(count) + " strings but only " +
                       std::to_string(cur_.remaining()) + " bytes remain");
    for (uint64_t i = 0; i < count; ++i) {
      if (cur_.at_end())
        return truncated(what + " ends after " + std::to_string(i) + " of " + std::to_string(count) + " strings");
      (void)cur_.line();
    }
    return Status::ok();
  }

  // Array metadata (VTK 8+): "METADATA", then lines up to a blank one.
  void skip_metadata() {
    (void)cur_.line();
    while (!cur_.at_end()) {
      const std::string_view l = cur_.line();
      if (std::all_of(l.begin(), l.end(), [](char c) { return io_detail::is_space(c); })) break;
    }
  }

  // ---- keywords -------------------------------------------------------------------------------
  Status keyword(const std::string& kw) {
    if (kw == "POINTS") return points();
    if (kw == "METADATA") {
      skip_metadata();
      return Status::ok();
    }
    if (kw == "POINT_DATA" || kw == "CELL_DATA") return section(kw);
    if (kw == "FIELD") return field();
    if (polydata_ && (kw == "VERTICES" || kw == "LINES" || kw == "POLYGONS" || kw == "TRIANGLE_STRIPS"))
      return polydata_cells(kw);
    if (!polydata_ && kw == "CELLS") return grid_cells();
    if (!polydata_ && kw == "CELL_TYPES") return cell_types();
    if (kw == "SCALARS" || kw == "COLOR_SCALARS" || kw == "VECTORS" || kw == "NORMALS" || kw == "TEXTURE_COORDINATES" ||
        kw == "TENSORS" || kw == "TENSORS6" || kw == "GLOBAL_IDS" || kw == "PEDIGREE_IDS" || kw == "EDGE_FLAGS" ||
        kw == "LOOKUP_TABLE") {
      if (section_ == Section::kDataset) return corrupt(kw + " appears before POINT_DATA or CELL_DATA");
      return attribute(kw);
    }
    return corrupt("keyword " + quoted(kw) + " is not known here (" + (polydata_ ? "POLYDATA" : "UNSTRUCTURED_GRID") +
                   ")");
  }

  Status points() {
    if (have_points_) return corrupt("file has a second POINTS section");
    uint64_t n = 0;
    LegacyType t;
    SALIENT_RETURN_IF_ERROR(need_count("POINTS", &n));
    SALIENT_RETURN_IF_ERROR(need_type("POINTS", &t));
    SALIENT_RETURN_IF_ERROR(io_detail::check_claimed_vertices(n, "VTK POINTS"));
    if (t.is_string) return corrupt("POINTS has a string type");
    std::vector<double> v;
    SALIENT_RETURN_IF_ERROR(read_values(t, 3 * n, "POINTS", &v));
    mesh_.positions.resize(n);
    for (uint64_t i = 0; i < n; ++i) mesh_.positions[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    have_points_ = true;
    return Status::ok();
  }

  // One cell array: "KW n size" then either n lists "k i1..ik" (size integers in all), or, from
  // version 5, "OFFSETS type" with n offsets and "CONNECTIVITY type" with size indices.
  Status cell_array(const std::string& kw, VtkCells* cells) {
    uint64_t n = 0, size = 0;
    SALIENT_RETURN_IF_ERROR(need_count(kw, &n));
    SALIENT_RETURN_IF_ERROR(need_count(kw, &size));
    if (new_cells_) {
      LegacyType ot, ct;
      std::string_view t;
      SALIENT_RETURN_IF_ERROR(need_token(kw + " (OFFSETS)", &t));
      if (upper(t) != "OFFSETS") return corrupt(kw + " has " + quoted(t) + " where OFFSETS belongs (version 5 layout)");
      SALIENT_RETURN_IF_ERROR(need_type(kw + " OFFSETS", &ot));
      std::vector<int64_t> off;
      SALIENT_RETURN_IF_ERROR(read_indices(ot, n, kw + " OFFSETS", &off));
      SALIENT_RETURN_IF_ERROR(need_token(kw + " (CONNECTIVITY)", &t));
      if (upper(t) != "CONNECTIVITY") return corrupt(kw + " has " + quoted(t) + " where CONNECTIVITY belongs");
      SALIENT_RETURN_IF_ERROR(need_type(kw + " CONNECTIVITY", &ct));
      SALIENT_RETURN_IF_ERROR(read_indices(ct, size, kw + " CONNECTIVITY", &cells->connectivity));
      if (n == 0) {
        if (size != 0) return corrupt(kw + " has " + std::to_string(size) + " indices but no offsets");
        return Status::ok();
      }
      if (off[0] != 0) return corrupt(kw + " OFFSETS does not start at 0");
      for (uint64_t i = 1; i < n; ++i)
        if (off[i] < off[i - 1]) return corrupt(kw + " OFFSETS decreases at entry " + std::to_string(i));
      if (static_cast<uint64_t>(off[n - 1]) != size)
        return corrupt(kw + " OFFSETS ends at " + std::to_string(off[n - 1]) + " but CONNECTIVITY has " +
                       std::to_string(size) + " indices");
      cells->offsets.assign(off.begin(), off.end());
      return Status::ok();
    }
    if (n > size)
      return corrupt(kw + " declares " + std::to_string(n) + " cells in only " + std::to_string(size) + " values");
    std::vector<int64_t>& raw = cells->connectivity;
    SALIENT_RETURN_IF_ERROR(read_indices(LegacyType{VtkType::kInt32}, size, kw, &raw));
    // Compact "k i1..ik" lists in place into connectivity + offsets (write index <= read index).
    cells->offsets.reserve(n + 1);
    uint64_t r = 0, w = 0;
    for (uint64_t c = 0; c < n; ++c) {
      if (r >= size)
        return corrupt(kw + " lists end after " + std::to_string(c) + " of " + std::to_string(n) + " cells");
      const int64_t k = raw[r++];
      if (k < 0 || static_cast<uint64_t>(k) > size - r)
        return corrupt(kw + " cell " + std::to_string(c) + " claims " + std::to_string(k) + " points but only " +
                       std::to_string(size - r) + " values are left");
      std::copy(raw.begin() + static_cast<std::ptrdiff_t>(r), raw.begin() + static_cast<std::ptrdiff_t>(r + k),
                raw.begin() + static_cast<std::ptrdiff_t>(w));
      r += static_cast<uint64_t>(k);
      w += static_cast<uint64_t>(k);
      cells->offsets.push_back(w);
    }
    if (r != size)
      return corrupt(kw + " size " + std::to_string(size) + " does not match its " + std::to_string(n) +
                     " cells, which use " + std::to_string(r) + " values");
    raw.resize(w);
    return Status::ok();
  }

  Status polydata_cells(const std::string& kw) {
    VtkCells* target = kw == "VERTICES" ? &verts_ : kw == "LINES" ? &lines_ : kw == "POLYGONS" ? &polys_ : &strips_;
    if (target->size() > 0 || !target->connectivity.empty()) return corrupt("file has a second " + kw + " section");
    return cell_array(kw, target);
  }

  Status grid_cells() {
    if (have_cells_) return corrupt("file has a second CELLS section");
    have_cells_ = true;
    return cell_array("CELLS", &cells_);
  }

  Status cell_types() {
    if (have_types_) return corrupt("file has a second CELL_TYPES section");
    have_types_ = true;
    uint64_t n = 0;
    SALIENT_RETURN_IF_ERROR(need_count("CELL_TYPES", &n));
    return read_indices(LegacyType{VtkType::kInt32}, n, "CELL_TYPES", &types_);
  }

  Status section(const std::string& kw) {
    uint64_t n = 0;
    SALIENT_RETURN_IF_ERROR(need_count(kw, &n));
    if (kw == "POINT_DATA") {
      if (!have_points_) return corrupt("POINT_DATA appears before POINTS");
      if (n != mesh_.positions.size())
        return corrupt("POINT_DATA " + std::to_string(n) + " does not match the " +
                       std::to_string(mesh_.positions.size()) + " points");
      section_ = Section::kPoint;
    } else {
      section_ = Section::kCell;
    }
    section_count_ = n;
    return Status::ok();
  }

  // One array of `components` x `tuples` values: an attribute when it is point data of the right
  // length, else read past (its values still checked) and named in a note.
  Status array(const std::string& name, const LegacyType& t, uint64_t components, uint64_t tuples,
               const std::string& what) {
    if (components == 0) return corrupt(what + " has 0 components");
    if (components > kMaxComponents)
      return error(StatusCode::kLimitExceeded, what + " has " + std::to_string(components) + " components; at most " +
                                                   std::to_string(kMaxComponents) + " are supported");
    const uint64_t count = io_detail::mul_sat(components, tuples);
    if (t.is_string) {
      SALIENT_RETURN_IF_ERROR(skip_strings(count, what));
      skipped(name, tuples, "string");
      return Status::ok();
    }
    if (section_ == Section::kPoint && tuples == mesh_.positions.size()) {
      std::vector<double> v;
      SALIENT_RETURN_IF_ERROR(read_values(t, count, what, &v));
      io_detail::add_point_array(&mesh_, name, t.type, static_cast<size_t>(components), v, kFormat, report_);
      return Status::ok();
    }
    SALIENT_RETURN_IF_ERROR(read_values(t, count, what, nullptr));
    skipped(name, tuples, nullptr);
    return Status::ok();
  }

  void skipped(const std::string& name, uint64_t tuples, const char* why) {
    if (section_ == Section::kCell) {
      cell_arrays_.push_back(name);
    } else if (section_ == Section::kDataset) {
      field_arrays_.push_back(name);
    } else if (why) {
      note(std::string(kFormat) + ": skipped point " + why + " array '" + name + "'");
    } else {
      note(std::string(kFormat) + ": skipped point FIELD array '" + name + "' (" + std::to_string(tuples) +
           " tuples for " + std::to_string(mesh_.positions.size()) + " points)");
    }
  }

  // The attribute keywords of POINT_DATA and CELL_DATA.
  Status attribute(const std::string& kw) {
    std::string_view t;
    SALIENT_RETURN_IF_ERROR(need_token(kw + " name", &t));
    const std::string name = decode_name(t);
    const std::string what = kw + " " + quoted(name);
    LegacyType type;
    uint64_t components = 1;
    if (kw == "LOOKUP_TABLE") {  // a colour table: size RGBA entries, float (ASCII) or uchar
      uint64_t size = 0;
      SALIENT_RETURN_IF_ERROR(need_count(what, &size));
      type.type = binary_ ? VtkType::kUInt8 : VtkType::kFloat32;
      SALIENT_RETURN_IF_ERROR(read_values(type, io_detail::mul_sat(size, 4), what, nullptr));
      note(std::string(kFormat) + ": skipped lookup table '" + name + "'");
      return Status::ok();
    }
    if (kw == "COLOR_SCALARS") {  // float 0..1 in ASCII files, uchar in binary ones
      SALIENT_RETURN_IF_ERROR(need_count(what, &components));
      type.type = binary_ ? VtkType::kUInt8 : VtkType::kFloat32;
    } else if (kw == "TEXTURE_COORDINATES") {
      SALIENT_RETURN_IF_ERROR(need_count(what, &components));
      SALIENT_RETURN_IF_ERROR(need_type(what, &type));
    } else {
      SALIENT_RETURN_IF_ERROR(need_type(what, &type));
      if (kw == "VECTORS" || kw == "NORMALS") components = 3;
      if (kw == "TENSORS") components = 9;
      if (kw == "TENSORS6") components = 6;
    }
    if (kw == "SCALARS") {
      // "SCALARS name type [numComp]", then an optional "LOOKUP_TABLE name" line.
      const auto rest = io_detail::split_blanks(cur_.line());
      if (!rest.empty() && !io_detail::parse_uint64(rest[0], &components))
        return corrupt(what + ": " + quoted(rest[0]) + " is not a component count");
      if (cur_.next_line_starts_with("LOOKUP_TABLE")) {
        (void)cur_.token();
        (void)cur_.line();
      }
    }
    return array(name, type, components, section_count_, what);
  }

  // "FIELD name n", then n arrays "name components tuples type" with their values.
  Status field() {
    std::string_view t;
    uint64_t n = 0;
    SALIENT_RETURN_IF_ERROR(need_token("FIELD name", &t));
    SALIENT_RETURN_IF_ERROR(need_count("FIELD " + quoted(t), &n));
    for (uint64_t i = 0; i < n; ++i) {
      SALIENT_RETURN_IF_ERROR(need_token("FIELD array name", &t));
      if (upper(t) == "METADATA") {  // belongs to the previous array
        skip_metadata();
        --i;
        continue;
      }
      if (upper(t) == "NULL_ARRAY") continue;
      const std::string name = decode_name(t);
      const std::string what = "FIELD array " + quoted(name);
      uint64_t components = 0, tuples = 0;
      LegacyType type;
      SALIENT_RETURN_IF_ERROR(need_count(what, &components));
      SALIENT_RETURN_IF_ERROR(need_count(what, &tuples));
      SALIENT_RETURN_IF_ERROR(need_type(what, &type));
      SALIENT_RETURN_IF_ERROR(array(name, type, components, tuples, what));
    }
    return Status::ok();
  }

  // ---- assembly -------------------------------------------------------------------------------
  Expected<Mesh> finish() {
    if (!have_points_) return truncated("file ends before its POINTS");
    io_detail::VtkSurfaceBuilder surface(&mesh_, kFormat);
    if (polydata_) {
      surface.reserve(polys_);
      surface.reserve(strips_);
      for (uint64_t c = 0; c < polys_.size(); ++c)
        SALIENT_RETURN_IF_ERROR(surface.polygon(polys_.cell(c), polys_.corners(c), "polygon", c));
      for (uint64_t c = 0; c < strips_.size(); ++c)
        SALIENT_RETURN_IF_ERROR(surface.strip(strips_.cell(c), strips_.corners(c), "triangle strip", c));
      if (verts_.size() + lines_.size() > 0)
        note("skipped " + std::to_string(verts_.size()) + " vertex and " + std::to_string(lines_.size()) +
             " line cells (not surfaces)");
    } else {
      SALIENT_RETURN_IF_ERROR(grid_surface(&surface));
    }
    surface.add_notes(report_);
    if (!cell_arrays_.empty()) note("ignored cell data: " + io_detail::join_names(cell_arrays_));
    if (!field_arrays_.empty()) note("ignored dataset field data: " + io_detail::join_names(field_arrays_));
    SALIENT_RETURN_IF_ERROR(io_detail::check_read_mesh(mesh_, kFormat));
    return std::move(mesh_);
  }

  Status grid_surface(io_detail::VtkSurfaceBuilder* surface) {
    if (types_.size() != cells_.size())
      return corrupt("CELL_TYPES lists " + std::to_string(types_.size()) + " types for " +
                     std::to_string(cells_.size()) + " cells");
    surface->reserve(cells_);
    std::map<int64_t, uint64_t> skipped;  // cell type -> count
    uint64_t pixels = 0;
    for (uint64_t c = 0; c < cells_.size(); ++c) {
      const int64_t type = types_[c];
      const uint64_t n = cells_.corners(c);
      const int64_t* ids = cells_.cell(c);
      auto wrong = [&](const char* kind, int corners) {
        return corrupt("cell " + std::to_string(c) + " is a " + kind + " with " + std::to_string(n) +
                       " points instead of " + std::to_string(corners));
      };
      switch (type) {
        case 5:  // triangle
          if (n != 3) return wrong("triangle", 3);
          SALIENT_RETURN_IF_ERROR(surface->polygon(ids, n, "cell", c));
          break;
        case 9:  // quad
          if (n != 4) return wrong("quad", 4);
          SALIENT_RETURN_IF_ERROR(surface->polygon(ids, n, "cell", c));
          break;
        case 8: {  // pixel: an axis-aligned quad whose corners are in grid order, not around it
          if (n != 4) return wrong("pixel", 4);
          const int64_t quad[4] = {ids[0], ids[1], ids[3], ids[2]};
          SALIENT_RETURN_IF_ERROR(surface->polygon(quad, 4, "cell", c));
          ++pixels;
          break;
        }
        case 7: SALIENT_RETURN_IF_ERROR(surface->polygon(ids, n, "cell", c)); break;
        case 6: SALIENT_RETURN_IF_ERROR(surface->strip(ids, n, "cell", c)); break;
        default: ++skipped[type];
      }
    }
    if (pixels > 0) note("read " + std::to_string(pixels) + " pixel cells as quads");
    if (skipped.empty()) return Status::ok();
    std::string list;
    bool surface_like = false;  // a 2D or 3D cell we cannot use: the file is not a plain surface
    for (const auto& [type, count] : skipped) {
      const CellKind k = cell_kind(type);
      list += (list.empty() ? "" : ", ") + std::to_string(count) + " " +
              (k.name ? std::string(k.name) : "type " + std::to_string(type));
      surface_like = surface_like || k.dimension >= 2;
    }
    if (surface->triangles() == 0 && surface_like)
      return corrupt("unstructured grid has no triangle, quad, polygon or strip cells (it has " + list +
                     "); extract its surface first (ParaView: Extract Surface)");
    note("skipped cells that are not linear surface cells: " + list);
    return Status::ok();
  }

  Cursor cur_;
  ReadReport* report_;
  Mesh mesh_;
  bool binary_ = false, polydata_ = false, new_cells_ = false;
  bool have_points_ = false, have_cells_ = false, have_types_ = false;
  Section section_ = Section::kDataset;
  uint64_t section_count_ = 0;
  VtkCells verts_, lines_, polys_, strips_, cells_;
  std::vector<int64_t> types_;
  std::vector<std::string> cell_arrays_, field_arrays_;
};

}  // namespace

Expected<Mesh> read_vtk(const std::vector<uint8_t>& bytes, ReadReport* report) {
  return LegacyReader(bytes, report).run();
}

}  // namespace salient
