// VTK XML PolyData reader (.vtp): inline ascii / base64 and appended raw / base64 arrays, with or
// without zlib compression, either byte order, UInt32 or UInt64 size headers.
//
// Why our own reader: VTK's library (Debian's libvtk9-dev) is very large and would slow the
// project's two-command setup a lot, while a surface with its point data needs a small part of
// the format. What can come from Debian does: the XML is parsed by tinyxml2 (libtinyxml2-dev,
// small, fuzzed, with a nesting-depth limit) and compressed blocks are inflated by zlib
// (zlib1g-dev). Base64 is the one piece written here (io/base64.h says why).
//
// Appended data is not XML: after '_' come raw bytes, which may hold '<' or '&'. Only the text
// before it goes to the XML parser, closed with the tags it would have had; arrays are then read
// from the bytes after '_' at their offsets.
//
// Every size is checked before allocating: an array's size header must equal what the Piece's
// counts imply, the bytes it claims must be present, and compressed blocks may claim at most what
// deflate can expand their bytes to (1032:1).
#include <tinyxml2.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "io/base64.h"
#include "io/text_util.h"
#include "io/vtk_common.h"
#include "salient/io.h"

namespace salient {
namespace {

using io_detail::VtkCells;
using io_detail::VtkType;
using tinyxml2::XMLElement;

constexpr const char* kFormat = "VTP";
constexpr uint64_t kMaxComponents = 4096;
constexpr uint64_t kMaxArrayBytes = uint64_t{1} << 32;  // one decoded array
// deflate codes a 258-byte match in as little as about 2 bits: no stream expands more than this.
constexpr uint64_t kZlibMaxRatio = 1032;

bool parse_type(std::string_view s, VtkType* t) {
  static constexpr std::pair<const char*, VtkType> kTypes[] = {
      {"Int8", VtkType::kInt8},       {"UInt8", VtkType::kUInt8},   {"Int16", VtkType::kInt16},
      {"UInt16", VtkType::kUInt16},   {"Int32", VtkType::kInt32},   {"UInt32", VtkType::kUInt32},
      {"Int64", VtkType::kInt64},     {"UInt64", VtkType::kUInt64}, {"Float32", VtkType::kFloat32},
      {"Float64", VtkType::kFloat64},
  };
  for (const auto& [name, type] : kTypes)
    if (s == name) {
      *t = type;
      return true;
    }
  return false;
}

std::string trimmed(const char* s) {
  std::string_view v = s ? s : "";
  while (!v.empty() && io_detail::is_space(v.front())) v.remove_prefix(1);
  while (!v.empty() && io_detail::is_space(v.back())) v.remove_suffix(1);
  return std::string(v);
}

// Where an array's binary bytes come from: raw bytes, or base64 text (inline or appended).
class ByteSource {
 public:
  static ByteSource raw(const uint8_t* p, const uint8_t* end) { return ByteSource(p, end, nullptr, nullptr); }
  static ByteSource base64(const char* p, const char* end) { return ByteSource(nullptr, nullptr, p, end); }

  using Got = io_detail::Base64Reader::Got;
  Got read(uint8_t* out, size_t n) {
    if (!is_raw_) return b64_.read(out, n);
    if (static_cast<size_t>(end_ - p_) < n) return Got::kEnd;
    std::copy(p_, p_ + n, out);
    p_ += n;
    return Got::kOk;
  }
  uint64_t max_left() const { return is_raw_ ? static_cast<uint64_t>(end_ - p_) : b64_.max_bytes_left(); }

 private:
  ByteSource(const uint8_t* p, const uint8_t* end, const char* bp, const char* bend)
      : is_raw_(p != nullptr), p_(p), end_(end), b64_(bp, bend) {}
  bool is_raw_;
  const uint8_t* p_;
  const uint8_t* end_;
  io_detail::Base64Reader b64_;
};

// One <DataArray>, its attributes checked.
struct ArrayInfo {
  const XMLElement* element = nullptr;
  std::string name;
  std::string what;  // "PointData array 'Temp'", for messages
  VtkType type = VtkType::kFloat32;
  uint64_t components = 1;
  enum class Format : uint8_t { kAscii, kBinary, kAppended } format = Format::kAscii;
  uint64_t offset = 0;
};

class VtpReader {
 public:
  VtpReader(const std::vector<uint8_t>& bytes, ReadReport* report) : bytes_(bytes), report_(report) {}

