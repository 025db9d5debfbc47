// The context derivations of the connectivity and orientation symbols (codec/split_models.h,
// docs/FORMAT.md §5.3–5.4). A collision of two contexts or a derivation that ignores a feature
// would not break a round trip, only the rate, so they are checked here directly (an index past
// its model array would be caught here before it corrupts memory).
#include <gtest/gtest.h>

#include <cstdint>
#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "codec/connectivity_coder.h"
#include "codec/split_models.h"
#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"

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

// Over every ring state: each context `context` gives lies in [0, limit), and there are as many
// distinct contexts as distinct feature tuples `features` gives (no two tuples share one).
template <typename Context, typename Features>
void expect_one_context_per_tuple(Context context, Features features, int limit) {
  std::set<int> contexts;
  std::set<std::vector<int>> tuples;
  for (const RingState& r : all_ring_states()) {
    const int c = context(r);
    ASSERT_GE(c, 0);
    ASSERT_LT(c, limit);
    contexts.insert(c);
    tuples.insert(features(r));
  }
  EXPECT_EQ(contexts.size(), tuples.size());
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

TEST(RingContexts, CoarseBothContextStaysInRangeAndIgnoresOnlyWhatItDrops) {
  expect_one_context_per_tuple(
      nbr_both_coarse_context,
      [](const RingState& r) { return std::vector<int>{r.e12, r.wings, static_cast<int>(r.edge_tris), r.dir, r.seen}; },
      kNbrBothCoarse);
  RingState r;
  r.wings = 7;
  r.edge_tris = 9;
  RingState capped = r;
  capped.wings = 2;
  capped.edge_tris = 3;
  EXPECT_EQ(nbr_both_coarse_context(r), nbr_both_coarse_context(capped));
  EXPECT_EQ(nbr_both_root_context(r), nbr_both_root_context(capped));
  expect_one_context_per_tuple(
      nbr_both_root_context,
      [](const RingState& x) { return std::vector<int>{x.e12, static_cast<int>(x.edge_tris), x.dir}; }, kNbrBothRoot);
}

TEST(RingContexts, BothContextsAreDistinct) {
  // Two feature tuples in one context would pool statistics the formula means to keep apart.
  expect_one_context_per_tuple(
      nbr_both_context,
      [](const RingState& r) {
        return std::vector<int>{r.e12, r.wings, static_cast<int>(r.remaining), ring_successor(r), ring_relative(r),
                                static_cast<int>(r.edge_tris), r.seen};
      },
      kNbrBoth);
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
  expect_one_context_per_tuple(
      nbr_side_context,
      [](const RingState& r) { return std::vector<int>{r.predecessor, r.path_side, r.wings, r.sdir}; }, kNbrSide);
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


// Minimal symbol ports with the two calls code_with_parent needs beyond bit() (geometry_coder.h).
struct ParentEnc {
  entropy::RangeEncoder& enc;
  int bit(BitModel& m, int value) {
    enc.encode(value, m);
    return value;
  }
  int bit_p(uint32_t p0, int value) {
    enc.encode_p(value, p0);
    return value;
  }
  void adapt(BitModel& m, const BitModel& start, int bit) {
    m = start;
    m.update(bit);
  }
};
struct ParentDec {
  entropy::RangeDecoder& dec;
  int bit(BitModel& m, int) { return dec.decode(m); }
  int bit_p(uint32_t p0, int) { return dec.decode_p(p0); }
  void adapt(BitModel& m, const BitModel& start, int bit) { dec.update(m, start, bit); }
};

bool same_state(const BitModel& a, const BitModel& b) {
  return a.p0 == b.p0 && a.fast == b.fast && a.slow == b.slow && a.count == b.count && a.uses == b.uses;
}

TEST(ParentInitialisation, FirstUseStartsFromTheCoarseModelThenLeavesIt) {
  // A coarse model trained to a skew; a fresh detailed model coded once must end as if it had
  // started from the coarse estimates; after kParentUses bits the coarse model is left alone.
  BitModel coarse;
  for (int i = 0; i < 40; ++i) coarse.update(i % 8 == 0);
  coarse.uses = 1;  // initialised: the root does not apply
  BitModel root;
  for (int i = 0; i < 40; ++i) root.update(i % 2 == 0);
  const BitModel trained = coarse, root_trained = root;
  entropy::RangeEncoder enc;
  ParentEnc io{enc};
  BitModel fine;
  ASSERT_EQ(detail::code_with_parent(io, fine, coarse, root, 0), 0);
  BitModel expect_fine = fine;
  expect_fine.p0 = trained.p0;
  expect_fine.fast = trained.fast;
  expect_fine.slow = trained.slow;
  expect_fine.count = 0;
  expect_fine.uses = 0;
  expect_fine.update(0);
  EXPECT_EQ(fine.p0, expect_fine.p0);
  EXPECT_EQ(fine.fast, expect_fine.fast);
  EXPECT_EQ(fine.slow, expect_fine.slow);
  EXPECT_EQ(fine.count, 1);
  EXPECT_EQ(fine.uses, 1);
  BitModel expect_coarse = trained;
  expect_coarse.update(0);
  EXPECT_EQ(coarse.p0, expect_coarse.p0);
  BitModel expect_root = root_trained;
  expect_root.update(0);
  EXPECT_EQ(root.p0, expect_root.p0);
  EXPECT_EQ(coarse.uses, 1);
  for (int i = 1; i < kParentUses; ++i) (void)detail::code_with_parent(io, fine, coarse, root, 1);
  EXPECT_EQ(fine.uses, kParentUses);
  const BitModel settled = coarse, root_settled = root;
  const BitModel before = fine;
  (void)detail::code_with_parent(io, fine, coarse, root, 1);
  EXPECT_EQ(coarse.p0, settled.p0);
  EXPECT_EQ(coarse.count, settled.count);
  EXPECT_EQ(root.p0, root_settled.p0);
  EXPECT_EQ(root.count, root_settled.count);
  BitModel plain = before;
  plain.update(1);
  EXPECT_EQ(fine.p0, plain.p0);
  EXPECT_EQ(fine.uses, kParentUses);
}

TEST(ParentInitialisation, AFreshCoarseModelStartsFromTheRoot) {
  BitModel root;
  for (int i = 0; i < 30; ++i) root.update(1);
  const BitModel root_trained = root;
  BitModel fine, coarse;
  entropy::RangeEncoder enc;
  ParentEnc io{enc};
  (void)detail::code_with_parent(io, fine, coarse, root, 1);
  // Both fresh models started from the root's estimates, then adapted once.
  BitModel expect = root_trained;
  expect.count = 0;
  expect.update(1);
  EXPECT_EQ(coarse.p0, expect.p0);
  EXPECT_EQ(coarse.slow, expect.slow);
  EXPECT_EQ(fine.p0, expect.p0);
  EXPECT_EQ(coarse.uses, 1);
  EXPECT_EQ(fine.uses, 1);
  EXPECT_LT(fine.p0, entropy::kProbOne / 4);  // far from the 1/2 it would have started at
}

TEST(ParentInitialisation, EncoderAndDecoderAgreeAndRollBack) {
  // Many fine contexts sharing few coarse ones, from young to settled: the decoder reads back
  // every bit and ends with the encoder's model states; a rolled-back run leaves every model as
  // it was, so that a transactional retry sees the same states.
  constexpr int kFine = 300, kCoarse = 7, kRoot = 2;
  std::mt19937 rng(11);
  std::vector<std::pair<int, int>> script;  // (fine context, bit)
  for (int i = 0; i < 30000; ++i) {
    const int f = static_cast<int>(rng() % (1 + i / 100 % kFine));
    script.push_back({f, static_cast<int>(rng() % 100) < 10 + 8 * (f % 10)});
  }
  std::vector<BitModel> ef(kFine), ec(kCoarse), er(kRoot), df(kFine), dc(kCoarse), dr(kRoot);
  entropy::RangeEncoder enc;
  ParentEnc eio{enc};
  for (const auto& [f, b] : script)
    ASSERT_EQ(detail::code_with_parent(eio, ef[f], ec[f % kCoarse], er[f % kRoot], b), b);
  const std::vector<uint8_t> bytes = enc.finish();
  int young = 0;
  for (const BitModel& m : ef) young += m.uses < kParentUses;
  EXPECT_GT(young, 0);
  EXPECT_LT(young, kFine);

  entropy::RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  entropy::ModelUndoLog log;
  ParentDec dio{dec};
  for (size_t i = 0; i < script.size(); ++i) {
    const auto [f, b] = script[i];
    if (i == script.size() / 2) {
      // A trial run of the rest, rolled back: the models must come out as they went in.
      const std::vector<BitModel> keep_f = df, keep_c = dc, keep_r = dr;
      const auto checkpoint = dec.save();
      dec.set_undo_log(&log);
      for (size_t j = i; j < script.size(); ++j) {
        const auto [g, c] = script[j];
        (void)detail::code_with_parent(dio, df[g], dc[g % kCoarse], dr[g % kRoot], c);
      }
      log.rollback();
      dec.set_undo_log(nullptr);
      dec.restore(checkpoint);
      for (int g = 0; g < kFine; ++g) ASSERT_TRUE(same_state(df[g], keep_f[g])) << g;
      for (int g = 0; g < kCoarse; ++g) ASSERT_TRUE(same_state(dc[g], keep_c[g])) << g;
      for (int g = 0; g < kRoot; ++g) ASSERT_TRUE(same_state(dr[g], keep_r[g])) << g;
    }
    ASSERT_EQ(detail::code_with_parent(dio, df[f], dc[f % kCoarse], dr[f % kRoot], 0), b) << i;
  }
  for (int g = 0; g < kFine; ++g) EXPECT_TRUE(same_state(df[g], ef[g])) << g;
  for (int g = 0; g < kCoarse; ++g) EXPECT_TRUE(same_state(dc[g], ec[g])) << g;
  for (int g = 0; g < kRoot; ++g) EXPECT_TRUE(same_state(dr[g], er[g])) << g;
}

}  // namespace
}  // namespace salient::codec
