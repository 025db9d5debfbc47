// Unit tests of the entropy layer: BitModel, RangeEncoder/RangeDecoder and the binarisations.
//
// Every expectation compares the decoder's output with the encoder's input (or with a bound
// computed from the source statistics), never with a recorded output of this code.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "entropy/binarization.h"
#include "entropy/bit_model.h"
#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"

namespace salient::entropy {
namespace {

// ---------------------------------------------------------------------------------------------
// A symbol script: one list of symbols drives both the encoder and the decoder, so every test
// decodes with exactly the model sequence the encoder used.

enum class Kind { kBit, kBypass, kTree, kGolomb, kSigned };

struct Symbol {
  Kind kind;
  int arg;        // kBit: context index; kBypass: width in bits; others unused
  int64_t value;  // the value coded
};

constexpr int kContexts = 8;
constexpr int kTreeBits = 5;

struct Models {
  std::array<BitModel, kContexts> bits{};
  TreeModel<kTreeBits> tree;
  GolombModel golomb;
  SignedGolombModel sgolomb;
};

void encode_symbol(RangeEncoder& enc, Models& m, const Symbol& s) {
  switch (s.kind) {
    case Kind::kBit: enc.encode(static_cast<int>(s.value), m.bits[s.arg]); break;
    case Kind::kBypass: enc.encode_bypass(static_cast<uint32_t>(s.value), s.arg); break;
    case Kind::kTree: m.tree.encode(enc, static_cast<uint32_t>(s.value)); break;
    case Kind::kGolomb: m.golomb.encode(enc, static_cast<uint32_t>(s.value)); break;
    case Kind::kSigned: m.sgolomb.encode(enc, s.value); break;
  }
}

int64_t decode_symbol(RangeDecoder& dec, Models& m, const Symbol& s) {
  switch (s.kind) {
    case Kind::kBit: return dec.decode(m.bits[s.arg]);
    case Kind::kBypass: return dec.decode_bypass(s.arg);
    case Kind::kTree: return m.tree.decode(dec);
    case Kind::kGolomb: return m.golomb.decode(dec);
    case Kind::kSigned: return m.sgolomb.decode(dec);
  }
  return -1;
}

std::vector<uint8_t> encode_all(const std::vector<Symbol>& syms, std::array<double, 16>* cost = nullptr) {
  RangeEncoder enc;
  Models m;
  for (const Symbol& s : syms) encode_symbol(enc, m, s);
  if (cost) *cost = enc.cost();
  return enc.finish();
}

// Decodes the whole script from the whole buffer and checks every symbol and the end state.
void expect_round_trip(const std::vector<Symbol>& syms, const std::vector<uint8_t>& bytes) {
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  Models m;
  for (size_t i = 0; i < syms.size(); ++i) {
    const int64_t got = decode_symbol(dec, m, syms[i]);
    ASSERT_EQ(got, syms[i].value) << "symbol " << i << " of " << syms.size();
  }
  EXPECT_FALSE(dec.overrun());
  EXPECT_LE(dec.position(), bytes.size());
}

// A mixed script: skewed contexts, long runs, bypass of widths 1..24 and the binarisations.
std::vector<Symbol> mixed_script(uint32_t seed, size_t n, size_t max_run = 200) {
  std::mt19937 rng(seed);
  // P(bit = 1) per context: fair, skewed both ways, very skewed.
  static constexpr std::array<double, kContexts> kP1 = {0.5, 0.1, 0.9, 0.01, 0.99, 0.001, 0.3, 0.999};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::geometric_distribution<int64_t> geo(0.05);
  std::vector<Symbol> syms;
  syms.reserve(n);
  while (syms.size() < n) {
    const uint32_t what = rng() % 16;
    if (what < 8) {
      const int ctx = static_cast<int>(rng() % kContexts);
      syms.push_back({Kind::kBit, ctx, u(rng) < kP1[ctx] ? 1 : 0});
    } else if (what < 10) {
      const int w = 1 + static_cast<int>(rng() % 24);
      syms.push_back({Kind::kBypass, w, static_cast<int64_t>(rng() & ((1u << w) - 1))});
    } else if (what == 10) {
      syms.push_back({Kind::kTree, 0, static_cast<int64_t>(rng() % (1u << kTreeBits))});
    } else if (what == 11) {
      syms.push_back({Kind::kGolomb, 0, std::min<int64_t>(geo(rng), 0xFFFFFFFE)});
    } else if (what == 12) {
      const int64_t mag = std::min<int64_t>(geo(rng), 0xFFFFFFFE);
      syms.push_back({Kind::kSigned, 0, (rng() & 1) ? -mag : mag});
    } else {
      // A run of one bit value in one context: exercises long runs and 0xFF bytes held back.
      const int ctx = static_cast<int>(rng() % kContexts);
      const int bit = static_cast<int>(rng() & 1);
      const size_t len = 1 + rng() % max_run;
      for (size_t i = 0; i < len; ++i) syms.push_back({Kind::kBit, ctx, bit});
    }
  }
  return syms;
}

size_t longest_run_of(const std::vector<uint8_t>& bytes, uint8_t b) {
  size_t best = 0, cur = 0;
  for (uint8_t x : bytes) {
    cur = (x == b) ? cur + 1 : 0;
    best = std::max(best, cur);
  }
  return best;
}

double entropy_bits(double p) { return -(p * std::log2(p) + (1 - p) * std::log2(1 - p)); }

// ---------------------------------------------------------------------------------------------
// 1. Round trips of bits.

TEST(EntropyRoundTrip, EmptyStream) {
  const std::vector<Symbol> none;
  const auto bytes = encode_all(none);
  expect_round_trip(none, bytes);
}

TEST(EntropyRoundTrip, SingleContextSkews) {
  for (const double p1 : {0.5, 0.9, 0.99, 0.999, 0.1, 0.01, 0.001}) {
    SCOPED_TRACE(p1);
    std::mt19937 rng(1234);
    std::bernoulli_distribution bern(p1);
    std::vector<Symbol> syms;
    for (int i = 0; i < 200000; ++i) syms.push_back({Kind::kBit, 0, bern(rng) ? 1 : 0});
    expect_round_trip(syms, encode_all(syms));
  }
}

TEST(EntropyRoundTrip, MixedContextsRunsAndBypass) {
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    const auto syms = mixed_script(seed, 300000);
    expect_round_trip(syms, encode_all(syms));
  }
}

TEST(EntropyRoundTrip, LongRunsOfSameBit) {
  // Runs of each bit value under one model (which first fights, then follows its training),
  // and runs of 1 bypass bits: those drive the coded value to the top of its interval, so the
  // encoder emits long runs of 0xFF bytes that it holds back until it knows their fate. (Carries
  // through such runs are aimed at deliberately in CarryThroughLongHeldBackFFRun.)
  std::mt19937 rng(77);
  std::vector<Symbol> syms;
  for (int round = 0; round < 40; ++round) {
    const int bit = round & 1;
    const int ctx = round % 3;
    const int len = 1000 + static_cast<int>(rng() % 20000);
    for (int i = 0; i < len; ++i) syms.push_back({Kind::kBit, ctx, bit});
    const int ones = 64 + static_cast<int>(rng() % 512);
    for (int i = 0; i < ones; ++i) syms.push_back({Kind::kBypass, 1, 1});
    for (int i = 0; i < 8; ++i) syms.push_back({Kind::kBypass, 24, 0xFFFFFF});
    // Random bits after the high run: each may or may not carry into the held-back run.
    for (int i = 0; i < 50; ++i) syms.push_back({Kind::kBypass, 8, static_cast<int64_t>(rng() & 0xFF)});
    for (int i = 0; i < 8; ++i) syms.push_back({Kind::kBypass, 24, 0});
  }
  const auto bytes = encode_all(syms);
  EXPECT_GE(longest_run_of(bytes, 0xFF), 16u) << "the script should produce long 0xFF runs";
  EXPECT_GE(longest_run_of(bytes, 0x00), 16u);
  expect_round_trip(syms, bytes);
}

TEST(EntropyRoundTrip, CarryThroughLongHeldBackFFRun) {
  // Aim the coder at a value just above a byte boundary: head, then 0x00 x K, then random.
  // Decoding those bytes yields the symbols whose interval holds that value; re-encoding
  // them walks along the boundary, so the encoder's low sits just below it (..FF FF FF held
  // back) and later crosses it, turning the whole held-back run into 00 with a carry.
  // The output must reproduce the aimed-at bytes, and the symbols must round-trip.
  for (uint32_t seed = 0; seed < 300; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    std::vector<uint8_t> target;
    const size_t head = 1 + rng() % 6, zeros = 4 + rng() % 40, tail = 64;
    for (size_t i = 0; i < head; ++i) target.push_back(static_cast<uint8_t>(rng()));
    target[0] = static_cast<uint8_t>(target[0] % 0xFF);  // the first code word is < range
    target.back() = static_cast<uint8_t>(1 + target.back() % 0xFF);
    target.insert(target.end(), zeros, 0x00);
    for (size_t i = 0; i < tail; ++i) target.push_back(static_cast<uint8_t>(rng()));

    std::vector<Symbol> syms;
    {
      RangeDecoder dec;
      dec.set_input(target.data(), target.size());
      dec.start();
      Models m;
      const size_t want = head + zeros + tail / 2;
      while (dec.position() < want) {
        Symbol s{Kind::kBit, static_cast<int>(rng() % kContexts), 0};
        if (rng() % 3 == 0) s = {Kind::kBypass, 1 + static_cast<int>(rng() % 24), 0};
        s.value = decode_symbol(dec, m, s);
        syms.push_back(s);
      }
      ASSERT_FALSE(dec.overrun());
    }
    const auto bytes = encode_all(syms);
    const size_t check = head + zeros + tail / 4;
    ASSERT_GE(bytes.size(), check);
    EXPECT_TRUE(std::equal(target.begin(), target.begin() + static_cast<std::ptrdiff_t>(check), bytes.begin()))
        << "the re-encoded stream should start with the bytes it was aimed at";
    ASSERT_NO_FATAL_FAILURE(expect_round_trip(syms, bytes));
  }
}

TEST(EntropyRoundTrip, BypassAllWidths) {
  std::mt19937 rng(5);
  std::vector<Symbol> syms;
  for (int rep = 0; rep < 2000; ++rep) {
    for (int w = 1; w <= 24; ++w) {
      const uint32_t mask = (1u << w) - 1;
      // Random values plus the extremes of each width.
      const uint32_t pick = rng() % 4;
      const uint32_t v = pick == 0 ? 0 : pick == 1 ? mask : (rng() & mask);
      syms.push_back({Kind::kBypass, w, v});
      syms.push_back({Kind::kBit, w % kContexts, static_cast<int64_t>(rng() % 8 == 0)});
    }
  }
  expect_round_trip(syms, encode_all(syms));
}

TEST(EntropyRoundTrip, BypassIgnoresHighBitsOfValue) {
  // encode_bypass codes the low nbits only.
  RangeEncoder enc;
  enc.encode_bypass(0xABCDEF12u, 8);
  enc.encode_bypass(0xFFFFFFFFu, 3);
  const auto bytes = enc.finish();
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  EXPECT_EQ(dec.decode_bypass(8), 0x12u);
  EXPECT_EQ(dec.decode_bypass(3), 0x7u);
  EXPECT_FALSE(dec.overrun());
}

// ---------------------------------------------------------------------------------------------
// 2. Efficiency.

TEST(EntropyEfficiency, IidSourceNearEntropy) {
  constexpr double kP1 = 0.05;
  constexpr int kN = 1000000;
  std::mt19937 rng(99);
  std::bernoulli_distribution bern(kP1);
  RangeEncoder enc;
  BitModel m;
  std::vector<int> bits(kN);
  int ones = 0;
  for (int i = 0; i < kN; ++i) {
    bits[i] = bern(rng) ? 1 : 0;
    ones += bits[i];
    enc.encode(bits[i], m);
  }
  const double reported = enc.cost()[0];
  const auto bytes = enc.finish();
  const double actual_bits = 8.0 * bytes.size();
  const double h = kN * entropy_bits(kP1);
  EXPECT_LE(actual_bits, h * 1.03 + 8 * 8) << "actual " << actual_bits << " bits, n*H " << h;
  // An i.i.d. sample cannot be coded much below the entropy of its own symbol frequencies.
  const double h_sample = kN * entropy_bits(static_cast<double>(ones) / kN);
  EXPECT_GE(actual_bits, h_sample * 0.99);
  EXPECT_NEAR(reported, actual_bits, actual_bits * 0.01) << "reported cost vs actual size";

  // And it still decodes.
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  BitModel dm;
  for (int i = 0; i < kN; ++i) ASSERT_EQ(dec.decode(dm), bits[i]) << i;
  EXPECT_FALSE(dec.overrun());
  // The decoder accumulates the same information content as the encoder.
  EXPECT_NEAR(dec.cost()[0], reported, 1e-6 * reported);
}

TEST(EntropyEfficiency, BypassCostsOneBitEach) {
  std::mt19937 rng(3);
  RangeEncoder enc;
  long total = 0;
  for (int i = 0; i < 100000; ++i) {
    const int w = 1 + static_cast<int>(rng() % 24);
    enc.encode_bypass(rng(), w);
    total += w;
  }
  EXPECT_DOUBLE_EQ(enc.cost()[0], static_cast<double>(total));
  const auto bytes = enc.finish();
  EXPECT_LE(8.0 * bytes.size(), total * 1.001 + 8 * 8);
  EXPECT_GE(8.0 * bytes.size(), static_cast<double>(total));
}

TEST(EntropyEfficiency, CostCategories) {
  // Costs go to the category current when the symbol is coded; the decoder mirrors them.
  std::mt19937 rng(8);
  std::vector<int> bits(30000), cats(30000);
  RangeEncoder enc;
  std::array<BitModel, 3> em{};
  for (size_t i = 0; i < bits.size(); ++i) {
    cats[i] = static_cast<int>(rng() % 3);
    bits[i] = (rng() % 10) < static_cast<uint32_t>(cats[i] * 4) ? 1 : 0;
    enc.set_category(static_cast<unsigned>(cats[i]) * 2);
    enc.encode(bits[i], em[cats[i]]);
  }
  const auto ecost = enc.cost();
  const auto bytes = enc.finish();
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  std::array<BitModel, 3> dm{};
  for (size_t i = 0; i < bits.size(); ++i) {
    dec.set_category(static_cast<unsigned>(cats[i]) * 2);
    ASSERT_EQ(dec.decode(dm[cats[i]]), bits[i]);
  }
  double sum = 0;
  for (unsigned c = 0; c < 8; ++c) {
    EXPECT_NEAR(dec.cost()[c], ecost[c], 1e-9 * (1 + ecost[c])) << c;
    if (c % 2 == 1 || c > 4) {
      EXPECT_EQ(ecost[c], 0.0) << c;
    }
    sum += ecost[c];
  }
  EXPECT_GT(ecost[0], 0.0);
  EXPECT_GT(ecost[2], 0.0);
  EXPECT_GT(ecost[4], 0.0);
  EXPECT_NEAR(sum, 8.0 * bytes.size(), 0.02 * 8.0 * bytes.size() + 64);
}

TEST(EntropyEfficiency, CostBitsMatchesLog2) {
  // cost_bits is a table; it should track -log2(p) closely wherever p is not tiny.
  for (uint32_t p = 32; p < kProbOne; p += 7) {
    const double exact = -std::log2(static_cast<double>(p) / kProbOne);
    const double got = cost_bits(p);
    // Within half a table step (32 units of p) of the exact cost.
    const double lo = -std::log2(std::min<double>(p + 32, kProbOne) / kProbOne);
    const double hi = -std::log2(std::max<double>(p - 32, 1) / kProbOne);
    ASSERT_GE(got, lo - 1e-6) << p << " exact " << exact;
    ASSERT_LE(got, hi + 1e-6) << p << " exact " << exact;
  }
}

// ---------------------------------------------------------------------------------------------
// 3. Binarisations.

template <int kBits>
void tree_round_trip(uint32_t seed, bool skewed) {
  std::mt19937 rng(seed);
  constexpr uint32_t kSize = 1u << kBits;
  std::vector<uint32_t> values;
  std::geometric_distribution<uint32_t> geo(0.3);
  for (int i = 0; i < 20000; ++i) values.push_back(skewed ? std::min(geo(rng), kSize - 1) : rng() % kSize);
  values.push_back(0);
  values.push_back(kSize - 1);
  RangeEncoder enc;
  auto em = std::make_unique<TreeModel<kBits>>();
  for (uint32_t v : values) em->encode(enc, v);
  const auto bytes = enc.finish();
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  auto dm = std::make_unique<TreeModel<kBits>>();
  for (size_t i = 0; i < values.size(); ++i) ASSERT_EQ(dm->decode(dec), values[i]) << kBits << " bits, value " << i;
  EXPECT_FALSE(dec.overrun());
}

TEST(EntropyBinarization, TreeModelRoundTrip) {
  for (bool skewed : {false, true}) {
    tree_round_trip<1>(1, skewed);
    tree_round_trip<2>(2, skewed);
    tree_round_trip<3>(3, skewed);
    tree_round_trip<5>(4, skewed);
    tree_round_trip<8>(5, skewed);
    tree_round_trip<12>(6, skewed);
    tree_round_trip<16>(7, skewed);
  }
}

TEST(EntropyBinarization, TreeModelLearnsDistribution) {
  // A tree model over a peaked distribution costs well under its kBits per value.
  std::mt19937 rng(11);
  RangeEncoder enc;
  TreeModel<8> m;
  constexpr int kN = 50000;
  for (int i = 0; i < kN; ++i) m.encode(enc, (rng() % 10 == 0) ? rng() % 256 : 42);
  const auto bytes = enc.finish();
  EXPECT_LT(8.0 * bytes.size(), 0.25 * 8 * kN);
}

std::vector<uint32_t> golomb_values(uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint32_t> v = {0, 1, 2, 3, 0, 0, 1, 0xFFFFFFFEu, 0xFFFFFFFDu, 0x7FFFFFFFu, 0x80000000u,
                             0x80000001u, 0xFFFFFFFEu, 0};
  for (int b = 0; b < 32; ++b) {
    const uint64_t p = uint64_t{1} << b;
    for (int64_t d = -2; d <= 2; ++d) {
      const int64_t x = static_cast<int64_t>(p) + d;
      if (x >= 0 && x <= 0xFFFFFFFEll) v.push_back(static_cast<uint32_t>(x));
    }
  }
  for (double q : {0.9, 0.5, 0.1, 0.01, 0.0001}) {
    std::geometric_distribution<uint64_t> geo(q);
    for (int i = 0; i < 5000; ++i) v.push_back(static_cast<uint32_t>(std::min<uint64_t>(geo(rng), 0xFFFFFFFEu)));
  }
  for (int i = 0; i < 5000; ++i) v.push_back(std::min<uint32_t>(rng(), 0xFFFFFFFEu));
  for (int i = 0; i < 5000; ++i) v.push_back(rng() >> (rng() % 32));
  std::shuffle(v.begin() + 14, v.end(), rng);
  return v;
}

TEST(EntropyBinarization, GolombModelRoundTrip) {
  const auto values = golomb_values(21);
  RangeEncoder enc;
  GolombModel em;
  for (uint32_t v : values) em.encode(enc, v);
  const auto bytes = enc.finish();
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  GolombModel dm;
  for (size_t i = 0; i < values.size(); ++i) ASSERT_EQ(dm.decode(dec), values[i]) << i;
  EXPECT_FALSE(dec.overrun());
  EXPECT_LE(dec.position(), bytes.size());
}

TEST(EntropyBinarization, GolombSingleValues) {
  // Each value alone in a stream (fresh models), the smallest and the largest in particular.
  for (uint32_t value : {0u, 1u, 2u, 0xFFu, 0x100u, 0xFFFFu, 0x7FFFFFFFu, 0xFFFFFFFDu, 0xFFFFFFFEu}) {
    RangeEncoder enc;
    GolombModel em;
    em.encode(enc, value);
    const auto bytes = enc.finish();
    RangeDecoder dec;
    dec.set_input(bytes.data(), bytes.size());
    dec.start();
    GolombModel dm;
    EXPECT_EQ(dm.decode(dec), value);
    EXPECT_FALSE(dec.overrun()) << value;
  }
}

TEST(EntropyBinarization, BoundedSignedGolombRoundTrip) {
  // Ranges of every shape: a single value, one side closed, magnitudes at the bound (where the
  // unary bucket has no terminator) and up to 2^61; two bin sets, as a modelling layer picks.
  std::mt19937_64 rng(12);
  struct Sym {
    int64_t value, lo, hi;
    int bins;
  };
  std::vector<Sym> syms = {{0, 0, 0, 0},           {0, -5, 0, 0},  {-5, -5, 0, 1},           {7, 0, 7, 0},
                           {8, 0, 8, 1},           {-1, -1, 1, 0}, {1, -1, 1, 1},            {3, -4, 3, 0},
                           {int64_t{1} << 61, -3, int64_t{1} << 61, 1}, {-(int64_t{1} << 40) + 1, -(int64_t{1} << 40), 2, 0}};
  for (int i = 0; i < 20000; ++i) {
    const int64_t lo = -static_cast<int64_t>(rng() >> (4 + rng() % 60));
    const int64_t hi = static_cast<int64_t>(rng() >> (4 + rng() % 60));
    std::geometric_distribution<int64_t> geo(0.2);
    int64_t v = (rng() & 1) ? geo(rng) : -geo(rng);
    if (rng() % 8 == 0) v = (rng() & 1) ? hi : lo;
    syms.push_back({std::clamp(v, lo, hi), lo, hi, static_cast<int>(rng() % 2)});
  }
  RangeEncoder enc;
  BoundedSignedGolomb em;
  std::array<BoundedSignedBins, 2> eb{};
  for (const Sym& s : syms) em.encode(enc, eb[s.bins], s.value, s.lo, s.hi);
  const auto bytes = enc.finish();
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  BoundedSignedGolomb dm;
  std::array<BoundedSignedBins, 2> db{};
  for (size_t i = 0; i < syms.size(); ++i)
    ASSERT_EQ(dm.decode(dec, db[syms[i].bins], syms[i].lo, syms[i].hi), syms[i].value) << i;
  EXPECT_FALSE(dec.overrun());
}

TEST(EntropyBinarization, BoundedSignedGolombUsesTheBounds) {
  // What the range rules out costs nothing: a forced value, the sign of a one-sided range, and
  // the terminator of the last bucket.
  auto cost = [](int64_t v, int64_t lo, int64_t hi) {
    RangeEncoder enc;
    BoundedSignedGolomb g;
    BoundedSignedBins b;
    g.encode(enc, b, v, lo, hi);
    double c = 0;
    for (double x : enc.cost()) c += x;
    return c;
  };
  EXPECT_EQ(cost(0, 0, 0), 0.0);
  EXPECT_LT(cost(3, 0, 3), cost(3, -3, 3));
  EXPECT_LT(cost(3, 0, 3), cost(3, 0, 4));
  // Hostile bits: whatever is decoded from noise, the unary loop stops at the bound's bucket.
  std::vector<uint8_t> noise(64, 0xFF);
  RangeDecoder dec;
  dec.set_input(noise.data(), noise.size());
  dec.start();
  BoundedSignedGolomb g;
  BoundedSignedBins b;
  const int64_t v = g.decode(dec, b, -1000, 1000);
  EXPECT_LT(v < 0 ? -v : v, 2048);
}

TEST(EntropyBinarization, GolombGeometricIsCompact) {
  // A geometric source with mean ~19 (entropy ~5.7 bits) must cost far less than 32 bits.
  std::mt19937 rng(4);
  std::geometric_distribution<uint32_t> geo(0.05);
  RangeEncoder enc;
  GolombModel m;
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) m.encode(enc, geo(rng));
  const auto bytes = enc.finish();
  const double q = 0.05;
  const double h = entropy_bits(q) / q;  // entropy of a geometric distribution in bits
  EXPECT_LT(8.0 * bytes.size() / kN, h * 1.15);
}

