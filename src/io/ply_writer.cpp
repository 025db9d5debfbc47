// PLY writer: binary little-endian or ASCII, every attribute under its own name and type, so
// read_ply(write_ply(m)) gives m back (positions up to the chosen float precision; double
// whenever a coordinate is outside float's normal range).
#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <string>
#include <type_traits>

#include "io/atomic_file.h"
#include "mesh/stored_value.h"
#include "salient/io.h"

namespace salient {
namespace {

// The bytes of a PLY file. With a file they go out in blocks of about kBlock bytes; without
// one they all stay in memory for take().
class Out {
 public:
  static constexpr size_t kBlock = size_t{1} << 20;
  // The most bytes one value can take: to_chars' shortest double is at most 24 characters.
  static constexpr size_t kMaxValue = 32;

  Out(bool ascii, AtomicFile* file) : ascii_(ascii), file_(file) {
    if (file_) buf_.resize(kBlock);
  }

  void text(const std::string& s) {
    room(s.size());
    std::memcpy(buf_.data() + len_, s.data(), s.size());
    len_ += s.size();
  }

  /// Makes room for `n` more bytes (a line's worth: a line never straddles two blocks).
  void room(size_t n) {
    if (len_ + n <= buf_.size()) return;
    if (file_) (void)flush();  // a failure sticks: the final flush() returns it
    if (len_ + n > buf_.size()) buf_.resize(std::max({len_ + n, 2 * buf_.size(), buf_.capacity()}));
  }

  /// `n` bytes to write straight into: binary records, a block at a time.
  uint8_t* claim(size_t n) {
    room(n);
    uint8_t* at = buf_.data() + len_;
    len_ += n;
    return at;
  }

  // One value; in ASCII followed by a blank, the caller ends the line. Needs room() for it.
  void value(ScalarType t, double v) {
    switch (t) {
      case ScalarType::kInt8: put(stored_integer<int8_t>(v)); break;
      case ScalarType::kUInt8: put(stored_integer<uint8_t>(v)); break;
      case ScalarType::kInt16: put(stored_integer<int16_t>(v)); break;
      case ScalarType::kUInt16: put(stored_integer<uint16_t>(v)); break;
      case ScalarType::kInt32: put(stored_integer<int32_t>(v)); break;
      case ScalarType::kUInt32: put(stored_integer<uint32_t>(v)); break;
      case ScalarType::kFloat32: put(static_cast<float>(v)); break;
      case ScalarType::kFloat64: put(v); break;
    }
  }
  template <typename T>
  void put(T x) {
    uint8_t* at = buf_.data() + len_;
    if (ascii_) {
      // to_chars gives the shortest text that reads back to the same value: lossless ASCII.
      auto res = std::to_chars(reinterpret_cast<char*>(at), reinterpret_cast<char*>(at) + kMaxValue - 1,
                               to_printable(x));
      *res.ptr = ' ';
      len_ = static_cast<size_t>(reinterpret_cast<uint8_t*>(res.ptr) + 1 - buf_.data());
      return;
    }
    std::memcpy(at, &x, sizeof x);
    if constexpr (std::endian::native == std::endian::big)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(at[i], at[sizeof(T) - 1 - i]);
    len_ += sizeof x;
  }
  void end_line() {
    if (!ascii_) return;
    if (len_ > 0 && buf_[len_ - 1] == ' ') {
      buf_[len_ - 1] = '\n';
    } else {
      room(1);
      buf_[len_++] = '\n';
    }
  }

  /// Writes out what the buffer holds; the first failure sticks.
  Status flush() {
    if (status_.is_ok() && len_ > 0) status_ = file_->write({buf_.data(), len_});
    len_ = 0;
    return status_;
  }
  std::vector<uint8_t> take() {
    buf_.resize(len_);
    return std::move(buf_);
  }
  void reserve(size_t n) { buf_.reserve(n); }

