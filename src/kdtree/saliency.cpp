#include "kdtree/saliency.h"

#include <algorithm>
#include <cmath>

namespace salient::kdtree {

PlaneChoice SaliencySearch::most_salient_plane(const Box& box, const std::array<int, 3>& voxels, const uint32_t* verts,
                                               uint32_t count, const DriveData& drive) {
  const int terms = drive.terms(), width = 3 * terms;
  const int nx = voxels[0], ny = voxels[1], nz = voxels[2];
  const size_t cells = static_cast<size_t>(nx) * ny * nz;
  counts_.assign(cells, 0);
  sums_.assign(cells * width, 0.0);
  // Local voxelisation (paper Fig. 1b): each voxel averages the vertices it holds.
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t v = verts[i];
    const auto& q = (*drive.positions)[v];
    size_t idx = 0;
    for (int a = 2; a >= 0; --a) {
      const uint64_t slab = uint64_t{q[a] - box.lo[a]} * static_cast<uint64_t>(voxels[a]) / box.size(a);
      idx = idx * static_cast<size_t>(voxels[a]) + slab;
    }
    ++counts_[idx];
    const float* m = &drive.metric[size_t{v} * width];
    double* s = &sums_[idx * width];
    for (int k = 0; k < width; ++k) s[k] += m[k];
  }
  means_.resize(sums_.size());
  for (size_t c = 0; c < cells; ++c)
    if (counts_[c])
      for (int k = 0; k < width; ++k) means_[c * width + k] = sums_[c * width + k] / counts_[c];

  double weight_total = 0;
  for (double w : drive.weights) weight_total += w;
  // The same voxel numbering as the build loop above: x fastest, then y, then z.
  auto index_of = [&](int x, int y, int z) { return (static_cast<size_t>(z) * ny + y) * nx + x; };

  PlaneChoice best;
  term_sum_.resize(terms);
  const uint32_t longest = std::max({box.size(0), box.size(1), box.size(2)});

  for (int a = 0; a < 3; ++a) {
    const int n = voxels[a];
    // Only axes at least half as long as the longest: cutting a cell across its short side
    // makes slivers whose centres, the level of detail's vertices, sit far from the surface.
    if (n < 2 || 2 * box.size(a) < longest) continue;
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const int centre_k = n / 2;
    best.centre_index[a] = centre_k;
    for (int k = 1; k < n; ++k) {
      std::fill(term_sum_.begin(), term_sum_.end(), 0.0);
      uint64_t pairs = 0;
      const int reach = std::min({2, k, n - k});
      for (int j = 0; j < reach; ++j) {
        const int s1 = k - 1 - j, s2 = k + j;
        for (int u = 0; u < voxels[b]; ++u)
          for (int w = 0; w < voxels[c]; ++w) {
            std::array<int, 3> p1{}, p2{};
            p1[a] = s1;
            p2[a] = s2;
            p1[b] = p2[b] = u;
            p1[c] = p2[c] = w;
            const size_t i1 = index_of(p1[0], p1[1], p1[2]), i2 = index_of(p2[0], p2[1], p2[2]);
            if (!counts_[i1] || !counts_[i2]) continue;
            ++pairs;
            for (int t = 0; t < terms; ++t) {
              const double* m1 = &means_[i1 * width + 3 * t];
              const double* m2 = &means_[i2 * width + 3 * t];
              const double dx = m1[0] - m2[0], dy = m1[1] - m2[1], dz = m1[2] - m2[2];
              term_sum_[t] += std::sqrt(dx * dx + dy * dy + dz * dz);
            }
          }
      }
      if (pairs == 0) continue;
      // Equation 1: the (weighted) mean over properties of the mean distance over pairs.
      double s = 0;
      for (int t = 0; t < terms; ++t) s += drive.weights[t] * term_sum_[t] / static_cast<double>(pairs);
      s /= weight_total;
      if (best.axis < 0 || s > best.saliency) {
        best.axis = a;
        best.index = k;
        best.saliency = s;
      }
      if (k == centre_k) best.centre_saliency[a] = s;
    }
  }
  return best;
}

}  // namespace salient::kdtree