TEST(EntropyBinarization, SignedGolombRoundTrip) {
  std::mt19937 rng(31);
  constexpr int64_t kMin32 = std::numeric_limits<int32_t>::min();
  constexpr int64_t kMax32 = std::numeric_limits<int32_t>::max();
  std::vector<int64_t> values = {0, 1, -1, 2, -2, kMin32, kMax32, kMin32 + 1, kMax32 - 1, 0, 0, -1,
                                 // the documented extremes: |v| - 1 up to 2^32 - 2
                                 0xFFFFFFFFll, -0xFFFFFFFFll, 0xFFFFFFFEll, -0xFFFFFFFEll};
  std::geometric_distribution<int64_t> geo(0.02);
  for (int i = 0; i < 20000; ++i) {
    const int64_t mag = geo(rng);
    values.push_back((rng() & 1) ? -mag : mag);
  }
  for (int i = 0; i < 5000; ++i) values.push_back(static_cast<int32_t>(rng()));
  std::shuffle(values.begin() + 4, values.end(), rng);

  RangeEncoder enc;
  SignedGolombModel em;
  for (int64_t v : values) em.encode(enc, v);
  const auto bytes = enc.finish();
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  SignedGolombModel dm;
  for (size_t i = 0; i < values.size(); ++i) ASSERT_EQ(dm.decode(dec), values[i]) << i;
  EXPECT_FALSE(dec.overrun());
}

