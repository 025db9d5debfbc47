// Breadth-first order of split events (docs/FORMAT.md §5), shared by encoder and decoder:
// level by level, and within a level in the order the previous level produced the cells
// (first child before second child).
#pragma once

#include <vector>

#include "codec/complex.h"

namespace salient::kdtree {

class Traversal {
 public:
  void reset(bool has_root) {
    cur_.clear();
    next_.clear();
    pos_ = 0;
    level_ = 0;
    if (has_root) cur_.push_back(codec::NodeId(0));
  }

  /// The node of the next event, or an invalid id once every cell is a single grid point
  /// holding a single vertex. Skipping finished cells is idempotent, so peeking twice is safe.
  codec::NodeId peek(const codec::Complex& cx) {
    for (;;) {
      if (pos_ == cur_.size()) {
        if (next_.empty()) return {};
        cur_.swap(next_);
        next_.clear();
        pos_ = 0;
        ++level_;
        continue;
      }
      const codec::Cell& n = cx.cell(cur_[pos_]);
      if (n.count == 1 && n.box.is_unit()) {
        ++pos_;
        continue;
      }
      return cur_[pos_];
    }
  }

  /// Records the event at the front as done; its children go to the next level.
  void done(codec::NodeId first, codec::NodeId second = {}) {
    next_.push_back(first);
    if (second.valid()) next_.push_back(second);
    ++pos_;
  }

  /// The node `k` places after the front in this level (possibly finished), or invalid.
  codec::NodeId ahead(size_t k) const { return pos_ + k < cur_.size() ? cur_[pos_ + k] : codec::NodeId(); }

  int level() const { return level_; }

 private:
  std::vector<codec::NodeId> cur_, next_;
  size_t pos_ = 0;
  int level_ = 0;
};

}  // namespace salient::kdtree
