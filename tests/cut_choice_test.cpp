// The encoder's choice of cut policy (EncoderOptions::choose_data_cuts, src/codec/cut_choice.cpp):
// the stream it returns is one of the three policies' own streams, byte for byte, and decodes to
// the input exactly; middle cuts never choose.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "salient/encoder.h"
#include "salient/samples.h"

namespace salient {
namespace {

std::vector<uint8_t> encoded(const Mesh& mesh, const StreamParams& params, const EncoderOptions& options) {
  Expected<EncodeResult> r = encode(mesh, params, options);
  EXPECT_TRUE(static_cast<bool>(r)) << (r ? std::string() : r.status().to_string());
  return r ? r->bytes : std::vector<uint8_t>{};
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
    const std::vector<uint8_t> got = encoded(mesh, params, chosen);
    ASSERT_FALSE(got.empty());

    StreamParams deeper = params;
    deeper.data_share = 4 * params.data_share;
    EncoderOptions none = options;
    none.saliency_threshold = std::numeric_limits<double>::infinity();
    const std::vector<std::vector<uint8_t>> policies = {encoded(mesh, params, options), encoded(mesh, deeper, options),
                                                        encoded(mesh, params, none)};
    int same = 0;
    for (const auto& p : policies) same += p == got;
    EXPECT_GE(same, 1) << "kind " << static_cast<int>(kind);
    // The three policies are distinct streams here, so the test sees which one was taken.
    EXPECT_NE(policies[0], policies[1]);
    EXPECT_NE(policies[0], policies[2]);
  }
}

TEST(CutChoice, MiddleCutsDoNotChoose) {
  const Mesh mesh = make_sample(SampleKind::kPainted, 2000);
  StreamParams params;
  EncoderOptions options;
  EncoderOptions chosen = options;
  chosen.choose_data_cuts = true;
  EXPECT_EQ(encoded(mesh, params, options), encoded(mesh, params, chosen));
}

}  // namespace
}  // namespace salient