  Expected<Mesh> run() {
    SALIENT_RETURN_IF_ERROR(parse_xml());
    SALIENT_RETURN_IF_ERROR(file_attributes());
    const XMLElement* poly = doc_.RootElement()->FirstChildElement("PolyData");
    if (!poly) return corrupt("file has no <PolyData> element");
    const XMLElement* piece = poly->FirstChildElement("Piece");
    if (!piece) return corrupt("<PolyData> has no <Piece>");
    uint64_t pieces = 0;
    for (const XMLElement* p = piece; p; p = p->NextSiblingElement("Piece")) ++pieces;
    if (pieces > 1) return corrupt("file has " + std::to_string(pieces) + " pieces; only single-piece files are read");
    note_names(poly->FirstChildElement("FieldData"), "ignored field data: ");
    note_names(doc_.RootElement()->FirstChildElement("FieldData"), "ignored field data: ");

    uint64_t points = 0, verts = 0, lines = 0, strips = 0, polys = 0;
    SALIENT_RETURN_IF_ERROR(count_attribute(piece, "NumberOfPoints", true, &points));
    SALIENT_RETURN_IF_ERROR(count_attribute(piece, "NumberOfVerts", false, &verts));
    SALIENT_RETURN_IF_ERROR(count_attribute(piece, "NumberOfLines", false, &lines));
    SALIENT_RETURN_IF_ERROR(count_attribute(piece, "NumberOfStrips", false, &strips));
    SALIENT_RETURN_IF_ERROR(count_attribute(piece, "NumberOfPolys", false, &polys));
    SALIENT_RETURN_IF_ERROR(io_detail::check_claimed_vertices(points, "VTP Piece"));
    SALIENT_RETURN_IF_ERROR(read_points(piece, points));

    VtkCells poly_cells, strip_cells;
    SALIENT_RETURN_IF_ERROR(read_cells(piece, "Polys", polys, &poly_cells));
    SALIENT_RETURN_IF_ERROR(read_cells(piece, "Strips", strips, &strip_cells));
    io_detail::VtkSurfaceBuilder surface(&mesh_, kFormat);
    surface.reserve(poly_cells);
    surface.reserve(strip_cells);
    for (uint64_t c = 0; c < poly_cells.size(); ++c)
      SALIENT_RETURN_IF_ERROR(surface.polygon(poly_cells.cell(c), poly_cells.corners(c), "polygon", c));
    for (uint64_t c = 0; c < strip_cells.size(); ++c)
      SALIENT_RETURN_IF_ERROR(surface.strip(strip_cells.cell(c), strip_cells.corners(c), "triangle strip", c));
    if (verts + lines > 0)
      note("skipped " + std::to_string(verts) + " vertex and " + std::to_string(lines) + " line cells (not surfaces)");

    SALIENT_RETURN_IF_ERROR(read_point_data(piece->FirstChildElement("PointData")));
    surface.add_notes(report_);
    note_names(piece->FirstChildElement("CellData"), "ignored cell data: ");
    SALIENT_RETURN_IF_ERROR(io_detail::check_read_mesh(mesh_, kFormat));
    return std::move(mesh_);
  }

 private:
  Status corrupt(const std::string& what) const {
    return {StatusCode::kCorruptData, std::string(kFormat) + " " + what};
  }
  Status truncated(const std::string& what) const {
    return {StatusCode::kTruncated, std::string(kFormat) + " " + what};
  }
  void note(std::string s) {
    if (report_) report_->notes.push_back(std::move(s));
  }
  void note_names(const XMLElement* section, const std::string& prefix) {
    if (!section) return;
    std::vector<std::string> names;
    for (const XMLElement* a = section->FirstChildElement(); a; a = a->NextSiblingElement())
      names.push_back(a->Attribute("Name") ? a->Attribute("Name") : a->Name());
    if (!names.empty()) note(prefix + io_detail::join_names(names));
  }

