#include "codec/level_flips.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "core/small_vector.h"

namespace salient::codec {

namespace {

using Vec = std::array<double, 3>;

Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// A flip must lower the cost by more than this: sums of the same terms in another order may
// differ in their last bits, and a flip and its reverse must not both win.
constexpr double kMinGain = 1.0 / (1 << 30);

// The most slots a node may lie on and still take part in a flip (§6.4).
constexpr size_t kMaxFan = 256;

constexpr uint32_t kNone = UINT32_MAX;     // no single neighbour across an edge
constexpr uint32_t kUnknown = UINT32_MAX - 1;  // not looked up yet

// A triangle's unit normal (0 when it has no area) and each data component's gradient over its
// plane, kept per slot so that an edge's cost reads them rather than computing them again.
struct Facet {
  Vec normal{};
  Vec* grad;  // comps_ entries
};

class Flipper {
 public:
  Flipper(std::vector<Triangle>& tris, std::span<const int64_t> placed, std::span<const uint8_t> counts,
          std::span<const double> data, size_t components)
      : tris_(tris), counts_(counts), data_(data), comps_(components), at_(counts.size()),
        flipped_in_(counts.size(), -1) {
    pos_.resize(counts.size());
    for (size_t u = 0; u < pos_.size(); ++u)
      for (int a = 0; a < 3; ++a) pos_[u][a] = static_cast<double>(placed[3 * u + a]);
    double total = 0;
    for (uint32_t f = 0; f < tris.size(); ++f) {
      for (uint32_t u : tris[f]) at_[u].push_back(f);
      for (int k = 0; k < 3; ++k) total += length(tris[f][k], tris[f][(k + 1) % 3]);
    }
    const double mean_length = tris.empty() ? 0 : total / (3.0 * static_cast<double>(tris.size()));
    per_length_ = mean_length > 0 ? 1.0 / mean_length : 0;
    opp_.assign(tris.size(), {kUnknown, kUnknown, kUnknown});
    // Left uninitialised: a slot is written when it is first described, and fresh pages cost
    // about 3 ms a megabyte on these machines (a level of 250k triangles with colours: 24 MB).
    described_.assign(tris.size(), 0);
    normal_.reset(new Vec[tris.size()]);
    grad_.reset(new Vec[(tris.size() + 2) * comps_]);  // the last two: a flip's candidates
  }

  // Sweep `s` over the triangles' edges (§6.4); returns how many it flipped. After the first,
  // a sweep looks only at edges with an end that a flip has touched since the sweep before
  // began: elsewhere nothing has changed, and the answer would be the same.
  size_t sweep(int s) {
    if (!(per_length_ > 0)) return 0;  // §6.4: nothing flips unless the mean length is above 0
    size_t flips = 0;
    for (uint32_t f1 = 0; f1 < tris_.size(); ++f1)
      for (int k = 0; k < 3; ++k) {
        const uint32_t u = tris_[f1][k], v = tris_[f1][(k + 1) % 3];
        if (u >= v || !(coarse(u) || coarse(v)) || crowded(u) || crowded(v)) continue;
        if (s > 0 && flipped_in_[u] < s - 1 && flipped_in_[v] < s - 1) continue;
        if (across(f1, k) == kNone) continue;
        if (try_flip(f1, k, s)) ++flips;
      }
    return flips;
  }