// ---------------------------------------------------------------------------------------------
// 4. Exactness on prefixes.

TEST(EntropyPrefix, EveryPrefixDecodesExactlyUntilOverrun) {
  for (uint32_t seed = 100; seed < 140; ++seed) {
    SCOPED_TRACE(seed);
    const auto syms = mixed_script(seed, 100 + seed % 7 * 150, 4);
    const auto bytes = encode_all(syms);
    ASSERT_LE(bytes.size(), 4000u);
    size_t prev_good = 0;
    for (size_t len = 0; len <= bytes.size(); ++len) {
      // Exactly `len` bytes on the heap so that a read beyond them is caught by ASan.
      auto buf = std::make_unique<uint8_t[]>(len);
      std::copy(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(len), buf.get());
      RangeDecoder dec;
      dec.set_input(buf.get(), len);
      dec.start();
      Models m;
      size_t good = 0;  // symbols decoded with overrun() still false after them
      for (size_t i = 0; i < syms.size(); ++i) {
        const bool before = dec.overrun();
        const int64_t got = decode_symbol(dec, m, syms[i]);
        if (!dec.overrun()) {
          ASSERT_FALSE(before) << "overrun() must stay set";
          ASSERT_EQ(got, syms[i].value) << "len " << len << " symbol " << i;
          ++good;
        }
      }
      // Once set, overrun stays set, so the good symbols are a prefix; more bytes never fewer.
      EXPECT_GE(good, prev_good) << len;
      prev_good = good;
      if (len == bytes.size()) {
        EXPECT_EQ(good, syms.size());
        EXPECT_FALSE(dec.overrun());
        EXPECT_LE(dec.position(), bytes.size());
      } else if (dec.overrun()) {
        EXPECT_GT(dec.position(), len);
      }
    }
  }
}

