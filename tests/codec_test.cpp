// Round trips and prefix decoding of the core codec, always compared with the input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "codec_checks.h"
#include "codec/kd_encoder.h"
#include "mesh_compare.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/io.h"
#include "test_meshes.h"

namespace salient {
namespace {

using namespace salient::testing;

TEST(Codec, EmptyMesh) { expect_lossless(Mesh{}, bits_params(14)); }
TEST(Codec, OneVertex) { expect_lossless(testing::random_points(1, 1), bits_params(14)); }
TEST(Codec, PointCloud) { expect_lossless(testing::random_points(500, 2), bits_params(12)); }
TEST(Codec, Grid) { expect_lossless(testing::grid_mesh(12, 9), bits_params(14)); }
TEST(Codec, Sphere) { expect_lossless(testing::sphere_mesh(4), bits_params(14)); }
TEST(Codec, NonManifoldFan) { expect_lossless(testing::nonmanifold_fan(), bits_params(10)); }
TEST(Codec, TwoComponents) { expect_lossless(testing::merge(testing::sphere_mesh(2), testing::grid_mesh(5, 5), 3.0), bits_params(14)); }
TEST(Codec, LowPrecisionMergesManyPointsIntoOneCell) { expect_lossless(testing::sphere_mesh(4), bits_params(3)); }

TEST(Codec, DuplicatePositionsAreKept) {
  Mesh m = testing::grid_mesh(4, 4);
  // A seam: vertex 25 duplicates vertex 12's position and takes over two of its faces.
  m.positions.push_back(m.positions[12]);
  m.positions.push_back(m.positions[12]);
  int moved = 0;
  for (Triangle& t : m.triangles)
    for (uint32_t& v : t)
      if (v == 12 && moved < 2) {
        v = 25;
        ++moved;
      }
  expect_lossless(m, bits_params(14));
}

TEST(Codec, DegenerateFaces) {
  Mesh m = testing::grid_mesh(3, 3);
  m.triangles.push_back({0, 0, 1});                                   // repeated index: dropped
  m.triangles.push_back(m.triangles[0]);                              // exact duplicate: dropped
  m.triangles.push_back({m.triangles[1][0], m.triangles[1][2], m.triangles[1][1]});  // opposite: kept
  m.positions.push_back(m.positions[5]);                              // zero-area face on a shared point
  m.triangles.push_back({5, 16, 6});
  StreamParams p;
  Expected<EncodeResult> enc = encode(m, p);
  ASSERT_TRUE(enc);
  EXPECT_EQ(enc->dropped_triangles, 2u);
  expect_lossless(m, bits_params(14));
}

TEST(Codec, EveryPrefixOfSmallStreams) {
  expect_prefixes_valid(testing::nonmanifold_fan(), bits_params(10), 1);
  expect_prefixes_valid(testing::grid_mesh(4, 3), bits_params(12), 1);
  expect_prefixes_valid(testing::sphere_mesh(2), bits_params(14), 1);
}

TEST(Codec, SampledPrefixesOfLargerStream) { expect_prefixes_valid(testing::sphere_mesh(5), bits_params(14), 97); }

TEST(Codec, StreamingFeedMatchesWholeDecode) {
  const Mesh m = testing::sphere_mesh(4);
  Expected<EncodeResult> enc = encode(m, StreamParams{});
  ASSERT_TRUE(enc);
  Expected<DecodeResult> whole = decode(enc->bytes);
  ASSERT_TRUE(whole);
  for (size_t chunk : {1, 13, 4096}) {
    ProgressiveDecoder dec;
    size_t last = 0;
    for (size_t pos = 0; pos < enc->bytes.size(); pos += chunk) {
      const size_t len = std::min(chunk, enc->bytes.size() - pos);
      ASSERT_TRUE(dec.feed(std::span(enc->bytes).subspan(pos, len)));
      ASSERT_GE(dec.events_decoded(), last);
      last = dec.events_decoded();
    }
    ASSERT_TRUE(dec.complete());
    const Mesh out = dec.current_mesh();
    EXPECT_EQ(out.positions, whole->mesh.positions);
    EXPECT_EQ(out.triangles, whole->mesh.triangles);
  }
}

}  // namespace
}  // namespace salient

namespace salient {
namespace {

std::vector<std::string> shared_meshes() {
  std::vector<std::string> out;
  const std::filesystem::path dir(SALIENT_SHARED_MESHES);
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".ply" || ext == ".off" || ext == ".obj") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CodecSharedMeshes, EveryMeshRoundTripsLosslessly) {
  const auto files = shared_meshes();
  if (files.empty()) GTEST_SKIP() << "no shared meshes at " << SALIENT_SHARED_MESHES;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Expected<Mesh> m = read_mesh(f);
    ASSERT_TRUE(m) << m.status().to_string();
    expect_lossless(*m, bits_params(14));
  }
}

TEST(CodecSharedMeshes, SampledPrefixesMatchTheEncodersReconstruction) {
  const auto files = shared_meshes();
  if (files.empty()) GTEST_SKIP() << "no shared meshes at " << SALIENT_SHARED_MESHES;
  for (const char* name : {"triceratops.off", "monkey2.obj"}) {
    const std::string path = std::string(SALIENT_SHARED_MESHES) + "/" + name;
    if (!std::filesystem::exists(path)) continue;
    SCOPED_TRACE(path);
    Expected<Mesh> m = read_mesh(path);
    ASSERT_TRUE(m);
    expect_prefixes_valid(*m, bits_params(14), 997);
  }
}

}  // namespace
}  // namespace salient
