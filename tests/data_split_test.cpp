// The data-driven cut (paper §3.1): lossless, prefix-exact, and following colour borders.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <filesystem>
#include <random>

#include "codec_checks.h"
#include "kdtree/data_cut.h"
#include "kdtree/traversal.h"
#include "salient/io.h"
#include "test_meshes.h"

namespace salient {
namespace {

using namespace salient::testing;

StreamParams data_params() {
  StreamParams p;
  p.split = SplitMode::kData;
  p.properties.color = ColorSpace::kRgb8;
  return p;
}

/// A grid painted red left of x = `border` and blue right of it.
Mesh two_colour_grid(double border, int n = 40) {
  Mesh m = grid_mesh(n, n, 0.0);
  VertexAttribute r{"red", ScalarType::kUInt8, {}}, g{"green", ScalarType::kUInt8, {}}, b{"blue", ScalarType::kUInt8, {}};
  for (const Position& p : m.positions) {
    const bool left = p[0] < border;
    r.values.push_back(left ? 255 : 0);
    g.values.push_back(0);
    b.values.push_back(left ? 0 : 255);
  }
  m.attributes = {r, g, b};
  return m;
}

TEST(DataSplit, VoxelCountsFollowSizeAndDensity) {
  kdtree::Box root;
  root.hi = {1024, 1024, 1024};
  // The root holds everything: S = 1, R = 1, so N_max voxels per axis.
  EXPECT_EQ(kdtree::voxels_per_axis(root, 1000, 1000, 10, 8), (std::array<int, 3>{8, 8, 8}));
  // A cell 1/8 the side with its uniform share of the vertices: S = 1/8, R = 1, so
  // floor(8 sqrt(1/8)) = 2.
  kdtree::Box small;
  small.hi = {128, 128, 128};
  EXPECT_EQ(kdtree::voxels_per_axis(small, 4096 / 512, 4096, 10, 8)[0], 2);
  EXPECT_EQ(kdtree::voxels_per_axis(small, 1, 4096, 10, 8)[0], 1);     // sparse: one voxel
  EXPECT_EQ(kdtree::voxels_per_axis(small, 4096, 4096, 10, 8)[0], 8);  // dense: clamped to N_max
  kdtree::Box thin = small;
  thin.hi[2] = 3;
  EXPECT_EQ(kdtree::voxels_per_axis(thin, 1000, 1000, 10, 8)[2], 3);  // never finer than the grid
  for (int k = 1; k < 8; ++k) {
    const uint32_t p = kdtree::plane_position(root, 0, 8, k);
    EXPECT_GT(p, root.lo[0]);
    EXPECT_LT(p, root.hi[0]);
  }
}

TEST(DataSplit, VoxelCountsArePowersOfTwo) {
  kdtree::Box root;
  root.hi = {1024, 1024, 1024};
  // floor(N_max × sqrt(S × R)) = 6 at the root with N_max = 6, rounded down to 4.
  EXPECT_EQ(kdtree::voxels_per_axis(root, 1000, 1000, 10, 6), (std::array<int, 3>{4, 4, 4}));
  std::mt19937 rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    kdtree::Box b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = rng() % 1000;
      b.hi[a] = b.lo[a] + 1 + rng() % (1024 - b.lo[a]);
    }
    const auto v = kdtree::voxels_per_axis(b, 1 + rng() % 5000, 5000, 10, 2 + static_cast<int>(rng() % 15));
    const int n = std::max({v[0], v[1], v[2]});
    EXPECT_TRUE(std::has_single_bit(static_cast<unsigned>(n))) << n;
    for (int a = 0; a < 3; ++a) EXPECT_EQ(v[a], std::min<int>(n, static_cast<int>(b.size(a))));
  }
}

