// The tree of the vertices no face uses (docs/FORMAT.md §3.2): coded after the surface, so that
// no coarse level of the surface mixes their positions or values into its cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>

#include "bitstream/header.h"
#include "codec/kd_encoder.h"
#include "codec_checks.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/samples.h"

namespace salient {
namespace {

constexpr double kSurfaceBlue = 200;
constexpr size_t kLoose = 300;
constexpr double kSlack = 1;

/// The painted sample in one colour, (0, 0, 200), plus kLoose red vertices that no face uses,
/// scattered over its bounding box (a few on surface vertices' own positions): what
/// colored_airplane.ply is like.
Mesh surface_with_loose_vertices() {
  Mesh m = make_sample(SampleKind::kPainted, 2000);
  const size_t surface = m.vertex_count();
  std::array<double, 3> lo = m.positions[0], hi = m.positions[0];
  for (const Position& p : m.positions)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (size_t i = 0; i < kLoose; ++i) {
    Position p;
    for (int a = 0; a < 3; ++a) p[a] = lo[a] + unit(rng) * (hi[a] - lo[a]);
    if (i % 50 == 0) p = m.positions[i];  // the same grid point as a surface vertex
    m.positions.push_back(p);
  }
  for (VertexAttribute& a : m.attributes) {
    const double surface_value = a.name == "blue" ? kSurfaceBlue : 0;
    const double loose_value = a.name == "red" ? 255 : 0;
    a.values.assign(surface, surface_value);
    a.values.resize(surface + kLoose, loose_value);
  }
  return m;
}

StreamParams params_of(SplitMode split) {
  StreamParams p;
  p.split = split;
  p.order = default_order(split);
  return p;
}

/// (grid point, red, green, blue) of every vertex, sorted: the mesh's content, in any order.
using Content = std::vector<std::tuple<testing::GridPoint, double, double, double>>;
Content content(const Mesh& m, const testing::Grid& g) {
  const std::vector<testing::GridPoint> points = testing::grid_points(m, g);
  const VertexAttribute* r = m.find_attribute("red");
  const VertexAttribute* gr = m.find_attribute("green");
  const VertexAttribute* b = m.find_attribute("blue");
  Content c;
  for (size_t v = 0; v < m.vertex_count(); ++v) c.emplace_back(points[v], r->values[v], gr->values[v], b->values[v]);
  std::sort(c.begin(), c.end());
  return c;
}

class IsolatedTree : public ::testing::TestWithParam<SplitMode> {};

TEST_P(IsolatedTree, TheWholeStreamGivesBackEveryVertexAndItsColour) {
  const Mesh input = surface_with_loose_vertices();
  Expected<EncodeResult> enc = encode(input, params_of(GetParam()));
  ASSERT_TRUE(enc) << enc.status().to_string();
  Expected<DecodeResult> dec = decode(enc->bytes);
  ASSERT_TRUE(dec) << dec.status().to_string();
  EXPECT_EQ(dec->header.isolated_count, kLoose);
  testing::expect_decodes_to(input, *dec);
  const testing::Grid g = testing::grid_of(dec->header);
  EXPECT_EQ(content(dec->mesh, g), content(input, g));
}

TEST_P(IsolatedTree, NoLevelOfTheSurfaceMixesInTheLooseVertices) {
  const Mesh input = surface_with_loose_vertices();
  const size_t surface = input.vertex_count() - kLoose;
  Expected<EncodeResult> enc = encode(input, params_of(GetParam()));
  ASSERT_TRUE(enc) << enc.status().to_string();
  const Expected<StreamHeader> h = read_header(enc->bytes);
  ASSERT_TRUE(h);
  size_t coarse_levels = 0, with_loose = 0;
  for (size_t len = h->header_bytes + 8; len < enc->bytes.size(); len += enc->bytes.size() / 40) {
    DecodeOptions opt;
    opt.max_bytes = len;
    Expected<DecodeResult> dec = decode(enc->bytes, opt);
    ASSERT_TRUE(dec) << dec.status().to_string();
    const Mesh& m = dec->mesh;
    const size_t shown = std::min(m.vertex_count(), surface);
    // The surface's nodes come first (its tree is coded first), each in the surface's colour
    // within the coarse means' slack (--mean-slack 3: one unit, docs/FORMAT.md §5.6.1). One loose
    // red vertex in a cell of 60 would make its red 4.
    for (size_t v = 0; v < shown; ++v) {
      ASSERT_LE(m.find_attribute("red")->values[v], kSlack) << "prefix " << len << ", vertex " << v;
      ASSERT_NEAR(m.find_attribute("blue")->values[v], kSurfaceBlue, kSlack) << "prefix " << len << ", vertex " << v;
    }
    for (const Triangle& t : m.triangles)
      for (uint32_t v : t) ASSERT_LT(v, surface) << "a face of prefix " << len << " uses a loose vertex";
    if (m.vertex_count() > 1 && m.vertex_count() < surface) ++coarse_levels;
    if (m.vertex_count() > surface) {
      // The loose vertices come once the surface is whole.
      ++with_loose;
      EXPECT_EQ(m.triangles.size(), input.triangles.size()) << "prefix " << len;
    }
  }
  // Both kinds of level were seen: the checks above did not pass on nothing.
  EXPECT_GE(coarse_levels, 5u);
  EXPECT_GE(with_loose, 1u);
}

TEST_P(IsolatedTree, EveryPrefixIsTheEncodersOwnLevel) {
  testing::expect_prefixes_valid(surface_with_loose_vertices(), params_of(GetParam()), 997);
}

// The level right after the surface's last event already holds the isolated root (FORMAT
// §3.2), whether an event limit or the bytes end the decode, and it is the encoder's level.
TEST_P(IsolatedTree, TheLooseRootComesRightAfterTheSurfacesLastEvent) {
  const Mesh input = surface_with_loose_vertices();
  const size_t surface = input.vertex_count() - kLoose;
  const StreamParams params = params_of(GetParam());
  codec::KdEncoder kd;
  ASSERT_TRUE(kd.prepare(input, params));
  entropy::RangeEncoder sink;
  uint64_t events = 0;
  while (kd.complex().node_count() <= surface && kd.run(sink, 1) == 1) ++events;
  ASSERT_EQ(kd.complex().node_count(), surface + 1) << "after " << events << " events";
  Expected<EncodeResult> enc = encode(input, params);
  ASSERT_TRUE(enc);
  DecodeOptions opt;
  opt.max_events = events;
  Expected<DecodeResult> dec = decode(enc->bytes, opt);
  ASSERT_TRUE(dec) << dec.status().to_string();
  EXPECT_EQ(dec->mesh.vertex_count(), surface + 1);
  EXPECT_EQ(dec->mesh.triangles.size(), input.triangles.size());
  testing::expect_matches_reconstruction(input, params, {}, dec->mesh, events);
}

INSTANTIATE_TEST_SUITE_P(BothSplits, IsolatedTree, ::testing::Values(SplitMode::kMiddle, SplitMode::kData),
                         [](const auto& info) { return std::string(split_mode_name(info.param)); });

TEST(IsolatedTreeCount, OnlyAMeshWithFacesSetsVerticesApart) {
  Mesh cloud = surface_with_loose_vertices();
  cloud.triangles.clear();  // a point cloud: every vertex is in the one tree
  Expected<EncodeResult> enc = encode(cloud, StreamParams{});
  ASSERT_TRUE(enc);
  EXPECT_EQ(read_header(enc->bytes)->isolated_count, 0u);
  Mesh full = make_sample(SampleKind::kPainted, 2000);  // every vertex on a face
  enc = encode(full, StreamParams{});
  ASSERT_TRUE(enc);
  EXPECT_EQ(read_header(enc->bytes)->isolated_count, 0u);
}

/// The stream of `input` with its header replaced by `edit` applied to it.
std::vector<uint8_t> with_header(const Mesh& input, void (*edit)(StreamHeader&)) {
  Expected<EncodeResult> enc = encode(input, StreamParams{});
  EXPECT_TRUE(enc);
  Expected<StreamHeader> h = read_header(enc->bytes);
  EXPECT_TRUE(h && h->isolated_count > 0);
  if (!h || h->isolated_count == 0) return {};
  std::vector<uint8_t> payload(enc->bytes.begin() + h->header_bytes, enc->bytes.end());
  edit(*h);
  std::vector<uint8_t> bytes = bitstream::write_header(*h);
  bytes.insert(bytes.end(), payload.begin(), payload.end());
  return bytes;
}

TEST(IsolatedTreeHostile, ImpossibleHeadersAreCorruptData) {
  const Mesh input = surface_with_loose_vertices();
  for (auto edit :
       {+[](StreamHeader& h) { h.isolated_count = h.vertex_count; }, +[](StreamHeader& h) { h.triangle_count = 0; },
        +[](StreamHeader& h) { h.properties[0].isolated_sum[0] = 256 * h.isolated_count; },
        +[](StreamHeader& h) { h.properties[0].root_sum[0] = 256 * (h.vertex_count - h.isolated_count); }}) {
    Expected<DecodeResult> dec = decode(with_header(input, edit));
    ASSERT_FALSE(dec);
    EXPECT_EQ(dec.status().code(), StatusCode::kCorruptData) << dec.status().to_string();
  }
}

TEST(IsolatedTreeHostile, CorruptedPayloadsNeverCrash) {
  Expected<EncodeResult> enc = encode(surface_with_loose_vertices(), StreamParams{});
  ASSERT_TRUE(enc);
  const Expected<StreamHeader> h = read_header(enc->bytes);
  ASSERT_TRUE(h);
  std::mt19937 rng(13);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<uint8_t> bad = enc->bytes;
    // Flips in the last fifth of the payload, where the isolated tree is.
    const size_t from = h->header_bytes + (bad.size() - h->header_bytes) * 4 / 5;
    bad[from + rng() % (bad.size() - from)] ^= static_cast<uint8_t>(1 + rng() % 255);
    Expected<DecodeResult> r = decode(bad);
    if (r) {
      EXPECT_TRUE(validate(r->mesh));
      EXPECT_LE(r->mesh.positions.size(), h->vertex_count);
    } else {
      EXPECT_EQ(r.status().code(), StatusCode::kCorruptData) << r.status().to_string();
    }
  }
}

}  // namespace
}  // namespace salient
