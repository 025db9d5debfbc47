// The data-driven cut driven by curvature (paper §4.3): an encoder choice only, so the streams
// stay lossless and prefix-exact, and the decoder never sees the curvature.
#include <gtest/gtest.h>

#include <filesystem>

#include "codec_checks.h"
#include "salient/io.h"
#include "salient/samples.h"
#include "test_meshes.h"

namespace salient {
namespace {

using namespace salient::testing;

StreamParams data_params() {
  StreamParams p;
  p.split = SplitMode::kData;
  return p;
}

EncoderOptions by_curvature(double weight = 1) {
  EncoderOptions o;
  o.drive = {{DriveTerm::Kind::kCurvature, "", weight}};
  return o;
}

TEST(CurvatureDrive, RoundTripsLosslessly) {
  expect_lossless(grid_mesh(40, 40, 0.2), data_params(), by_curvature());
  expect_lossless(sphere_mesh(4), data_params(), by_curvature(2));
  // Isolated vertices and a second component ride along.
  Mesh shape = make_sample(SampleKind::kPainted, 3000);
  shape.attributes.clear();
  Mesh m = merge(shape, grid_mesh(10, 10, 0.3), 3.0);
  m.positions.push_back({1.5, 0.5, 0.5});
  expect_lossless(m, data_params(), by_curvature());
}

TEST(CurvatureDrive, EveryPrefixMatchesTheEncodersReconstruction) {
  expect_prefixes_valid(grid_mesh(12, 12, 0.3), data_params(), 1, by_curvature());
  expect_prefixes_valid(make_sample(SampleKind::kPainted, 1500), data_params(), 97, by_curvature());
}

TEST(CurvatureDrive, CombinesWithColour) {
  const Mesh m = make_sample(SampleKind::kPainted, 3000);
  EncoderOptions o;
  o.drive = {{DriveTerm::Kind::kColor, "", 1.0}, {DriveTerm::Kind::kCurvature, "", 0.5}};
  expect_lossless(m, data_params(), o);
}

TEST(CurvatureDrive, ChangesTheCutsButNotTheDecoder) {
  // A wavy sheet: curvature varies, so some plane must beat the middle cut somewhere.
  const Mesh m = grid_mesh(60, 60, 0.3);
  StreamParams middle = data_params();
  middle.split = SplitMode::kMiddle;
  Expected<EncodeResult> a = encode(m, middle), b = encode(m, data_params(), by_curvature());
  ASSERT_TRUE(a);
  ASSERT_TRUE(b);
  EXPECT_NE(a->bytes, b->bytes);
  // The stream names no curvature: no property was added to carry it.
  Expected<StreamHeader> h = read_header(b->bytes);
  ASSERT_TRUE(h);
  EXPECT_TRUE(h->properties.empty());
}

TEST(CurvatureDrive, PointCloudsAreRefused) {
  Expected<EncodeResult> enc = encode(random_points(200, 4), data_params(), by_curvature());
  ASSERT_FALSE(enc);
  EXPECT_EQ(enc.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(enc.status().message().find("curvature needs triangles"), std::string::npos);
  // With the middle cut the drive is never computed, so nothing to refuse.
  StreamParams middle;
  EXPECT_TRUE(encode(random_points(200, 4), middle, by_curvature()));
}

TEST(CurvatureDriveSharedMeshes, RoundTrip) {
  if (!std::filesystem::is_directory(SALIENT_SHARED_MESHES)) GTEST_SKIP() << "no shared meshes";
  bool any = false;
  for (const char* name : {"fandisk.off", "triceratops.off"}) {
    const std::string path = std::string(SALIENT_SHARED_MESHES) + "/" + name;
    if (!std::filesystem::exists(path)) continue;
    SCOPED_TRACE(name);
    any = true;
    Expected<Mesh> m = read_mesh(path);
    ASSERT_TRUE(m) << m.status().to_string();
    expect_lossless(*m, data_params(), by_curvature());
    Expected<EncodeResult> enc = encode(*m, data_params(), by_curvature());
    ASSERT_TRUE(enc);
    // About a dozen prefixes: every one re-encodes the mesh to compare.
    expect_prefixes_valid(*m, data_params(), enc->bytes.size() / 12 + 1, by_curvature());
  }
  if (!any) GTEST_SKIP() << "neither fandisk.off nor triceratops.off in " << SALIENT_SHARED_MESHES;
}

}  // namespace
}  // namespace salient