TEST(EntropyPrefix, ZeroLengthStreamNeedsNoBytesBeyondItself) {
  // A stream with no symbols decodes to nothing with no overrun from its own bytes.
  RangeEncoder enc;
  const auto bytes = enc.finish();
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  EXPECT_FALSE(dec.overrun());
  EXPECT_LE(dec.position(), bytes.size());
}

// ---------------------------------------------------------------------------------------------
// 5. Transactions over growing input.

struct Event {
  size_t begin, end;  // symbol range
};

std::vector<Event> split_events(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Event> ev;
  size_t i = 0;
  while (i < n) {
    const size_t len = std::min<size_t>(n - i, 1 + rng() % 12);
    ev.push_back({i, i + len});
    i += len;
  }
  return ev;
}

// Decodes `syms` from `bytes` delivered `chunk` bytes at a time, event by event, rolling an
// event back and retrying it whenever it ran out of input. Returns the number of retries.
size_t transactional_decode(const std::vector<Symbol>& syms, const std::vector<Event>& events,
                            const std::vector<uint8_t>& bytes, size_t chunk, std::vector<int64_t>& out,
                            std::array<double, 16>& cost_out) {
  RangeDecoder dec;
  ModelUndoLog log;
  dec.set_undo_log(&log);
  Models m;
  size_t avail = std::min(chunk, bytes.size());
  dec.set_input(bytes.data(), avail);
  size_t retries = 0;
  auto grow = [&] {
    EXPECT_LT(avail, bytes.size()) << "overrun with the whole stream available";
    avail = std::min(avail + chunk, bytes.size());
    dec.set_input(bytes.data(), avail);
    ++retries;
  };
  // Starting is a transaction of its own.
  for (;;) {
    const auto cp = dec.save();
    dec.start();
    if (!dec.overrun()) break;
    dec.restore(cp);
    if (avail == bytes.size()) return retries;
    grow();
  }
  size_t e = 0;
  std::vector<int64_t> pending;
  while (e < events.size()) {
    const auto cp = dec.save();
    pending.clear();
    for (size_t i = events[e].begin; i < events[e].end; ++i) pending.push_back(decode_symbol(dec, m, syms[i]));
    if (dec.overrun()) {
      dec.restore(cp);
      log.rollback();
      if (avail == bytes.size()) return retries;
      grow();
      continue;
    }
    log.clear();
    out.insert(out.end(), pending.begin(), pending.end());
    ++e;
  }
  EXPECT_FALSE(dec.overrun());
  EXPECT_LE(dec.position(), bytes.size());
  cost_out = dec.cost();
  return retries;
}

