// Where a mesh writer's bytes go: an AtomicFile in blocks of about a megabyte (so a decoded
// level of detail is never held whole as file bytes), or memory for standard output. Shared by
// the OBJ, VTK, VTP and glTF writers; the PLY writer keeps its own buffer, tuned for its records.
#pragma once

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "io/atomic_file.h"
#include "salient/mesh.h"
#include "salient/status.h"

namespace salient::io {

class BlockSink {
 public:
  static constexpr size_t kBlock = size_t{1} << 20;

  /// Bytes go to `file` (flushed every kBlock bytes) or, when it is null, stay for take().
  explicit BlockSink(AtomicFile* file) : file_(file) {
    if (file_) buf_.reserve(kBlock + 4096);
  }

  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    buf_.insert(buf_.end(), p, p + n);
    maybe_flush();
  }
  void text(std::string_view s) { bytes(s.data(), s.size()); }

  /// One value in binary, in the given byte order.
  template <typename T>
  void binary(T x, std::endian order) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &x, sizeof x);
    if (order != std::endian::native)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    bytes(b, sizeof b);
  }

  /// The shortest text that reads back to the same value of type `t` (to_chars), so text
  /// formats round-trip exactly; integer types are rounded and clamped as the PLY writer does.
  void number(ScalarType t, double v) {
    char s[32];
    std::to_chars_result r{};
    switch (t) {
      case ScalarType::kFloat32: r = std::to_chars(s, s + sizeof s, static_cast<float>(v)); break;
      case ScalarType::kFloat64: r = std::to_chars(s, s + sizeof s, v); break;
      case ScalarType::kInt8: r = std::to_chars(s, s + sizeof s, to_int<int8_t>(v)); break;
      case ScalarType::kUInt8: r = std::to_chars(s, s + sizeof s, to_int<uint8_t>(v)); break;
      case ScalarType::kInt16: r = std::to_chars(s, s + sizeof s, to_int<int16_t>(v)); break;
      case ScalarType::kUInt16: r = std::to_chars(s, s + sizeof s, to_int<uint16_t>(v)); break;
      case ScalarType::kInt32: r = std::to_chars(s, s + sizeof s, to_int<int32_t>(v)); break;
      case ScalarType::kUInt32: r = std::to_chars(s, s + sizeof s, to_int<uint32_t>(v)); break;
    }
    bytes(s, static_cast<size_t>(r.ptr - s));
  }

  /// One value of type `t` in binary (integers rounded and clamped).
  void binary_value(ScalarType t, double v, std::endian order) {
    switch (t) {
      case ScalarType::kFloat32: binary(static_cast<float>(v), order); break;
      case ScalarType::kFloat64: binary(v, order); break;
      case ScalarType::kInt8: binary(to_int<int8_t>(v), order); break;
      case ScalarType::kUInt8: binary(to_int<uint8_t>(v), order); break;
      case ScalarType::kInt16: binary(to_int<int16_t>(v), order); break;
      case ScalarType::kUInt16: binary(to_int<uint16_t>(v), order); break;
      case ScalarType::kInt32: binary(to_int<int32_t>(v), order); break;
      case ScalarType::kUInt32: binary(to_int<uint32_t>(v), order); break;
    }
  }

  /// Writes out what is buffered; the first failure sticks and is returned from then on.
  Status flush() {
    if (file_ && status_.is_ok() && !buf_.empty()) status_ = file_->write(buf_);
    if (file_) buf_.clear();
    return status_;
  }
  std::vector<uint8_t> take() { return std::move(buf_); }

  /// Integers are held as doubles; on disk they are rounded and clamped to their type (NaN: 0),
  /// never an undefined conversion.
  template <typename T>
  static T to_int(double v) {
    if (std::isnan(v)) return 0;
    const double r = std::round(v);
    if (r <= static_cast<double>(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
    if (r >= static_cast<double>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
    return static_cast<T>(r);
  }

 private:
  void maybe_flush() {
    if (file_ && buf_.size() >= kBlock) (void)flush();  // a failure sticks: the final flush() returns it
  }

  AtomicFile* file_;
  std::vector<uint8_t> buf_;
  Status status_;
};

}  // namespace salient::io
