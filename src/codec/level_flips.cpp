#include "codec/level_flips.h"

#include <array>
#include <cmath>

#include "core/small_vector.h"

namespace salient::codec {

namespace {

using Vec = std::array<double, 3>;

Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The weight of the data's term against the surface's in an edge's cost (§6.4). The levels'
// rate–quality moved little between 0.3 and 1.5 (docs/RESULTS.md §4).
constexpr double kDataWeight = 0.5;

// A flip must lower the cost by more than this: sums of the same terms in another order may
// differ in their last bits, and a flip and its reverse must not both win.
constexpr double kMinGain = 1.0 / (1 << 30);

class Flipper {
 public:
  Flipper(std::vector<Triangle>& tris, std::span<const int64_t> placed, std::span<const uint8_t> coarse,
          std::span<const double> data, size_t components)
      : tris_(tris), coarse_(coarse), data_(data), comps_(components), at_(coarse.size()) {
    pos_.resize(coarse.size());
    for (size_t u = 0; u < pos_.size(); ++u)
      for (int a = 0; a < 3; ++a) pos_[u][a] = static_cast<double>(placed[3 * u + a]);
    normal_.resize(tris.size());
    grad_.resize(tris.size() * comps_);
    double total = 0;
    for (uint32_t f = 0; f < tris.size(); ++f) {
      for (uint32_t u : tris[f]) at_[u].push_back(f);
      for (int k = 0; k < 3; ++k) total += length(tris[f][k], tris[f][(k + 1) % 3]);
      describe(f);
    }
    mean_length_ = tris.empty() ? 0 : total / (3.0 * static_cast<double>(tris.size()));
  }

  // One sweep over the triangles' edges; returns how many it flipped.
  size_t sweep() {
    if (!(mean_length_ > 0)) return 0;
    size_t flips = 0;
    for (uint32_t f1 = 0; f1 < tris_.size(); ++f1)
      for (int k = 0; k < 3; ++k) {
        const uint32_t u = tris_[f1][k], v = tris_[f1][(k + 1) % 3];
        if (u < v && try_flip(f1, u, v)) ++flips;
      }
    return flips;
  }

 private:
  // The edge u -> v of f1 against the other diagonal of f1 and its neighbour across it.
  bool try_flip(uint32_t f1, uint32_t u, uint32_t v) {
    uint32_t f2 = 0;
    if (!manifold(u, v, nullptr, &f2)) return false;
    const uint32_t x = third(f1, u, v), y = third(f2, u, v);
    if (x == y || joined(x, y)) return false;
    if (!(coarse_[u] || coarse_[v] || coarse_[x] || coarse_[y])) return false;
    const Vec n = add(face_cross(tris_[f1]), face_cross(tris_[f2]));
    const Vec m1 = face_cross({x, u, y}), m2 = face_cross({y, v, x});
    if (!(dot(m1, m2) > 0) || !(dot(add(m1, m2), n) > 0)) return false;  // no fold, no turn

    const double before = cost(u, v) + ring_cost(u, v, x, y);
    const Triangle t1 = tris_[f1], t2 = tris_[f2];
    apply(f1, f2, {x, u, y}, {y, v, x}, u, v, x, y);
    if (cost(x, y) + ring_cost(u, v, x, y) < before - kMinGain) return true;
    apply(f1, f2, t1, t2, x, y, u, v);
    return false;
  }

  // The four outer edges of the quad u, y, v, x.
  double ring_cost(uint32_t u, uint32_t v, uint32_t x, uint32_t y) const {
    return cost(v, x) + cost(x, u) + cost(u, y) + cost(y, v);
  }

  // Replaces f1 and f2 by t1 and t2: `lose_a` leaves f2, `lose_b` leaves f1, `gain_a` joins f2
  // and `gain_b` joins f1 (a flip one way, or its undoing with the roles swapped).
  void apply(uint32_t f1, uint32_t f2, const Triangle& t1, const Triangle& t2, uint32_t lose_a, uint32_t lose_b,
             uint32_t gain_a, uint32_t gain_b) {
    tris_[f1] = t1;
    tris_[f2] = t2;
    erase(at_[lose_a], f2);
    erase(at_[lose_b], f1);
    at_[gain_a].push_back(f2);
    at_[gain_b].push_back(f1);
    describe(f1);
    describe(f2);
  }

  static void erase(SmallVector<uint32_t, 8>& list, uint32_t f) {
    for (uint32_t& g : list)
      if (g == f) {
        g = list[list.size() - 1];
        list.resize(list.size() - 1);
        return;
      }
  }