  // ---- XML ------------------------------------------------------------------------------------
  Status parse_xml() {
    const std::string_view all(reinterpret_cast<const char*>(bytes_.data()), bytes_.size());
    if (all.empty()) return truncated("file is empty");
    const size_t tag = all.find("<AppendedData");
    std::string_view xml = all;
    std::string closed;
    if (tag != std::string_view::npos) {
      const size_t gt = all.find('>', tag);
      if (gt == std::string_view::npos) return truncated("file ends inside its <AppendedData> tag");
      const bool empty_tag = all[gt - 1] == '/';
      closed = std::string(all.substr(0, gt + 1)) + (empty_tag ? "" : "</AppendedData>") + "</VTKFile>";
      xml = closed;
      size_t u = gt + 1;
      while (!empty_tag && u < all.size() && io_detail::is_space(all[u])) ++u;
      if (!empty_tag && u < all.size() && all[u] != '_')
        return corrupt("<AppendedData> content does not start with '_'");
      appended_begin_ = empty_tag ? all.size() : std::min(u + 1, all.size());
      has_appended_ = true;
    }
    doc_.Parse(xml.data(), xml.size());
    if (doc_.Error()) {
      const std::string where = std::string(doc_.ErrorName()) + " at line " + std::to_string(doc_.ErrorLineNum());
      if (xml.find("</VTKFile") == std::string_view::npos)
        return truncated("file ends before </VTKFile> (XML: " + where + ")");
      return corrupt("XML is malformed (" + where + ")");
    }
    return Status::ok();
  }

  Status file_attributes() {
    const XMLElement* root = doc_.RootElement();
    if (!root || std::string_view(root->Name()) != "VTKFile") return corrupt("file's root element is not <VTKFile>");
    const std::string type = trimmed(root->Attribute("type"));
    if (type != "PolyData") return corrupt("file holds '" + type + "' data; only PolyData (.vtp) is read");
    const std::string order = trimmed(root->Attribute("byte_order"));
    if (order == "BigEndian") {
      swap_ = std::endian::native != std::endian::big;
    } else if (order == "LittleEndian" || order.empty()) {
      swap_ = std::endian::native != std::endian::little;
    } else {
      return corrupt("byte_order '" + order + "' is neither LittleEndian nor BigEndian");
    }
    const std::string header = trimmed(root->Attribute("header_type"));
    if (header == "UInt64") {
      header_size_ = 8;
    } else if (header != "UInt32" && !header.empty()) {
      return corrupt("header_type '" + header + "' is neither UInt32 nor UInt64");
    }
    const std::string compressor = trimmed(root->Attribute("compressor"));
    if (compressor == "vtkZLibDataCompressor") {
      zlib_ = true;
    } else if (!compressor.empty()) {
      return corrupt("compressor '" + compressor + "' is not supported (only vtkZLibDataCompressor)");
    }
    if (has_appended_) {
      const XMLElement* app = root->FirstChildElement("AppendedData");
      const std::string enc = app ? trimmed(app->Attribute("encoding")) : "";
      const std::string_view all(reinterpret_cast<const char*>(bytes_.data()), bytes_.size());
      if (enc == "raw") {
        appended_raw_ = true;
        appended_end_ = all.size();  // raw bytes may contain anything, "</AppendedData>" too
      } else if (enc == "base64") {
        const size_t close = all.find("</AppendedData", appended_begin_);
        appended_end_ = close == std::string_view::npos ? all.size() : close;
      } else {
        return corrupt("<AppendedData> encoding '" + enc + "' is neither raw nor base64");
      }
    }
    return Status::ok();
  }

  Status count_attribute(const XMLElement* e, const char* name, bool required, uint64_t* out) {
    *out = 0;
    const char* a = e->Attribute(name);
    if (!a) return required ? corrupt(std::string("<") + e->Name() + "> has no " + name) : Status::ok();
    if (!io_detail::parse_uint64(trimmed(a), out))
      return corrupt(std::string("<") + e->Name() + "> " + name + "=\"" + trimmed(a).substr(0, 40) +
                     "\" is not a count");
    return Status::ok();
  }

