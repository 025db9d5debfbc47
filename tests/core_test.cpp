// The hand-written containers of src/core.
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "core/small_vector.h"

namespace salient {
namespace {

std::vector<uint32_t> contents(const SmallVector<uint32_t, 8>& v) { return {v.begin(), v.end()}; }

// Entries and their order survive the move from the inline storage to the heap (which shares
// that storage with the heap pointer), growth, shrinking and moves of the vector itself.
TEST(SmallVector, InlineThenHeap) {
  SmallVector<uint32_t, 8> v;
  std::vector<uint32_t> want;
  for (uint32_t i = 0; i < 40; ++i) {
    v.push_back(i * 7);
    want.push_back(i * 7);
    ASSERT_EQ(contents(v), want) << i;
  }
  v.resize(3);
  want.resize(3);
  EXPECT_EQ(contents(v), want);
  SmallVector<uint32_t, 8> moved(std::move(v));
  EXPECT_EQ(contents(moved), want);
  EXPECT_TRUE(v.empty());
  v.push_back(1);  // the moved-from vector is usable again, inline
  EXPECT_EQ(contents(v), std::vector<uint32_t>{1});
}

TEST(SmallVector, ReserveAndMoveAssign) {
  SmallVector<uint32_t, 8> a, b;
  for (uint32_t i = 0; i < 5; ++i) a.push_back(i);
  a.reserve(20);  // onto the heap with its entries
  EXPECT_EQ(contents(a), (std::vector<uint32_t>{0, 1, 2, 3, 4}));
  for (uint32_t i = 0; i < 3; ++i) b.push_back(100 + i);
  b = std::move(a);
  EXPECT_EQ(contents(b), (std::vector<uint32_t>{0, 1, 2, 3, 4}));
  SmallVector<uint32_t, 8> c;
  c.push_back(9);
  b = std::move(c);  // inline into a vector that was on the heap
  EXPECT_EQ(contents(b), std::vector<uint32_t>{9});
}

}  // namespace
}  // namespace salient
