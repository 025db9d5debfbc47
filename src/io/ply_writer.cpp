// PLY writer: binary little-endian or ASCII, every attribute under its own name and type, so
// read_ply(write_ply(m)) gives m back (positions up to the chosen float precision).
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "salient/io.h"

namespace salient {
namespace {

// Integer attributes hold doubles in memory; on disk they are rounded and clamped to their
// type's range (NaN becomes 0) so the writer never invokes an undefined conversion.
template <typename T>
T to_int(double v) {
  if (std::isnan(v)) return 0;
  const double r = std::round(v);
  if (r <= static_cast<double>(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
  if (r >= static_cast<double>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
  return static_cast<T>(r);
}

class Out {
 public:
  explicit Out(bool ascii) : ascii_(ascii) {}

  void text(const std::string& s) { bytes_.insert(bytes_.end(), s.begin(), s.end()); }

  // One value; in ASCII followed by a blank, the caller ends the line.
  void value(ScalarType t, double v) {
    switch (t) {
      case ScalarType::kInt8: put(to_int<int8_t>(v)); break;
      case ScalarType::kUInt8: put(to_int<uint8_t>(v)); break;
      case ScalarType::kInt16: put(to_int<int16_t>(v)); break;
      case ScalarType::kUInt16: put(to_int<uint16_t>(v)); break;
      case ScalarType::kInt32: put(to_int<int32_t>(v)); break;
      case ScalarType::kUInt32: put(to_int<uint32_t>(v)); break;
      case ScalarType::kFloat32: put(static_cast<float>(v)); break;
      case ScalarType::kFloat64: put(v); break;
    }
  }
  void end_line() {
    if (!ascii_) return;
    if (!bytes_.empty() && bytes_.back() == ' ') {
      bytes_.back() = '\n';
    } else {
      bytes_.push_back('\n');
    }
  }
  std::vector<uint8_t> take() { return std::move(bytes_); }
  void reserve(size_t n) { bytes_.reserve(n); }

 private:
  template <typename T>
  void put(T x) {
    if (ascii_) {
      // to_chars gives the shortest text that reads back to the same value: lossless ASCII.
      char buf[64] = {};
      auto res = std::to_chars(buf, buf + sizeof buf, to_printable(x));
      bytes_.insert(bytes_.end(), buf, res.ptr);
      bytes_.push_back(' ');
      return;
    }
    uint8_t b[sizeof(T)];
    std::memcpy(b, &x, sizeof x);
    if constexpr (std::endian::native == std::endian::big)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    bytes_.insert(bytes_.end(), b, b + sizeof b);
  }
  // int8/uint8 would print as characters; widen them.
  template <typename T>
  static auto to_printable(T x) {
    if constexpr (std::is_integral_v<T> && sizeof(T) == 1) {
      return static_cast<int>(x);
    } else {
      return x;
    }
  }

  bool ascii_;
  std::vector<uint8_t> bytes_;
};

// A PLY header token cannot hold blanks; an attribute name that has them is written with '_'.
std::string ply_name(const std::string& name) {
  std::string s = name.empty() ? std::string("unnamed") : name;
  for (char& c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  return s;
}

}  // namespace

std::vector<uint8_t> write_ply(const Mesh& mesh, PlyEncoding encoding, bool double_positions) {
  const bool ascii = encoding == PlyEncoding::kAscii;
  const size_t n = mesh.positions.size();
  const ScalarType pos_type = double_positions ? ScalarType::kFloat64 : ScalarType::kFloat32;

  std::string header = "ply\n";
  header += ascii ? "format ascii 1.0\n" : "format binary_little_endian 1.0\n";
  header += "comment written by salient\n";
  header += "element vertex " + std::to_string(n) + "\n";
  for (const char* axis : {"x", "y", "z"}) header += std::string("property ") + ply_type_name(pos_type) + " " + axis + "\n";
  for (const auto& a : mesh.attributes)
    header += std::string("property ") + ply_type_name(a.type) + " " + ply_name(a.name) + "\n";
  header += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  header += "property list uchar uint vertex_indices\nend_header\n";

  Out out(ascii);
  size_t per_vertex = 3 * 8 + 8 * mesh.attributes.size();
  out.reserve(header.size() + n * per_vertex + mesh.triangles.size() * 13);
  out.text(header);
  for (size_t i = 0; i < n; ++i) {
    for (double c : mesh.positions[i]) out.value(pos_type, c);
    // A value missing from a short attribute (an invalid mesh) is written as 0 rather than read
    // out of bounds; validate() is where such a mesh is reported.
    for (const auto& a : mesh.attributes) out.value(a.type, i < a.values.size() ? a.values[i] : 0.0);
    out.end_line();
  }
  for (const Triangle& t : mesh.triangles) {
    out.value(ScalarType::kUInt8, 3);
    for (uint32_t v : t) out.value(ScalarType::kUInt32, v);
    out.end_line();
  }
  return out.take();
}

}  // namespace salient