  // Whether exactly one triangle runs a -> b and one b -> a (their indices in *ab and *ba).
  bool manifold(uint32_t a, uint32_t b, uint32_t* ab, uint32_t* ba) const {
    int forward = 0, backward = 0;
    for (uint32_t f : at_[a]) {
      const Triangle& t = tris_[f];
      const int k = t[0] == a ? 0 : (t[1] == a ? 1 : 2);
      if (t[(k + 1) % 3] == b) {
        ++forward;
        if (ab) *ab = f;
      }
      if (t[(k + 2) % 3] == b) {
        ++backward;
        if (ba) *ba = f;
      }
    }
    return forward == 1 && backward == 1;
  }

  bool joined(uint32_t a, uint32_t b) const {
    for (uint32_t f : at_[a])
      if (tris_[f][0] == b || tris_[f][1] == b || tris_[f][2] == b) return true;
    return false;
  }

  uint32_t third(uint32_t f, uint32_t a, uint32_t b) const {
    for (uint32_t w : tris_[f])
      if (w != a && w != b) return w;
    return a;
  }

  // An edge's cost: how much the surface bends across it, and how much the gradients of the
  // data jump, each times its length; 0 unless two triangles share it, one each way.
  double cost(uint32_t a, uint32_t b) const {
    uint32_t f = 0, g = 0;
    if (!manifold(a, b, &f, &g)) return 0;
    const double len = length(a, b);
    double c = len * (1.0 - dot(normal_[f], normal_[g])) / mean_length_;
    double jump = 0;
    for (size_t j = 0; j < comps_; ++j) {
      const Vec d = sub(grad_[f * comps_ + j], grad_[g * comps_ + j]);
      jump += std::sqrt(dot(d, d));
    }
    return c + kDataWeight * len * jump;
  }

  double length(uint32_t a, uint32_t b) const {
    const Vec d = sub(pos_[a], pos_[b]);
    return std::sqrt(dot(d, d));
  }

  Vec face_cross(const Triangle& t) const { return cross(sub(pos_[t[1]], pos_[t[0]]), sub(pos_[t[2]], pos_[t[0]])); }
  static Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

  // Triangle f's unit normal (0 when it has no area) and each data component's gradient over
  // its plane: g with g·e1 = d1 and g·e2 = d2, g = (d1 (e2 × n) + d2 (n × e1)) / n·n.
  void describe(uint32_t f) {
    const Triangle& t = tris_[f];
    const Vec e1 = sub(pos_[t[1]], pos_[t[0]]), e2 = sub(pos_[t[2]], pos_[t[0]]);
    const Vec n = cross(e1, e2);
    const double nn = dot(n, n);
    if (!(nn > 0)) {
      normal_[f] = {0, 0, 0};
      for (size_t j = 0; j < comps_; ++j) grad_[f * comps_ + j] = {0, 0, 0};
      return;
    }
    const double len = std::sqrt(nn);
    normal_[f] = {n[0] / len, n[1] / len, n[2] / len};
    const Vec a = cross(e2, n), b = cross(n, e1);
    for (size_t j = 0; j < comps_; ++j) {
      const double c0 = data_[t[0] * comps_ + j];
      const double d1 = data_[t[1] * comps_ + j] - c0, d2 = data_[t[2] * comps_ + j] - c0;
      grad_[f * comps_ + j] = {(d1 * a[0] + d2 * b[0]) / nn, (d1 * a[1] + d2 * b[1]) / nn,
                               (d1 * a[2] + d2 * b[2]) / nn};
    }
  }

  std::vector<Triangle>& tris_;
  std::span<const uint8_t> coarse_;
  std::span<const double> data_;
  size_t comps_;
  std::vector<SmallVector<uint32_t, 8>> at_;  // the triangles at each node
  std::vector<Vec> pos_;
  std::vector<Vec> normal_;
  std::vector<Vec> grad_;  // per triangle and data component
  double mean_length_ = 0;
};

}  // namespace

void flip_level_edges(std::vector<Triangle>& triangles, std::span<const int64_t> placed,
                      std::span<const uint8_t> coarse, std::span<const double> data, size_t components) {
  Flipper flipper(triangles, placed, coarse, data, components);
  for (int s = 0; s < kFlipSweeps; ++s)
    if (flipper.sweep() == 0) break;
}

}  // namespace salient::codec
