#include "codec/split_models.h"

#include <algorithm>
#include <cmath>

#include "codec/raw_normal.h"

namespace salient::codec {

int predict_orientation(const Complex& cx, const std::array<Vec3d, 3>& tri, const std::array<NodeId, 2>& around,
                        NodeId skip) {
  // Scanning a bounded number of triangles keeps coarse, high-valence events linear.
  constexpr int kMaxScan = 12;
  Vec3d ref{0, 0, 0};
  for (NodeId u : around) {
    int scanned = 0;
    for (TriId t : cx.node(u).tris) {
      const Tri& r = cx.tri(t);
      if (r.orient == kBoth || r.v[0] == skip || r.v[1] == skip || r.v[2] == skip) continue;
      if (++scanned > kMaxScan) break;
      Vec3d n = raw_normal(center2(cx.cell(r.v[0]).box), center2(cx.cell(r.v[1]).box), center2(cx.cell(r.v[2]).box));
      const double len = length(n);
      if (len == 0) continue;
      const double s = (r.orient == kSame ? 1.0 : -1.0) / len;
      for (int k = 0; k < 3; ++k) ref[k] += n[k] * s;
    }
  }
  const Vec3d n = raw_normal(tri[0], tri[1], tri[2]);
  const double dot = n[0] * ref[0] + n[1] * ref[1] + n[2] * ref[2];
  if (dot == 0) return 0;
  return dot > 0 ? 1 : 2;
}

}  // namespace salient::codec