TEST(DataSplit, OnlyLargeCellsTakeDataCuts) {
  EXPECT_TRUE(kdtree::data_cut_allowed(125, 1000, 8));
  EXPECT_FALSE(kdtree::data_cut_allowed(124, 1000, 8));
  EXPECT_FALSE(kdtree::data_cut_allowed(15, 16, 1 << 16));  // never below kDataCutMinCount
  EXPECT_TRUE(kdtree::data_cut_allowed(16, 1000, 1 << 16));
}

TEST(DataSplit, MiddleCutGoesBackOntoTheDyadicGrid) {
  kdtree::Box b;
  b.hi = {64, 64, 64};
  EXPECT_EQ(kdtree::middle_cut(b).position, 32u);  // dyadic: the centre, as Gandoin–Devillers
  b.lo[0] = 16;                                     // [16, 64) after a data-driven cut at 1/4
  b.hi[1] = b.hi[2] = 32;
  EXPECT_EQ(kdtree::middle_cut(b).axis, 0);
  EXPECT_EQ(kdtree::middle_cut(b).position, 32u);   // not 40: both children dyadic again
  std::mt19937 rng(12);
  for (int trial = 0; trial < 5000; ++trial) {
    kdtree::Box r;
    r.lo = {0, 0, 0};
    r.hi = {1, 1, 1};
    r.lo[0] = rng() % 5000;
    r.hi[0] = r.lo[0] + 2 + rng() % 5000;
    const kdtree::Cut cut = kdtree::middle_cut(r);
    ASSERT_EQ(cut.axis, 0);
    ASSERT_GT(cut.position, r.lo[0]);
    ASSERT_LT(cut.position, r.hi[0]);
    // No grid plane strictly inside the box is aligned to a larger power of two.
    const int tz = std::countr_zero(cut.position);
    const uint32_t step = uint32_t{2} << tz;
    const uint32_t first = (r.lo[0] / step + 1) * step;
    EXPECT_GE(first, r.hi[0]) << r.lo[0] << " " << r.hi[0] << " cut at " << cut.position;
    if (std::has_single_bit(r.hi[0] - r.lo[0]) && r.lo[0] % (r.hi[0] - r.lo[0]) == 0) {
      EXPECT_EQ(cut.position, r.lo[0] + (r.hi[0] - r.lo[0]) / 2);
    }
  }
}

TEST(DataSplit, SizeBucketsNeverGrowDownTheTree) {
  // The traversal's largest-first order relies on it: a child never lands in a larger bucket.
  std::mt19937 rng(13);
  for (int trial = 0; trial < 5000; ++trial) {
    kdtree::Box b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = rng() % 1000;
      b.hi[a] = b.lo[a] + 1 + rng() % 3000;
    }
    const int axis = static_cast<int>(rng() % 3);
    if (b.size(axis) < 2) continue;
    const kdtree::Cut cut{axis, b.lo[axis] + 1 + static_cast<uint32_t>(rng() % (b.size(axis) - 1))};
    EXPECT_LE(kdtree::size_bucket(kdtree::lower_child(b, cut)), kdtree::size_bucket(b));
    EXPECT_LE(kdtree::size_bucket(kdtree::upper_child(b, cut)), kdtree::size_bucket(b));
  }
  // Dyadic levels: each middle cut lowers the bucket, so levels never share one.
  kdtree::Box b;
  b.hi = {1024, 1024, 1024};
  int previous = kdtree::size_bucket(b);
  while (!b.is_unit()) {
    b = kdtree::lower_child(b, kdtree::middle_cut(b));
    EXPECT_LT(kdtree::size_bucket(b), previous);
    previous = kdtree::size_bucket(b);
  }
}

TEST(DataSplit, RoundTripsLosslessly) {
  expect_lossless(two_colour_grid(0.3), data_params());
  expect_lossless(two_colour_grid(0.71, 25), data_params());
  Mesh m = sphere_mesh(4);
  std::mt19937 rng(3);
  VertexAttribute q{"quality", ScalarType::kFloat32, {}};
  for (const Position& p : m.positions) q.values.push_back(p[0] > 0.2 ? 5.0 : 1.0 + 0.01 * (rng() % 10));
  m.attributes = {q};
  EncoderOptions by_quality;
  by_quality.drive = {{DriveTerm::Kind::kScalar, "quality", 1.0}};
  expect_lossless(m, data_params(), by_quality);
}

