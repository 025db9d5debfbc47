#include "entropy/range_encoder.h"

namespace salient::entropy {

namespace {
constexpr uint32_t kTop = 1u << 24;
}

RangeEncoder::RangeEncoder() { out_.reserve(1 << 12); }

void RangeEncoder::shift_low() {
  // Carry handling: a run of 0xFF bytes is held back (cache_size_) until we know whether a
  // carry from below turns them into 0x00 and increments the byte before them.
  if (static_cast<uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const auto carry = static_cast<uint8_t>(low_ >> 32);
    uint8_t temp = cache_;
    do {
      out_.push_back(static_cast<uint8_t>(temp + carry));
      temp = 0xFF;
    } while (--cache_size_ != 0);
    cache_ = static_cast<uint8_t>(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void RangeEncoder::normalize() {
  while (range_ < kTop) {
    range_ <<= 8;
    shift_low();
  }
}

void RangeEncoder::encode(int bit, BitModel& m) {
  const uint32_t bound = (range_ >> kProbBits) * m.p0;
  if (bit) {
    cost_[category_] += cost_bits(kProbOne - m.p0);
    low_ += bound;
    range_ -= bound;
  } else {
    cost_[category_] += cost_bits(m.p0);
    range_ = bound;
  }
  m.update(bit);
  normalize();
}

void RangeEncoder::encode_p(int bit, uint32_t p0) {
  const uint32_t bound = (range_ >> kProbBits) * p0;
  if (bit) {
    cost_[category_] += cost_bits(kProbOne - p0);
    low_ += bound;
    range_ -= bound;
  } else {
    cost_[category_] += cost_bits(p0);
    range_ = bound;
  }
  normalize();
}

void RangeEncoder::encode_bypass(uint32_t value, int nbits) {
  cost_[category_] += nbits;
  for (int i = nbits - 1; i >= 0; --i) {
    range_ >>= 1;
    if ((value >> i) & 1u) low_ += range_;
    normalize();
  }
}

std::vector<uint8_t> RangeEncoder::finish() {
  for (int i = 0; i < 5; ++i) shift_low();
  // The first byte out of this scheme is always the initial cache, zero: drop it, the
  // decoder starts as if it had read it (docs/FORMAT.md §4).
  out_.erase(out_.begin());
  return std::move(out_);
}

}  // namespace salient::entropy
