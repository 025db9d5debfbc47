// Golden streams (tests/data/README.md): one small stream per format version and split mode,
// written by the encoder of the commit that made that version. Today's decoder must decode the
// current version's to the mesh it came from and refuse the others as `unsupported version`
// (docs/FORMAT.md §7: decoders read one version only); today's encoder must reproduce the
// current version's byte for byte, so any change to the bytes shows up here and needs a new
// version (and a new golden stream).
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "bitstream/header.h"
#include "codec_checks.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/io.h"
#include "salient/samples.h"

namespace salient {
namespace {

struct Golden {
  const char* file;  // in tests/data/
  uint16_t version;  // its format_version
  SplitMode split;
};

// One line per stream: a new format version adds its two here (tests/data/README.md).
constexpr Golden kGolden[] = {
    {"painted300_v3_middle.spm", 3, SplitMode::kMiddle},
    {"painted300_v3_data.spm", 3, SplitMode::kData},
    {"painted300_v4_middle.spm", 4, SplitMode::kMiddle},
    {"painted300_v4_data.spm", 4, SplitMode::kData},
    {"painted300_v5_middle.spm", 5, SplitMode::kMiddle},
    {"painted300_v5_data.spm", 5, SplitMode::kData},
    {"painted300_v6_middle.spm", 6, SplitMode::kMiddle},
    {"painted300_v6_data.spm", 6, SplitMode::kData},
    {"painted300_v7_middle.spm", 7, SplitMode::kMiddle},
    {"painted300_v7_data.spm", 7, SplitMode::kData},
    {"painted300_v8_middle.spm", 8, SplitMode::kMiddle},
    {"painted300_v8_data.spm", 8, SplitMode::kData},
    {"painted300_v9_middle.spm", 9, SplitMode::kMiddle},
    {"painted300_v9_data.spm", 9, SplitMode::kData},
    {"painted300_v10_middle.spm", 10, SplitMode::kMiddle},
    {"painted300_v10_data.spm", 10, SplitMode::kData},
    {"painted300_v11_middle.spm", 11, SplitMode::kMiddle},
    {"painted300_v11_data.spm", 11, SplitMode::kData},
    {"painted300_v12_middle.spm", 12, SplitMode::kMiddle},
    {"painted300_v12_data.spm", 12, SplitMode::kData},
    {"painted300_v13_middle.spm", 13, SplitMode::kMiddle},
    {"painted300_v13_data.spm", 13, SplitMode::kData},
    {"painted300_v14_middle.spm", 14, SplitMode::kMiddle},
    {"painted300_v14_data.spm", 14, SplitMode::kData},
    {"painted300_v15_middle.spm", 15, SplitMode::kMiddle},
    {"painted300_v15_data.spm", 15, SplitMode::kData},
    {"painted300_v16_middle.spm", 16, SplitMode::kMiddle},
    {"painted300_v16_data.spm", 16, SplitMode::kData},
    {"painted300_v17_middle.spm", 17, SplitMode::kMiddle},
    {"painted300_v17_data.spm", 17, SplitMode::kData},
    {"painted300_v18_middle.spm", 18, SplitMode::kMiddle},
    {"painted300_v18_data.spm", 18, SplitMode::kData},
};

void PrintTo(const Golden& g, std::ostream* os) { *os << g.file; }

std::string golden_name(const ::testing::TestParamInfo<Golden>& info) {
  std::string name = info.param.file;
  name = name.substr(0, name.find('.'));
  return name;
}

std::vector<uint8_t> read_golden(const Golden& g) {
  Expected<std::vector<uint8_t>> bytes = read_file(std::string(SALIENT_TEST_DATA) + "/" + g.file);
  EXPECT_TRUE(bytes) << bytes.status().to_string();
  return bytes ? *bytes : std::vector<uint8_t>{};
}

/// The mesh the golden streams came from, made as tests/data/README.md says: the painted
/// sample asked for 300 vertices (it has 252), through binary PLY (positions as float32).
Mesh golden_source() {
  Expected<Mesh> mesh = read_ply(write_ply(make_sample(SampleKind::kPainted, 300)));
  EXPECT_TRUE(mesh) << mesh.status().to_string();
  return mesh ? *mesh : Mesh{};
}

class GoldenStream : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenStream, HeaderSaysItsVersionAndSplit) {
  const std::vector<uint8_t> bytes = read_golden(GetParam());
  ASSERT_GE(bytes.size(), 6u);
  // format_version sits after the 4-byte magic, little endian (docs/FORMAT.md §2), in every version.
  EXPECT_EQ(bytes[4] | (bytes[5] << 8), GetParam().version);
  if (GetParam().version != bitstream::kFormatVersion) return;
  Expected<StreamHeader> h = read_header(bytes);
  ASSERT_TRUE(h) << h.status().to_string();
  EXPECT_EQ(h->params.split, GetParam().split);
}

TEST_P(GoldenStream, CurrentVersionDecodesToItsSourceOthersAreRefused) {
  const std::vector<uint8_t> bytes = read_golden(GetParam());
  ASSERT_FALSE(bytes.empty());
  Expected<DecodeResult> dec = decode(bytes);
  if (GetParam().version != bitstream::kFormatVersion) {
    ASSERT_FALSE(dec) << "a version " << GetParam().version << " stream decoded";
    EXPECT_EQ(dec.status().code(), StatusCode::kUnsupportedVersion) << dec.status().to_string();
    return;
  }
  ASSERT_TRUE(dec) << dec.status().to_string();
  const Mesh source = golden_source();
  ASSERT_GT(source.vertex_count(), 0u);
  testing::expect_decodes_to(source, *dec);
  EXPECT_EQ(dec->mesh.attributes.size(), source.attributes.size());
}

TEST_P(GoldenStream, TodaysEncoderReproducesTheCurrentVersion) {
  if (GetParam().version != bitstream::kFormatVersion) GTEST_SKIP() << "an older version";
  StreamParams params;  // the defaults of `salient encode`, as when the stream was made
  params.split = GetParam().split;
  params.order = default_order(params.split);  // `--order auto`
  Expected<EncodeResult> enc = encode(golden_source(), params);
  ASSERT_TRUE(enc) << enc.status().to_string();
  EXPECT_TRUE(enc->bytes == read_golden(GetParam()))
      << "the encoder's bytes changed: a format change needs a new format_version and golden streams";
}

INSTANTIATE_TEST_SUITE_P(All, GoldenStream, ::testing::ValuesIn(kGolden), golden_name);

/// The open sheet of tests/data/make_sheet.sh, as its OFF file reads:
/// a 12 × 12 grid at heights (i × j) mod 5, two triangles a square. Its outline gives the stream
/// outline points (docs/FORMAT.md §5.8), which the closed painted sample has none of.
Mesh sheet_source() {
  constexpr uint32_t n = 12;
  Mesh m;
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) m.positions.push_back({double(i), double(j), double((i * j) % 5)});
  for (uint32_t j = 0; j + 1 < n; ++j)
    for (uint32_t i = 0; i + 1 < n; ++i) {
      const uint32_t v = j * n + i;
      m.triangles.push_back({v, v + 1, v + n + 1});
      m.triangles.push_back({v, v + n + 1, v + n});
    }
  return m;
}

