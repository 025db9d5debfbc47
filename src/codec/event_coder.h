// The symbols of one split event, in stream order (docs/FORMAT.md §5), written once for both
// sides. `IO` is the encoder's or the decoder's symbol port:
//   int bit(BitModel&, int value)            encoder codes `value`; decoder returns what it reads
//   uint32_t tree(TreeModel<K>&, uint32_t)   likewise for a K-bit tree symbol
//   int64_t sgolomb(SignedGolombModel&, int64_t)
//   int64_t bounded(BoundedSignedGolomb&, BoundedSignedBins&, int64_t, int64_t lo, int64_t hi)
//   int bit_p(uint32_t p0, int value)        a bit with a given probability of a 0, no model adapted
//   void adapt(BitModel& m, const BitModel& start, int bit)
//                                            m = start adapted to a bit coded by bit_p (undo-logged)
//   bool ok()                                no failure and (decoder) no byte missing so far
//   void category(CostPart)                  cost accounting
//   void fail(const char*)                   decoded symbols contradict the stream's rules
// On the encoder side the value arguments are the truth; on the decoder side they are ignored.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "complex/complex.h"
#include "codec/split_models.h"
#include "kdtree/cell.h"
#include "kdtree/data_cut.h"
#include "salient/stream_info.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace salient::codec {

/// Offset of the mean neighbour centre from the cut, in units of the cell's half-size; `has`
/// is false for a cell without neighbours.
/// `spread2` receives the variance of the neighbour centres along the axis, in the same unit
/// squared: small when the surface crosses the axis (the prediction is sharp), large when the
/// axis runs along the surface. (The variance, not the deviation: no square root per event.)
inline double neighbour_offset(const Complex& cx, NodeId c, const kdtree::Cut& cut, bool& has,
                               double& spread2) {
  const Node& p = cx.node(c);
  has = !p.nbrs.empty();
  spread2 = 0;
  if (!has) return 0;
  double sum = 0, sum2 = 0;
  if (p.nbrs.size() <= cx.exact_sum_count()) {
    // The same sums in integers (exact, see exact_sum_count): no conversion per neighbour, and
    // the additions' chain is not the floating-point latency that held up every event.
    uint64_t isum = 0, isum2 = 0;
    for (NodeId x : p.nbrs) {
      const auto v = static_cast<uint64_t>(cx.cell(x).box.center2(cut.axis));
      isum += v;
      isum2 += v * v;
    }
    sum = static_cast<double>(isum);
    sum2 = static_cast<double>(isum2);
  } else {
    for (NodeId x : p.nbrs) {
      const auto v = static_cast<double>(cx.cell(x).box.center2(cut.axis));
      sum += v;
      sum2 += v * v;
    }
  }
  const double k = static_cast<double>(p.nbrs.size());
  const double mean = sum / k;
  const uint32_t size = cx.cell(c).box.size(cut.axis);
  const double half = size;
  const double variance = std::max(0.0, sum2 / k - mean * mean);
  const double offset = mean - 2.0 * cut.position;
  if ((size & (size - 1)) == 0) {
    // A power of two (every cell of middle cuts): dividing by it is multiplying by its exact
    // reciprocal, the same result without two divisions' latency at the end of each event.
    const double inverse = std::bit_cast<double>(uint64_t{1023u - std::countr_zero(size)} << 52);  // 2^-j
    spread2 = variance * (inverse * inverse);
    return offset * inverse;
  }
  spread2 = variance / (half * half);
  return offset / half;
}

/// The deviation bucketed at {1/4, 1/2, 1, 2, 4}, from the variance (6 values).
inline int spread_bucket(double s2) {
  return (s2 >= 0.0625) + (s2 >= 0.25) + (s2 >= 1.0) + (s2 >= 4.0) + (s2 >= 16.0);
}

/// Where the neighbours of a multi-vertex cell lie from the cut, by |offset| at
/// {0.12, 0.35, 0.75, 1.5} (5 values): near it the surface likely crosses the cut.
inline int distance_bucket(double d) {
  const double a = std::fabs(d);
  return (a >= 0.12) + (a >= 0.35) + (a >= 0.75) + (a >= 1.5);
}

