// Deterministic mutation runs over small valid inputs of every format: each reader must return
// (a mesh that validates, or a Status), never crash or hang. Run under SALIENT_SANITIZE=ON to
// also catch out-of-bounds reads. Not a replacement for a coverage-guided fuzzer, but cheap.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <functional>

#include "io_test_util.h"
#include "salient/io.h"

namespace salient::test {
namespace {

// xorshift64*: a fixed seed gives the same mutations on every run and machine.
struct Rng {
  uint64_t s;
  uint64_t next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 2685821657736338717ull;
  }
  size_t below(size_t n) { return n ? size_t(next() % n) : 0; }
};

std::vector<uint8_t> mutate(const std::vector<uint8_t>& in, Rng& rng) {
  std::vector<uint8_t> out = in;
  const int edits = 1 + int(rng.below(4));
  // Bytes that matter to text formats, so mutations often stay "almost valid".
  static const char kInteresting[] = "0123456789 \n-.#/eE9999999999";
  for (int e = 0; e < edits; ++e) {
    switch (rng.below(5)) {
      case 0:  // flip a byte
        if (!out.empty()) out[rng.below(out.size())] ^= uint8_t(1 + rng.below(255));
        break;
      case 1:  // overwrite with an interesting character
        if (!out.empty()) out[rng.below(out.size())] = uint8_t(kInteresting[rng.below(sizeof kInteresting - 1)]);
        break;
      case 2:  // truncate
        out.resize(rng.below(out.size() + 1));
        break;
      case 3:  // insert a run of digits (huge counts, huge indices)
        out.insert(out.begin() + long(rng.below(out.size() + 1)), size_t(1 + rng.below(12)), '9');
        break;
      default:  // duplicate a slice
        if (!out.empty()) {
          const size_t a = rng.below(out.size()), n = rng.below(std::min<size_t>(64, out.size() - a) + 1);
          std::vector<uint8_t> slice(out.begin() + long(a), out.begin() + long(a + n));
          out.insert(out.begin() + long(rng.below(out.size() + 1)), slice.begin(), slice.end());
        }
    }
  }
  return out;
}

void run_mutations(const std::vector<uint8_t>& seed, const std::function<Expected<Mesh>(const std::vector<uint8_t>&)>& read,
                   uint64_t rng_seed) {
  ASSERT_TRUE(read(seed)) << "the seed input itself must be valid";
  Rng rng{rng_seed};
  const auto start = std::chrono::steady_clock::now();
  size_t accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto input = mutate(seed, rng);
    auto m = read(input);
    if (m) {
      ++accepted;
      ASSERT_TRUE(validate(*m)) << "mutation " << i << " gave an invalid mesh";
    } else {
      ASSERT_NE(m.status().code(), StatusCode::kOk);
      ASSERT_FALSE(m.status().message().empty());
    }
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
  ::testing::Test::RecordProperty("accepted", std::to_string(accepted));
}

std::vector<uint8_t> binary_ply_seed(bool big) {
  std::string h = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n";
  h += "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
       "element face 3\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
       "element edge 1\nproperty list int ushort path\nend_header\n";
  BinBody b{big, {}};
  for (int i = 0; i < 4; ++i) b.put<float>(float(i)).put<float>(float(i * i)).put<float>(1.5f).put<uint8_t>(uint8_t(i));
  b.put<uint8_t>(3).put<int32_t>(0).put<int32_t>(1).put<int32_t>(2).put<uint8_t>(0);
  b.put<uint8_t>(4).put<int32_t>(0).put<int32_t>(2).put<int32_t>(3).put<int32_t>(1).put<uint8_t>(0);
  b.put<uint8_t>(3).put<int32_t>(3).put<int32_t>(2).put<int32_t>(1).put<uint8_t>(0);
  b.put<int32_t>(2).put<uint16_t>(0).put<uint16_t>(3);
  return concat(h, b.bytes);
}

TEST(Fuzz, BinaryPly) {
  auto read = [](const std::vector<uint8_t>& b) { return read_ply(b); };
  run_mutations(binary_ply_seed(false), read, 1);
  run_mutations(binary_ply_seed(true), read, 2);
}

TEST(Fuzz, AsciiPly) {
  run_mutations(bytes_of("ply\nformat ascii 1.0\ncomment x\nelement vertex 4\nproperty double x\nproperty double y\n"
                         "property double z\nproperty short s\nelement face 2\nproperty list uint uint vertex_index\n"
                         "end_header\n0 0 0 1\n1 0 0 -2\n1 1 0 3\n0 1 0 4\n4 0 1 2 3\n3 0 2 3\n"),
                [](const std::vector<uint8_t>& b) { return read_ply(b); }, 3);
}

TEST(Fuzz, Off) {
  run_mutations(bytes_of("COFF\n# comment\n4 2 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n"
                         "0 1 0 9 9 9\n4 0 1 2 3 1 1 1\n3 0 2 3\n"),
                [](const std::vector<uint8_t>& b) { return read_off(b); }, 4);
}

TEST(Fuzz, Obj) {
  run_mutations(bytes_of("# obj\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 1 1 1\nvt 0 0\nvn 0 0 1\n"
                         "f 1/1/1 2/1/1 3/1/1\nf -4//1 -2//1 -1//1\nf 1 2 3 4\nl 1 2\n"),
                [](const std::vector<uint8_t>& b) { return read_obj_bytes(b); }, 5);
}

}  // namespace
}  // namespace salient::test
