// What the legacy VTK reader (vtk_reader.cpp) and the XML PolyData reader (vtp_reader.cpp) share:
// VTK's value types, checked value parsing, point arrays turned into attributes, and the cell to
// triangle conversion with its notes, so both formats map to a Mesh in exactly the same way.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/text_util.h"
#include "salient/io.h"
#include "salient/mesh.h"

namespace salient::io_detail {

/// Value types of VTK arrays, under their XML names (the legacy names map onto these).
enum class VtkType : uint8_t {
  kBit,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64
};

inline const char* vtk_type_name(VtkType t) {
  switch (t) {
    case VtkType::kBit: return "Bit";
    case VtkType::kInt8: return "Int8";
    case VtkType::kUInt8: return "UInt8";
    case VtkType::kInt16: return "Int16";
    case VtkType::kUInt16: return "UInt16";
    case VtkType::kInt32: return "Int32";
    case VtkType::kUInt32: return "UInt32";
    case VtkType::kInt64: return "Int64";
    case VtkType::kUInt64: return "UInt64";
    case VtkType::kFloat32: return "Float32";
    case VtkType::kFloat64: return "Float64";
  }
  return "?";
}

/// Bytes per value; kBit is packed 8 to a byte and answers 0 here (callers handle it apart).
inline size_t vtk_type_size(VtkType t) {
  switch (t) {
    case VtkType::kBit: return 0;
    case VtkType::kInt8:
    case VtkType::kUInt8: return 1;
    case VtkType::kInt16:
    case VtkType::kUInt16: return 2;
    case VtkType::kInt32:
    case VtkType::kUInt32:
    case VtkType::kFloat32: return 4;
    case VtkType::kInt64:
    case VtkType::kUInt64:
    case VtkType::kFloat64: return 8;
  }
  return 8;
}

inline bool vtk_is_float(VtkType t) { return t == VtkType::kFloat32 || t == VtkType::kFloat64; }

/// Reads one value of type t (not kBit) from `p`; `swap` when the file's byte order is not ours.
inline double load_vtk_value(const uint8_t* p, VtkType t, bool swap) {
  uint8_t b[8];
  const size_t n = vtk_type_size(t);
  std::memcpy(b, p, n);
  if (swap)
    for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
  auto as = [&b]<typename T>(T) {
    T x;
    std::memcpy(&x, b, sizeof x);
    return x;
  };
  switch (t) {
    case VtkType::kInt8: return static_cast<int8_t>(b[0]);
    case VtkType::kBit:
    case VtkType::kUInt8: return b[0];
    case VtkType::kInt16: return as(int16_t{});
    case VtkType::kUInt16: return as(uint16_t{});
    case VtkType::kInt32: return as(int32_t{});
    case VtkType::kUInt32: return as(uint32_t{});
    case VtkType::kInt64: return static_cast<double>(as(int64_t{}));
    case VtkType::kUInt64: return static_cast<double>(as(uint64_t{}));
    case VtkType::kFloat32: return as(float{});
    case VtkType::kFloat64: return as(double{});
  }
  return 0;
}

/// Reads one integer of type t for connectivity, offsets and cell types. False for a float type or
/// a UInt64 above INT64_MAX (no index can be that large; the caller reports it).
inline bool load_vtk_index(const uint8_t* p, VtkType t, bool swap, int64_t* out) {
  if (vtk_is_float(t) || t == VtkType::kBit) return false;
  if (t == VtkType::kInt64 || t == VtkType::kUInt64) {
    uint8_t b[8];
    std::memcpy(b, p, 8);
    if (swap)
      for (size_t i = 0; i < 4; ++i) std::swap(b[i], b[7 - i]);
    uint64_t u;
    std::memcpy(&u, b, 8);
    if (t == VtkType::kUInt64 && u > static_cast<uint64_t>(INT64_MAX)) return false;
    *out = static_cast<int64_t>(u);
    return true;
  }
  *out = static_cast<int64_t>(load_vtk_value(p, t, swap));  // exact: at most 32 bits
  return true;
}

/// Parses an ASCII value of type t: integer types need an integer of their range (VTK writes
/// "3", never "3.0", but "3.0" is accepted, as the PLY reader does); Float32 values are rounded to
/// float, as a binary file would hold them, and must fit one. "nan" and "inf" are accepted.
inline bool parse_vtk_value(std::string_view tok, VtkType t, double* v) {
  if (!parse_double(tok, v)) return false;
  const double x = *v;
  switch (t) {
    case VtkType::kFloat64: return true;
    case VtkType::kFloat32:
      if (std::isfinite(x) && std::fabs(x) > std::numeric_limits<float>::max()) return false;
      *v = static_cast<double>(static_cast<float>(x));
      return true;
    default: break;
  }
  if (!std::isfinite(x) || std::floor(x) != x) return false;
  switch (t) {
    case VtkType::kBit: return x == 0 || x == 1;
    case VtkType::kInt8: return x >= -128 && x <= 127;
    case VtkType::kUInt8: return x >= 0 && x <= 255;
    case VtkType::kInt16: return x >= -32768 && x <= 32767;
    case VtkType::kUInt16: return x >= 0 && x <= 65535;
    case VtkType::kInt32: return x >= -2147483648.0 && x <= 2147483647.0;
    case VtkType::kUInt32: return x >= 0 && x <= 4294967295.0;
    case VtkType::kInt64: return x >= -9223372036854775808.0 && x < 9223372036854775808.0;
    case VtkType::kUInt64: return x >= 0 && x < 18446744073709551616.0;
    default: return true;
  }
}

/// Parses an ASCII index (connectivity, offsets, cell types, counts): a plain integer.
inline bool parse_vtk_index(std::string_view tok, int64_t* v) { return parse_int64(tok, v); }

/// A cell array as offsets (cells + 1 entries, the first 0) into a flat connectivity list.
struct VtkCells {
  std::vector<uint64_t> offsets{0};
  std::vector<int64_t> connectivity;
  uint64_t size() const { return offsets.size() - 1; }
  uint64_t corners(uint64_t c) const { return offsets[c + 1] - offsets[c]; }
  const int64_t* cell(uint64_t c) const { return connectivity.data() + offsets[c]; }
};

/// Turns cells into triangles: polygons (triangles, quads, n-gons) by the shared fan (v0, vi,
/// vi+1); triangle strips with alternating orientation, so every triangle keeps the first one's
/// winding. Every index is checked against the point count; notes count what was converted.
class VtkSurfaceBuilder {
 public:
  VtkSurfaceBuilder(Mesh* mesh, const char* format) : mesh_(mesh), format_(format), fan_(&mesh->triangles) {}