TEST(EntropyTransactions, ChunkedInputWithRollback) {
  for (uint32_t seed = 7; seed < 10; ++seed) {
    const auto syms = mixed_script(seed, 20000, 8);
    const auto events = split_events(syms.size(), seed * 3);
    std::array<double, 16> ecost{};
    const auto bytes = encode_all(syms, &ecost);
    for (size_t chunk : {size_t{1}, size_t{7}, size_t{100}}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << " chunk " << chunk);
      std::vector<int64_t> out;
      std::array<double, 16> dcost{};
      const size_t retries = transactional_decode(syms, events, bytes, chunk, out, dcost);
      ASSERT_EQ(out.size(), syms.size());
      for (size_t i = 0; i < syms.size(); ++i) ASSERT_EQ(out[i], syms[i].value) << i;
      // Some events must have been retried, or the test would not exercise rollback.
      EXPECT_GE(retries, (bytes.size() - 1) / chunk / 2);
      // Restored checkpoints also restore the cost, so it equals the encoder's.
      EXPECT_NEAR(dcost[0], ecost[0], 1e-6 * ecost[0]);
    }
  }
}

TEST(EntropyTransactions, RollbackRestoresModelsExactly) {
  // After a rolled-back event the models are bit-identical to those before it.
  const auto syms = mixed_script(55, 5000, 8);
  const auto bytes = encode_all(syms);
  RangeDecoder dec;
  ModelUndoLog log;
  dec.set_undo_log(&log);
  const size_t half = bytes.size() / 2;
  dec.set_input(bytes.data(), half);
  dec.start();
  Models m;
  size_t i = 0;
  for (; i < syms.size(); ++i) {
    // Snapshot models, decode one symbol, and keep going while it did not overrun.
    const Models before = m;
    const auto cp = dec.save();
    decode_symbol(dec, m, syms[i]);
    if (dec.overrun()) {
      dec.restore(cp);
      log.rollback();
      for (int c = 0; c < kContexts; ++c) {
        EXPECT_EQ(m.bits[c].p0, before.bits[c].p0);
        EXPECT_EQ(m.bits[c].count, before.bits[c].count);
      }
      EXPECT_FALSE(dec.overrun());
      EXPECT_EQ(dec.position(), cp.pos);
      // The rolled-back models must decode the rest correctly once all bytes are there.
      dec.set_input(bytes.data(), bytes.size());
      break;
    }
    log.clear();
  }
  ASSERT_LT(i, syms.size()) << "half the stream should not hold all symbols";
  for (; i < syms.size(); ++i) ASSERT_EQ(decode_symbol(dec, m, syms[i]), syms[i].value) << i;
  EXPECT_FALSE(dec.overrun());
}

