#include "entropy/bit_model.h"

#include <cmath>

namespace salient::entropy {

// Entry i covers p in [64 i, 64 i + 64), valued at its midpoint.
const std::array<float, 1024> kCostTable = [] {
  std::array<float, 1024> t{};
  for (int i = 0; i < 1024; ++i) t[i] = static_cast<float>(-std::log2((i + 0.5) / 1024.0));
  return t;
}();

}  // namespace salient::entropy
