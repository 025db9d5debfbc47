// Binarisation layer: integers to bins under context models (docs/style.md, "Entropy in three
// layers"). Each model class owns its BitModels; the mesh modelling picks which instance to use.
#pragma once

#include <array>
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
