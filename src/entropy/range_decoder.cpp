#include "entropy/range_decoder.h"

namespace salient::entropy {

namespace {
constexpr uint32_t kTop = 1u << 24;
}

void RangeDecoder::start() {
  // The encoder drops its always-zero first byte, so the code is the next four bytes.
  code_ = 0;
  range_ = 0xFFFFFFFFu;
  for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next_byte();
}

void RangeDecoder::normalize() {
  while (range_ < kTop) {
    range_ <<= 8;
    code_ = (code_ << 8) | next_byte();
  }
}

uint32_t RangeDecoder::decode_bypass(int nbits) {
  cost_[category_] += nbits;
  uint32_t v = 0;
  for (int i = 0; i < nbits; ++i) {
    range_ >>= 1;
    uint32_t bit = 0;
    if (code_ >= range_) {
      code_ -= range_;
      bit = 1;
    }
    v = (v << 1) | bit;
    normalize();
  }
  return v;
}

}  // namespace salient::entropy