 private:
  // The edge from corner k of f1 to the next, against the other diagonal of f1 and its
  // neighbour f2 across it: f1 = (u, v, x), f2 = (v, u, y) become (x, u, y) and (y, v, x).
  bool try_flip(uint32_t f1, int k, int s) {
    const uint32_t f2 = across(f1, k);
    const uint32_t u = tris_[f1][k], v = tris_[f1][(k + 1) % 3], x = tris_[f1][(k + 2) % 3];
    const int k2 = corner(f2, v);  // f2's edge v -> u
    const uint32_t y = tris_[f2][(k2 + 2) % 3];
    if (x == y || crowded(x) || crowded(y)) return false;
    const Triangle t1 = {x, u, y}, t2 = {y, v, x};
    const Vec n = add(face_cross(tris_[f1]), face_cross(tris_[f2]));
    const Vec m1 = face_cross(t1), m2 = face_cross(t2);
    if (!(dot(m1, m2) > 0) || !(dot(add(m1, m2), n) > 0)) return false;  // no fold, no turn

    // The four outer edges keep their neighbours across them; f1's and f2's places there go to
    // the new triangles: {v, x} and {y, v} to t2, {x, u} and {u, y} to t1.
    const Facet old1 = facet(f1), old2 = facet(f2);
    const Facet new1{describe(t1, grad(spare(0))), grad(spare(0))}, new2{describe(t2, grad(spare(1))), grad(spare(1))};
    const std::array<uint32_t, 4> outer = {across(f1, (k + 1) % 3), across(f1, (k + 2) % 3), across(f2, (k2 + 1) % 3),
                                           across(f2, (k2 + 2) % 3)};
    const std::array<std::array<uint32_t, 2>, 4> ring = {{{v, x}, {x, u}, {u, y}, {y, v}}};
    const std::array<const Facet*, 4> was = {&old1, &old1, &old2, &old2}, will = {&new2, &new1, &new1, &new2};
    double ring_before = 0, ring_after = 0;
    for (int e = 0; e < 4; ++e) {
      if (outer[e] == kNone) continue;
      const Facet other = facet(outer[e]);
      const double len = length(ring[e][0], ring[e][1]);
      ring_before += cost(len, *was[e], other);
      ring_after += cost(len, *will[e], other);
    }
    const double before = cost(length(u, v), old1, old2) + ring_before;
    const double after = cost(length(x, y), new1, new2) + ring_after;
    if (!(after < before - kMinGain) || joined(x, y)) return false;

    tris_[f1] = t1;
    tris_[f2] = t2;
    opp_[f1] = {outer[1], outer[2], f2};
    opp_[f2] = {outer[3], outer[0], f1};
    repoint(outer[0], f1, f2);  // {v, x} now borders f2
    repoint(outer[2], f2, f1);  // {u, y} now borders f1
    erase(at_[u], f2);
    erase(at_[v], f1);
    at_[x].push_back(f2);
    at_[y].push_back(f1);
    normal_[f1] = new1.normal;
    normal_[f2] = new2.normal;
    std::copy_n(new1.grad, comps_, grad(f1));
    std::copy_n(new2.grad, comps_, grad(f2));
    described_[f1] = described_[f2] = 1;
    for (uint32_t w : {u, v, x, y}) flipped_in_[w] = s;
    return true;
  }

  // Slot f's neighbour across its edge k (corner k to k + 1), looked up the first time.
  uint32_t across(uint32_t f, int k) {
    uint32_t& g = opp_[f][k];
    if (g == kUnknown) g = twin(tris_[f][k], tris_[f][(k + 1) % 3]);
    return g;
  }

  // A neighbour whose edge bordered `from` now borders `to` (an edge not looked up yet is found
  // again from the slots at its ends when it is).
  void repoint(uint32_t f, uint32_t from, uint32_t to) {
    if (f == kNone) return;
    for (uint32_t& g : opp_[f])
      if (g == from) g = to;
  }

  static void erase(SmallVector<uint32_t, 8>& list, uint32_t f) {
    for (uint32_t& g : list)
      if (g == f) {
        g = list[list.size() - 1];
        list.resize(list.size() - 1);
        return;
      }
  }

  // A node on more than kMaxFan slots takes part in no flip: every look-up scans a node's
  // slots, and a hostile stream can make a level of one node on all of them.
  bool crowded(uint32_t a) const { return at_[a].size() > kMaxFan; }
  bool coarse(uint32_t a) const { return counts_[a] >= kFlipMinCount; }

  int corner(uint32_t f, uint32_t a) const { return tris_[f][0] == a ? 0 : (tris_[f][1] == a ? 1 : 2); }

  // The slot that runs b -> a when exactly one runs a -> b and one b -> a, else kNone.
  uint32_t twin(uint32_t a, uint32_t b) const {
    int forward = 0, backward = 0;
    uint32_t found = kNone;
    for (uint32_t f : at_[a]) {
      const int k = corner(f, a);
      if (tris_[f][(k + 1) % 3] == b) ++forward;
      if (tris_[f][(k + 2) % 3] == b) {
        ++backward;
        found = f;
      }
    }
    return forward == 1 && backward == 1 ? found : kNone;
  }

  bool joined(uint32_t a, uint32_t b) const {
    for (uint32_t f : at_[a])
      if (tris_[f][0] == b || tris_[f][1] == b || tris_[f][2] == b) return true;
    return false;
  }

  // An edge's cost between the triangles on its two sides: how much the surface bends across
  // it, and how much the gradients of the data jump, each times its length `len`.
  double cost(double len, const Facet& f, const Facet& g) const {
    const double c = len * (1.0 - dot(f.normal, g.normal)) * per_length_;
    double jump = 0;  // squared, over every component: one square root an edge
    for (size_t j = 0; j < comps_; ++j) {
      const Vec d = sub(f.grad[j], g.grad[j]);
      jump += dot(d, d);
    }
    return comps_ ? c + len * std::sqrt(jump) : c;
  }