  /// `kind` and `cell` name the cell in a message ("polygon 12", "cell 7").
  Status polygon(const int64_t* ids, uint64_t n, const char* kind, uint64_t cell) {
    SALIENT_RETURN_IF_ERROR(check(ids, n, kind, cell));
    if (n == 4) {
      ++quads_;
    } else if (n > 4) {
      ++polygons_;
      polygon_triangles_ += n - 2;
    }
    fan_.begin(n);
    for (uint64_t i = 0; i < n; ++i) fan_.corner(static_cast<uint32_t>(ids[i]));
    return Status::ok();
  }

  Status strip(const int64_t* ids, uint64_t n, const char* kind, uint64_t cell) {
    SALIENT_RETURN_IF_ERROR(check(ids, n, kind, cell));
    if (n < 3) {
      ++small_strips_;
      return Status::ok();
    }
    ++strips_;
    for (uint64_t k = 0; k + 2 < n; ++k) {
      const auto a = static_cast<uint32_t>(ids[k]), b = static_cast<uint32_t>(ids[k + 1]),
                 c = static_cast<uint32_t>(ids[k + 2]);
      mesh_->triangles.push_back(k % 2 == 0 ? Triangle{a, b, c} : Triangle{b, a, c});
      ++strip_triangles_;
    }
    return Status::ok();
  }

  /// Reserves for the triangles these cells make (added to earlier calls), computed exactly from
  /// their corner counts, so it never exceeds what the connectivity really holds.
  void reserve(const VtkCells& cells) {
    for (uint64_t c = 0; c < cells.size(); ++c) planned_ += cells.corners(c) >= 3 ? cells.corners(c) - 2 : 0;
    mesh_->triangles.reserve(planned_);
  }

  uint64_t triangles() const { return mesh_->triangles.size(); }

  void add_notes(ReadReport* report) const {
    if (!report) return;
    auto n = [](uint64_t v) { return std::to_string(v); };
    if (quads_ > 0)
      report->notes.push_back("triangulated " + n(quads_) + " quads into " + n(2 * quads_) + " triangles");
    if (polygons_ > 0)
      report->notes.push_back("triangulated " + n(polygons_) + " polygons of 5 or more corners into " +
                              n(polygon_triangles_) + " triangles");
    if (strips_ > 0)
      report->notes.push_back("triangulated " + n(strips_) + " triangle strips into " + n(strip_triangles_) +
                              " triangles");
    if (fan_.skipped_small + small_strips_ > 0)
      report->notes.push_back("skipped " + n(fan_.skipped_small + small_strips_) +
                              " polygons or strips with fewer than 3 points");
  }

