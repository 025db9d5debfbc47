// Outline points (docs/FORMAT.md §5.8): after every event, a node of two or more vertices (not a
// unit cell) holds an outline point exactly when some of its vertices lie on the input's outline,
// and the point's interval holds their mean; streams with them stay lossless and decode a byte
// at a time as they do whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "codec/kd_encoder.h"
#include "codec/placement.h"
#include "codec_checks.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/samples.h"
#include "test_meshes.h"

namespace salient {
namespace {

/// The input's vertices on an edge of one face, found here from its triangles.
std::vector<uint8_t> outline_vertices(const Mesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> faces;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++faces[std::minmax(t[k], t[(k + 1) % 3])];
  std::vector<uint8_t> on(m.positions.size(), 0);
  for (const auto& [edge, count] : faces)
    if (count == 1) on[edge.first] = on[edge.second] = 1;
  return on;
}

void expect_points_hold(const Mesh& mesh, const StreamParams& params) {
  codec::KdEncoder kd;
  ASSERT_TRUE(kd.prepare(mesh, params));
  ASSERT_GT(kd.header().params.outline_bits, 0);
  const auto q = testing::input_grid(mesh, kd.header());
  const std::vector<uint8_t> on = outline_vertices(mesh);
  entropy::RangeEncoder sink;
  size_t narrowed = 0;
  while (kd.run(sink, 1) == 1) {
    const complex::Complex& cx = kd.complex();
    std::vector<std::array<double, 3>> sum(cx.node_count(), {0, 0, 0});
    std::vector<uint32_t> count(cx.node_count(), 0);
    for (size_t v = 0; v < q.size(); ++v) {
      if (!on[v]) continue;
      const complex::NodeId node = kd.vertex_node(static_cast<uint32_t>(v));
      ++count[node.value];
      for (int a = 0; a < 3; ++a) sum[node.value][a] += static_cast<double>(2 * q[v][a] + 1);
    }
    for (size_t i = 0; i < cx.node_count(); ++i) {
      const auto id = complex::NodeId(static_cast<uint32_t>(i));
      const complex::Cell& cell = cx.cell(id);
      const complex::CentroidBox* b = cx.outline_points().find(id);
      if (cell.count < 2 || cell.box.is_unit()) continue;
      ASSERT_EQ(b != nullptr, count[i] > 0) << "node " << i << " of " << cell.count << " vertices, " << count[i]
                                            << " on the outline";
      if (b == nullptr) continue;
      for (int a = 0; a < 3; ++a) {
        const double mean = sum[i][a] * codec::kPlacementScale / count[i];
        EXPECT_LE(static_cast<double>(b->lo[a]), mean) << "node " << i << " axis " << a;
        EXPECT_GE(static_cast<double>(b->hi[a]), mean) << "node " << i << " axis " << a;
        narrowed += b->hi[a] - b->lo[a] < 2 * int64_t{cell.box.size(a)} * codec::kPlacementScale / 2;
      }
    }
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(narrowed, 0u) << "no outline point was coded";
}

TEST(OutlinePoints, IntervalsHoldTheMeanOfTheOutlineVertices) {
  expect_points_hold(testing::grid_mesh(24, 20), testing::bits_params(10));
}

// One bit a slot, on a grid of 2^26 points a side.
TEST(OutlinePoints, IntervalsHoldWithOneBitAndWideBoxes) {
  StreamParams p = testing::bits_params(26);
  p.outline_bits = 1;
  expect_points_hold(testing::grid_mesh(16, 16), p);
}

TEST(OutlinePoints, OnlyWhereTheInputHasAnOutline) {
  // A closed surface has no outline, and its header no outline_bits (§2).
  codec::KdEncoder kd;
  ASSERT_TRUE(kd.prepare(make_sample(SampleKind::kPainted, 300), testing::bits_params(10)));
  EXPECT_EQ(kd.header().params.outline_bits, 0);
  EXPECT_FALSE(kd.complex().outline_points().enabled());
  StreamParams none = testing::bits_params(10);
  none.outline_bits = 0;
  ASSERT_TRUE(kd.prepare(testing::grid_mesh(10, 10), none));
  EXPECT_FALSE(kd.complex().outline_points().enabled());
}

TEST(OutlinePoints, LosslessPrefixesAndByteAtATime) {
  const Mesh mesh = testing::grid_mesh(20, 18);
  for (int bits : {1, 3, 8}) {
    StreamParams p = testing::bits_params(12);
    p.outline_bits = bits;
    SCOPED_TRACE(bits);
    testing::expect_lossless(mesh, p);
    testing::expect_prefixes_valid(mesh, p, 29);
    Expected<EncodeResult> enc = encode(mesh, p);
    ASSERT_TRUE(enc) << enc.status().to_string();
    Expected<StreamHeader> h = read_header(enc->bytes);
    ASSERT_TRUE(h) << h.status().to_string();
    EXPECT_EQ(h->params.outline_bits, bits);
    Expected<DecodeResult> whole = decode(enc->bytes);
    ASSERT_TRUE(whole) << whole.status().to_string();
    ProgressiveDecoder dec;
    for (size_t pos = 0; pos < enc->bytes.size(); ++pos)
      ASSERT_TRUE(dec.feed(std::span(enc->bytes).subspan(pos, 1))) << "at byte " << pos;
    ASSERT_TRUE(dec.complete());
    EXPECT_EQ(dec.current_mesh().positions, whole->mesh.positions);
  }
  StreamParams bad = testing::bits_params(12);
  bad.outline_bits = 9;
  EXPECT_FALSE(bad.validate());
}

TEST(OutlinePoints, AHeaderWithTooManyBitsIsCorrupt) {
  // Middle cuts, largest first, T = 16: magic, version, position_bits, split, order, T, K,
  // placement, outline, then outline_bits at byte 13 (FORMAT §2).
  Expected<EncodeResult> enc = encode(testing::grid_mesh(12, 12), testing::bits_params(10));
  ASSERT_TRUE(enc) << enc.status().to_string();
  std::vector<uint8_t> bad = enc->bytes;
  ASSERT_NE(bad[12], 0) << "no outline";
  ASSERT_EQ(bad[13], StreamParams{}.outline_bits);
  bad[13] = 9;
  EXPECT_EQ(decode(bad).status().code(), StatusCode::kCorruptData);
}

}  // namespace
}  // namespace salient
