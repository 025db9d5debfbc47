// The connectivity and orientation of a split event into two non-empty children
// (docs/FORMAT.md §5.3–5.4), written once for both sides: the generalized vertex split of
// Gandoin–Devillers, with the symbols of each neighbour and triangle of the parent's star in
// an order both sides derive the same way. `IO` is the symbol port (geometry_coder.h).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "codec/split_models.h"
#include "complex/complex.h"
#include "salient/stream_info.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace salient::codec {

/// Scratch of code_connectivity, in buffers that only grow: each side keeps one across events.
struct ConnectivityScratch {
  struct Neighbour {
    uint32_t edge_tris;     // triangles on its edge to the parent
    uint32_t adj, fill;     // its adjacency around the parent: start in `adj`, next free place
    uint32_t from;          // ring walk: the neighbour whose visit pushed it, ~0 for a start
    uint8_t pushed, coded;  // walk of the ring
    uint8_t hint[2];        // per child: the direction its edge runs (code_images)
    uint8_t dir, sdir;      // ring_direction and signed_ring_direction (split_models.h)
    uint8_t path_side;      // ring walk: the last single state on the path to it, 0 if none
  };
  std::vector<Neighbour> nb;                    // per neighbour, in the parent's edge order
  std::vector<uint32_t> adj, stack;             // adjacency lists (CSR), the ring walk's stack
  std::vector<std::array<uint32_t, 2>> tri_nb;  // per triangle: its other corners' neighbour indices
};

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
                                                          const Box& child) {
  std::array<std::array<double, 3>, 3> pos;
  for (int k = 0; k < 3; ++k) pos[k] = center2(r.v[k] == c ? child : cx.cell(r.v[k]).box);
  return pos;
}

/// Orientation of a child image (child, xy[0], xy[1]) predicted from the directions already
/// known on its edges to xy[0] and xy[1] (`hint[side]`: 1 child -> x, 2 x -> child): a consistently
/// oriented neighbour runs a shared edge the other way. An orientation_class; 0: no hint.
inline int hint_prediction(const ConnectivityScratch::Neighbour* nb, int side, uint32_t ia, uint32_t ib) {
  // kSame runs child -> x (neighbour ia) and y (neighbour ib) -> child.
  const uint8_t h0 = nb[ia].hint[side], h1 = nb[ib].hint[side];
  return orientation_class(h0 == 0 ? 0 : (h0 == 1 ? 2 : 1), h1 == 0 ? 0 : (h1 == 2 ? 2 : 1));
}

/// `n` entries of a scratch buffer that only grows: resizing to the exact size per event, with
/// its call and fill, cost as much as the loops over the star.
template <typename T>
T* scratch_of(std::vector<T>& v, size_t n) {
  if (v.size() < n) v.resize(n);
  return v.data();
}

/// Up to this many neighbours a corner's neighbour index is found by searching the list, which
/// is in cache; larger stars mark their neighbours (Complex::mark) instead, to stay linear.
inline constexpr size_t kSearchMax = 16;

/// The last places of xy[0] and xy[1] among the k <= kSearchMax entries of `list` (~0 where
/// absent), without branches: where a match falls is unpredictable. With SSE2 the list is
/// compared four entries at a time: one of up to kInlineEntries as the whole inline storage
/// (which always holds that many), a longer one in loads that stay within its entries.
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
  // Longer lists (up to kSearchMax, on the heap) four entries at a time, the last four from
  // k - 4 so that no load passes the list's end; an entry seen twice sets the same bit.
  // (Half the splits of the 1M-vertex sphere have more than 8 neighbours.)
  const __m128i wa = _mm_set1_epi32(static_cast<int>(xy[0].value));
  const __m128i wb = _mm_set1_epi32(static_cast<int>(xy[1].value));
  unsigned ma = 0, mb = 0;
  auto scan = [&](size_t from) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(list + from));
    ma |= static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(v, wa)))) << from;
    mb |= static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(v, wb)))) << from;
  };
  for (size_t from = 0; from + 4 <= k; from += 4) scan(from);
  if (k % 4 != 0) scan(k - 4);
  a = ma == 0 ? ~uint32_t{0} : static_cast<uint32_t>(31 - std::countl_zero(ma));
  b = mb == 0 ? ~uint32_t{0} : static_cast<uint32_t>(31 - std::countl_zero(mb));
  return;
#endif
  for (uint32_t j = 0; j < k; ++j) {
    a = list[j] == xy[0] ? j : a;
    b = list[j] == xy[1] ? j : b;
  }
}


