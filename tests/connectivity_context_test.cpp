// The context derivations of the connectivity and orientation symbols (codec/split_models.h,
// docs/FORMAT.md §5.3–5.4). A collision of two contexts or a derivation that ignores a feature
// would not break a round trip, only the rate, so they are checked here directly (an index past
// its model array would be caught here before it corrupts memory).
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <vector>

#include "codec/split_models.h"

namespace salient::codec {
namespace {

TEST(RingDirection, BucketsTheSquaredCosineAtItsEdges) {
  const double dist2 = 100000.0;
  // The edges 0.0003, 0.002, 0.01, 0.05 of cos² = along² / dist², each one inclusive.
  EXPECT_EQ(ring_direction(0.0, dist2, false), 1);
  EXPECT_EQ(ring_direction(29.9, dist2, false), 1);
  EXPECT_EQ(ring_direction(30.0, dist2, false), 2);
  EXPECT_EQ(ring_direction(199.9, dist2, false), 2);
  EXPECT_EQ(ring_direction(200.0, dist2, false), 3);
  EXPECT_EQ(ring_direction(1000.0, dist2, false), 4);
  EXPECT_EQ(ring_direction(4999.9, dist2, false), 4);
  EXPECT_EQ(ring_direction(5000.0, dist2, false), 5);
  EXPECT_EQ(ring_direction(dist2, dist2, false), 5);
  // A neighbour straddling the cut counts as at most 2, whatever its angle.
  EXPECT_EQ(ring_direction(dist2, dist2, true), 2);
  EXPECT_EQ(ring_direction(3000.0, dist2, true), 2);
  EXPECT_EQ(ring_direction(0.0, dist2, true), 1);
  // Scale-free: the same angle at any distance (cos² between the edges, where rounding cannot
  // tip the comparison).
  for (double scale : {1e-3, 1.0, 1e9})
    for (int i = 0; i < 100; ++i) {
      const double c2 = (i + 0.5) / 100;
      EXPECT_EQ(ring_direction(c2 * scale, scale, false), ring_direction(c2 * 7, 7, false)) << c2;
    }
}

TEST(RingDirection, SignedDirectionsMirrorAcrossTheCut) {
  for (int dir = 1; dir < kRingDirections; ++dir) {
    const int below = signed_ring_direction(dir, true), above = signed_ring_direction(dir, false);
    EXPECT_LT(below, kRingMiddle);
    EXPECT_GT(above, kRingMiddle);
    EXPECT_GE(below, 0);
    EXPECT_LT(above, kRingSignedDirections);
    // Seen from the child on its own side a neighbour looks the same from either child.
    EXPECT_EQ(toward_child(above, 2), toward_child(below, 1));
    EXPECT_EQ(toward_child(below, 2), toward_child(above, 1));
    EXPECT_GT(toward_child(above, 2), kRingMiddle);
  }
}

/// Every combination of the features a ring context reads, each at every value it can take.
std::vector<RingState> all_ring_states() {
  std::vector<RingState> states;
  for (int e12 = 0; e12 < 2; ++e12)
    for (int wings = 0; wings <= 2; ++wings)
      for (uint32_t remaining = 1; remaining <= 3; ++remaining)
        for (uint8_t seen = 0; seen < 4; ++seen)
          for (uint8_t pred = 0; pred < 4; ++pred)
            for (uint8_t side = 0; side < 3; ++side)
              for (uint32_t tris = 0; tris <= 3; ++tris)
                for (int dir = 0; dir < kRingDirections; ++dir)
                  for (int below = 0; below < (dir == 0 ? 1 : 2); ++below)
                    for (int succ = -1; succ < kRingDirections; ++succ)
                      for (int succ_below = 0; succ_below < (succ <= 0 ? 1 : 2); ++succ_below) {
                        RingState r;
                        r.e12 = e12 != 0;
                        r.wings = wings;
                        r.remaining = remaining;
                        r.seen = seen;
                        r.predecessor = pred;
                        r.path_side = side;
                        r.edge_tris = tris;
                        r.dir = dir;
                        r.sdir = dir == 0 ? kRingMiddle : signed_ring_direction(dir, below != 0);
                        r.has_successor = succ >= 0;
                        r.successor_dir = succ < 0 ? 0 : succ;
                        r.successor_sdir = succ <= 0 ? kRingMiddle : signed_ring_direction(succ, succ_below != 0);
                        states.push_back(r);
                      }
  return states;
}

TEST(RingContexts, StayInsideTheirModelArrays) {
  for (const RingState& r : all_ring_states()) {
    ASSERT_GE(nbr_both_context(r), 0);
    ASSERT_LT(nbr_both_context(r), kNbrBoth);
    ASSERT_GE(nbr_side_context(r), 0);
    ASSERT_LT(nbr_side_context(r), kNbrSide);
  }
  // Beyond the caps the contexts are those of the caps.
  RingState r;
  r.wings = 9;
  r.remaining = 40;
  r.edge_tris = 12;
  RingState capped = r;
  capped.wings = 2;
  capped.remaining = 3;
  capped.edge_tris = 3;
  EXPECT_EQ(nbr_both_context(r), nbr_both_context(capped));
  EXPECT_EQ(nbr_side_context(r), nbr_side_context(capped));
}

TEST(RingContexts, BothContextsAreDistinct) {
  // Two feature tuples in one context would pool statistics the formula means to keep apart.
  std::set<int> contexts;
  std::set<std::vector<int>> tuples;
  for (const RingState& r : all_ring_states()) {
    contexts.insert(nbr_both_context(r));
    tuples.insert({r.e12, r.wings, static_cast<int>(r.remaining), ring_successor(r), ring_relative(r),
                   static_cast<int>(r.edge_tris), r.seen});
  }
  EXPECT_EQ(contexts.size(), tuples.size());
}

TEST(RingContexts, RelativeDirectionFollowsThePathSide) {
  // A neighbour far on the side the walk comes from, and one far across, differ by the path
  // side only through toward_child: swapping the side and mirroring the neighbour is neutral.
  RingState a, b;
  a.dir = b.dir = 5;
  a.path_side = 1;
  a.sdir = signed_ring_direction(5, true);
  b.path_side = 2;
  b.sdir = signed_ring_direction(5, false);
  EXPECT_EQ(ring_relative(a), ring_relative(b));
  b.sdir = signed_ring_direction(5, true);
  EXPECT_NE(ring_relative(a), ring_relative(b));
  // The successor: none, near the plane, on the path side, across.
  RingState s;
  s.path_side = 1;
  EXPECT_EQ(ring_successor(s), 0);
  s.has_successor = true;
  s.successor_dir = 1;
  s.successor_sdir = signed_ring_direction(1, false);
  EXPECT_EQ(ring_successor(s), 1);
  s.successor_dir = 4;
  s.successor_sdir = signed_ring_direction(4, true);
  EXPECT_EQ(ring_successor(s), 2);
  s.successor_sdir = signed_ring_direction(4, false);
  EXPECT_EQ(ring_successor(s), 3);
}

TEST(RingContexts, SideContextsAreDistinct) {
  std::set<int> contexts;
  std::set<std::vector<int>> tuples;
  for (const RingState& r : all_ring_states()) {
    contexts.insert(nbr_side_context(r));
    tuples.insert({r.predecessor, r.path_side, r.wings, r.sdir});
  }
  EXPECT_EQ(contexts.size(), tuples.size());
}

TEST(SplitContexts, SmallContextsAreDistinctAndInRange) {
  std::set<int> e12, new_tri, tri_both, sizes;
  for (size_t k = 0; k <= 5; ++k)
    for (uint32_t n : {2u, 3u, 8u, 9u, 1000u}) e12.insert(e12_context(k, n));
  EXPECT_EQ(e12.size(), 4u * 3u);
  for (int v : e12) EXPECT_LT(v, 12);
  for (uint32_t t = 0; t <= 4; ++t)
    for (int so_far = 0; so_far <= 3; ++so_far)
      for (int wings = 0; wings <= 4; ++wings) new_tri.insert(new_tri_context(t, so_far, wings));
  EXPECT_EQ(new_tri.size(), 4u * 3u * 3u);
  for (int v : new_tri) EXPECT_LT(v, 36);
  // wings 0 and 1 share a context: a new triangle needs at least one state-3 neighbour.
  EXPECT_EQ(new_tri_context(2, 0, 0), new_tri_context(2, 0, 1));
  for (double dm : {0.0, 0.7, 1.2, 2.0, 3.0, 9.0, -9.0})
    for (int wings = 1; wings <= 3; ++wings)
      for (uint32_t n : {2u, 5u, 50u}) tri_both.insert(tri_both_context(dm, wings, n));
  EXPECT_EQ(tri_both.size(), static_cast<size_t>(kAbsBuckets) * 3 * 3);
  for (int v : tri_both) EXPECT_LT(v, kAbsBuckets * 9);
  for (uint32_t n : {2u, 5u, 50u})
    for (int wings = 0; wings <= 5; ++wings) sizes.insert(orientation_event_class(n, wings));
  EXPECT_EQ(sizes.size(), 9u);
}

TEST(OrientationContexts, ClassesTellWhereThePredictionComesFrom) {
  EXPECT_EQ(orientation_class(0, 0), 0);
  EXPECT_EQ(orientation_class(1, 0), 3);
  EXPECT_EQ(orientation_class(0, 1), 3);
  EXPECT_EQ(orientation_class(2, 0), 4);
  EXPECT_EQ(orientation_class(0, 2), 4);
  EXPECT_EQ(orientation_class(1, 1), 5);
  EXPECT_EQ(orientation_class(2, 2), 6);
  EXPECT_EQ(orientation_class(1, 2), 7);
  EXPECT_EQ(orientation_class(2, 1), 8);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const int c = orientation_class(a, b);
      EXPECT_LT(c, kOrientPredictions);
      // A class from hints is never mistaken for a geometric prediction (1, 2).
      EXPECT_EQ(orientation_source(c), c == 0 ? 0 : 2);
    }
  EXPECT_EQ(orientation_source(1), 1);
  EXPECT_EQ(orientation_source(2), 1);
}

}  // namespace
}  // namespace salient::codec
