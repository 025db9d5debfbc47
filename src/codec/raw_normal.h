// A triangle's raw normal and a vector's length in binary64, for the encoder's and decoder's
// estimates that read the shape of a level (split_models.cpp, placement_choice.cpp).
#pragma once

#include <array>
#include <cmath>

namespace salient::codec {

using Vec3d = std::array<double, 3>;

/// (b − a) × (c − a): along the normal of the triangle wound a → b → c, twice its area long.
inline Vec3d raw_normal(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const Vec3d v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

inline double length(const Vec3d& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

}  // namespace salient::codec
