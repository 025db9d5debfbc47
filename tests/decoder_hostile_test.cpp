// The decoder on hostile input: every corruption yields a valid mesh or a Status, never a crash.
#include <gtest/gtest.h>

#include <random>

#include "bitstream/header.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "test_meshes.h"

namespace salient {
namespace {

std::vector<uint8_t> sample_stream() {
  Expected<EncodeResult> enc = encode(testing::sphere_mesh(3), StreamParams{});
  EXPECT_TRUE(enc);
  return enc->bytes;
}

TEST(DecoderHostile, HeaderErrorsAreDistinct) {
  const std::vector<uint8_t> good = sample_stream();
  std::vector<uint8_t> bad = good;
  bad[0] = 'X';
  EXPECT_EQ(decode(bad).status().code(), StatusCode::kCorruptData);
  // The version before this one and the next.
  for (const int version : {bitstream::kFormatVersion - 1, bitstream::kFormatVersion + 1}) {
    bad = good;
    bad[4] = static_cast<uint8_t>(version);
    EXPECT_EQ(decode(bad).status().code(), StatusCode::kUnsupportedVersion) << version;
  }
  EXPECT_EQ(decode(std::span(good).first(5)).status().code(), StatusCode::kTruncated);
  bad = good;
  bad.push_back(0);
  EXPECT_EQ(decode(bad).status().code(), StatusCode::kCorruptData);  // trailing byte
  bad = good;
  bad[6] = 31;  // position_bits above the maximum
  EXPECT_EQ(decode(bad).status().code(), StatusCode::kCorruptData);
}

TEST(DecoderHostile, HugeCountsAreRefusedBeforeAllocating) {
  std::vector<uint8_t> s = sample_stream();
  // vertex_count is the varint at offset 14 (after magic, format_version, position_bits, split
  // and order of a middle-cut stream, the one-byte centroid_threshold and centroid_bits of the
  // default, placement, outline and drawn_means); make it 2^35 with a longer varint.
  ASSERT_GT(StreamParams{}.centroid_threshold, 0u);
  ASSERT_LT(StreamParams{}.centroid_threshold, 128u);
  std::vector<uint8_t> bad(s.begin(), s.begin() + 14);
  for (uint8_t b : {0x80, 0x80, 0x80, 0x80, 0x80, 0x01}) bad.push_back(b);
  size_t pos = 14;
  while (s[pos] & 0x80) ++pos;
  bad.insert(bad.end(), s.begin() + static_cast<long>(pos) + 1, s.end());
  EXPECT_EQ(decode(bad).status().code(), StatusCode::kLimitExceeded);
}

TEST(DecoderHostile, CorruptedPayloadsNeverCrash) {
  const std::vector<uint8_t> good = sample_stream();
  const Expected<StreamHeader> h = read_header(good);
  ASSERT_TRUE(h);
  std::mt19937 rng(7);
  int failures = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<uint8_t> bad = good;
    const int flips = 1 + trial % 8;
    for (int f = 0; f < flips; ++f) {
      const size_t at = h->header_bytes + rng() % (bad.size() - h->header_bytes);
      bad[at] ^= static_cast<uint8_t>(1 + rng() % 255);
    }
    Expected<DecodeResult> r = decode(bad);
    if (!r) {
      ++failures;
      EXPECT_EQ(r.status().code(), StatusCode::kCorruptData) << r.status().to_string();
    } else {
      EXPECT_TRUE(validate(r->mesh));
      EXPECT_LE(r->mesh.positions.size(), h->vertex_count);
      EXPECT_LE(r->mesh.triangles.size(), 2 * h->triangle_count);
    }
  }
  EXPECT_GT(failures, 0);  // corruption is detected, at least sometimes
}

TEST(DecoderHostile, RandomPayloadAfterAValidHeader) {
  const std::vector<uint8_t> good = sample_stream();
  const Expected<StreamHeader> h = read_header(good);
  ASSERT_TRUE(h);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<uint8_t> bad(good.begin(), good.begin() + h->header_bytes);
    for (uint64_t i = 0; i < h->payload_bytes; ++i) bad.push_back(static_cast<uint8_t>(rng()));
    Expected<DecodeResult> r = decode(bad);
    if (r) {
      EXPECT_TRUE(validate(r->mesh));
    }
  }
}

}  // namespace
}  // namespace salient