/// The parent's star as the phases of code_connectivity see it. Raw pointers: a store through
/// a uint8_t may alias anything, so through the vectors every store made the compiler reload
/// every vector's data pointer. (The phases are forced inline: one function, as before, and
/// the compiler keeps these in registers.)
struct Star {
  NodeId c;
  size_t k, tc;  // neighbours, triangles
  const NodeId* nbrs;
  const TriId* tris;
  uint8_t* nbr_state;
  uint8_t* new_tri;
  uint8_t* child1;
  uint8_t* child2;
  ConnectivityScratch::Neighbour* nb;
  std::array<uint32_t, 2>* tri_nb;
  uint32_t* adj = nullptr;
};

/// Corners: per triangle the neighbour indices of its other two corners (in stored cyclic
/// order after c), and per neighbour the number of triangles on its edge and, in CSR form from
/// nb[j].adj, the other corner of each of them in triangle order (its adjacency around c).
/// The index of a corner is the last place it takes in the neighbour list: found by a search
/// without branches (where the match falls is unpredictable), or for large stars by marks
/// (index + 1). False if a corner is not a neighbour (apply_split keeps every corner one).
[[gnu::always_inline]] inline bool find_corners(Complex& cx, Star& s, ConnectivityScratch& scratch) {
  const size_t k = s.k, tc = s.tc;
  ConnectivityScratch::Neighbour* nb = s.nb;
  const bool marks = k > kSearchMax;
  if (marks)
    for (size_t j = 0; j < k; ++j) cx.mark(s.nbrs[j]) = static_cast<uint32_t>(j + 1);
  bool consistent = true;
  for (size_t i = 0; i < tc && consistent; ++i) {
    const auto xy = cx.others(s.tris[i], s.c);
    uint32_t a = ~uint32_t{0}, b = ~uint32_t{0};
    if (marks) {
      a = cx.mark(xy[0]) - 1;
      b = cx.mark(xy[1]) - 1;
    } else {
      last_places(s.nbrs, k, xy, a, b);
    }
    consistent = a < k && b < k;
    if (!consistent) break;
    s.tri_nb[i] = {a, b};
    ++nb[a].edge_tris;
    ++nb[b].edge_tris;
  }
  if (marks)
    for (size_t j = 0; j < k; ++j) cx.mark(s.nbrs[j]) = 0;
  if (!consistent) return false;

  uint32_t fill = 0;
  for (size_t j = 0; j < k; ++j) {
    nb[j].adj = fill;
    nb[j].fill = fill;
    fill += nb[j].edge_tris;
  }
  s.adj = scratch_of(scratch.adj, fill);
  for (size_t i = 0; i < tc; ++i) {
    const auto [a, b] = s.tri_nb[i];
    s.adj[nb[a].fill++] = b;
    s.adj[nb[b].fill++] = a;
  }
  return true;
}

