#include "codec/split_models.h"

#include <algorithm>
#include <cmath>

namespace salient::codec {

namespace {
using V3 = std::array<double, 3>;
V3 normal_of(const V3& a, const V3& b, const V3& c) {
  const V3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const V3 v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}
double length_of(const V3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
}  // namespace

int predict_orientation(const Complex& cx, const std::array<V3, 3>& tri, const std::array<NodeId, 2>& around,
                        NodeId skip) {
  // Scanning a bounded number of triangles keeps coarse, high-valence events linear.
  constexpr int kMaxScan = 12;
  V3 ref{0, 0, 0};
  for (NodeId u : around) {
    int scanned = 0;
    for (TriId t : cx.node(u).tris) {
      const Tri& r = cx.tri(t);
      if (r.orient == kBoth || r.v[0] == skip || r.v[1] == skip || r.v[2] == skip) continue;
      if (++scanned > kMaxScan) break;
      V3 n = normal_of(center2(cx.cell(r.v[0]).box), center2(cx.cell(r.v[1]).box), center2(cx.cell(r.v[2]).box));
      const double len = length_of(n);
      if (len == 0) continue;
      const double s = (r.orient == kSame ? 1.0 : -1.0) / len;
      for (int k = 0; k < 3; ++k) ref[k] += n[k] * s;
    }
  }
  const V3 n = normal_of(tri[0], tri[1], tri[2]);
  const double dot = n[0] * ref[0] + n[1] * ref[1] + n[2] * ref[2];
  if (dot == 0) return 0;
  return dot > 0 ? 1 : 2;
}

}  // namespace salient::codec