  // ---- arrays ---------------------------------------------------------------------------------
  // Checks a <DataArray>'s attributes. An unsupported type answers kOk with *supported = false
  // (point data skips such arrays); everything else wrong is an error.
  Status array_info(const XMLElement* e, const std::string& what_prefix, ArrayInfo* a, bool* supported) {
    a->element = e;
    a->name = e->Attribute("Name") ? e->Attribute("Name") : "";
    a->what = what_prefix + " '" + a->name.substr(0, 80) + "'";
    const std::string type = trimmed(e->Attribute("type"));
    *supported = parse_type(type, &a->type);
    if (!*supported) return Status::ok();
    if (e->Attribute("NumberOfComponents")) {
      SALIENT_RETURN_IF_ERROR(count_attribute(e, "NumberOfComponents", true, &a->components));
      if (a->components == 0) return corrupt(a->what + " has 0 components");
      if (a->components > kMaxComponents)
        return Status(StatusCode::kLimitExceeded, std::string(kFormat) + " " + a->what + " has " +
                                                      std::to_string(a->components) + " components; at most " +
                                                      std::to_string(kMaxComponents) + " are supported");
    }
    const std::string format = trimmed(e->Attribute("format"));
    if (format == "ascii") {
      a->format = ArrayInfo::Format::kAscii;
    } else if (format == "binary") {
      a->format = ArrayInfo::Format::kBinary;
    } else if (format == "appended") {
      a->format = ArrayInfo::Format::kAppended;
      if (!has_appended_) return corrupt(a->what + " is appended but the file has no <AppendedData>");
      SALIENT_RETURN_IF_ERROR(count_attribute(e, "offset", true, &a->offset));
      if (a->offset > appended_end_ - appended_begin_)  // most likely a cut file
        return truncated(a->what + " offset " + std::to_string(a->offset) + " is past the end of the " +
                         std::to_string(appended_end_ - appended_begin_) + " bytes of appended data");
    } else {
      return corrupt(a->what + " format '" + format.substr(0, 40) + "' is not ascii, binary or appended");
    }
    return Status::ok();
  }

  Status check_size(const ArrayInfo& a, uint64_t values, uint64_t* bytes) const {
    *bytes = io_detail::mul_sat(values, io_detail::vtk_type_size(a.type));
    if (*bytes > kMaxArrayBytes)
      return {StatusCode::kLimitExceeded, std::string(kFormat) + " " + a.what + " needs " + std::to_string(*bytes) +
                                              " bytes; at most " + std::to_string(kMaxArrayBytes) +
                                              " per array are supported"};
    return Status::ok();
  }

