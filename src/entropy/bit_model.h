// Adaptive binary probability model, shared by the range encoder and decoder.
//
// The engine layer of docs/style.md: it knows bits and probabilities, nothing of meshes.
// Written by hand because the coder is the product: no packaged library offers an adaptive
// binary range coder whose decoder can stop and resume at any event boundary (docs/FORMAT.md §4).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace salient::entropy {

inline constexpr int kProbBits = 16;
inline constexpr uint32_t kProbOne = 1u << kProbBits;  // probabilities are in (0, kProbOne)

/// P(bit == 0) in kProbBits fixed point, with a rate that starts fast and settles: the first
/// few symbols move the estimate a lot, later ones refine it (a count-based two-speed scheme).
struct BitModel {
  uint16_t p0 = kProbOne / 2;     // the estimate the engine codes with
  uint16_t fast = kProbOne / 2;   // quick to follow changes
  uint16_t slow = kProbOne / 2;   // precise once settled
  uint8_t count = 0;
  uint8_t uses = 0;  // bits coded while young (codec::code_with_parent); fills padding

  void update(int bit) {
    // Per count: the slow rate's shift, the fast rate's (the slow one's, at most 4), and the
    // next count (capped at 15), from one table: every bit decoded runs this.
    struct Step {
      uint8_t slow, fast, next;
    };
    static constexpr std::array<uint8_t, 16> kShift = {2, 3, 3, 4, 4, 4, 5, 5, 5, 5, 5, 6, 6, 6, 6, 7};
    static constexpr std::array<Step, 16> kSteps = [] {
      std::array<Step, 16> t{};
      for (size_t i = 0; i < t.size(); ++i)
        t[i] = {kShift[i], static_cast<uint8_t>(kShift[i] < 4 ? kShift[i] : 4),
                static_cast<uint8_t>(i + 1 < t.size() ? i + 1 : i)};
      return t;
    }();
    const Step step = kSteps[count];
    count = step.next;
    const int slow_shift = step.slow;
    const int fast_shift = step.fast;
    if (bit) {
      fast -= fast >> fast_shift;
      slow -= slow >> slow_shift;
    } else {
      fast += (kProbOne - fast) >> fast_shift;
      slow += (kProbOne - slow) >> slow_shift;
    }
    uint32_t p = (uint32_t{fast} + slow) >> 1;
    // Keep both symbols codable: the engine needs 0 < p0 < kProbOne with margin.
    if (p < 31) p = 31;
    if (p > kProbOne - 31) p = kProbOne - 31;
    p0 = static_cast<uint16_t>(p);
  }
};

/// Information content, -log2(p), of a symbol whose probability is p (fixed point): a table
/// over the top 10 bits of p (costs are for reporting only, so 0.1% is plenty).
extern const std::array<float, 1024> kCostTable;
inline double cost_bits(uint32_t p) { return kCostTable[p >> (kProbBits - 10)]; }

}  // namespace salient::entropy