TEST(EntropyTransactions, UndoLogRecordsRepeatedChangesOfOneModel) {
  // Several changes of the same model inside one event: rollback restores the first state.
  BitModel a;
  for (int i = 0; i < 5; ++i) a.update(1);
  const BitModel original = a;
  ModelUndoLog log;
  for (int i = 0; i < 20; ++i) {
    log.record(&a);
    a.update(i % 3 == 0);
  }
  log.rollback();
  EXPECT_EQ(a.p0, original.p0);
  EXPECT_EQ(a.count, original.count);
  // A cleared log undoes nothing.
  log.record(&a);
  a.update(0);
  const BitModel changed = a;
  log.clear();
  log.rollback();
  EXPECT_EQ(a.p0, changed.p0);
}

// ---------------------------------------------------------------------------------------------
// 6. Hostile input.

TEST(EntropyHostile, GarbageNeverCrashesAndStaysInRange) {
  std::mt19937 rng(666);
  for (int trial = 0; trial < 300; ++trial) {
    const size_t len = trial < 100 ? static_cast<size_t>(trial) : 1 + rng() % 4096;
    // Exact-size heap buffer: ASan reports any read past it.
    auto buf = std::make_unique<uint8_t[]>(len);
    const int flavour = trial % 4;
    for (size_t i = 0; i < len; ++i) {
      buf[i] = flavour == 0 ? static_cast<uint8_t>(rng()) : flavour == 1 ? 0xFF : flavour == 2 ? 0x00 : 0x80;
    }
    RangeDecoder dec;
    dec.set_input(buf.get(), len);
    dec.start();
    TreeModel<1> t1;
    TreeModel<7> t7;
    TreeModel<13> t13;
    GolombModel g;
    SignedGolombModel sg;
    BitModel b;
    for (int i = 0; i < 2000; ++i) {
      switch (rng() % 7) {
        case 0: ASSERT_LT(t1.decode(dec), 2u); break;
        case 1: ASSERT_LT(t7.decode(dec), 1u << 7); break;
        case 2: ASSERT_LT(t13.decode(dec), 1u << 13); break;
        case 3: ASSERT_LE(g.decode(dec), 0xFFFFFFFEu); break;
        case 4: {
          const int64_t v = sg.decode(dec);
          ASSERT_LE(v, 0xFFFFFFFFll);
          ASSERT_GE(v, -0xFFFFFFFFll);
          break;
        }
        case 5: ASSERT_LE(dec.decode(b), 1); break;
        case 6: {
          const int w = 1 + static_cast<int>(rng() % 24);
          ASSERT_LT(dec.decode_bypass(w), 1u << w);
          break;
        }
      }
    }
    // Thousands of symbols need more bytes than a short garbage buffer holds.
    if (len < 64) {
      EXPECT_TRUE(dec.overrun()) << len;
    }
    if (dec.overrun()) {
      EXPECT_GT(dec.position(), len);
    }
  }
}

