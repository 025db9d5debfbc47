// Little-endian byte writer and checked byte reader for the stream header.
#pragma once

#include "core/bit_cast.h"
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "salient/status.h"

namespace salient::bitstream {

class ByteWriter {
 public:
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) {
    u8(static_cast<uint8_t>(v));
    u8(static_cast<uint8_t>(v >> 8));
  }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<uint8_t>(v >> (8 * i)));
  }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<uint8_t>(v >> (8 * i)));
  }
  void f64(double v) { u64(bit_cast<uint64_t>(v)); }
  /// LEB128: 7 bits a byte, low first, high bit set on all but the last.
  void varint(uint64_t v) {
    while (v >= 0x80) {
      u8(static_cast<uint8_t>(v | 0x80));
      v >>= 7;
    }
    u8(static_cast<uint8_t>(v));
  }
  std::vector<uint8_t>& bytes() { return out_; }

 private:
  std::vector<uint8_t> out_;
};

/// Every read checks the bytes remaining; the first failure sticks and is reported once.
class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> in) : in_(in) {}

  bool u8(uint8_t& v) {
    if (pos_ >= in_.size()) return fail_truncated();
    v = in_[pos_++];
    return true;
  }
  bool u16(uint16_t& v) {
    uint64_t t;
    if (!fixed(2, t)) return false;
    v = static_cast<uint16_t>(t);
    return true;
  }
  bool u32(uint32_t& v) {
    uint64_t t;
    if (!fixed(4, t)) return false;
    v = static_cast<uint32_t>(t);
    return true;
  }
  bool u64(uint64_t& v) { return fixed(8, v); }
  bool f64(double& v) {
    uint64_t t;
    if (!fixed(8, t)) return false;
    v = bit_cast<double>(t);
    return true;
  }
  bool varint(uint64_t& v) {
    v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      uint8_t b;
      if (!u8(b)) return false;
      v |= uint64_t{b & 0x7Fu} << shift;
      if ((b & 0x80) == 0) return true;
    }
    status_ = Status(StatusCode::kCorruptData, "varint longer than 64 bits", static_cast<int64_t>(pos_));
    return false;
  }
  size_t position() const { return pos_; }
  const Status& status() const { return status_; }

 private:
  bool fixed(int n, uint64_t& v) {
    if (in_.size() - pos_ < static_cast<size_t>(n)) return fail_truncated();
    v = 0;
    for (int i = 0; i < n; ++i) v |= uint64_t{in_[pos_ + i]} << (8 * i);
    pos_ += n;
    return true;
  }
  bool fail_truncated() {
    if (status_.is_ok())
      status_ = Status(StatusCode::kTruncated, "stream header is incomplete", static_cast<int64_t>(pos_));
    return false;
  }

  std::span<const uint8_t> in_;
  size_t pos_ = 0;
  Status status_;
};

}  // namespace salient::bitstream