TEST(GoldenStreams, TheOpenSheetOfTheCurrentVersionDecodesAndIsReproduced) {
  const Golden sheet{"sheet144_v18.spm", 18, SplitMode::kMiddle};
  ASSERT_EQ(sheet.version, bitstream::kFormatVersion) << "a new version needs a new sheet stream (tests/data/README.md)";
  const std::vector<uint8_t> bytes = read_golden(sheet);
  Expected<StreamHeader> h = read_header(bytes);
  ASSERT_TRUE(h) << h.status().to_string();
  EXPECT_GT(h->params.outline_bits, 0);
  Expected<DecodeResult> dec = decode(bytes);
  ASSERT_TRUE(dec) << dec.status().to_string();
  testing::expect_decodes_to(sheet_source(), *dec);
  Expected<EncodeResult> enc = encode(sheet_source(), testing::bits_params(10));  // `--qp 10`
  ASSERT_TRUE(enc) << enc.status().to_string();
  EXPECT_TRUE(enc->bytes == bytes)
      << "the encoder's bytes changed: a format change needs a new format_version and golden streams";
}

TEST(GoldenStreams, EveryVersionUpToTheCurrentHasBothSplitModes) {
  for (uint16_t v = 3; v <= bitstream::kFormatVersion; ++v)
    for (SplitMode s : {SplitMode::kMiddle, SplitMode::kData}) {
      bool found = false;
      for (const Golden& g : kGolden) found = found || (g.version == v && g.split == s);
      EXPECT_TRUE(found) << "no golden stream for version " << v << ", split " << split_mode_name(s);
    }
}

}  // namespace
}  // namespace salient
