// Binarisation layer: integers to bins under context models (docs/style.md, "Entropy in three
// layers"). Each model class owns its BitModels; the mesh modelling picks which instance to use.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

#include "entropy/bit_model.h"
#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"

namespace salient::entropy {

/// Values in [0, 2^kBits) coded MSB first along a binary tree of models: the full
/// distribution is learnt. Decoding always yields a value in range.
template <int kBits>
class TreeModel {
 public:
  static constexpr uint32_t kSize = 1u << kBits;
  void encode(RangeEncoder& enc, uint32_t value) {
    uint32_t node = 1;
    for (int i = kBits - 1; i >= 0; --i) {
      const int bit = (value >> i) & 1u;
      enc.encode(bit, models_[node]);
      node = (node << 1) | bit;
    }
  }
  uint32_t decode(RangeDecoder& dec) {
    uint32_t node = 1;
    for (int i = 0; i < kBits; ++i) node = (node << 1) | dec.decode(models_[node]);
    return node - kSize;
  }

 private:
  std::array<BitModel, kSize> models_{};
};

/// Unsigned integers by adaptive Exp-Golomb: the bucket (bit length) in unary under its own
/// models, then the bits below the leading one, the first two of them modelled per bucket.
/// Values up to 2^32 - 2; decoding caps the bucket so hostile input cannot loop.
class GolombModel {
 public:
  static constexpr int kMaxBucket = 32;
  void encode(RangeEncoder& enc, uint32_t value) {
    const uint64_t v = uint64_t{value} + 1;
    int bucket = 0;
    while ((v >> (bucket + 1)) != 0) ++bucket;
    for (int i = 0; i < bucket; ++i) enc.encode(1, prefix_[i]);
    if (bucket < kMaxBucket) enc.encode(0, prefix_[bucket]);
    for (int i = bucket - 1; i >= 0; --i) {
      const int bit = (v >> i) & 1u;
      const int rank = bucket - 1 - i;
      if (rank < 2) {
        enc.encode(bit, suffix_[bucket][rank == 0 ? 0 : 1 + ((v >> (i + 1)) & 1u)]);
      } else {
        enc.encode_bypass(bit, 1);
      }
    }
  }
  uint32_t decode(RangeDecoder& dec) {
    int bucket = 0;
    while (bucket < kMaxBucket && dec.decode(prefix_[bucket])) ++bucket;
    uint64_t v = 1;
    for (int i = bucket - 1; i >= 0; --i) {
      const int rank = bucket - 1 - i;
      int bit;
      if (rank < 2) {
        bit = dec.decode(suffix_[bucket][rank == 0 ? 0 : 1 + (v & 1u)]);
      } else {
        bit = static_cast<int>(dec.decode_bypass(1));
      }
      v = (v << 1) | static_cast<uint64_t>(bit);
    }
    const uint64_t value = v - 1;
    return value > 0xFFFFFFFEu ? 0xFFFFFFFEu : static_cast<uint32_t>(value);
  }