TEST(EntropyHostile, AllOnesMaximisesGolombBuckets) {
  // 0xFF bytes drive the decoder toward 1 bits: the bucket cap must stop the unary prefix.
  std::vector<uint8_t> ff(1 << 16, 0xFF);
  RangeDecoder dec;
  dec.set_input(ff.data(), ff.size());
  dec.start();
  GolombModel g;
  for (int i = 0; i < 5000; ++i) ASSERT_LE(g.decode(dec), 0xFFFFFFFEu);
}

TEST(EntropyHostile, ZeroLengthInput) {
  for (int variant = 0; variant < 2; ++variant) {
    // A null pointer, and a zero-size heap block (ASan flags any byte read from it).
    std::unique_ptr<uint8_t[]> block(variant == 0 ? nullptr : new uint8_t[0]);
    RangeDecoder dec;
    dec.set_input(block.get(), 0);
    EXPECT_FALSE(dec.overrun());
    dec.start();
    EXPECT_TRUE(dec.overrun());
    EXPECT_EQ(dec.position(), 4u);  // four bytes were wanted, none read
    BitModel b;
    GolombModel g;
    SignedGolombModel sg;
    TreeModel<6> t;
    EXPECT_LE(dec.decode(b), 1);
    EXPECT_LE(g.decode(dec), 0xFFFFFFFEu);
    const int64_t s = sg.decode(dec);
    EXPECT_LE(s, 0xFFFFFFFFll);
    EXPECT_GE(s, -0xFFFFFFFFll);
    EXPECT_LT(t.decode(dec), 64u);
    EXPECT_LT(dec.decode_bypass(24), 1u << 24);
    EXPECT_TRUE(dec.overrun());
  }
}

// ---------------------------------------------------------------------------------------------
// 7. BitModel adaptation.

TEST(EntropyBitModel, StartsAtOneHalf) {
  BitModel m;
  EXPECT_EQ(m.p0, kProbOne / 2);
}

TEST(EntropyBitModel, ManyZerosApproachUpperClampWithoutReachingOne) {
  BitModel m;
  uint16_t prev = m.p0;
  for (int i = 0; i < 100000; ++i) {
    m.update(0);
    ASSERT_GE(m.p0, prev) << "zeros must never lower P(0)";
    ASSERT_LT(m.p0, kProbOne);
    ASSERT_LE(m.p0, kProbOne - 31);
    prev = m.p0;
  }
  // The slowest rate is 1/128: it stops moving once kProbOne - p0 < 128.
  EXPECT_GE(m.p0, kProbOne - 128);
  EXPECT_GT(m.p0, kProbOne * 0.99);
}

TEST(EntropyBitModel, ManyOnesApproachLowerClampWithoutReachingZero) {
  BitModel m;
  uint16_t prev = m.p0;
  for (int i = 0; i < 100000; ++i) {
    m.update(1);
    ASSERT_LE(m.p0, prev) << "ones must never raise P(0)";
    ASSERT_GT(m.p0, 0u);
    ASSERT_GE(m.p0, 31u);
    prev = m.p0;
  }
  EXPECT_LE(m.p0, 128u);
}

TEST(EntropyBitModel, StaysInsideBoundsOnAnySequence) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    BitModel m;
    const uint32_t bias = rng() % 1001;  // P(1) in thousandths
    for (int i = 0; i < 5000; ++i) {
      m.update(rng() % 1000 < bias ? 1 : 0);
      ASSERT_GE(m.p0, 31u);
      ASSERT_LE(m.p0, kProbOne - 31);
    }
  }
}

TEST(EntropyBitModel, ConvergesToSourceProbability) {
  for (const double p1 : {0.5, 0.2, 0.05}) {
    std::mt19937 rng(23);
    std::bernoulli_distribution bern(p1);
    BitModel m;
    double avg = 0;
    constexpr int kWarm = 2000, kN = 200000;
    for (int i = 0; i < kWarm + kN; ++i) {
      m.update(bern(rng) ? 1 : 0);
      if (i >= kWarm) avg += static_cast<double>(m.p0) / kProbOne;
    }
    avg /= kN;
    EXPECT_NEAR(avg, 1.0 - p1, 0.01) << p1;
  }
}

