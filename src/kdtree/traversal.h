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

#include "complex/complex.h"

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
  void reset(const complex::Complex& cx, bool has_root) {
    buckets_.clear();
    top_ = -1;
    if (has_root) push(cx, complex::NodeId(0), 0);
  }

  /// The node of the next event, or an invalid id once every cell is a single grid point
  /// holding a single vertex. Peeking twice is safe.
  complex::NodeId peek() const {
    // Finished cells are never queued (push) and a queued cell changes only by its own event,
    // so the front is always a cell with an event. Used-up buckets are emptied in done().
    if (top_ < 0) return {};
    const Bucket& b = buckets_[top_];
    return b.q[b.head];
  }

  /// Records the event at the front as done and queues the resulting cells, each `boost`
  /// buckets above its box's own (the data-driven order, docs/FORMAT.md §3.1; 0 otherwise).
  void done(const complex::Complex& cx, complex::NodeId first, complex::NodeId second = {}, int boost1 = 0,
            int boost2 = 0) {
    const int front = top_;
    ++buckets_[front].head;
    push(cx, first, boost1);
    if (second.valid()) push(cx, second, boost2);
    // Checked after the pushes: a child may join the front bucket itself (a unit cell's
    // virtual split, or a cut that keeps the diagonal's bucket), and must then count in its size.
    if (buckets_[front].head == buckets_[front].q.size()) retire(front);
  }

  /// The node `k` places after the front in its bucket, or invalid.
  complex::NodeId ahead(size_t k) const {
    if (top_ < 0) return {};
    const Bucket& b = buckets_[top_];
    return b.head + k < b.q.size() ? b.q[b.head + k] : complex::NodeId();
  }

  /// How far the walk is, for progress reports: the bucket being split (falls towards 0).
  int bucket() const { return top_; }

 private:
  struct Bucket {
    std::vector<complex::NodeId> q;
    size_t head = 0;  // the first node not split yet
  };

  // The rare paths (growing a bucket, a new top bucket) are out of line. Not forced inline:
  // forced into the event loops it pushed the range decoder's bit reads out of line, more
  // instructions in all.
  void push(const complex::Complex& cx, complex::NodeId id, int boost) {
    // A finished cell (a single vertex on a single grid point) has no event and never changes
    // again, as events only rewrite the cells they split: leaving it out of the queues keeps
    // the order of the events exactly, and peek() need not look at the front's cell. The cell
    // was just written, so the test costs no memory access.
    const complex::Cell& n = cx.cell(id);
    if (n.count == 1 && n.box.is_unit()) return;
    const int k = size_bucket(n.box) + boost;
    // Above the front only for the root, or for a boosted node: children are never larger.
    if (k > top_) [[unlikely]] raise(k);
    std::vector<complex::NodeId>& q = buckets_[k].q;
    if (q.size() == q.capacity()) [[unlikely]] make_room(q);
    q.push_back(id);
  }

  [[gnu::noinline]] void raise(int k) {
    if (k >= static_cast<int>(buckets_.size())) buckets_.resize(k + 1);
    top_ = k;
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

  /// Empties bucket `k`, now used up, and if it was the top, moves to the largest non-empty
  /// bucket below it. A boosted node may refill an emptied bucket later.
  [[gnu::noinline]] void retire(int k) {
    // Keep the storage for the next bucket to fill rather than freeing and faulting pages again.
    Bucket& b = buckets_[k];
    b.q.clear();
    b.head = 0;
    if (spare_.capacity() < b.q.capacity()) spare_.swap(b.q);
    while (top_ >= 0 && buckets_[top_].q.empty()) --top_;
  }

  std::vector<Bucket> buckets_;
  std::vector<complex::NodeId> spare_;
  int top_ = -1;
};

}  // namespace salient::kdtree