  // The bytes of a binary or appended array: a size header then the data, or with zlib a block
  // header (count, block size, last block size, compressed sizes) then the compressed blocks.
  Status decode(const ArrayInfo& a, uint64_t expected, std::vector<uint8_t>* out) {
    ByteSource src = ByteSource::raw(nullptr, nullptr);
    if (a.format == ArrayInfo::Format::kBinary) {
      const char* text = a.element->GetText();
      text = text ? text : "";
      src = ByteSource::base64(text, text + std::strlen(text));
    } else {
      const uint8_t* base = bytes_.data() + appended_begin_ + a.offset;
      const uint8_t* end = bytes_.data() + appended_end_;
      src = appended_raw_ ? ByteSource::raw(base, end)
                          : ByteSource::base64(reinterpret_cast<const char*>(base), reinterpret_cast<const char*>(end));
    }
    auto fail = [&](ByteSource::Got g, const std::string& part) {
      return g == ByteSource::Got::kEnd ? truncated(a.what + " ends inside its " + part)
                                        : corrupt(a.what + " has bad base64 in its " + part);
    };
    auto header_int = [&](const std::string& part, uint64_t* v) {
      uint8_t b[8] = {};
      const ByteSource::Got g = src.read(b, header_size_);
      if (g != ByteSource::Got::kOk) return fail(g, part);
      if (swap_) std::reverse(b, b + header_size_);
      if (header_size_ == 8) {
        std::memcpy(v, b, 8);
      } else {
        uint32_t v32 = 0;
        std::memcpy(&v32, b, 4);
        *v = v32;
      }
      return Status::ok();
    };
    if (!zlib_) {
      uint64_t n = 0;
      SALIENT_RETURN_IF_ERROR(header_int("size header", &n));
      if (n != expected)
        return corrupt(a.what + " holds " + std::to_string(n) + " bytes but its counts need " +
                       std::to_string(expected));
      if (n > src.max_left())
        return truncated(a.what + " declares " + std::to_string(n) + " bytes but at most " +
                         std::to_string(src.max_left()) + " follow");
      out->resize(n);
      const ByteSource::Got g = src.read(out->data(), n);
      return g == ByteSource::Got::kOk ? Status::ok() : fail(g, "data");
    }
    uint64_t blocks = 0, block_size = 0, last_size = 0;
    SALIENT_RETURN_IF_ERROR(header_int("zlib header", &blocks));
    SALIENT_RETURN_IF_ERROR(header_int("zlib header", &block_size));
    SALIENT_RETURN_IF_ERROR(header_int("zlib header", &last_size));
    if (blocks > 0 && last_size > block_size)
      return corrupt(a.what + " zlib header has a last block of " + std::to_string(last_size) +
                     " bytes, larger than its block size " + std::to_string(block_size));
    const uint64_t last = last_size == 0 ? block_size : last_size;
    const uint64_t total = blocks == 0 ? 0 : io_detail::add_sat(io_detail::mul_sat(blocks - 1, block_size), last);
    if (total != expected)
      return corrupt(a.what + " zlib header describes " + std::to_string(total) + " bytes but its counts need " +
                     std::to_string(expected));
    if (io_detail::mul_sat(blocks, header_size_) > src.max_left())
      return truncated(a.what + " zlib header declares " + std::to_string(blocks) + " blocks but only " +
                       std::to_string(src.max_left()) + " bytes follow");
    std::vector<uint64_t> sizes(blocks);
    uint64_t compressed = 0;
    for (uint64_t& s : sizes) {
      SALIENT_RETURN_IF_ERROR(header_int("zlib header", &s));
      compressed = io_detail::add_sat(compressed, s);
    }
    if (compressed > src.max_left())
      return truncated(a.what + " zlib blocks need " + std::to_string(compressed) + " bytes but at most " +
                       std::to_string(src.max_left()) + " follow");
    if (total > io_detail::add_sat(io_detail::mul_sat(compressed, kZlibMaxRatio), io_detail::mul_sat(blocks, 64)))
      return corrupt(a.what + " zlib header claims " + std::to_string(total) + " bytes from " +
                     std::to_string(compressed) + " compressed bytes, more than deflate can expand to");
    std::vector<uint8_t> packed(compressed);
    if (const ByteSource::Got g = src.read(packed.data(), compressed); g != ByteSource::Got::kOk)
      return fail(g, "compressed data");
    out->resize(total);
    uint64_t in = 0, at = 0;
    for (uint64_t b = 0; b < blocks; ++b) {
      const uint64_t want = b + 1 == blocks ? last : block_size;
      uLongf got = static_cast<uLongf>(want);
      const int rc = uncompress(out->data() + at, &got, packed.data() + in, static_cast<uLong>(sizes[b]));
      if (rc == Z_BUF_ERROR)  // zlib's word both for "output too small" and "input cut short"
        return corrupt(a.what + " zlib block " + std::to_string(b) + " inflates to more than " + std::to_string(want) +
                       " bytes or is cut short");
      if (rc != Z_OK)
        return corrupt(a.what + " zlib block " + std::to_string(b) + " does not inflate (zlib: " + zError(rc) + ")");
      if (got != want)
        return corrupt(a.what + " zlib block " + std::to_string(b) + " inflates to " + std::to_string(got) +
                       " bytes instead of " + std::to_string(want));
      in += sizes[b];
      at += want;
    }
    return Status::ok();
  }

