// Coded centroids (docs/FORMAT.md §5.7): the interval of every node, and of every centroid group
// (§5.7.1), holds the true centroid of its input vertices, a freshly coded one is one slot wide,
// and streams with centroids stay lossless and prefix-consistent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "codec/centroid.h"
#include "codec_checks.h"
#include "salient/samples.h"
#include "test_meshes.h"

namespace salient {
namespace {

StreamParams centroid_params(uint32_t threshold, int bits, SplitMode split = SplitMode::kMiddle) {
  StreamParams p;
  p.position_bits = 12;
  p.split = split;
  p.centroid_threshold = threshold;
  p.centroid_bits = bits;
  return p;
}

/// After every event: each node's interval holds the mean of its input vertices' 2q + 1 (times
/// 256, §6.1), and a child just coded (count >= T, not a unit box) is within one slot.
void expect_centroids_hold(const Mesh& mesh, const StreamParams& params) {
  codec::KdEncoder kd;
  ASSERT_TRUE(kd.prepare(mesh, params));
  const auto q = testing::input_grid(mesh, kd.header());
  entropy::RangeEncoder sink;
  std::vector<uint32_t> counts;
  size_t coded = 0, max_groups = 0;
  while (kd.run(sink, 1) == 1) {
    const complex::Complex& cx = kd.complex();
    ASSERT_TRUE(cx.has_centroids());
    std::vector<std::array<double, 3>> sum(cx.node_count(), {0, 0, 0});
    for (size_t v = 0; v < q.size(); ++v) {
      const complex::NodeId node = kd.vertex_node(static_cast<uint32_t>(v));
      const complex::Box& box = cx.cell(node).box;
      for (int a = 0; a < 3; ++a) {
        ASSERT_GE(q[v][a], box.lo[a]);  // the vertex is in its node's cell
        ASSERT_LT(q[v][a], box.hi[a]);
        sum[node.value][a] += static_cast<double>(2 * q[v][a] + 1);
      }
    }
    const bool split = cx.node_count() > counts.size();
    for (size_t i = 0; i < cx.node_count(); ++i) {
      const auto id = complex::NodeId(static_cast<uint32_t>(i));
      const complex::Cell& cell = cx.cell(id);
      const complex::CentroidBox& b = cx.centroid(id);
      // Fresh children of this event: the new node, and the one whose count changed.
      const bool fresh = split && (i + 1 == cx.node_count() || (i < counts.size() && counts[i] != cell.count));
      for (int a = 0; a < 3; ++a) {
        const double centroid = sum[i][a] * codec::kPlacementScale / cell.count;
        EXPECT_LE(static_cast<double>(b.lo[a]), centroid) << "node " << i << " axis " << a;
        EXPECT_GE(static_cast<double>(b.hi[a]), centroid) << "node " << i << " axis " << a;
        if (fresh && cell.count >= params.centroid_threshold && !cell.box.is_unit()) {
          const int64_t slot = (2 * int64_t{cell.box.size(a)} * codec::kPlacementScale) >> params.centroid_bits;
          EXPECT_LE(b.hi[a] - b.lo[a], slot) << "node " << i << " axis " << a;
          ++coded;
        }
      }
    }
    // Each centroid group's interval (§5.7.1) holds the mean of its nodes' vertices, and their
    // counts add up to the group's.
    std::vector<std::array<double, 3>> group_sum(cx.group_count(), {0, 0, 0});
    std::vector<uint64_t> group_count(cx.group_count(), 0);
    for (size_t i = 0; i < cx.node_count(); ++i) {
      const uint32_t g = cx.group_of(complex::NodeId(static_cast<uint32_t>(i)));
      if (g == 0) continue;
      group_count[g - 1] += cx.cells()[i].count;
      for (int a = 0; a < 3; ++a) group_sum[g - 1][a] += sum[i][a];
    }
    for (uint32_t g = 1; g <= cx.group_count(); ++g) {
      ASSERT_EQ(group_count[g - 1], cx.group_vertices(g)) << "group " << g;
      const complex::CentroidBox& interval = cx.group_interval(g);
      for (int a = 0; a < 3; ++a) {
        const double centroid = group_sum[g - 1][a] * codec::kPlacementScale / cx.group_vertices(g);
        EXPECT_LE(static_cast<double>(interval.lo[a]), centroid) << "group " << g << " axis " << a;
        EXPECT_GE(static_cast<double>(interval.hi[a]), centroid) << "group " << g << " axis " << a;
      }
    }
    max_groups = std::max(max_groups, cx.group_count());
    if (::testing::Test::HasFailure()) return;
    counts.resize(cx.node_count());
    for (size_t i = 0; i < cx.node_count(); ++i) counts[i] = cx.cell(complex::NodeId(static_cast<uint32_t>(i))).count;
  }
  EXPECT_GT(coded, 0u) << "no centroid was coded";
  EXPECT_GT(max_groups, 0u) << "no centroid group was made";
}

TEST(Centroid, IntervalsHoldTheInputCentroidsMiddleCuts) {
  expect_centroids_hold(make_sample(SampleKind::kPainted, 400), centroid_params(4, 3));
}

TEST(Centroid, IntervalsHoldTheInputCentroidsDataCutsOneBit) {
  expect_centroids_hold(make_sample(SampleKind::kPainted, 400), centroid_params(2, 1, SplitMode::kData));
}

// 28 bits per coordinate: the root spans more than 2^23 grid points, too many for the packed
// 32-bit offsets, and the intervals are kept whole (complex.h).
TEST(Centroid, IntervalsHoldWithWideBoxes) {
  StreamParams p = centroid_params(4, 3);
  p.position_bits = 28;
  expect_centroids_hold(make_sample(SampleKind::kPainted, 400), p);
}

// Three bits per coordinate: many vertices share a grid point, cells are tiny (codec_test's
// LowPrecisionMergesManyPointsIntoOneCell found a decoder failure here).
TEST(Centroid, IntervalsHoldAtLowPrecision) {
  StreamParams p = centroid_params(16, 3);
  p.position_bits = 3;
  expect_centroids_hold(testing::sphere_mesh(4), p);
}

TEST(Centroid, LosslessAndPrefixesMatchTheEncoder) {
  const Mesh mesh = make_sample(SampleKind::kPainted, 300);
  for (const StreamParams& p : {centroid_params(2, 3), centroid_params(16, 5, SplitMode::kData)}) {
    testing::expect_lossless(mesh, p);
    testing::expect_prefixes_valid(mesh, p, 37);
  }
}

TEST(Centroid, FieldsRoundTripThroughTheHeader) {
  Expected<EncodeResult> enc = encode(make_sample(SampleKind::kPainted, 100), centroid_params(7, 2));
  ASSERT_TRUE(enc) << enc.status().to_string();
  Expected<StreamHeader> h = read_header(enc->bytes);
  ASSERT_TRUE(h) << h.status().to_string();
  EXPECT_EQ(h->params.centroid_threshold, 7u);
  EXPECT_EQ(h->params.centroid_bits, 2);
  EXPECT_FALSE(centroid_params(1, 3).validate());
  EXPECT_FALSE(centroid_params(4, 9).validate());
}

}  // namespace
}  // namespace salient

namespace salient {
namespace {

// Transactional events (FORMAT §4) with centroids: a stream fed a byte at a time decodes as
// the whole stream does.
TEST(Centroid, ByteAtATimeMatchesWholeDecode) {
  for (const StreamParams& p : {centroid_params(0, 3), centroid_params(16, 3), centroid_params(2, 3)}) {
    SCOPED_TRACE(p.centroid_threshold);
    Expected<EncodeResult> enc = encode(make_sample(SampleKind::kPainted, 400), p);
    ASSERT_TRUE(enc);
    Expected<DecodeResult> whole = decode(enc->bytes);
    ASSERT_TRUE(whole) << whole.status().to_string();
    ProgressiveDecoder dec;
    for (size_t pos = 0; pos < enc->bytes.size(); ++pos) {
      const Status fed = dec.feed(std::span(enc->bytes).subspan(pos, 1));
      ASSERT_TRUE(fed) << "at byte " << pos << ": " << fed.to_string();
    }
    ASSERT_TRUE(dec.complete());
    EXPECT_EQ(dec.current_mesh().positions, whole->mesh.positions);
  }
}

}  // namespace
}  // namespace salient
