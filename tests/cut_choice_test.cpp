// The encoder's choice of cut policy (EncoderOptions::choose_data_cuts, src/codec/cut_choice.cpp):
// its measures of a level against the input's values and positions, computed here from the mesh
// alone; the stream it returns is one of the three policies' own streams, byte for byte, and
// decodes to the input exactly; middle cuts and curvature drives never choose.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "codec/kd_encoder.h"
#include "properties/property.h"
#include "salient/encoder.h"
#include "salient/samples.h"

namespace salient {
namespace {

std::vector<uint8_t> encoded(const Mesh& mesh, const StreamParams& params, const EncoderOptions& options) {
  Expected<EncodeResult> r = encode(mesh, params, options);
  EXPECT_TRUE(static_cast<bool>(r)) << (r ? std::string() : r.status().to_string());
  return r ? r->bytes : std::vector<uint8_t>{};
}

TEST(CutChoice, TheMeasuresAreEachVertexsDistanceFromItsCellsMeanColourAndCentroid) {
  const Mesh mesh = make_sample(SampleKind::kPainted, 600);
  StreamParams params;
  params.position_bits = 10;
  params.split = SplitMode::kData;
  codec::KdEncoder kd;
  ASSERT_TRUE(kd.prepare(mesh, params).ok());
  // Before any event one cell holds every vertex: the mean distance of the colours' metric
  // (paper §3.2's, CIELUV for rgb8) from their mean, from the input's 8-bit colours.
  const PropertyDescriptor& color = kd.header().properties.at(0);
  ASSERT_EQ(color.kind, PropertyKind::kColor);
  std::vector<std::array<double, 3>> m(mesh.vertex_count());
  std::array<double, 3> mean{0, 0, 0};
  for (size_t v = 0; v < m.size(); ++v) {
    double rgb[3];
    for (int k = 0; k < 3; ++k) rgb[k] = mesh.attributes[static_cast<size_t>(k)].values[v];
    properties::property_metric(color, rgb, m[v].data());
    for (int k = 0; k < 3; ++k) mean[k] += m[v][k] / static_cast<double>(m.size());
  }
  double expected = 0;
  for (const auto& x : m) expected += std::hypot(x[0] - mean[0], x[1] - mean[1], x[2] - mean[2]) / static_cast<double>(m.size());
  ASSERT_GT(expected, 1.0);
  entropy::RangeEncoder enc;
  EXPECT_NEAR(kd.drive_dispersion(), expected, 1e-4 * expected);
  // And the positions' distance from their centroid in grid units, within the grid's rounding.
  std::array<double, 3> centroid{0, 0, 0};
  for (const auto& p : mesh.positions)
    for (int k = 0; k < 3; ++k) centroid[k] += p[k] / static_cast<double>(mesh.vertex_count());
  double spread = 0;
  for (const auto& p : mesh.positions)
    spread += std::hypot(p[0] - centroid[0], p[1] - centroid[1], p[2] - centroid[2]) / static_cast<double>(mesh.vertex_count());
  const double units = std::ldexp(1.0, params.position_bits) / kd.header().cube_size;
  EXPECT_NEAR(kd.position_dispersion(), spread * units, 1.0);
  ASSERT_GT(spread * units, 50.0);
  // It falls as the cells split, to 0 once every vertex is a cell of its own.
  kd.run(enc, 2000);
  const double some = kd.drive_dispersion();
  EXPECT_LT(some, 0.9 * expected);
  EXPECT_GT(some, 0.0);
  EXPECT_LT(kd.position_dispersion(), 0.9 * spread * units);
  kd.run(enc, UINT64_MAX);
  EXPECT_EQ(kd.drive_dispersion(), 0.0);
  EXPECT_EQ(kd.position_dispersion(), 0.0);
}

TEST(CutChoice, TheStreamIsOneOfThePoliciesAndDecodesExactly) {
  for (SampleKind kind : {SampleKind::kPainted, SampleKind::kScalar}) {
    const Mesh mesh = make_sample(kind, 3000);
    StreamParams params;
    params.position_bits = 10;
    params.split = SplitMode::kData;
    EncoderOptions options;
    if (kind == SampleKind::kScalar) options.drive = {{DriveTerm::Kind::kScalar, "temperature", 1.0}};
    EncoderOptions chosen = options;
    chosen.choose_data_cuts = true;
    chosen.verify = true;  // the full decode against the encoder's own quantized input
    Expected<EncodeResult> result = encode(mesh, params, chosen);
    ASSERT_TRUE(static_cast<bool>(result)) << result.status().to_string();
    EXPECT_TRUE(result->data_cuts_chosen);
    const std::vector<uint8_t>& got = result->bytes;

    StreamParams deeper = params;
    deeper.data_share = 4 * params.data_share;
    EncoderOptions none = options;
    none.saliency_threshold = std::numeric_limits<double>::infinity();
    const std::vector<std::vector<uint8_t>> policies = {encoded(mesh, params, options), encoded(mesh, deeper, options),
                                                        encoded(mesh, params, none)};
    int same = 0;
    for (const auto& p : policies) same += p == got;
    EXPECT_GE(same, 1) << "kind " << static_cast<int>(kind);
    EXPECT_EQ(result->data_cuts, got != policies[2]);
    // The three policies are distinct streams here, so the test sees which one was taken.
    EXPECT_NE(policies[0], policies[1]);
    EXPECT_NE(policies[0], policies[2]);
  }
}

TEST(CutChoice, MiddleCutsAndCurvatureDoNotChoose) {
  const Mesh mesh = make_sample(SampleKind::kPainted, 2000);
  StreamParams params;
  EncoderOptions options;
  EncoderOptions chosen = options;
  chosen.choose_data_cuts = true;
  EXPECT_EQ(encoded(mesh, params, options), encoded(mesh, params, chosen));
  params.split = SplitMode::kData;
  options.drive = chosen.drive = {{DriveTerm::Kind::kCurvature, "", 1.0}};
  Expected<EncodeResult> r = encode(mesh, params, chosen);
  ASSERT_TRUE(static_cast<bool>(r)) << r.status().to_string();
  EXPECT_FALSE(r->data_cuts_chosen);
  EXPECT_EQ(r->bytes, encoded(mesh, params, options));
}

}  // namespace
}  // namespace salient
