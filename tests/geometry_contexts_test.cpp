// The geometry symbols of code_count (docs/FORMAT.md §5.2) on a hand-built complex: every count
// round-trips through the range coder, and a cell whose neighbour lies above the cut codes its
// count as the mirror image of one whose neighbour lies below (the same symbols under the same
// models), which is what lets the two share their statistics.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "complex/complex.h"
#include "codec/geometry_coder.h"
#include "codec/split_models.h"
#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"
#include "kdtree/cell.h"

namespace salient::codec {
namespace {

// Minimal symbol ports over the range coder, as the encoder's and decoder's (geometry_coder.h).
struct Enc {
  entropy::RangeEncoder& enc;
  int bit(BitModel& m, int value) {
    enc.encode(value, m);
    return value;
  }
  template <int K>
  uint32_t tree(entropy::TreeModel<K>& t, uint32_t value) {
    t.encode(enc, value);
    return value;
  }
  int64_t sgolomb(entropy::SignedGolombModel& g, int64_t value) {
    g.encode(enc, value);
    return value;
  }
  bool ok() const { return true; }
  void category(CostPart) {}
  void fail(const char*) {}
};

struct Dec {
  entropy::RangeDecoder& dec;
  const char* error = nullptr;
  int bit(BitModel& m, int) { return dec.decode(m); }
  template <int K>
  uint32_t tree(entropy::TreeModel<K>& t, uint32_t) {
    return t.decode(dec);
  }
  int64_t sgolomb(entropy::SignedGolombModel& g, int64_t) { return g.decode(dec); }
  bool ok() const { return !error && !dec.overrun(); }
  void category(CostPart) {}
  void fail(const char* why) { error = why; }
};

kdtree::Box cube(uint32_t x, uint32_t y, uint32_t z, uint32_t size) {
  return {{x, y, z}, {x + size, y + size, z + size}};
}

/// Node 0: a cube of side 16 at x = `cell_x` holding n vertices; node 1: one vertex in a cube
/// of side 8 at x = `nbr_x`, joined to node 0 by an edge. The middle cut of node 0 is along x.
Complex two_nodes(uint32_t cell_x, uint32_t nbr_x, uint32_t n) {
  Complex cx;
  cx.reset(cube(0, 0, 0, 64), n + 1);
  SplitDecisions d;
  d.reset(0, 0);
  d.box1 = cube(cell_x, 0, 0, 16);
  d.box2 = cube(nbr_x, 0, 0, 8);
  d.n1 = n;
  d.n2 = 1;
  d.e12 = true;
  cx.apply_split(NodeId(0), d, complex::kNoAxisHistory);
  return cx;
}

struct Event {
  const Complex* cx;
  uint32_t n, n1;
};

/// Codes the count of node 0 of each event in turn under one set of models; `decoded`
/// receives what a decoder reads back.
std::vector<uint8_t> code(const std::vector<Event>& events, std::vector<uint32_t>& decoded) {
  entropy::RangeEncoder enc;
  GeometryModels em;
  Enc eio{enc};
  for (const Event& e : events)
    code_count(eio, em, *e.cx, NodeId(0), kdtree::middle_cut(e.cx->cell(NodeId(0)).box), e.n, e.n1);
  const std::vector<uint8_t> bytes = enc.finish();
  entropy::RangeDecoder dec;
  dec.set_input(bytes.data(), bytes.size());
  dec.start();
  GeometryModels dm;
  Dec dio{dec};
  decoded.clear();
  for (const Event& e : events)
    decoded.push_back(code_count(dio, dm, *e.cx, NodeId(0), kdtree::middle_cut(e.cx->cell(NodeId(0)).box), e.n, 0));
  EXPECT_EQ(dio.error, nullptr);
  return bytes;
}

std::vector<uint32_t> counts_of(const std::vector<Event>& events) {
  std::vector<uint32_t> out;
  for (const Event& e : events) out.push_back(e.n1);
  return out;
}

TEST(GeometryContexts, CountsRoundTripOnEverySide) {
  // Neighbour below the cut, across it, above it; small counts (tree) and large (Golomb).
  const uint32_t nbr_xs[] = {0, 20, 40};
  for (uint32_t nbr_x : nbr_xs) {
    for (uint32_t n : {1u, 2u, 3u, 7u, 17u, 18u, 41u}) {
      const Complex cx = two_nodes(16, nbr_x, n);
      std::vector<Event> events;
      for (uint32_t rep = 0; rep < 3; ++rep)
        for (uint32_t n1 = 0; n1 <= n; ++n1) events.push_back({&cx, n, n == 1 ? n1 % 2 : (n1 * 7 + rep) % (n + 1)});
      std::vector<uint32_t> decoded;
      code(events, decoded);
      EXPECT_EQ(decoded, counts_of(events)) << "neighbour at x = " << nbr_x << ", n = " << n;
    }
  }
}

TEST(GeometryContexts, NeighbourAboveCodesTheMirroredCount) {
  // Below: the cell at x in [32, 48) (cut at 40), its neighbour in [16, 24); above: the cell
  // at [16, 32) (cut at 24), its neighbour in [40, 48). Offsets in half-sizes: (40 − 80) / 16
  // = −2.5 and (88 − 48) / 16 = +2.5, the same spread (one neighbour) and distance. Coding a
  // count with the neighbour above must be coding its mirror with the neighbour below, under
  // the same models: the stream of the two mixed equals the stream of the below case twice.
  for (uint32_t n : {3u, 9u, 17u, 25u, 60u}) {
    const Complex below = two_nodes(32, 16, n), above = two_nodes(16, 40, n);
    std::vector<Event> mixed, twice;
    for (uint32_t i = 0; i < 2 * n; ++i) {
      const uint32_t n1 = 1 + (i * 5) % (n - 1);
      mixed.push_back(i % 2 ? Event{&above, n, n - n1} : Event{&below, n, n1});
      twice.push_back({&below, n, n1});
    }
    std::vector<uint32_t> decoded_mixed, decoded_twice;
    const std::vector<uint8_t> bytes_mixed = code(mixed, decoded_mixed), bytes_twice = code(twice, decoded_twice);
    EXPECT_EQ(decoded_mixed, counts_of(mixed));
    EXPECT_EQ(decoded_twice, counts_of(twice));
    EXPECT_EQ(bytes_mixed, bytes_twice) << "n = " << n;
  }
}

}  // namespace
}  // namespace salient::codec
