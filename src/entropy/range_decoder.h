// Range decoder matching RangeEncoder, safe on hostile and on incomplete input.
//
// Reading past the bytes available never touches memory: it yields zeros and sets overrun().
// Everything decoded before overrun() became true used only genuine bytes, so a caller can
// decode an event, then accept it (no overrun) or roll it back (restore() plus the model undo
// log) and retry when more bytes have arrived: the transactional events of docs/FORMAT.md §4.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "entropy/bit_model.h"

namespace salient::entropy {

/// Records model states before their first change so a failed event can be undone.
class ModelUndoLog {
 public:
  void record(BitModel* m) { entries_.push_back({m, *m}); }
  void rollback() {
    for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) *it->model = it->saved;
    entries_.clear();
  }
  void clear() { entries_.clear(); }

 private:
  struct Entry {
    BitModel* model;
    BitModel saved;
  };
  std::vector<Entry> entries_;
};

class RangeDecoder {
 public:
  /// `data` must stay valid (and may grow, see set_input) while the decoder is used.
  RangeDecoder() = default;
  void set_input(const uint8_t* data, size_t size) {
    data_ = data;
    size_ = size;
  }
  /// Reads the initial code bytes; call once after the first set_input().
  void start();

  /// Inline: this is the decoder's innermost operation. What most bits do not need (the undo
  /// log, cost accounting, reading a byte) stays out of line, so that this is small enough to
  /// inline everywhere: it had become a call per bit, with six registers saved and restored.
  [[gnu::always_inline]] int decode(BitModel& m) {
    if (undo_) [[unlikely]] record_undo(m);
    const uint32_t bound = (range_ >> kProbBits) * m.p0;
    const int bit = code_ >= bound;
    if (track_cost_) [[unlikely]] add_cost(bit ? kProbOne - m.p0 : m.p0);
    if (bit) {
      code_ -= bound;
      range_ -= bound;
    } else {
      range_ = bound;
    }
    m.update(bit);
    if (range_ < (1u << 24)) [[unlikely]] normalize();
    return bit;
  }
  uint32_t decode_bypass(int nbits);
  /// Decodes a bit coded with the given probability of a 0, p0 in [1, kProbOne - 1] (the
  /// encoder's encode_p); no model is touched. Kept apart from decode(BitModel&) so that its
  /// fast path stays as it is.
  int decode_p(uint32_t p0) {
    const uint32_t bound = (range_ >> kProbBits) * p0;
    const int bit = code_ >= bound;
    if (track_cost_) [[unlikely]] add_cost(bit ? kProbOne - p0 : p0);
    if (bit) {
      code_ -= bound;
      range_ -= bound;
    } else {
      range_ = bound;
    }
    if (range_ < (1u << 24)) [[unlikely]] normalize();
    return bit;
  }
  /// Sets `m` to `start` adapted to `bit`, outside of decoding (after decode_p), through the
  /// undo log like decode. (`start` is a copy, not `m` itself, when a model is initialised
  /// from another; it may be `m`.)
  void update(BitModel& m, const BitModel& start, int bit) {
    if (undo_) [[unlikely]] record_undo(m);
    m = start;
    m.update(bit);
  }

  /// True once a byte beyond the available input was needed.
  bool overrun() const { return overrun_; }
  /// Bytes of input the decoded symbols depend on so far.
  size_t position() const { return pos_; }

  struct Checkpoint {
    uint32_t range, code;
    size_t pos;
    std::array<double, 16> cost;
  };
  Checkpoint save() const { return {range_, code_, pos_, cost_}; }
  void restore(const Checkpoint& c) {
    range_ = c.range;
    code_ = c.code;
    pos_ = c.pos;
    cost_ = c.cost;
    overrun_ = false;
  }

  /// When set, every model change is recorded so that it can be rolled back.
  void set_undo_log(ModelUndoLog* log) { undo_ = log; }

  void set_category(unsigned category) { category_ = category; }
  const std::array<double, 16>& cost() const { return cost_; }
  /// Information content is added up only when asked for (reporting, not decoding, needs it).
  void set_cost_tracking(bool on) { track_cost_ = on; }

 private:
  uint8_t next_byte() {
    if (pos_ < size_) return data_[pos_++];
    overrun_ = true;
    ++pos_;
    return 0;
  }
  [[gnu::noinline]] void normalize();
  [[gnu::noinline]] void add_cost(uint32_t p) { cost_[category_] += cost_bits(p); }
  [[gnu::noinline]] void record_undo(BitModel& m) { undo_->record(&m); }

  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
  size_t pos_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;
  bool overrun_ = false;
  ModelUndoLog* undo_ = nullptr;
  unsigned category_ = 0;
  bool track_cost_ = true;
  std::array<double, 16> cost_{};
};

}  // namespace salient::entropy