/// The cut of a cell that is not a unit cell (docs/FORMAT.md §5.1). With data-driven splits,
/// the encoder's choice is `symbol` (0..2 an axis, 3 the middle cut, when no plane was salient
/// enough) and `index` (1..voxels-1); the decoder ignores both. Nothing is coded where the
/// decoder can infer the middle cut: a single vertex, or a single voxel per axis (paper §3.1).
template <typename IO>
kdtree::Cut code_cut(IO& io, CutModels& m, const StreamHeader& h, const Cell& cell, int symbol, int index) {
  if (h.params.split != SplitMode::kData || !kdtree::data_cut_allowed(cell.count, h.vertex_count, h.params.data_share))
    return kdtree::middle_cut(cell.box);
  const auto vox = kdtree::voxels_per_axis(cell.box, cell.count, h.vertex_count, h.params.position_bits, h.params.nmax);
  if (vox[0] < 2 && vox[1] < 2 && vox[2] < 2) return kdtree::middle_cut(cell.box);
  io.category(CostPart::kPlanes);
  const auto s = static_cast<int>(io.tree(m.axis[cell.history], static_cast<uint32_t>(symbol)));
  if (s == 3) return kdtree::middle_cut(cell.box);
  if (vox[s] < 2) {
    io.fail("a data-driven cut on an axis without planes");
    return kdtree::middle_cut(cell.box);
  }
  const auto k = static_cast<int>(io.tree(m.index[vox[s]], static_cast<uint32_t>(index - 1))) + 1;
  if (k > vox[s] - 1) {
    io.fail("a data-driven plane index beyond the cell's planes");
    return kdtree::middle_cut(cell.box);
  }
  return {s, kdtree::plane_position(cell.box, s, vox[s], k)};
}

/// Codes n1, the count of the lower child, for a middle cut of a cell with n > 0 vertices.
template <typename IO>
uint32_t code_count(IO& io, GeometryModels& m, const Complex& cx, NodeId c, const kdtree::Cut& cut,
                    uint32_t n, uint32_t n1) {
  const Node& p = cx.node(c);
  io.category(CostPart::kGeometry);
  bool has = false;
  double spread = 0;
  const double d = neighbour_offset(cx, c, cut, has, spread);
  if (n == 1) {
    const int k = static_cast<int>(std::min<size_t>(p.nbrs.size(), 3));
    const int ctx = has ? 1 + ((k - 1) * kSpreadBuckets + spread_bucket(spread)) * kSignedBuckets + signed_bucket(d) : 0;
    return io.bit(m.single[ctx], n1 == 0) ? 0 : 1;
  }
  const int side = !has ? 3 : (d < -0.35 ? 0 : (d > 0.35 ? 2 : 1));
  const int nb = static_cast<int>(std::min<uint32_t>(n, 5)) - 2;
  // The lower child's share of the cell: 1/2 for middle cuts; a data-driven plane (paper §3.1)
  // can sit anywhere, and the counts follow the volumes.
  const kdtree::Box& box = cx.cell(c).box;
  const double frac = static_cast<double>(cut.position - box.lo[cut.axis]) / box.size(cut.axis);
  const int fb = frac < 0.3 ? 0 : (frac < 0.45 ? 1 : (frac <= 0.55 ? 2 : (frac <= 0.7 ? 3 : 4)));
  // Whether the surface leaves one child empty: unlikely when the neighbours lie near the cut,
  // or spread far along the axis (the surface runs along it, across the cut). Which child then
  // has them all follows the neighbours' offset, bucketed finely: with three sides, those
  // across the cut cost 0.93 bit per such event on the 1M-vertex sphere.
  const int empty_ctx = has ? distance_bucket(d) * kSpreadBuckets + spread_bucket(spread) : kEmptyNoNeighbours;
  if (io.bit(m.some_empty[(fb * 4 + nb) * kEmptyContexts + empty_ctx], n1 == 0 || n1 == n))
    return io.bit(m.which_empty[fb * (kSignedBuckets + 1) + (has ? signed_bucket(d) : kSignedBuckets)], n1 == 0) ? 0 : n;
  if (n == 2) return 1;
  const uint32_t span = n - 2;  // n1 - 1 lies in [0, span]
  // Where the neighbours lie says where the surface goes on: more of the cell's vertices are
  // on their side. A cell whose neighbours lie above is coded as the mirror image of one whose
  // neighbours lie below (the upper child's count under the cut's mirrored share), so the two
  // share their models: the sides alone split them too thinly for the smaller meshes.
  const bool mirror = side == 2;
  const int cs = mirror ? 0 : (side == 3 ? 2 : side);  // 0 a side, 1 across the cut, 2 none
  const uint32_t n_near = mirror ? n - n1 : n1;  // the count of the child on the neighbours' side
  // The share of the cell on the near side, and its bucket.
  const int fm = mirror ? kFractionBuckets - 1 - fb : fb;
  uint32_t v;
  if (n <= kSmallCountMax) {
    v = io.tree(m.small[(fm * (kSmallCountMax - 2) + (n - 3)) * kCountSides + cs], n_near - 1);
  } else {
    const double frac_near = mirror ? 1.0 - frac : frac;
    const uint32_t mid = fm == 2 ? span / 2 : static_cast<uint32_t>(std::floor(frac_near * span + 0.5));
    const int log = std::bit_width(n);
    const int64_t delta = io.sgolomb(m.large[log * kCountSides + cs], int64_t{n_near - 1} - mid);
    const int64_t value = int64_t{mid} + delta;
    v = (value < 0 || value > span) ? span + 1 : static_cast<uint32_t>(value);
  }
  if (v > span) {
    io.fail("decoded count is larger than the cell's");
    return 1;
  }
  return mirror ? n - 1 - v : v + 1;
}