/// Directions: where each neighbour lies seen from the cell, the angle between the cut axis
/// and the direction to it (ring_direction). Scale-free, so it tells the side at fine levels
/// too, where every neighbour is many half-sizes away. Returns where the ring walk starts: the
/// neighbour whose direction is nearest the axis (largest cos², the first of equals), the one
/// surest to lie on one side, so that the path side is known for all that follow.
[[gnu::always_inline]] inline size_t code_directions(const Complex& cx, const Star& s, int axis) {
  const Box& box = cx.cell(s.c).box;
  const std::array<int64_t, 3> centre = {box.center2(0), box.center2(1), box.center2(2)};
  const int64_t mid2 = axis < 0 ? 0 : box.center2(axis);
  const int64_t extent2 = axis < 0 ? 0 : int64_t{box.size(axis)};  // the cell's half-extent, 2x units
  size_t first = 0;
  double first_along2 = -1, first_dist2 = 1;
  for (size_t j = 0; j < s.k; ++j) {
    int dir = 0, sdir = kRingMiddle;
    double along2 = 0, dist2 = 1;
    if (axis >= 0) {
      // In doubles: at 30-bit positions the squares overflow 64-bit integers. The rounding is
      // the same on both sides (no contraction, see CMakeLists.txt).
      const Box& xb = cx.cell(s.nbrs[j]).box;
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
    s.nb[j].dir = static_cast<uint8_t>(dir);
    s.nb[j].sdir = static_cast<uint8_t>(sdir);
    // Cross-multiplied: no division per neighbour.
    if (along2 * first_dist2 > first_along2 * dist2) {
      first_along2 = along2;
      first_dist2 = dist2;
      first = j;
    }
  }
  return first;
}

/// Ring walk: the state of every neighbour (its edge to child 1, child 2 or both). Neighbours
/// that share a triangle with c are adjacent around c; a vertex split cuts that ring into two
/// arcs, so the states of adjacent neighbours already coded predict this one. The walk goes
/// depth first over adjacency, so that each neighbour but the first of a ring follows one
/// already coded, its predecessor (nb[].from). A neighbour is coded when it leaves the stack.
/// Each is pushed once, so the stack holds at most k (plus the place written, without a
/// branch, for a push not made). The first walk starts at `first`, later ones at the remaining
/// neighbours in list order. Returns the walk's final state (its count of wings).
template <typename IO>
[[gnu::always_inline]] inline RingState walk_ring(IO& io, ConnectivityModels& m, const Star& s, bool e12,
                                                  size_t first, ConnectivityScratch& scratch) {
  const size_t k = s.k;
  ConnectivityScratch::Neighbour* nb = s.nb;
  const uint32_t* adj = s.adj;
  uint8_t* nbr_state = s.nbr_state;
  uint32_t* stack = scratch_of(scratch.stack, k + 1);
  constexpr uint32_t kNoNeighbour = ~uint32_t{0};  // no predecessor (a start), no successor
  RingState ring;
  ring.e12 = e12;
  for (size_t w = 0; w < k; ++w) {
    const size_t start = w == 0 ? first : (w - 1 < first ? w - 1 : w);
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
      if (code_with_parent(io, m.nbr_both[nbr_both_context(ring)], m.nbr_both_coarse[nbr_both_coarse_context(ring)],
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
  return ring;
}

/// Images: which children each triangle cxy keeps (c1xy, c2xy or both, limited to what the
/// neighbour states allow) and the orientation of each image that can have either. False if
/// a triangle loses both its images.
template <typename IO>
[[gnu::always_inline]] inline bool code_images(IO& io, SplitModels& models, const Complex& cx, const Star& s, int axis,
                                               const SplitDecisions& d, int wings, int event_class) {
  ConnectivityModels& m = models.connectivity;
  ConnectivityScratch::Neighbour* nb = s.nb;
  const Box& box = cx.cell(s.c).box;
  const double half = axis < 0 ? 1.0 : static_cast<double>(box.size(axis));
  const int64_t mid2 = axis < 0 ? 0 : box.center2(axis);
  auto offset = [&](NodeId x) {
    return axis < 0 ? 0.0 : static_cast<double>(cx.cell(x).box.center2(axis) - mid2) / half;
  };
  for (size_t i = 0; i < s.tc; ++i) {
    const TriId t = s.tris[i];
    const auto [ia, ib] = s.tri_nb[i];
    const std::array<NodeId, 2> xy = {s.nbrs[ia], s.nbrs[ib]};
    const uint8_t sx = s.nbr_state[ia];
    const uint8_t sy = s.nbr_state[ib];
    const bool can1 = (sx & 1) && (sy & 1);
    const bool can2 = (sx & 2) && (sy & 2);
    if (!can1 && !can2) return false;
    bool has1 = can1, has2 = can2;
    if (can1 && can2) {
      io.category(CostPart::kConnectivity);
      const double dm = 0.5 * (offset(xy[0]) + offset(xy[1]));
      if (io.bit(m.tri_both[tri_both_context(dm, wings, d.n1 + d.n2)], s.child1[i] != kNone && s.child2[i] != kNone)) {
        has1 = has2 = true;
      } else {
        const bool upper = io.bit(m.tri_side[signed_bucket(dm)], s.child1[i] == kNone);
        has1 = !upper;
        has2 = upper;
      }
    }
    const Tri& r = cx.tri(t);
    uint8_t o1 = r.orient, o2 = r.orient;
    if (has1 && has2 && r.orient == kBoth) {
      io.category(CostPart::kOrientation);
      int pred1 = hint_prediction(nb, 0, ia, ib);
      if (pred1 == 0) pred1 = predict_orientation(cx, tri_positions(cx, r, s.c, d.box1), xy, s.c);
      o1 = code_orientation(io, models.orientation, OrientKind::kChild1, pred1, event_class, s.child1[i]);
      int pred2 = hint_prediction(nb, 1, ia, ib);
      if (pred2 == 0) pred2 = predict_orientation(cx, tri_positions(cx, r, s.c, d.box2), xy, s.c);
      o2 = code_second_orientation(io, models.orientation, o1, pred2, event_class, s.child2[i]);
    }
    s.child1[i] = has1 ? o1 : uint8_t{kNone};
    s.child2[i] = has2 ? o2 : uint8_t{kNone};
    // Which way the single-orientation images run along their edges to x and y: a new
    // triangle on such an edge, consistently oriented, runs the other way.
    for (int side = 0; side < 2; ++side) {
      const uint8_t o = side == 0 ? s.child1[i] : s.child2[i];
      if (o != kSame && o != kFlipped) continue;
      // Stored cycle (c, xy[0], xy[1]): c -> xy[0] and xy[1] -> c when kSame.
      const bool same = o == kSame;
      nb[ia].hint[side] = same ? 1 : 2;  // 1: child -> x, 2: x -> child
      nb[ib].hint[side] = same ? 2 : 1;
    }
  }
  return true;
}

/// New triangles: for each neighbour joined to both children when the edge c1c2 exists,
/// whether the triangle (c1, c2, x) is there, and its orientation.
template <typename IO>
[[gnu::always_inline]] inline void code_new_triangles(IO& io, SplitModels& models, const Complex& cx, const Star& s,
                                                      const SplitDecisions& d, int wings, int event_class) {
  ConnectivityModels& m = models.connectivity;
  int new_count = 0;
  for (size_t j = 0; j < s.k; ++j) {
    if (!d.e12 || s.nbr_state[j] != 3) {
      s.new_tri[j] = kNone;
      continue;
    }
    const NodeId x = s.nbrs[j];
    io.category(CostPart::kConnectivity);
    if (!io.bit(m.new_tri[new_tri_context(s.nb[j].edge_tris, new_count, wings)], s.new_tri[j] != kNone)) {
      s.new_tri[j] = kNone;
      continue;
    }
    ++new_count;
    io.category(CostPart::kOrientation);
    // (c1, c2, x) runs x -> c1 and c2 -> x.
    const uint8_t h1 = s.nb[j].hint[0], h2 = s.nb[j].hint[1];
    int pred = orientation_class(h1 == 0 ? 0 : (h1 == 1 ? 1 : 2), h2 == 0 ? 0 : (h2 == 1 ? 2 : 1));
    if (pred == 0) {
      const std::array<std::array<double, 3>, 3> pos = {center2(d.box1), center2(d.box2), center2(cx.cell(x).box)};
      pred = predict_orientation(cx, pos, {x, x}, s.c);
    }
    s.new_tri[j] = code_orientation(io, models.orientation, OrientKind::kNew, pred, event_class, s.new_tri[j]);
  }
}

}  // namespace detail

/// Codes the connectivity of a split of `c` into two non-empty children (docs/FORMAT.md §5.3),
/// in the order of the phases above: corners (nothing coded), the edge c1c2, directions
/// (nothing coded), the ring walk, the images, the new triangles. `axis` is the cut axis, or
/// -1 for a virtual split of a unit cell. `d` holds the truth on the encoder side and receives
/// the decisions on the decoder side (sized by the caller).
template <typename IO>
void code_connectivity(IO& io, SplitModels& models, Complex& cx, NodeId c, int axis, SplitDecisions& d,
                       ConnectivityScratch& scratch) {
  const Node& p = cx.node(c);
  detail::Star s{c,
                 p.nbrs.size(),
                 p.tris.size(),
                 p.nbrs.data(),
                 p.tris.data(),
                 d.nbr_state.data(),
                 d.new_tri.data(),
                 d.child1.data(),
                 d.child2.data(),
                 detail::scratch_of(scratch.nb, p.nbrs.size()),
                 detail::scratch_of(scratch.tri_nb, p.tris.size())};
  std::fill_n(s.nb, s.k, ConnectivityScratch::Neighbour{});
  if (!detail::find_corners(cx, s, scratch)) {
    io.fail("a triangle corner that is not a neighbour");
    return;
  }
  io.category(CostPart::kConnectivity);
  d.e12 = io.bit(models.connectivity.e12[e12_context(s.k, d.n1 + d.n2)], d.e12);
  const size_t first = detail::code_directions(cx, s, axis);
  const RingState ring = detail::walk_ring(io, models.connectivity, s, d.e12, first, scratch);
  const int event_class = orientation_event_class(d.n1 + d.n2, ring.wings);
  // On a failure the new triangles are still read, as they always were: a decoder stops at the
  // error after the event, and the bytes it reads must not change.
  if (!detail::code_images(io, models, cx, s, axis, d, ring.wings, event_class))
    io.fail("a triangle loses both its images");
  detail::code_new_triangles(io, models, cx, s, d, ring.wings, event_class);
}

}  // namespace salient::codec
