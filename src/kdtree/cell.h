// Cuts of the kd-tree's cells and the middle cut (shared by encoder and decoder).
#pragma once

#include <bit>
#include <cstdint>

#include "complex/cell.h"

namespace salient::kdtree {

using complex::Box;

/// A cut: grid points with coordinate < `position` along `axis` go to the first child.
struct Cut {
  int axis = 0;
  uint32_t position = 0;
};

/// Gandoin–Devillers middle cut: across the longest side, ties to the lowest axis, at the
/// grid plane inside the box that is a multiple of the largest power of two. For the dyadic
/// boxes of middle cuts that is the centre, lo + size / 2; a box left off the dyadic grid by a
/// data-driven cut (paper §3.1) goes back onto it, where neighbouring cells have equal sizes
/// and positions share their high bits (our addition). Requires a box that is not a unit cell.
inline Cut middle_cut(const Box& b) {
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (b.size(a) > b.size(axis)) axis = a;
  const uint32_t lo = b.lo[axis], last = b.hi[axis] - 1;  // lo < last
  const int h = std::bit_width(lo ^ last) - 1;             // highest bit where they differ
  return {axis, (last >> h) << h};
}

inline Box lower_child(Box b, const Cut& c) {
  b.hi[c.axis] = c.position;
  return b;
}
inline Box upper_child(Box b, const Cut& c) {
  b.lo[c.axis] = c.position;
  return b;
}
/// Shrinks `b` in place to one of its children (the upper one if `upper`). Most events leave
/// one child empty; writing one coordinate in place, rather than a copied box back, spares a
/// stalled store-to-load forwarding of the copy on every such event (5% of a decode's profile).
inline void keep_child(Box& b, const Cut& c, bool upper) { (upper ? b.lo : b.hi)[c.axis] = c.position; }

}  // namespace salient::kdtree
