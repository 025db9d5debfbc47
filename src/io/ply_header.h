// PLY header model and parser, private to src/io. Header-only so that it needs no entry in the
// library's source list. The header is text up to the "end_header" line; everything after it is
// the body, ASCII or binary. Every rejection names the header line it happened on.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "salient/mesh.h"
#include "salient/status.h"
#include "io/text_util.h"

namespace salient::io_detail {

enum class PlyFormat : uint8_t { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyProperty {
  std::string name;
  bool is_list = false;
  ScalarType type = ScalarType::kFloat32;        // the scalar type, or the list's item type
  ScalarType count_type = ScalarType::kUInt8;    // lists only
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  // first byte after the end_header line
};

// Limits that bound the work and memory a hostile header can cause before the body is read.
inline constexpr size_t kPlyMaxHeaderBytes = 1 << 20;
inline constexpr size_t kPlyMaxElements = 1024;
inline constexpr size_t kPlyMaxProperties = 4096;  // per element

namespace ply_internal {

// Both the classic names and the sized aliases ("int32", "float64") appear in real files.
inline bool parse_type(std::string_view s, ScalarType* t) {
  struct Name {
    const char* name;
    ScalarType type;
  };
  static const Name kNames[] = {
      {"char", ScalarType::kInt8},     {"int8", ScalarType::kInt8},       {"uchar", ScalarType::kUInt8},
      {"uint8", ScalarType::kUInt8},   {"short", ScalarType::kInt16},     {"int16", ScalarType::kInt16},
      {"ushort", ScalarType::kUInt16}, {"uint16", ScalarType::kUInt16},   {"int", ScalarType::kInt32},
      {"int32", ScalarType::kInt32},   {"uint", ScalarType::kUInt32},     {"uint32", ScalarType::kUInt32},
      {"float", ScalarType::kFloat32}, {"float32", ScalarType::kFloat32}, {"double", ScalarType::kFloat64},
      {"float64", ScalarType::kFloat64}};
  for (const Name& n : kNames)
    if (s == n.name) {
      *t = n.type;
      return true;
    }
  return false;
}

inline Status header_error(size_t line_no, const std::string& what) {
  return {StatusCode::kCorruptData, "PLY header line " + std::to_string(line_no) + ": " + what};
}

}  // namespace ply_internal

inline size_t scalar_size(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8:
    case ScalarType::kUInt8: return 1;
    case ScalarType::kInt16:
    case ScalarType::kUInt16: return 2;
    case ScalarType::kInt32:
    case ScalarType::kUInt32:
    case ScalarType::kFloat32: return 4;
    case ScalarType::kFloat64: return 8;
  }
  return 8;
}

inline bool is_integer_type(ScalarType t) { return t != ScalarType::kFloat32 && t != ScalarType::kFloat64; }

inline Expected<PlyHeader> parse_ply_header(const std::vector<uint8_t>& bytes) {
  using ply_internal::header_error;
  using ply_internal::parse_type;
  if (bytes.empty()) return Status(StatusCode::kTruncated, "PLY input is empty");
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (all.size() < 4 && std::string_view("ply\n").substr(0, all.size()) == all)
    return Status(StatusCode::kTruncated, "PLY input ends inside its 'ply' first line");
  // The first line's end is the header's: LF (a CR before it is stripped as a blank), or a lone
  // CR as some CAD exporters write. One terminator throughout, so that the binary body starts
  // right after end_header's own: its first byte may well be 0x0A.
  const char eol = all.substr(0, 4) == "ply\r" && all.substr(0, 5) != "ply\r\n" ? '\r' : '\n';
  if (all.substr(0, 4) != "ply\n" && all.substr(0, 4) != "ply\r")
    return Status(StatusCode::kCorruptData, "not a PLY file: it does not start with a 'ply' line");

  PlyHeader h;
  bool have_format = false;
  size_t pos = 0;
  for (size_t line_no = 1;; ++line_no) {
    const size_t limit = std::min(all.size(), kPlyMaxHeaderBytes);
    const size_t nl = all.find(eol, pos);
    if (nl == std::string_view::npos || nl >= limit) {
      if (all.size() > kPlyMaxHeaderBytes)
        return Status(StatusCode::kLimitExceeded,
                      "PLY header is longer than " + std::to_string(kPlyMaxHeaderBytes) + " bytes");
      return Status(StatusCode::kTruncated, "PLY header ends without an end_header line");
    }
    const std::string_view line = all.substr(pos, nl - pos);
    pos = nl + 1;
    if (line_no == 1) continue;  // the "ply" magic, checked above
    const auto tok = split_blanks(line);
    if (tok.empty()) continue;  // tolerated: some writers emit blank lines
    const std::string_view key = tok[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      if (!have_format) return Status(StatusCode::kCorruptData, "PLY header has no format line");
      h.body_offset = pos;
      return h;
    }
    if (key == "format") {
      if (tok.size() < 2) return header_error(line_no, "format line without a format");
      if (tok[1] == "ascii") {
        h.format = PlyFormat::kAscii;
      } else if (tok[1] == "binary_little_endian") {
        h.format = PlyFormat::kBinaryLittleEndian;
      } else if (tok[1] == "binary_big_endian") {
        h.format = PlyFormat::kBinaryBigEndian;
      } else {
        return header_error(line_no, "unknown format '" + std::string(tok[1]) + "'");
      }
      have_format = true;
    } else if (key == "element") {
      if (tok.size() != 3) return header_error(line_no, "element line needs a name and a count");
      PlyElement e;
      e.name = std::string(tok[1]);
      if (!parse_uint64(tok[2], &e.count))
        return header_error(line_no, "bad count '" + std::string(tok[2]) + "' for element '" + e.name + "'");
      for (const auto& other : h.elements)
        if (other.name == e.name) return header_error(line_no, "element '" + e.name + "' declared twice");
      if (h.elements.size() >= kPlyMaxElements)
        return Status(StatusCode::kLimitExceeded, "PLY header declares more than " +
                                                      std::to_string(kPlyMaxElements) + " elements");
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) return header_error(line_no, "property before any element");
      PlyElement& e = h.elements.back();
      PlyProperty p;
      if (tok.size() >= 2 && tok[1] == "list") {
        if (tok.size() != 5) return header_error(line_no, "list property needs a count type, an item type and a name");
        p.is_list = true;
        if (!parse_type(tok[2], &p.count_type))
          return header_error(line_no, "unknown property type '" + std::string(tok[2]) + "'");
        if (!parse_type(tok[3], &p.type))
          return header_error(line_no, "unknown property type '" + std::string(tok[3]) + "'");
        if (!is_integer_type(p.count_type))
          return header_error(line_no, "list count type '" + std::string(tok[2]) + "' is not an integer type");
        p.name = std::string(tok[4]);
      } else {
        if (tok.size() != 3) return header_error(line_no, "property line needs a type and a name");
        if (!parse_type(tok[1], &p.type))
          return header_error(line_no, "unknown property type '" + std::string(tok[1]) + "'");
        p.name = std::string(tok[2]);
      }
      for (const auto& other : e.properties)
        if (other.name == p.name)
          return header_error(line_no, "property '" + p.name + "' declared twice in element '" + e.name + "'");
      if (e.properties.size() >= kPlyMaxProperties)
        return Status(StatusCode::kLimitExceeded, "PLY element '" + e.name + "' has more than " +
                                                      std::to_string(kPlyMaxProperties) + " properties");
      e.properties.push_back(std::move(p));
    } else {
      return header_error(line_no, "unknown keyword '" + std::string(key) + "'");
    }
  }
}

}  // namespace salient::io_detail