namespace detail {

/// A bit with a detailed model `fine`, a coarse one `coarse` and a root one `root` (a chain of
/// ever fewer contexts, docs/FORMAT.md §5.3.1). Met for the first time, a model starts from the
/// estimates of the one above it, which has seen the like of it, instead of 1/2 (context
/// initialisation from the parent). For the first kParentUses bits of `fine` all three adapt,
/// fine first; afterwards `fine` codes alone and the others are left as they are, so that a
/// settled context costs what it did. The first bits are coded with the given probability of
/// the initialised state (bit_p): it must not be stored before the decoder's undo log has
/// recorded the model, which adapt does. (Mixing fine's and coarse's probabilities by fine's
/// use count instead, in sixteenths, gained a third of the coarse level; mixing on top of the
/// initialisation lost a little.)
template <typename IO>
[[gnu::noinline]] int code_young(IO& io, BitModel& fine, BitModel& coarse, BitModel& root, int value) {
  auto inherit = [](BitModel& m, const BitModel& parent) {
    m.p0 = parent.p0;
    m.fast = parent.fast;
    m.slow = parent.slow;
  };
  BitModel c = coarse;
  if (c.uses == 0) {
    inherit(c, root);
    c.uses = 1;  // a coarse model's `uses` only tells that it has been initialised
  }
  BitModel f = fine;
  if (f.uses == 0) inherit(f, c);
  const int bit = io.bit_p(f.p0, value);
  ++f.uses;
  io.adapt(fine, f, bit);
  io.adapt(coarse, c, bit);
  io.adapt(root, root, bit);
  return bit;
}
/// The common case inline, the young one out of line, so that code_connectivity grows by little
/// (inlined whole: 0.1% more instructions in decoding).
template <typename IO>
[[gnu::always_inline]] inline int code_with_parent(IO& io, BitModel& fine, BitModel& coarse, BitModel& root,
                                                   int value) {
  if (fine.uses >= kParentUses) [[likely]] return io.bit(fine, value);
  return code_young(io, fine, coarse, root, value);
}

template <typename IO>
uint8_t code_orientation(IO& io, OrientationModels& m, OrientKind kind, int pred, int event_class, uint8_t value) {
  const int k = static_cast<int>(kind);
  if (io.bit(m.both[(k * 3 + orientation_source(pred)) * 9 + event_class], value == kBoth)) return kBoth;
  return io.bit(m.flipped[k * kOrientPredictions + pred], value == kFlipped) ? kFlipped : kSame;
}

/// Second image of a triangle seen both ways: the two images together must show both.
template <typename IO>
uint8_t code_second_orientation(IO& io, OrientationModels& m, uint8_t first, int pred, int event_class,
                                uint8_t value) {
  if (first == kBoth) return code_orientation(io, m, OrientKind::kChild2, pred, event_class, value);
  const uint8_t single = first == kSame ? uint8_t{kFlipped} : uint8_t{kSame};
  return io.bit(m.second_both[first == kSame ? 0 : 1], value == kBoth) ? uint8_t{kBoth} : single;
}

inline std::array<std::array<double, 3>, 3> tri_positions(const Complex& cx, const Tri& r, NodeId c,
                                                          const kdtree::Box& child) {
  std::array<std::array<double, 3>, 3> pos;
  for (int k = 0; k < 3; ++k) pos[k] = center2(r.v[k] == c ? child : cx.cell(r.v[k]).box);
  return pos;
}

/// Orientation of a child image (child, xy[0], xy[1]) predicted from the directions already
/// known on its edges to xy[0] and xy[1] (`hint[side]`: 1 child -> x, 2 x -> child): a consistently
/// oriented neighbour runs a shared edge the other way. An orientation_class; 0: no hint.
inline int hint_prediction(const SplitDecisions::Neighbour* nb, int side, uint32_t ia, uint32_t ib) {
  // kSame runs child -> x (neighbour ia) and y (neighbour ib) -> child.
  const uint8_t h0 = nb[ia].hint[side], h1 = nb[ib].hint[side];
  return orientation_class(h0 == 0 ? 0 : (h0 == 1 ? 2 : 1), h1 == 0 ? 0 : (h1 == 2 ? 2 : 1));
}

/// `n` entries of a scratch buffer that only grows: resizing to the exact size per event, with
/// its call and fill, cost as much as the loops over the star.
template <typename T>
T* scratch(std::vector<T>& v, size_t n) {
  if (v.size() < n) v.resize(n);
  return v.data();
}

/// Up to this many neighbours a corner's neighbour index is found by searching the list, which
/// is in cache; larger stars mark their neighbours (Complex::mark) instead, to stay linear.
inline constexpr size_t kSearchMax = 16;

/// The last places of xy[0] and xy[1] among the k <= kSearchMax entries of `list` (~0 where
/// absent), without branches: where a match falls is unpredictable. With SSE2 a list of up to
/// kInlineEntries (whose storage always holds that many) is compared four entries at a time.
inline void last_places(const NodeId* list, size_t k, const std::array<NodeId, 2>& xy, uint32_t& a, uint32_t& b) {
#if defined(__SSE2__)
  static_assert(kInlineEntries == 8 && sizeof(NodeId) == 4);
  if (k <= kInlineEntries) {
    const auto* v = reinterpret_cast<const __m128i*>(list);
    const __m128i lo = _mm_loadu_si128(v), hi = _mm_loadu_si128(v + 1);
    const unsigned valid = (1u << k) - 1;
    auto place = [&](NodeId x) {
      const __m128i w = _mm_set1_epi32(static_cast<int>(x.value));
      const unsigned mask = (static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(lo, w)))) |
                             static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(hi, w)))) << 4) &
                            valid;
      return mask == 0 ? ~uint32_t{0} : static_cast<uint32_t>(31 - std::countl_zero(mask));
    };
    a = place(xy[0]);
    b = place(xy[1]);
    return;
  }