  // `values` doubles (values = tuples x components), ASCII tokens or decoded bytes.
  Status read_values(const ArrayInfo& a, uint64_t values, std::vector<double>* out) {
    uint64_t bytes = 0;
    SALIENT_RETURN_IF_ERROR(check_size(a, values, &bytes));
    if (a.format == ArrayInfo::Format::kAscii) {
      return ascii(
          a, values,
          [&](std::string_view tok, uint64_t i) {
            double v = 0;
            if (!io_detail::parse_vtk_value(tok, a.type, &v))
              return corrupt(a.what + " value " + std::to_string(i) + " '" + std::string(tok.substr(0, 40)) +
                             "' is not a valid " + io_detail::vtk_type_name(a.type));
            out->push_back(v);
            return Status::ok();
          },
          out);
    }
    std::vector<uint8_t> raw;
    SALIENT_RETURN_IF_ERROR(decode(a, bytes, &raw));
    const size_t size = io_detail::vtk_type_size(a.type);
    out->resize(values);
    for (uint64_t i = 0; i < values; ++i) (*out)[i] = io_detail::load_vtk_value(raw.data() + i * size, a.type, swap_);
    return Status::ok();
  }

  Status read_indices(const ArrayInfo& a, uint64_t values, std::vector<int64_t>* out) {
    if (io_detail::vtk_is_float(a.type))
      return corrupt(a.what + " has type " + io_detail::vtk_type_name(a.type) + "; integers are needed");
    if (a.components != 1) return corrupt(a.what + " has " + std::to_string(a.components) + " components instead of 1");
    uint64_t bytes = 0;
    SALIENT_RETURN_IF_ERROR(check_size(a, values, &bytes));
    if (a.format == ArrayInfo::Format::kAscii) {
      return ascii(
          a, values,
          [&](std::string_view tok, uint64_t i) {
            int64_t v = 0;
            if (!io_detail::parse_vtk_index(tok, &v))
              return corrupt(a.what + " value " + std::to_string(i) + " '" + std::string(tok.substr(0, 40)) +
                             "' is not an integer");
            out->push_back(v);
            return Status::ok();
          },
          out);
    }
    std::vector<uint8_t> raw;
    SALIENT_RETURN_IF_ERROR(decode(a, bytes, &raw));
    const size_t size = io_detail::vtk_type_size(a.type);
    out->resize(values);
    for (uint64_t i = 0; i < values; ++i)
      if (!io_detail::load_vtk_index(raw.data() + i * size, a.type, swap_, &(*out)[i]))
        return corrupt(a.what + " value " + std::to_string(i) + " is out of range");
    return Status::ok();
  }

  // Inline ASCII: exactly `values` blank-separated tokens, the count weighed against the text first.
  template <typename Each, typename Vec>
  Status ascii(const ArrayInfo& a, uint64_t values, Each&& each, Vec* out) {
    const char* text = a.element->GetText();
    const std::string_view s = text ? text : "";
    if (io_detail::mul_sat(values, 2) > s.size() + 1)
      return truncated(a.what + " needs " + std::to_string(values) + " ASCII values but its text has only " +
                       std::to_string(s.size()) + " characters");
    out->clear();
    out->reserve(values);
    size_t i = 0;
    uint64_t k = 0;
    while (true) {
      while (i < s.size() && io_detail::is_space(s[i])) ++i;
      if (i == s.size()) break;
      size_t j = i;
      while (j < s.size() && !io_detail::is_space(s[j])) ++j;
      if (k == values)
        return corrupt(a.what + " has more than the " + std::to_string(values) + " values its counts need");
      SALIENT_RETURN_IF_ERROR(each(s.substr(i, j - i), k));
      ++k;
      i = j;
    }
    if (k < values)
      return truncated(a.what + " has " + std::to_string(k) + " ASCII values; its counts need " +
                       std::to_string(values));
    return Status::ok();
  }

  const XMLElement* find_array(const XMLElement* section, const char* name) const {
    for (const XMLElement* e = section->FirstChildElement("DataArray"); e; e = e->NextSiblingElement("DataArray"))
      if (const char* n = e->Attribute("Name"); n && std::string_view(n) == name) return e;
    return nullptr;
  }