  double length(uint32_t a, uint32_t b) const {
    const Vec d = sub(pos_[a], pos_[b]);
    return std::sqrt(dot(d, d));
  }

  Vec face_cross(const Triangle& t) const { return cross(sub(pos_[t[1]], pos_[t[0]]), sub(pos_[t[2]], pos_[t[0]])); }
  static Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
  Vec* grad(size_t f) { return grad_.get() + f * comps_; }
  size_t spare(int i) const { return tris_.size() + static_cast<size_t>(i); }

  // Slot f's normal and gradients, computed the first time a flip looks at it (most slots of a
  // fine level never are).
  Facet facet(uint32_t f) {
    if (!described_[f]) {
      normal_[f] = describe(tris_[f], grad(f));
      described_[f] = 1;
    }
    return {normal_[f], grad(f)};
  }

  // Triangle t's unit normal (0 when it has no area), and into `g` each data component's
  // gradient over its plane: g with g·e1 = d1 and g·e2 = d2, g = (d1 / n·n) (e2 × n) + (d2 / n·n) (n × e1).
  Vec describe(const Triangle& t, Vec* g) const {
    const Vec e1 = sub(pos_[t[1]], pos_[t[0]]), e2 = sub(pos_[t[2]], pos_[t[0]]);
    const Vec n = cross(e1, e2);
    const double nn = dot(n, n);
    if (!(nn > 0)) {
      std::fill_n(g, comps_, Vec{0, 0, 0});
      return {0, 0, 0};
    }
    const double per_len = 1.0 / std::sqrt(nn), per_nn = per_len * per_len;
    const Vec a = cross(e2, n), b = cross(n, e1);
    for (size_t j = 0; j < comps_; ++j) {
      const double c0 = data_[t[0] * comps_ + j];
      const double d1 = (data_[t[1] * comps_ + j] - c0) * per_nn, d2 = (data_[t[2] * comps_ + j] - c0) * per_nn;
      g[j] = {d1 * a[0] + d2 * b[0], d1 * a[1] + d2 * b[1], d1 * a[2] + d2 * b[2]};
    }
    return {n[0] * per_len, n[1] * per_len, n[2] * per_len};
  }

 public:
  // The last step of §6.4: a slot with a corner of two vertices or more is reversed when its raw
  // normal points against the sum of the raw normals at two or more of its corners. Clustering
  // folds a thin part's two sides onto each other and leaves triangles wound against the surface
  // around them; a viewer that shades both sides with smooth normals draws those dark, and a
  // renderer that culls back faces drops them (docs/RESULTS.md §4).
  void wind_with_surface() {
    std::vector<Vec> around(pos_.size(), Vec{0, 0, 0});
    for (const Triangle& t : tris_) {
      const Vec n = raw_normal(t);
      for (uint32_t u : t)
        for (int a = 0; a < 3; ++a) around[u][a] += n[a];
    }
    for (Triangle& t : tris_) {
      if (counts_[t[0]] < 2 && counts_[t[1]] < 2 && counts_[t[2]] < 2) continue;  // the input's own face
      const Vec n = raw_normal(t);
      int against = 0;
      for (uint32_t u : t) against += dot(n, around[u]) < 0;
      if (against >= 2) std::swap(t[1], t[2]);
    }
  }

 private:
  Vec raw_normal(const Triangle& t) const { return cross(sub(pos_[t[1]], pos_[t[0]]), sub(pos_[t[2]], pos_[t[0]])); }

  std::vector<Triangle>& tris_;
  std::span<const uint8_t> counts_;  // vertices per node, at most 255
  std::span<const double> data_;
  size_t comps_;
  std::vector<SmallVector<uint32_t, 8>> at_;  // the slots at each node
  std::vector<int> flipped_in_;               // per node, the last sweep that flipped an edge of it
  std::vector<std::array<uint32_t, 3>> opp_;  // per slot and edge, the slot across it, kNone or kUnknown
  std::vector<Vec> pos_;
  std::vector<uint8_t> described_;
  std::unique_ptr<Vec[]> normal_;
  std::unique_ptr<Vec[]> grad_;  // per slot and data component
  double per_length_ = 0;  // 1 / the mean edge length, 0 when that is not above 0
};

}  // namespace

void flip_level_edges(std::vector<Triangle>& triangles, std::span<const int64_t> placed,
                      std::span<const uint8_t> counts, std::span<const double> data, size_t components) {
  Flipper flipper(triangles, placed, counts, data, components);
  for (int s = 0; s < kFlipSweeps; ++s)
    if (flipper.sweep(s) == 0) break;
  flipper.wind_with_surface();
}

}  // namespace salient::codec