TEST(EntropyBitModel, FastThenSlowAdaptation) {
  // A fresh model moves a lot on its first symbol; a settled one only refines.
  BitModel fresh;
  fresh.update(0);
  const int first_step = fresh.p0 - static_cast<int>(kProbOne / 2);
  BitModel settled;
  for (int i = 0; i < 1000; ++i) settled.update(i & 1);
  const int before = settled.p0;
  const int slow_before = settled.slow;
  settled.update(0);
  const int late_step = settled.p0 - before;
  const int slow_step = settled.slow - slow_before;
  EXPECT_GT(first_step, 0);
  EXPECT_GT(late_step, 0);
  // The coded estimate is the mean of a fast (shift 4) and a slow (shift 7) one: it keeps
  // reacting, but much less than at first, and its slow half only refines.
  EXPECT_GT(first_step, 5 * late_step);
  EXPECT_GT(first_step, 20 * slow_step);
  // A settled model near 1/2 stays near 1/2 on an alternating sequence.
  EXPECT_NEAR(static_cast<double>(before) / kProbOne, 0.5, 0.05);
}


// ---------------------------------------------------------------------------------------------
// Bits coded with a given probability (encode_p / decode_p), mixed with model-coded bits, and
// the undo-logged update that adapts a model after such a bit.

TEST(EntropyGivenProbability, RandomBitsAtRandomProbabilitiesRoundTrip) {
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<uint32_t> prob(1, kProbOne - 1);
  std::uniform_int_distribution<int> pick(0, 9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  struct Coded {
    int kind;  // 0 given probability, 1 model bit, 2 bypass byte
    uint32_t p0;
    int value;
  };
  std::vector<Coded> script;
  for (int i = 0; i < 200000; ++i) {
    const int kind = pick(rng) < 7 ? 0 : (pick(rng) < 8 ? 1 : 2);
    uint32_t p0 = prob(rng);
    // The extremes, where one symbol gets a single step of the range.
    if (i % 97 == 0) p0 = 1;
    if (i % 89 == 0) p0 = kProbOne - 1;
    // Mostly the likely symbol, sometimes the unlikely one, also at the extremes.
    const double p_zero = static_cast<double>(p0) / kProbOne;
    const int value = kind == 2 ? static_cast<int>(rng() & 0xFF) : (unit(rng) < p_zero ? 0 : 1);
    script.push_back({kind, p0, (i % 1000 == 0 && kind == 0) ? 1 - value : value});
  }
  RangeEncoder enc;
  BitModel em;
  for (const Coded& c : script) {
    if (c.kind == 0) enc.encode_p(c.value, c.p0);
    if (c.kind == 1) enc.encode(c.value, em);
    if (c.kind == 2) enc.encode_bypass(static_cast<uint32_t>(c.value), 8);
  }
  const std::vector<uint8_t> bytes = enc.finish();
  RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  BitModel dm;
  for (size_t i = 0; i < script.size(); ++i) {
    const Coded& c = script[i];
    int got = 0;
    if (c.kind == 0) got = dec.decode_p(c.p0);
    if (c.kind == 1) got = dec.decode(dm);
    if (c.kind == 2) got = static_cast<int>(dec.decode_bypass(8));
    ASSERT_EQ(got, c.value) << "symbol " << i << " p0 " << c.p0;
  }
  EXPECT_FALSE(dec.overrun());
  EXPECT_EQ(dm.p0, em.p0);
}

TEST(EntropyGivenProbability, CostFollowsTheGivenProbability) {
  // A skewed source coded at its own probability costs about its entropy; at the mirrored
  // probability far more: the given probability is the one the engine uses.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const uint32_t p0 = kProbOne * 9 / 10;
  std::vector<int> bits(50000);
  for (int& b : bits) b = unit(rng) < 0.9 ? 0 : 1;
  RangeEncoder right, wrong;
  for (int b : bits) {
    right.encode_p(b, p0);
    wrong.encode_p(b, kProbOne - p0);
  }
  const double entropy = -(0.9 * std::log2(0.9) + 0.1 * std::log2(0.1)) * bits.size();
  const size_t right_bytes = right.finish().size(), wrong_bytes = wrong.finish().size();
  EXPECT_LT(right_bytes * 8.0, entropy * 1.01 + 64);
  EXPECT_GT(wrong_bytes, 3 * right_bytes);
}

TEST(EntropyGivenProbability, UpdateIsUndoLogged) {
  BitModel m;
  for (int i = 0; i < 5; ++i) m.update(i & 1);
  const BitModel before = m;
  RangeDecoder dec;
  const std::vector<uint8_t> none;
  dec.set_input(none.data(), 0);
  dec.start();
  ModelUndoLog log;
  dec.set_undo_log(&log);
  dec.update(m, m, 0);
  BitModel other;
  other.fast = other.slow = other.p0 = 1000;
  dec.update(m, other, 0);  // from another model's state: what context initialisation does
  EXPECT_GT(m.p0, 1000);
  EXPECT_LT(m.p0, 30000);
  EXPECT_NE(m.p0, before.p0);
  log.rollback();
  EXPECT_EQ(m.p0, before.p0);
  EXPECT_EQ(m.fast, before.fast);
  EXPECT_EQ(m.slow, before.slow);
  EXPECT_EQ(m.count, before.count);
  // Without a log it adapts exactly as BitModel::update does.
  dec.set_undo_log(nullptr);
  BitModel twin = m;
  dec.update(m, m, 1);
  twin.update(1);
  EXPECT_EQ(m.p0, twin.p0);
}

}  // namespace
}  // namespace salient::entropy