 private:
  Status check(const int64_t* ids, uint64_t n, const char* kind, uint64_t cell) const {
    const uint64_t points = mesh_->positions.size();
    for (uint64_t i = 0; i < n; ++i)
      if (ids[i] < 0 || static_cast<uint64_t>(ids[i]) >= points)
        return {StatusCode::kCorruptData, std::string(format_) + " " + kind + " " + std::to_string(cell) +
                                              " references point " + std::to_string(ids[i]) + " but there are " +
                                              std::to_string(points) + " points"};
    return Status::ok();
  }

  Mesh* mesh_;
  const char* format_;
  FaceBuilder fan_;
  uint64_t planned_ = 0;
  uint64_t quads_ = 0, polygons_ = 0, polygon_triangles_ = 0, strips_ = 0, strip_triangles_ = 0, small_strips_ = 0;
};

/// Adds a point-data array (`components` values per point, point after point) as attributes:
/// NAME for one component; NAME_x, NAME_y, NAME_z for three; NAME_0, NAME_1, ... otherwise.
/// Storage types follow VTK's: Float32 -> kFloat32, Int32 -> kInt32, and so on; 64-bit integers
/// become kInt32 / kUInt32 when every value fits, else kFloat64 (exact up to 2^53) with a note;
/// Bit becomes kUInt8. A name already taken (or x, y, z, which PLY output uses for positions)
/// gets a _2, _3, ... suffix, with a note.
inline void add_point_array(Mesh* mesh, const std::string& name, VtkType type, size_t components,
                            const std::vector<double>& values, const char* format, ReadReport* report) {
  const size_t n = mesh->positions.size();
  if (components == 0 || values.size() != n * components) return;  // callers check this first
  auto note = [report](std::string s) {
    if (report) report->notes.push_back(std::move(s));
  };
  ScalarType st = ScalarType::kFloat64;
  switch (type) {
    case VtkType::kBit:
    case VtkType::kUInt8: st = ScalarType::kUInt8; break;
    case VtkType::kInt8: st = ScalarType::kInt8; break;
    case VtkType::kInt16: st = ScalarType::kInt16; break;
    case VtkType::kUInt16: st = ScalarType::kUInt16; break;
    case VtkType::kInt32: st = ScalarType::kInt32; break;
    case VtkType::kUInt32: st = ScalarType::kUInt32; break;
    case VtkType::kFloat32: st = ScalarType::kFloat32; break;
    case VtkType::kFloat64: st = ScalarType::kFloat64; break;
    case VtkType::kInt64:
    case VtkType::kUInt64: {
      const bool is_signed = type == VtkType::kInt64;
      const double lo = is_signed ? -2147483648.0 : 0.0, hi = is_signed ? 2147483647.0 : 4294967295.0;
      bool fits = true;
      for (double v : values) fits = fits && v >= lo && v <= hi;
      st = fits ? (is_signed ? ScalarType::kInt32 : ScalarType::kUInt32) : ScalarType::kFloat64;
      if (!fits)
        note(std::string(format) + " point array '" + name + "' holds " + vtk_type_name(type) +
             " values beyond 32 bits; kept as double (exact up to 2^53)");
      break;
    }
  }
  auto taken = [mesh](const std::string& s) {
    return s == "x" || s == "y" || s == "z" || mesh->find_attribute(s) != nullptr;
  };
  for (size_t c = 0; c < components; ++c) {
    std::string base = name.empty() ? std::string("unnamed") : name;
    if (components == 3)
      base += std::string("_") + "xyz"[c];
    else if (components > 1)
      base += "_" + std::to_string(c);
    std::string unique = base;
    for (int k = 2; taken(unique); ++k) unique = base + "_" + std::to_string(k);
    if (unique != base) note(std::string(format) + " point array '" + base + "' renamed '" + unique + "' (name taken)");
    VertexAttribute a{unique, st, {}};
    a.values.resize(n);
    for (size_t i = 0; i < n; ++i) a.values[i] = values[i * components + c];
    mesh->attributes.push_back(std::move(a));
  }
}

/// Joins names for a note, at most `limit` of them and then "and N more".
inline std::string join_names(const std::vector<std::string>& names, size_t limit = 8) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < limit; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > limit) s += " and " + std::to_string(names.size() - limit) + " more";
  return s;
}

}  // namespace salient::io_detail
