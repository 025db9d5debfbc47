#include "entropy/bit_model.h"

#include <cmath>

namespace salient::entropy {

double cost_bits(uint32_t p) {
  // A table over the top 10 bits of p: costs are for reporting only, so 0.1% is plenty.
  static const std::array<float, 1025> table = [] {
    std::array<float, 1025> t{};
    for (int i = 0; i <= 1024; ++i) t[i] = static_cast<float>(-std::log2((i + 0.5) / 1024.0));
    return t;
  }();
  return table[p >> (kProbBits - 10)];
}

}  // namespace salient::entropy