#endif
  for (uint32_t j = 0; j < k; ++j) {
    a = list[j] == xy[0] ? j : a;
    b = list[j] == xy[1] ? j : b;
  }
}

}  // namespace detail

/// Codes the connectivity of a split of `c` into two non-empty children (docs/FORMAT.md §5.3).
/// `axis` is the cut axis, or -1 for a virtual split of a unit cell. `d` holds the truth on
/// the encoder side and receives the decisions on the decoder side (sized by the caller).
template <typename IO>
void code_connectivity(IO& io, SplitModels& models, Complex& cx, NodeId c, int axis, SplitDecisions& d) {
  ConnectivityModels& m = models.connectivity;
  const Node& p = cx.node(c);
  const size_t k = p.nbrs.size(), tc = p.tris.size();
  const NodeId* nbrs = p.nbrs.data();
  const TriId* tris = p.tris.data();
  // Raw pointers: a store through a uint8_t may alias anything, so through the vectors every
  // store made the compiler reload every vector's data pointer.
  uint8_t* nbr_state = d.nbr_state.data();
  uint8_t* new_tri = d.new_tri.data();
  uint8_t* child1 = d.child1.data();
  uint8_t* child2 = d.child2.data();
  SplitDecisions::Neighbour* nb = detail::scratch(d.nb, k);
  std::fill_n(nb, k, SplitDecisions::Neighbour{});

  // Per triangle the neighbour indices of its other two corners (in stored cyclic order after
  // c), and per neighbour the number of triangles on its edge. The index of a corner is the
  // last place it takes in the neighbour list: found by a search without branches (where the
  // match falls is unpredictable), or for large stars by marks (index + 1).
  std::array<uint32_t, 2>* tri_nb = detail::scratch(d.tri_nb, tc);
  const bool marks = k > detail::kSearchMax;
  if (marks)
    for (size_t j = 0; j < k; ++j) cx.mark(nbrs[j]) = static_cast<uint32_t>(j + 1);
  bool consistent = true;
  for (size_t i = 0; i < tc && consistent; ++i) {
    const auto xy = cx.others(tris[i], c);
    uint32_t a = ~uint32_t{0}, b = ~uint32_t{0};
    if (marks) {
      a = cx.mark(xy[0]) - 1;
      b = cx.mark(xy[1]) - 1;
    } else {
      detail::last_places(nbrs, k, xy, a, b);
    }
    consistent = a < k && b < k;  // every corner is a neighbour: apply_split keeps it so
    if (!consistent) break;
    tri_nb[i] = {a, b};
    ++nb[a].edge_tris;
    ++nb[b].edge_tris;
  }
  if (marks)
    for (size_t j = 0; j < k; ++j) cx.mark(nbrs[j]) = 0;
  if (!consistent) {
    io.fail("a triangle corner that is not a neighbour");
    return;
  }

  const kdtree::Box& box = cx.cell(c).box;
  const double half = axis < 0 ? 1.0 : static_cast<double>(box.size(axis));
  const int64_t mid2 = axis < 0 ? 0 : box.center2(axis);
  auto offset = [&](NodeId x) {
    return axis < 0 ? 0.0 : static_cast<double>(cx.cell(x).box.center2(axis) - mid2) / half;
  };

  io.category(CostPart::kConnectivity);
  d.e12 = io.bit(m.e12[e12_context(k, d.n1 + d.n2)], d.e12);

  // Neighbours that share a triangle with c are adjacent around c; a vertex split cuts that
  // ring into two arcs, so the states of adjacent neighbours already coded predict this one.
  // Adjacency in CSR form: neighbour j's list, from nb[j].adj, holds in triangle order the
  // other corner of each of its edge_tris triangles.
  uint32_t fill = 0;
  for (size_t j = 0; j < k; ++j) {
    nb[j].adj = fill;
    nb[j].fill = fill;
    fill += nb[j].edge_tris;
  }
  uint32_t* adj = detail::scratch(d.adj, fill);
  for (size_t i = 0; i < tc; ++i) {
    const auto [a, b] = tri_nb[i];
    adj[nb[a].fill++] = b;
    adj[nb[b].fill++] = a;
  }
  // Where each neighbour lies seen from the cell: the angle between the cut axis and the
  // direction to it (ring_direction). Scale-free, so it tells the side at fine levels too, where
  // every neighbour is many half-sizes away.
  const std::array<int64_t, 3> centre = {box.center2(0), box.center2(1), box.center2(2)};
  const int64_t extent2 = axis < 0 ? 0 : int64_t{box.size(axis)};  // the cell's half-extent, 2x units
  size_t first = 0;
  double first_along2 = -1, first_dist2 = 1;
  for (size_t j = 0; j < k; ++j) {
    int dir = 0, sdir = kRingMiddle;
    double along2 = 0, dist2 = 1;
    if (axis >= 0) {
      // In doubles: at 30-bit positions the squares overflow 64-bit integers. The rounding is
      // the same on both sides (no contraction, see CMakeLists.txt).
      const kdtree::Box& xb = cx.cell(nbrs[j]).box;
      dist2 = 0;
      for (int a = 0; a < 3; ++a) {
        const auto v = static_cast<double>(xb.center2(a) - centre[a]);
        dist2 += v * v;
      }
      const int64_t along = xb.center2(axis) - mid2;
      along2 = static_cast<double>(along) * static_cast<double>(along);
      dir = ring_direction(along2, dist2, std::abs(along) <= extent2);
      sdir = signed_ring_direction(dir, along < 0);
    }
    nb[j].dir = static_cast<uint8_t>(dir);
    nb[j].sdir = static_cast<uint8_t>(sdir);
    // The walk starts at the neighbour whose direction is nearest the axis (largest cos², the
    // first of equals): the one surest to lie on one side, so that the path side is known for
    // all that follow. (Cross-multiplied: no division per neighbour.)
    if (along2 * first_dist2 > first_along2 * dist2) {
      first_along2 = along2;
      first_dist2 = dist2;
      first = j;
    }
  }

  // Code the neighbours walking the ring (depth first over adjacency), so that each one but
  // the first of a ring follows one already coded, its predecessor (nb[].from). A neighbour is
  // coded when it leaves the stack. Each is pushed once, so the stack holds at most k (plus
  // the place written, without a branch, for a push not made). The first walk starts at
  // `first`, later ones at the remaining neighbours in list order.
  uint32_t* stack = detail::scratch(d.stack, k + 1);
  constexpr uint32_t kNoNeighbour = ~uint32_t{0};  // no predecessor (a start), no successor
  RingState ring;
  ring.e12 = d.e12;
  for (size_t s = 0; s < k; ++s) {
    const size_t start = s == 0 ? first : (s - 1 < first ? s - 1 : s);
    if (nb[start].pushed) continue;
    size_t top = 0;
    stack[top++] = static_cast<uint32_t>(start);
    nb[start].pushed = 1;
    nb[start].from = kNoNeighbour;
    while (top > 0) {
      const uint32_t j = stack[--top];
      // One pass over j's adjacency: the union of the states of those already coded, its first
      // partner not yet coded (the ring successor), and the ones not yet pushed go on the stack
      // (in order; j itself is pushed and not coded). Without branches: which neighbours are
      // done is as good as random to the predictor.
      uint8_t seen = 0;
      uint32_t next = kNoNeighbour;
      const uint32_t end = nb[j].adj + nb[j].edge_tris;
      for (uint32_t e = nb[j].adj; e < end; ++e) {
        const uint32_t y = adj[e];
        seen |= static_cast<uint8_t>(nbr_state[y] & -nb[y].coded);
        next = (next == kNoNeighbour && !nb[y].coded) ? y : next;
        stack[top] = y;
        nb[y].from = nb[y].pushed ? nb[y].from : j;
        top += nb[y].pushed ^ 1u;
        nb[y].pushed = 1;
      }
      const bool root = nb[j].from == kNoNeighbour;
      ring.predecessor = root ? 0 : nbr_state[nb[j].from];
      ring.path_side = root ? 0 : nb[nb[j].from].path_side;
      ring.seen = seen;
      ring.edge_tris = nb[j].edge_tris;
      ring.remaining = static_cast<uint32_t>(k - ring.coded);
      ring.dir = nb[j].dir;
      ring.sdir = nb[j].sdir;
      ring.has_successor = next != kNoNeighbour;
      ring.successor_dir = ring.has_successor ? nb[next].dir : 0;
      ring.successor_sdir = ring.has_successor ? nb[next].sdir : kRingMiddle;
      if (detail::code_with_parent(io, m.nbr_both[nbr_both_context(ring)],
                                   m.nbr_both_coarse[nbr_both_coarse_context(ring)],
                                   m.nbr_both_root[nbr_both_root_context(ring)], nbr_state[j] == 3)) {
        nbr_state[j] = 3;
        ++ring.wings;
      } else {
        nbr_state[j] = io.bit(m.nbr_side[nbr_side_context(ring)], nbr_state[j] == 2) ? 2 : 1;
      }
      // The side of the last neighbour on the path from the walk's start that reaches a
      // single child: the arc the walk is in.
      nb[j].path_side = nbr_state[j] == 3 ? ring.path_side : nbr_state[j];
      nb[j].coded = 1;
      ++ring.coded;
    }
  }

  const int event_class = orientation_event_class(d.n1 + d.n2, ring.wings);
  for (size_t i = 0; i < tc; ++i) {
    const TriId t = tris[i];
    const auto [ia, ib] = tri_nb[i];
    const std::array<NodeId, 2> xy = {nbrs[ia], nbrs[ib]};
    const uint8_t sx = nbr_state[ia];
    const uint8_t sy = nbr_state[ib];
    const bool can1 = (sx & 1) && (sy & 1);
    const bool can2 = (sx & 2) && (sy & 2);
    if (!can1 && !can2) {
      io.fail("a triangle loses both its images");
      break;
    }
    bool has1 = can1, has2 = can2;
    if (can1 && can2) {
      io.category(CostPart::kConnectivity);
      const double dm = 0.5 * (offset(xy[0]) + offset(xy[1]));
      if (io.bit(m.tri_both[tri_both_context(dm, ring.wings, d.n1 + d.n2)], child1[i] != kNone && child2[i] != kNone)) {
        has1 = has2 = true;
      } else {
        const bool upper = io.bit(m.tri_side[signed_bucket(dm)], child1[i] == kNone);
        has1 = !upper;
        has2 = upper;
      }
    }
    const Tri& r = cx.tri(t);
    uint8_t o1 = r.orient, o2 = r.orient;
    if (has1 && has2 && r.orient == kBoth) {
      io.category(CostPart::kOrientation);
      int pred1 = detail::hint_prediction(nb, 0, ia, ib);
      if (pred1 == 0) pred1 = predict_orientation(cx, detail::tri_positions(cx, r, c, d.box1), xy, c);
      o1 = detail::code_orientation(io, models.orientation, OrientKind::kChild1, pred1, event_class, child1[i]);
      int pred2 = detail::hint_prediction(nb, 1, ia, ib);
      if (pred2 == 0) pred2 = predict_orientation(cx, detail::tri_positions(cx, r, c, d.box2), xy, c);
      o2 = detail::code_second_orientation(io, models.orientation, o1, pred2, event_class, child2[i]);
    }
    child1[i] = has1 ? o1 : uint8_t{kNone};
    child2[i] = has2 ? o2 : uint8_t{kNone};
    // Which way the single-orientation images run along their edges to x and y: a new
    // triangle on such an edge, consistently oriented, runs the other way.
    for (int side = 0; side < 2; ++side) {
      const uint8_t o = side == 0 ? child1[i] : child2[i];
      if (o != kSame && o != kFlipped) continue;
      // Stored cycle (c, xy[0], xy[1]): c -> xy[0] and xy[1] -> c when kSame.
      const bool same = o == kSame;
      nb[ia].hint[side] = same ? 1 : 2;  // 1: child -> x, 2: x -> child
      nb[ib].hint[side] = same ? 2 : 1;
    }
  }

  int new_count = 0;
  for (size_t j = 0; j < k; ++j) {
    if (!d.e12 || nbr_state[j] != 3) {
      new_tri[j] = kNone;
      continue;
    }
    const NodeId x = nbrs[j];
    io.category(CostPart::kConnectivity);
    if (!io.bit(m.new_tri[new_tri_context(nb[j].edge_tris, new_count, ring.wings)], new_tri[j] != kNone)) {
      new_tri[j] = kNone;
      continue;
    }
    ++new_count;
    io.category(CostPart::kOrientation);
    // (c1, c2, x) runs x -> c1 and c2 -> x.
    const uint8_t h1 = nb[j].hint[0], h2 = nb[j].hint[1];
    int pred = orientation_class(h1 == 0 ? 0 : (h1 == 1 ? 1 : 2), h2 == 0 ? 0 : (h2 == 1 ? 2 : 1));
    if (pred == 0) {
      const std::array<std::array<double, 3>, 3> pos = {center2(d.box1), center2(d.box2), center2(cx.cell(x).box)};
      pred = predict_orientation(cx, pos, {x, x}, c);
    }
    new_tri[j] = detail::code_orientation(io, models.orientation, OrientKind::kNew, pred, event_class, new_tri[j]);
  }
}

}  // namespace salient::codec
