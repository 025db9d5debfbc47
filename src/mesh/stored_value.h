// How an attribute value held as a double (VertexAttribute::values) is stored in its integer
// ScalarType: shared by the PLY writer and the WebAssembly decoder's typed arrays (web/), so a
// decoded level gives the same integers in a file and in a browser.
#pragma once

#include <cmath>
#include <limits>

namespace salient {

/// Rounded (half away from zero) and clamped to T's range, NaN as 0: never an undefined
/// conversion, whatever the double.
template <typename T>
T stored_integer(double v) {
  if (std::isnan(v)) return 0;
  const double r = std::round(v);
  if (r <= static_cast<double>(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
  if (r >= static_cast<double>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
  return static_cast<T>(r);
}

}  // namespace salient