 private:
  std::array<BitModel, kMaxBucket + 1> prefix_{};
  std::array<std::array<BitModel, 3>, kMaxBucket + 1> suffix_{};
};

/// The first bins of a BoundedSignedGolomb value, which the modelling layer picks per value
/// (they carry most of the information: is it zero, which sign, is it small).
struct BoundedSignedBins {
  static constexpr int kPrefix = 2;  // bucket bins held here; deeper ones are shared
  BitModel zero, sign;
  std::array<BitModel, kPrefix> prefix{};
};

/// Signed integers known to lie in [lo, hi] with lo <= 0 <= hi, as a constraint leaves them
/// (a property sum between what its children can hold). Nothing is coded when lo == hi; a
/// zero flag (1 = non-zero); the sign (1 = negative) only when both sides are open; then
/// m = |v| >= 1 as 1·b₁…b_k: the bucket k in unary, which stops without its terminating zero
/// at the bucket of the largest magnitude the side allows, then the bits below the leading
/// one, the first two modelled per bucket, the rest bypass. The zero flag, the sign and the
/// first kPrefix unary bins come from the caller's BoundedSignedBins; deeper unary bins and
/// the suffix bins belong to this object, so a rich context choice for the first bins does
/// not spread the rare deep ones thin. Decoding reads at most 62 unary bins; the value it
/// returns can exceed the bound within the last bucket, which the caller must reject.
class BoundedSignedGolomb {
 public:
  static constexpr int kMaxBucket = 62;
  void encode(RangeEncoder& enc, BoundedSignedBins& bins, int64_t value, int64_t lo, int64_t hi) {
    if (lo == hi) return;
    enc.encode(value != 0, bins.zero);
    if (value == 0) return;
    if (lo < 0 && hi > 0) enc.encode(value < 0, bins.sign);
    const uint64_t m = value < 0 ? uint64_t(0) - static_cast<uint64_t>(value) : static_cast<uint64_t>(value);
    const int top = last_bucket(value < 0 ? lo : hi);
    const int bucket = static_cast<int>(std::bit_width(m)) - 1;
    for (int i = 0; i < bucket; ++i) enc.encode(1, prefix(bins, i));
    if (bucket < top) enc.encode(0, prefix(bins, bucket));
    for (int i = bucket - 1; i >= 0; --i) {
      const int bit = static_cast<int>((m >> i) & 1u);
      const int rank = bucket - 1 - i;
      if (rank < 2) {
        enc.encode(bit, suffix_[bucket][rank == 0 ? 0 : 1 + ((m >> (i + 1)) & 1u)]);
      } else {
        enc.encode_bypass(static_cast<uint32_t>(bit), 1);
      }
    }
  }
  int64_t decode(RangeDecoder& dec, BoundedSignedBins& bins, int64_t lo, int64_t hi) {
    if (lo == hi) return 0;
    if (!dec.decode(bins.zero)) return 0;
    bool negative = lo < 0;
    if (lo < 0 && hi > 0) negative = dec.decode(bins.sign) != 0;
    const int top = last_bucket(negative ? lo : hi);
    int bucket = 0;
    while (bucket < top && dec.decode(prefix(bins, bucket))) ++bucket;
    uint64_t m = 1;
    for (int i = bucket - 1; i >= 0; --i) {
      const int rank = bucket - 1 - i;
      const int bit = rank < 2 ? dec.decode(suffix_[bucket][rank == 0 ? 0 : 1 + (m & 1u)])
                               : static_cast<int>(dec.decode_bypass(1));
      m = (m << 1) | static_cast<uint64_t>(bit);
    }
    const auto v = static_cast<int64_t>(m);  // m < 2^63
    return negative ? -v : v;
  }

 private:
  /// The bucket of the largest magnitude on a side (`bound` is lo or hi, not zero), capped.
  static int last_bucket(int64_t bound) {
    const uint64_t b = bound < 0 ? uint64_t(0) - static_cast<uint64_t>(bound) : static_cast<uint64_t>(bound);
    return std::min(static_cast<int>(std::bit_width(b)) - 1, kMaxBucket);
  }
  BitModel& prefix(BoundedSignedBins& bins, int i) {
    return i < BoundedSignedBins::kPrefix ? bins.prefix[static_cast<size_t>(i)] : prefix_[static_cast<size_t>(i)];
  }
  std::array<BitModel, kMaxBucket + 1> prefix_{};
  std::array<std::array<BitModel, 3>, kMaxBucket + 1> suffix_{};
};

/// Signed integers: zero flag, sign, then |v| - 1 by Exp-Golomb.
class SignedGolombModel {
 public:
  void encode(RangeEncoder& enc, int64_t value) {
    enc.encode(value != 0, zero_);
    if (value == 0) return;
    enc.encode(value < 0, sign_);
    magnitude_.encode(enc, static_cast<uint32_t>((value < 0 ? -value : value) - 1));
  }
  int64_t decode(RangeDecoder& dec) {
    if (!dec.decode(zero_)) return 0;
    const bool negative = dec.decode(sign_);
    const int64_t m = int64_t{magnitude_.decode(dec)} + 1;
    return negative ? -m : m;
  }

 private:
  BitModel zero_, sign_;
  GolombModel magnitude_;
};

}  // namespace salient::entropy
