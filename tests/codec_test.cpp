// Round trips and prefix decoding of the core codec, always compared with the input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "codec_checks.h"
#include "codec/kd_encoder.h"
#include "mesh_compare.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/io.h"
#include "salient/samples.h"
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
// The ring directions square 31-bit centre differences (docs/FORMAT.md §5.3): in binary64, which
// 64-bit integers could not hold at the largest precision.
TEST(Codec, HighestPrecisionRoundTrips) { expect_lossless(testing::sphere_mesh(4), bits_params(30)); }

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

// The encoder renumbers the vertices by their grid points before the walk (for its caches):
// the input's own order must not reach the stream. The painted sample with its vertices
// shuffled (faces and colours following them) has no two vertices on one grid point, so its
// stream is the same byte for byte, with either split mode.
TEST(Codec, TheInputsVertexOrderDoesNotReachTheStream) {
  const Mesh mesh = make_sample(SampleKind::kPainted, 3000);
  std::vector<uint32_t> to(mesh.vertex_count());
  for (uint32_t v = 0; v < to.size(); ++v) to[v] = v;
  std::mt19937 rng(9);
  std::shuffle(to.begin(), to.end(), rng);
  Mesh shuffled = mesh;
  for (size_t v = 0; v < to.size(); ++v) shuffled.positions[to[v]] = mesh.positions[v];
  for (size_t a = 0; a < mesh.attributes.size(); ++a)
    for (size_t v = 0; v < to.size(); ++v) shuffled.attributes[a].values[to[v]] = mesh.attributes[a].values[v];
  for (Triangle& t : shuffled.triangles)
    for (uint32_t& v : t) v = to[v];
  for (SplitMode split : {SplitMode::kMiddle, SplitMode::kData}) {
    StreamParams params;
    params.split = split;
    params.order = default_order(split);
    Expected<EncodeResult> a = encode(mesh, params), b = encode(shuffled, params);
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(a->bytes == b->bytes) << split_mode_name(split);
  }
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
// Placement's products at the largest precision (docs/FORMAT.md §6.1: coordinates near 2^39, the
// damped steps' unit normals of 2^14); UBSan, in CI, reports any that overflows.
TEST(Codec, PrefixesAtTheHighestPrecision) { expect_prefixes_valid(testing::sphere_mesh(4), bits_params(30), 211); }

// The CLI writes a decoded level of detail straight from the decoder (DecodeResult::source,
// write_ply_file): the file must hold exactly the bytes of write_ply of the decoded Mesh, for
// prefixes (triangles seen both ways) and with attributes, across the writer's 1 MiB blocks.
TEST(Codec, DecodedSourceWritesTheMeshBytes) {
  const std::string dir = ::testing::TempDir() + "salient_source_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/lod.ply";
  for (const Mesh& m : {make_sample(SampleKind::kPainted, 30000), make_sample(SampleKind::kSphere, 60000),
                         testing::nonmanifold_fan()}) {
    Expected<EncodeResult> enc = encode(m, StreamParams{});
    ASSERT_TRUE(enc) << enc.status().to_string();
    Expected<StreamHeader> header = read_header(enc->bytes);
    ASSERT_TRUE(header);
    const uint64_t payload = enc->bytes.size() - header->header_bytes;
    for (const uint64_t bytes : {header->header_bytes + payload / 3, header->header_bytes + payload}) {
      DecodeOptions options;
      options.max_bytes = bytes;
      Expected<DecodeResult> with_mesh = decode(enc->bytes, options);
      options.build_mesh = false;
      Expected<DecodeResult> with_source = decode(enc->bytes, options);
      ASSERT_TRUE(with_mesh) << with_mesh.status().to_string();
      ASSERT_TRUE(with_source) << with_source.status().to_string();
      ASSERT_TRUE(with_source->source);
      EXPECT_TRUE(with_source->mesh.positions.empty());
      EXPECT_EQ(with_source->source->vertex_count(), with_mesh->mesh.vertex_count());
      EXPECT_EQ(with_source->source->triangle_count(), with_mesh->mesh.triangles.size());
      for (PlyEncoding e : {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kAscii}) {
        ASSERT_TRUE(write_ply_file(path, *with_source->source, e));
        Expected<std::vector<uint8_t>> file = read_file(path);
        ASSERT_TRUE(file);
        EXPECT_TRUE(*file == write_ply(with_mesh->mesh, e)) << bytes << " bytes, encoding " << static_cast<int>(e);
      }
    }
  }
  std::filesystem::remove_all(dir);
}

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
