// Flipped diagonals of coarse levels (docs/FORMAT.md §6.4): on a grid of squares whose
// diagonals were drawn at random, the flips choose the diagonal that keeps the surface (or the
// values' linear interpolation) straight, keep every edge between two triangles that run it
// opposite ways, and leave the faces away from coarse nodes (the input's own) alone; a
// triangle wound against the surface around it is turned.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "codec/level_flips.h"

namespace salient {
namespace {

constexpr int kSide = 12;  // grid points a side

uint32_t at(int i, int j) { return static_cast<uint32_t>(i * kSide + j); }

// Two triangles per square, counter-clockwise seen from +z, along a diagonal picked at random.
std::vector<Triangle> random_diagonals(uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Triangle> tris;
  for (int i = 0; i + 1 < kSide; ++i)
    for (int j = 0; j + 1 < kSide; ++j) {
      const uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (rng() & 1) {
        tris.push_back({a, b, c});
        tris.push_back({a, c, d});
      } else {
        tris.push_back({a, b, d});
        tris.push_back({b, c, d});
      }
    }
  for (Triangle& t : tris) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(tris.begin(), tris.end());
  return tris;
}

// Positions in placement units: x = i, y = j (times 1024) and z = height(i, j).
template <class Height>
std::vector<int64_t> grid_positions(Height height) {
  std::vector<int64_t> p;
  for (int i = 0; i < kSide; ++i)
    for (int j = 0; j < kSide; ++j) {
      p.push_back(int64_t{1024} * i);
      p.push_back(int64_t{1024} * j);
      p.push_back(std::llround(1024.0 * height(i, j)));
    }
  return p;
}

// How many squares are split along the diagonal from (i + 1, j) to (i, j + 1): the edge
// across which z = (i + j)² / 8 or a value (i + j)² / 64 stays linear.
int anti_diagonals(const std::vector<Triangle>& tris) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const Triangle& t : tris)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
  int n = 0;
  for (int i = 0; i + 1 < kSide; ++i)
    for (int j = 0; j + 1 < kSide; ++j) n += edges.count(std::minmax(at(i + 1, j), at(i, j + 1))) ? 1 : 0;
  return n;
}

// Every directed edge is run by one triangle at most (the orientation stays consistent), and
// every triangle has three distinct corners.
void expect_consistent(const std::vector<Triangle>& tris) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const Triangle& t : tris) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(++directed[std::pair(t[k], t[(k + 1) % 3])], 1);
  }
}

constexpr int kSquares = (kSide - 1) * (kSide - 1);

TEST(LevelFlips, TheSurfaceChoosesTheDiagonalAlongWhichItIsStraight) {
  const std::vector<int64_t> p = grid_positions([](int i, int j) { return (i + j) * (i + j) / 8.0; });
  const std::vector<uint8_t> counts(kSide * kSide, codec::kFlipMinCount);
  for (uint32_t seed : {1u, 2u, 3u}) {
    std::vector<Triangle> tris = random_diagonals(seed);
    const size_t count = tris.size();
    ASSERT_LT(anti_diagonals(tris), kSquares * 3 / 4);
    codec::flip_level_edges(tris, p, counts, {}, 0);
    EXPECT_EQ(tris.size(), count);
    expect_consistent(tris);
    EXPECT_GE(anti_diagonals(tris), kSquares * 9 / 10) << "seed " << seed;
  }
}

TEST(LevelFlips, OnAPlaneTheValuesChoose) {
  const std::vector<int64_t> p = grid_positions([](int, int) { return 0.0; });
  const std::vector<uint8_t> counts(kSide * kSide, codec::kFlipMinCount);
  std::vector<double> values;
  for (int i = 0; i < kSide; ++i)
    for (int j = 0; j < kSide; ++j) values.push_back((i + j) * (i + j) / 484.0);
  std::vector<Triangle> tris = random_diagonals(4);
  const std::vector<Triangle> before = tris;
  codec::flip_level_edges(tris, p, counts, {}, 0);
  EXPECT_EQ(tris, before) << "a plane without values has no diagonal to prefer";
  codec::flip_level_edges(tris, p, counts, values, 1);
  expect_consistent(tris);
  EXPECT_GE(anti_diagonals(tris), kSquares * 9 / 10);
}

TEST(LevelFlips, OnlyEdgesAtCoarseNodesFlip) {
  const std::vector<int64_t> p = grid_positions([](int i, int j) { return (i + j) * (i + j) / 8.0; });
  std::vector<uint8_t> counts(kSide * kSide, 1);
  std::vector<Triangle> tris = random_diagonals(5);
  const std::vector<Triangle> before = tris;
  codec::flip_level_edges(tris, p, counts, {}, 0);
  EXPECT_EQ(tris, before);
  // One coarse node: only the squares around it may change.
  counts[at(5, 5)] = codec::kFlipMinCount;
  codec::flip_level_edges(tris, p, counts, {}, 0);
  size_t changed = 0;
  for (size_t f = 0; f < tris.size(); ++f)
    if (tris[f] != before[f]) {
      ++changed;
      const auto near = [](uint32_t u) {
        return std::abs(int(u / kSide) - 5) <= 1 && std::abs(int(u % kSide) - 5) <= 1;
      };
      EXPECT_TRUE(near(tris[f][0]) && near(tris[f][1]) && near(tris[f][2]));
    }
  EXPECT_GT(changed, 0u);
}

// A triangle wound against the surface around it (version 17's last step of §6.4).
std::vector<Triangle> with_one_reversed(std::vector<Triangle> tris, uint32_t corner) {
  for (Triangle& t : tris)
    if (t[0] == corner) {
      std::swap(t[1], t[2]);
      break;
    }
  return tris;
}

TEST(LevelFlips, ATriangleWoundAgainstTheSurfaceIsTurnedWithIt) {
  const std::vector<int64_t> p = grid_positions([](int i, int j) { return std::sin(i / 3.0) + std::cos(j / 4.0); });
  const std::vector<Triangle> even = random_diagonals(6);
  std::vector<Triangle> tris = with_one_reversed(even, at(4, 7));
  ASSERT_NE(tris, even);
  // Among single vertices (the input's own faces) it stays as it is.
  std::vector<uint8_t> counts(kSide * kSide, 1);
  const std::vector<Triangle> before = tris;
  codec::flip_level_edges(tris, p, counts, {}, 0);
  EXPECT_EQ(tris, before);
  // With a corner of two vertices it is reversed, and only it: every edge is run both ways again.
  counts[at(4, 7)] = 2;
  codec::flip_level_edges(tris, p, counts, {}, 0);
  expect_consistent(tris);
  size_t differ = 0;
  for (size_t f = 0; f < tris.size(); ++f) differ += tris[f] != before[f];
  EXPECT_EQ(differ, 1u);  // no flips: no node of four vertices
}

}  // namespace
}  // namespace salient
