// Range encoder (carry-propagating, 32-bit range, byte output), the engine of docs/FORMAT.md §4.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "entropy/bit_model.h"

namespace salient::entropy {

class RangeEncoder {
 public:
  RangeEncoder();

  /// Codes `bit` with model `m` and adapts the model.
  void encode(int bit, BitModel& m);
  /// Codes `bit` with the given probability of a 0, p0 in [1, kProbOne - 1], adapting nothing:
  /// for a probability taken from a model state the caller has not stored yet, then adapts
  /// (codec::code_with_parent).
  void encode_p(int bit, uint32_t p0);
  /// Codes the low `nbits` bits of `value` (MSB first) with probability 1/2 each; nbits <= 24.
  void encode_bypass(uint32_t value, int nbits);

  /// Information content is added to the current category (a CostPart index).
  void set_category(unsigned category) { category_ = category; }
  const std::array<double, 16>& cost() const { return cost_; }

  /// Flushes and returns the coded bytes. The encoder must not be used afterwards.
  std::vector<uint8_t> finish();
  /// Bytes emitted so far (a lower bound of the final size).
  size_t bytes_so_far() const { return out_.size() + cache_size_; }

 private:
  void shift_low();
  void normalize();

  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
  std::vector<uint8_t> out_;
  unsigned category_ = 0;
  std::array<double, 16> cost_{};
};

}  // namespace salient::entropy
