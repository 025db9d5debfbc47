// The data-driven cut (paper §3.1): lossless, prefix-exact, and following colour borders.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "codec_checks.h"
#include "kdtree/data_cut.h"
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
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bad = enc->bytes;
    bad[rng() % bad.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
    Expected<DecodeResult> r = decode(bad);
    if (r) EXPECT_TRUE(validate(r->mesh));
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
