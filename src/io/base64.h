// Streaming base64 decoder for the VTK XML reader (RFC 4648 alphabet, blanks skipped).
//
// Written by hand: Debian has no small, well-kept C++ base64 library (the candidates are parts of
// large frameworks), and the decoder is a table and a loop. It differs from a plain decoder in one
// way VTK needs: padding may end a 4-character quantum in the middle of the text and decoding goes
// on after it. VTK encodes a compressed array's header and its data as two separate base64 runs,
// so "AAAA...AA==eJzt..." is one byte stream; a reader that stops at the first '=' loses the data.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace salient::io_detail {

class Base64Reader {
 public:
  enum class Got : uint8_t { kOk, kEnd, kBad };

  Base64Reader(const char* begin, const char* end) : begin_(begin), p_(begin), end_(end) {}

  /// Decodes exactly `n` bytes into `out`. kEnd when the text runs out first (truncated), kBad on a
  /// character outside the alphabet or misplaced padding; `offset()` then points near the problem.
  Got read(uint8_t* out, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      if (pos_ == len_) {
        const Got g = next_quantum();
        if (g != Got::kOk) return g;
      }
      out[i] = buf_[pos_++];
    }
    return Got::kOk;
  }

  /// An upper bound on the bytes still decodable, for checking a declared size before allocating.
  uint64_t max_bytes_left() const { return static_cast<uint64_t>(end_ - p_) / 4 * 3 + (len_ - pos_); }
  /// Characters consumed so far, counted from `begin`.
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }

 private:
  static constexpr uint8_t kBlank = 0xFE, kPad = 0xFD, kInvalid = 0xFF;
  static constexpr std::array<uint8_t, 256> make_table() {
    std::array<uint8_t, 256> t{};
    for (auto& v : t) v = kInvalid;
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (uint8_t i = 0; i < 64; ++i) t[static_cast<uint8_t>(alphabet[i])] = i;
    for (char c : {' ', '\t', '\r', '\n', '\f', '\v'}) t[static_cast<uint8_t>(c)] = kBlank;
    t[static_cast<uint8_t>('=')] = kPad;
    return t;
  }

  // Decodes the next four significant characters: 3 bytes, or 2 / 1 with "x=" / "==" padding.
  Got next_quantum() {
    static constexpr std::array<uint8_t, 256> kTable = make_table();
    uint8_t q[4];
    int got = 0;
    while (got < 4) {
      if (p_ == end_) return Got::kEnd;  // also mid-quantum: the text was cut
      const uint8_t v = kTable[static_cast<uint8_t>(*p_)];
      if (v == kInvalid) return Got::kBad;
      ++p_;
      if (v != kBlank) q[got++] = v;
    }
    // Padding only in the last two places, and "=x" (a data character after padding) is invalid.
    if (q[0] == kPad || q[1] == kPad || (q[2] == kPad && q[3] != kPad)) return Got::kBad;
    const uint32_t bits = (uint32_t{q[0]} << 18) | (uint32_t{q[1]} << 12) | (uint32_t{q[2] == kPad ? 0u : q[2]} << 6) |
                          uint32_t{q[3] == kPad ? 0u : q[3]};
    buf_[0] = static_cast<uint8_t>(bits >> 16);
    buf_[1] = static_cast<uint8_t>(bits >> 8);
    buf_[2] = static_cast<uint8_t>(bits);
    len_ = q[2] == kPad ? 1 : q[3] == kPad ? 2 : 3;
    pos_ = 0;
    return Got::kOk;
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  uint8_t buf_[3] = {0, 0, 0};
  size_t len_ = 0, pos_ = 0;
};

}  // namespace salient::io_detail