  // ---- piece contents -------------------------------------------------------------------------
  Status read_points(const XMLElement* piece, uint64_t points) {
    const XMLElement* sec = piece->FirstChildElement("Points");
    const XMLElement* e = sec ? sec->FirstChildElement("DataArray") : nullptr;
    if (!e) {
      if (points == 0) return Status::ok();
      return corrupt("Piece has " + std::to_string(points) + " points but no <Points> array");
    }
    ArrayInfo a;
    bool supported = false;
    SALIENT_RETURN_IF_ERROR(array_info(e, "Points array", &a, &supported));
    if (!supported)
      return corrupt(a.what + " has unsupported type '" + trimmed(e->Attribute("type")).substr(0, 40) + "'");
    if (a.components != 3) return corrupt(a.what + " has " + std::to_string(a.components) + " components instead of 3");
    std::vector<double> v;
    SALIENT_RETURN_IF_ERROR(read_values(a, 3 * points, &v));
    mesh_.positions.resize(points);
    for (uint64_t i = 0; i < points; ++i) mesh_.positions[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    return Status::ok();
  }

  // <Polys> or <Strips>: "offsets" holds each cell's end in "connectivity".
  Status read_cells(const XMLElement* piece, const char* section, uint64_t cells, VtkCells* out) {
    if (cells == 0) return Status::ok();
    const XMLElement* sec = piece->FirstChildElement(section);
    if (!sec)
      return corrupt("Piece has Number" + std::string(section) + "=" + std::to_string(cells) + " but no <" + section +
                     ">");
    const XMLElement* oe = find_array(sec, "offsets");
    const XMLElement* ce = find_array(sec, "connectivity");
    if (!oe || !ce)
      return corrupt("<" + std::string(section) + "> lacks its '" + (oe ? "connectivity" : "offsets") + "' array");
    ArrayInfo oa, ca;
    bool ok1 = false, ok2 = false;
    SALIENT_RETURN_IF_ERROR(array_info(oe, std::string(section) + " array", &oa, &ok1));
    SALIENT_RETURN_IF_ERROR(array_info(ce, std::string(section) + " array", &ca, &ok2));
    if (!ok1 || !ok2) return corrupt("<" + std::string(section) + "> has an array of unsupported type");
    std::vector<int64_t> off;
    SALIENT_RETURN_IF_ERROR(read_indices(oa, cells, &off));
    int64_t prev = 0;
    for (uint64_t i = 0; i < cells; ++i) {
      if (off[i] < prev)
        return corrupt(oa.what + " entry " + std::to_string(i) + " (" + std::to_string(off[i]) +
                       ") is below the previous offset");
      prev = off[i];
    }
    SALIENT_RETURN_IF_ERROR(read_indices(ca, static_cast<uint64_t>(prev), &out->connectivity));
    out->offsets.resize(cells + 1);
    out->offsets[0] = 0;
    for (uint64_t i = 0; i < cells; ++i) out->offsets[i + 1] = static_cast<uint64_t>(off[i]);
    return Status::ok();
  }

  Status read_point_data(const XMLElement* pd) {
    if (!pd) return Status::ok();
    const uint64_t n = mesh_.positions.size();
    for (const XMLElement* e = pd->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (std::string_view(e->Name()) != "DataArray") {
        note(std::string(kFormat) + ": skipped point <" + e->Name() + "> '" +
             (e->Attribute("Name") ? e->Attribute("Name") : "") + "'");
        continue;
      }
      ArrayInfo a;
      bool supported = false;
      SALIENT_RETURN_IF_ERROR(array_info(e, "PointData array", &a, &supported));
      if (!supported) {
        note(std::string(kFormat) + ": skipped point array '" + a.name + "' of type '" +
             trimmed(e->Attribute("type")).substr(0, 40) + "'");
        continue;
      }
      std::vector<double> v;
      SALIENT_RETURN_IF_ERROR(read_values(a, io_detail::mul_sat(n, a.components), &v));
      io_detail::add_point_array(&mesh_, a.name, a.type, static_cast<size_t>(a.components), v, kFormat, report_);
    }
    return Status::ok();
  }

  const std::vector<uint8_t>& bytes_;
  ReadReport* report_;
  tinyxml2::XMLDocument doc_{true, tinyxml2::PRESERVE_WHITESPACE};
  Mesh mesh_;
  bool swap_ = false, zlib_ = false, has_appended_ = false, appended_raw_ = false;
  size_t header_size_ = 4;
  size_t appended_begin_ = 0, appended_end_ = 0;
};

}  // namespace

Expected<Mesh> read_vtp(const std::vector<uint8_t>& bytes, ReadReport* report) {
  return VtpReader(bytes, report).run();
}

}  // namespace salient