 private:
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
  AtomicFile* file_;
  std::vector<uint8_t> buf_;  // bytes [0, len_) are written, the rest is room
  size_t len_ = 0;
  Status status_;
};

// A PLY header token cannot hold blanks; an attribute name that has them is written with '_'.
std::string ply_name(const std::string& name) {
  std::string s = name.empty() ? std::string("unnamed") : name;
  for (char& c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  return s;
}

}  // namespace

namespace {

// Whether every coordinate is zero or within float's normal range. One beyond it would be
// written as infinity or flushed towards zero (a mesh spanning 1e-320 or reaching 1e300 is a
// valid mesh and a valid stream), so such a mesh gets double positions.
bool float_holds_positions(const MeshSource& mesh) {
  constexpr size_t kRecords = 4096;
  std::vector<Position> block(std::min<size_t>(mesh.vertex_count(), kRecords));
  for (size_t first = 0; first < mesh.vertex_count(); first += block.size()) {
    const std::span<Position> part = std::span(block).first(std::min(block.size(), mesh.vertex_count() - first));
    mesh.positions(first, part);
    for (const Position& p : part)
      for (double c : p)
        if (c != 0 && !(std::fabs(c) >= std::numeric_limits<float>::min() && std::fabs(c) <= std::numeric_limits<float>::max()))
          return false;
  }
  return true;
}

void write_body(Out& out, const MeshSource& mesh, bool ascii, bool double_positions) {
  const size_t n = mesh.vertex_count();
  double_positions = double_positions || !float_holds_positions(mesh);
  const ScalarType pos_type = double_positions ? ScalarType::kFloat64 : ScalarType::kFloat32;
  const std::vector<VertexAttribute>& attributes = mesh.attributes();

  std::string header = "ply\n";
  header += ascii ? "format ascii 1.0\n" : "format binary_little_endian 1.0\n";
  header += "comment written by salient\n";
  header += "element vertex " + std::to_string(n) + "\n";
  for (const char* axis : {"x", "y", "z"}) header += std::string("property ") + ply_type_name(pos_type) + " " + axis + "\n";
  for (const auto& a : attributes)
    header += std::string("property ") + ply_type_name(a.type) + " " + ply_name(a.name) + "\n";
  header += "element face " + std::to_string(mesh.triangle_count()) + "\n";
  header += "property list uchar uint vertex_indices\nend_header\n";
  out.text(header);

  // Blocks of a few thousand records: small enough to stay in cache between source and buffer.
  constexpr size_t kRecords = 4096;
  const size_t vertex_line = (3 + attributes.size()) * Out::kMaxValue + 1;
  // Binary records on a little-endian host are the values' own bytes: written a block at a
  // time, without a call per value (a million vertices and two million faces).
  const bool raw = !ascii && std::endian::native == std::endian::little;
  std::vector<Position> positions(std::min(n, kRecords));
  for (size_t first = 0; first < n; first += positions.size()) {
    const std::span<Position> block = std::span(positions).first(std::min(positions.size(), n - first));
    mesh.positions(first, block);
    if (raw && attributes.empty()) {
      uint8_t* at = out.claim(block.size() * 3 * (double_positions ? sizeof(double) : sizeof(float)));
      for (const Position& p : block)
        for (double c : p) {
          if (double_positions) {
            std::memcpy(at, &c, sizeof c);
            at += sizeof c;
          } else {
            const auto f = static_cast<float>(c);
            std::memcpy(at, &f, sizeof f);
            at += sizeof f;
          }
        }
      continue;
    }
    for (size_t i = 0; i < block.size(); ++i) {
      out.room(vertex_line);
      for (double c : block[i]) out.value(pos_type, c);
      // A value missing from a short attribute (an invalid mesh) is written as 0 rather than read
      // out of bounds; validate() is where such a mesh is reported.
      const size_t v = first + i;
      for (const auto& a : attributes) out.value(a.type, v < a.values.size() ? a.values[v] : 0.0);
      out.end_line();
    }
  }
  std::vector<Triangle> triangles(kRecords);
  size_t cursor = 0;
  for (size_t got; (got = mesh.triangles(cursor, triangles)) > 0;) {
    if (raw) {
      uint8_t* at = out.claim(got * (1 + sizeof(Triangle)));
      for (size_t i = 0; i < got; ++i) {
        *at++ = 3;
        std::memcpy(at, triangles[i].data(), sizeof(Triangle));
        at += sizeof(Triangle);
      }
      continue;
    }
    for (size_t i = 0; i < got; ++i) {
      out.room(4 * Out::kMaxValue + 1);
      out.put(uint8_t{3});
      for (uint32_t v : triangles[i]) out.put(v);
      out.end_line();
    }
  }
}

}  // namespace

std::vector<uint8_t> write_ply(const Mesh& mesh, PlyEncoding encoding, bool double_positions) {
  const bool ascii = encoding == PlyEncoding::kAscii;
  Out out(ascii, nullptr);
  const size_t per_vertex = 3 * 8 + 8 * mesh.attributes.size();
  out.reserve(1024 + mesh.positions.size() * per_vertex + mesh.triangles.size() * 13);
  write_body(out, *as_source(mesh), ascii, double_positions);
  return out.take();
}

std::vector<uint8_t> write_ply(const MeshSource& mesh, PlyEncoding encoding, bool double_positions) {
  const bool ascii = encoding == PlyEncoding::kAscii;
  Out out(ascii, nullptr);
  write_body(out, mesh, ascii, double_positions);
  return out.take();
}

Status write_ply_file(const std::string& path, const MeshSource& mesh, PlyEncoding encoding, bool double_positions) {
  AtomicFile file;
  SALIENT_RETURN_IF_ERROR(file.open(path));
  Out out(encoding == PlyEncoding::kAscii, &file);
  write_body(out, mesh, encoding == PlyEncoding::kAscii, double_positions);
  SALIENT_RETURN_IF_ERROR(out.flush());
  return file.commit();
}

}  // namespace salient
