// The order of split events (docs/FORMAT.md §3), shared by encoder and decoder: largest cell
// first. Cells wait in buckets keyed by their squared diagonal on a quarter-octave scale, each
// bucket first in, first out, and the largest non-empty bucket goes first.
//
// With middle cuts every cell of a level has the same box, and a child is never larger than its
// parent, so this is exactly the breadth-first order of Gandoin–Devillers. With the data-driven
// cut (paper §3.1) the two children of a cut can differ a lot in size, and breadth-first order
// would leave a large cell coarse while small ones are refined: the largest-first order keeps
// the level of detail's geometric error even across the mesh (our addition; measured in
// docs/RESULTS.md §4).
#pragma once

#include <bit>
#include <cstdint>
#include <vector>

#include "codec/complex.h"

namespace salient::kdtree {

/// The bucket of a box: floor(4 · log2(dx² + dy² + dz²)), in integers so both sides agree.
inline int size_bucket(const Box& b) {
  uint64_t d2 = 0;
  for (int a = 0; a < 3; ++a) d2 += uint64_t{b.size(a)} * b.size(a);
  const int e = std::bit_width(d2) - 1;  // d2 >= 3 for any box, so e >= 1
  const uint64_t quarter = e >= 2 ? d2 >> (e - 2) : d2 << (2 - e);  // the two bits after the leading one
  return 4 * e + static_cast<int>(quarter & 3);
}

class Traversal {
 public:
  void reset(const codec::Complex& cx, bool has_root) {
    buckets_.clear();
    pos_ = 0;
    top_ = -1;
    if (has_root) push(cx, codec::NodeId(0));
  }

  /// The node of the next event, or an invalid id once every cell is a single grid point
  /// holding a single vertex. Skipping finished cells is idempotent, so peeking twice is safe.
  codec::NodeId peek(const codec::Complex& cx) {
    for (;;) {
      if (top_ < 0) return {};
      std::vector<codec::NodeId>& q = buckets_[top_];
      if (pos_ == q.size()) {
        // Children never land in a larger bucket, so an empty bucket stays empty: keep its
        // storage for the next bucket to fill rather than freeing and faulting pages again.
        q.clear();
        if (spare_.capacity() < q.capacity()) spare_.swap(q);
        pos_ = 0;
        --top_;
        continue;
      }
      const codec::Cell& n = cx.cell(q[pos_]);
      if (n.count == 1 && n.box.is_unit()) {
        ++pos_;
        continue;
      }
      return q[pos_];
    }
  }

  /// Records the event at the front as done and queues the resulting cells.
  void done(const codec::Complex& cx, codec::NodeId first, codec::NodeId second = {}) {
    ++pos_;
    push(cx, first);
    if (second.valid()) push(cx, second);
  }

  /// The node `k` places after the front in its bucket (possibly finished), or invalid.
  codec::NodeId ahead(size_t k) const {
    if (top_ < 0) return {};
    const std::vector<codec::NodeId>& q = buckets_[top_];
    return pos_ + k < q.size() ? q[pos_ + k] : codec::NodeId();
  }

  /// How far the walk is, for progress reports: the bucket being split (falls towards 0).
  int bucket() const { return top_; }

 private:
  void push(const codec::Complex& cx, codec::NodeId id) {
    const int k = size_bucket(cx.cell(id).box);
    if (k >= static_cast<int>(buckets_.size())) buckets_.resize(k + 1);
    if (k > top_) top_ = k;  // only the root: children are never larger than the front
    std::vector<codec::NodeId>& q = buckets_[k];
    if (q.empty() && q.capacity() < spare_.capacity()) q.swap(spare_);
    q.push_back(id);
  }

  std::vector<std::vector<codec::NodeId>> buckets_;
  std::vector<codec::NodeId> spare_;
  size_t pos_ = 0;  // front of buckets_[top_]
  int top_ = -1;
};

}  // namespace salient::kdtree