TEST(DataSplit, EveryPrefixMatchesTheEncodersReconstruction) {
  expect_prefixes_valid(two_colour_grid(0.3, 12), data_params(), 1);
  expect_prefixes_valid(two_colour_grid(0.62, 30), data_params(), 23);
}

TEST(DataSplit, DeepDataCutsRoundTrip) {
  // data_share at its maximum: every cell of 16 vertices or more may take a data-driven cut,
  // so off-dyadic boxes, realigning middle cuts and mixed buckets are all exercised.
  StreamParams deep = data_params();
  deep.data_share = 1 << 16;
  expect_lossless(two_colour_grid(0.3), deep);
  expect_lossless(two_colour_grid(0.71, 25), deep);
  expect_prefixes_valid(two_colour_grid(0.43, 14), deep, 1);
  expect_prefixes_valid(two_colour_grid(0.62, 30), deep, 17);
  deep.data_share = 0;
  EXPECT_EQ(encode(two_colour_grid(0.3, 5), deep).status().code(), StatusCode::kInvalidArgument);
}

TEST(DataSplit, FirstCutsFollowTheColourBorder) {
  // The border sits at x = 3/8, off the middle but on a voxel plane of the root: the middle
  // cut mixes the colours in its two cells, the data-driven cut separates them (paper Fig. 2).
  const Mesh m = two_colour_grid(0.375);
  auto impurity = [&](SplitMode mode) {
    StreamParams p = data_params();
    p.split = mode;
    Expected<EncodeResult> enc = encode(m, p);
    EXPECT_TRUE(enc);
    DecodeOptions opt;
    opt.max_events = 1;
    Expected<DecodeResult> r = decode(enc->bytes, opt);
    EXPECT_TRUE(r);
    // How far from pure red or pure blue each coarse vertex is, at worst.
    double worst = 0;
    const VertexAttribute* red = r->mesh.find_attribute("red");
    for (double v : red->values) worst = std::max(worst, std::min(v, 255 - v));
    return worst;
  };
  EXPECT_LE(impurity(SplitMode::kData), 8.0);
  EXPECT_GE(impurity(SplitMode::kMiddle), 40.0);
}

TEST(DataSplit, NeedsSomethingToDriveIt) {
  Expected<EncodeResult> enc = encode(sphere_mesh(2), data_params());
  ASSERT_FALSE(enc);
  EXPECT_EQ(enc.status().code(), StatusCode::kInvalidArgument);
}

TEST(DataSplit, CorruptedStreamsNeverCrash) {
  Expected<EncodeResult> enc = encode(two_colour_grid(0.3, 20), data_params());
  ASSERT_TRUE(enc);
  // data_share is the varint after magic, version, position_bits, split and nmax.
  std::vector<uint8_t> zero_share = enc->bytes;
  ASSERT_EQ(zero_share[9], 8);
  zero_share[9] = 0;
  EXPECT_EQ(decode(zero_share).status().code(), StatusCode::kCorruptData);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bad = enc->bytes;
    bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
    Expected<DecodeResult> r = decode(bad);
    if (r) {
      EXPECT_TRUE(validate(r->mesh));
    }
  }
}

TEST(DataSplitSharedMeshes, ColouredMeshesRoundTrip) {
  if (!std::filesystem::is_directory(SALIENT_SHARED_MESHES)) GTEST_SKIP() << "no shared meshes";
  for (const char* name : {"monkey2.obj", "swirl_colorgradient.off", "colored_airplane.ply"}) {
    SCOPED_TRACE(name);
    Expected<Mesh> m = read_mesh(std::string(SALIENT_SHARED_MESHES) + "/" + name);
    ASSERT_TRUE(m);
    expect_lossless(*m, data_params());
  }
}

}  // namespace
}  // namespace salient
