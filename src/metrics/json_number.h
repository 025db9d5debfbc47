// How measured values go into JSON (`salient eval --json`, rd.json): JSON has no infinity, so
// the PSNR of identical views (+inf) is written as 999 dB, far above any finite PSNR of 8-bit
// images (one unit of difference in 10 views of 4096² is 135 dB); NaN (not measured) as null.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace salient {

inline constexpr double kJsonPsnrIdentical = 999.0;

inline nlohmann::ordered_json number_or_null(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? kJsonPsnrIdentical : -kJsonPsnrIdentical;
  return v;
}

}  // namespace salient
