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
#include <span>
#include <vector>

#include "complex/complex.h"
#include "kdtree/cell.h"
#include "kdtree/refinement_order.h"

namespace salient::kdtree {

/// The bucket of a box: floor(4 · log2(dx² + dy² + dz²)), in integers so both sides agree.
inline int size_bucket(const Box& b) {
  uint64_t d2 = 0;
  for (int a = 0; a < 3; ++a) d2 += uint64_t{b.size(a)} * b.size(a);
  return squared_bucket(d2);  // d2 >= 3 for any box
}

class Traversal {
 public:
  void reset(const complex::Complex& cx, bool has_root) {
    buckets_.clear();
    heads_.clear();
    pos_ = 0;
    top_ = -1;
    if (has_root) push(cx, complex::NodeId(0));
  }

  /// Queues the root of a second tree (docs/FORMAT.md §3.2), once the first has no event left.
  void add_root(const complex::Complex& cx, complex::NodeId id) { push(cx, id); }

  /// The data-driven order of `h` (docs/FORMAT.md §3.1), or none (largest first).
  void set_priority(const StreamHeader& h) { priority_.reset(h); }

  /// The node of the next event, or an invalid id once every cell is a single grid point
  /// holding a single vertex. Peeking twice is safe.
  complex::NodeId peek() const {
    // Finished cells are never queued (push) and a queued cell changes only by its own event,
    // so the front is always a cell with an event. Used-up buckets are emptied in next_bucket().
    if (top_ < 0) return {};
    return buckets_[top_][pos_];
  }

  /// Records the event at the front as done and queues the resulting cells, each its boost
  /// above its box's own bucket (the data-driven order, docs/FORMAT.md §3.1; else 0).
  [[gnu::always_inline]] void done(const complex::Complex& cx, complex::NodeId first, complex::NodeId second = {}) {
    // Advanced before the pushes, which may make a boosted child's bucket the front (raise()
    // keeps this bucket's place); compared after them, since a child may join the front bucket
    // itself (a unit cell's virtual split, or a cut that keeps the diagonal's bucket) and must
    // then count in its size.
    ++pos_;
    push(cx, first);
    if (second.valid()) push(cx, second);
    if (pos_ == buckets_[top_].size()) next_bucket();
  }

  /// The front bucket's nodes from the front on, the next events in order (empty when peek()
  /// is invalid): one look for the decoder's three prefetch distances.
  std::span<const complex::NodeId> coming() const {
    if (top_ < 0) return {};
    const std::vector<complex::NodeId>& q = buckets_[top_];
    return std::span<const complex::NodeId>(q).subspan(pos_);
  }

  /// How far the walk is, for progress reports: the bucket being split (falls towards 0).
  int bucket() const { return top_; }

 private:
  // The rare paths (growing a bucket, a new front bucket) are out of line, and the common ones
  // are as they were before the data-driven order: not forced inline, since forced into the
  // event loops it pushed the range decoder's bit reads out of line, more instructions in all.
  [[gnu::always_inline]] void push(const complex::Complex& cx, complex::NodeId id) {
    // A finished cell (a single vertex on a single grid point) has no event and never changes
    // again, as events only rewrite the cells they split: leaving it out of the queues keeps
    // the order of the events exactly, and peek() need not look at the front's cell. The cell
    // was just written, so the test costs no memory access.
    const complex::Cell& n = cx.cell(id);
    if (n.count == 1 && n.box.is_unit()) return;
    if (priority_.enabled()) [[unlikely]] return push_boosted(cx, id, size_bucket(n.box));
    queue(id, size_bucket(n.box));
  }

  void queue(complex::NodeId id, int k) {
    // Above the front only for the root or a boosted node: children are never larger.
    if (k > top_) [[unlikely]] raise(k);
    std::vector<complex::NodeId>& q = buckets_[k];
    if (q.size() == q.capacity()) [[unlikely]] make_room(q);
    q.push_back(id);
  }

  /// The data-driven order's push. Out of line: with it inside push(), the event loops grew
  /// past what GCC inlines, and middle-cut decodes ran 4.6% more instructions (callgrind).
  [[gnu::noinline]] void push_boosted(const complex::Complex& cx, complex::NodeId id, int k) {
    queue(id, k + priority_.boost(cx, id, k));
  }

  /// Makes bucket k the front, keeping the place reached in the bucket it leaves.
  [[gnu::noinline]] void raise(int k) {
    if (k >= static_cast<int>(buckets_.size())) {
      buckets_.resize(k + 1);
      heads_.resize(k + 1, 0);
    }
    if (top_ >= 0) heads_[top_] = pos_;
    top_ = k;
    pos_ = heads_[k];
  }

  /// Room for one more entry in a full bucket: the spare storage if it is larger, else the
  /// vector's own doubling.
  [[gnu::noinline]] void make_room(std::vector<complex::NodeId>& q) {
    if (spare_.capacity() > q.capacity()) {
      spare_.assign(q.begin(), q.end());
      q.swap(spare_);
      spare_.clear();
    } else {
      q.reserve(q.capacity() < 16 ? 16 : 2 * q.capacity());
    }
  }

  /// Leaves the front bucket, now used up, for the largest bucket below it with nodes left
  /// (a bucket left for a boosted node's may be used up too).
  [[gnu::noinline]] void next_bucket() {
    do {
      // A used-up bucket is emptied, and keeps its storage for the next bucket to fill rather
      // than freeing and faulting pages again. A boosted node may fill it again later.
      std::vector<complex::NodeId>& q = buckets_[top_];
      q.clear();
      heads_[top_] = 0;
      if (spare_.capacity() < q.capacity()) spare_.swap(q);
      --top_;
    } while (top_ >= 0 && heads_[top_] == buckets_[top_].size());
    pos_ = top_ >= 0 ? heads_[top_] : 0;
  }

  RefinementPriority priority_;
  std::vector<std::vector<complex::NodeId>> buckets_;
  std::vector<size_t> heads_;  // per bucket below the front: the place reached (raise())
  std::vector<complex::NodeId> spare_;
  size_t pos_ = 0;  // front of buckets_[top_]
  int top_ = -1;
};

}  // namespace salient::kdtree
