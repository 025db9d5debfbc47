// Taubin's λ|μ smoothing (G. Taubin, "A signal processing approach to fair surface design",
// SIGGRAPH 1995) over the edges of the complex, each step clamped to the grid points of the
// node's cell (docs/FORMAT.md §6.1). Plain Laplacian smoothing shrinks a curved surface towards
// its inside; the μ step pushes back, so the level keeps its volume while the staircase of cell
// centres is smoothed away. With placement 1 (§6.1.1) a thin-plate pass follows. All in
// integers: native and WASM decoders must agree to the bit.
#include "codec/placement.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdlib>

#include "codec/node_layout.h"

#if SALIENT_PARALLEL_PLACEMENT
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

namespace salient::codec {

using namespace complex;

namespace {

// λ = 63/100, μ = −67/100 (pass band k_PB = 1/λ + 1/μ ≈ 0.09) and 40 rounds: measured on the
// shared coloured meshes against Taubin's 1/2, −53/100 and 10 to 60 rounds (docs/RESULTS.md §4).
// Jacobi steps converge slowly on the long, flat terraces of a coarse level, so it takes tens
// of rounds; Gauss–Seidel steps drifted (the RMS distance grew with the rounds).
// A level of more than 2^22 / 40 moving nodes shares 2^22 node-rounds, but takes at least 8
// (format 11): its cells are small and the thin-plate pass follows; on the 1M sphere's levels at
// 2–4 bpv 8 rounds left SSIM within 0.001 of 40, 4 rounds lost 0.0007 at 4 bpv, and no Taubin
// at all lost 0.1–0.17 (docs/RESULTS.md §4).
constexpr int kRounds = 40;
constexpr int64_t kMinRounds = 8;
constexpr int64_t kRoundBudget = int64_t{1} << 22;  // a level's rounds × moving nodes, unless below the minimum
constexpr std::array<std::array<int64_t, 2>, 2> kSteps = {{{63, 100}, {-67, 100}}};

// A node of more neighbours than this keeps its centre: the sum of their coordinates
// (below 2^39 each) must stay within 64 bits.
constexpr size_t kMaxDegree = size_t{1} << 20;

// Every pass below is a loop over nodes in which each node writes only its own entries, from
// values no other node of the loop writes: run on the cores, it gives what it gives in order.
// Natively (TBB) a loop of at least kParallelNodes nodes is shared out; the WebAssembly decoder
// has no threads. A level of 594k nodes took a second to draw on one core (docs/RESULTS.md §4).
constexpr size_t kParallelNodes = size_t{1} << 14;
template <typename Body>
void for_each_node(size_t count, const Body& body) {
#if SALIENT_PARALLEL_PLACEMENT
  if (count >= kParallelNodes) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 4096), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t k = r.begin(); k < r.end(); ++k) body(k);
    });
    return;
  }
#endif
  for (size_t k = 0; k < count; ++k) body(k);
}

int64_t floor_div(int64_t a, int64_t b) {  // b > 0
  const int64_t q = a / b;
  return q - ((a % b) != 0 && a < 0);
}

/// The neighbours whose positions pull node `i`, by slot: along a boundary (edges of a single
/// triangle) only the boundary neighbours, so that an open border keeps its curve instead of
/// being drawn into the surface; elsewhere every neighbour.
void smoothing_neighbours(const Complex& cx, const NodeLayout& layout, NodeId i, std::vector<uint32_t>& counts,
                          std::vector<uint32_t>& out) {
  const auto& nbrs = cx.node(i).nbrs;
  counts.assign(nbrs.size(), 0);
  for (TriId t : cx.node(i).tris)
    for (NodeId x : cx.others(t, i))
      for (size_t k = 0; k < nbrs.size(); ++k)
        if (nbrs[k] == x) ++counts[k];
  size_t border = 0;
  for (uint32_t c : counts) border += c == 1;
  for (size_t k = 0; k < nbrs.size(); ++k)
    if (border < 2 || counts[k] == 1) out.push_back(layout.at(nbrs[k].value));
}

/// Nodes with their smoothing neighbours: node `nodes[k]`, at slot `slots()[k]`, is pulled by
/// the slots `pull[first[k]]` to `pull[first[k + 1] − 1]`.
struct SmoothingLists {
  std::vector<uint32_t> nodes, at, first{0}, pull;  // `at` stays empty in a numbered layout
  const std::vector<uint32_t>& slots() const { return at.empty() ? nodes : at; }
};

/// The nodes that move (not a unit cell, 1 to kMaxDegree neighbours), in slot order, with their
/// smoothing neighbours; `coarse` tells whether any node is not a single grid point.
SmoothingLists movable_nodes(const Complex& cx, const NodeLayout& layout, bool& coarse) {
  SmoothingLists m;
  std::vector<uint32_t> counts;
  coarse = false;
  for (uint32_t j = 0; j < layout.count; ++j) {
    const auto id = NodeId(layout.node_at(j));
    const Node& node = cx.node(id);
    if (cx.cells()[id.value].box.is_unit()) continue;
    coarse = true;
    if (node.nbrs.empty() || node.nbrs.size() > kMaxDegree) continue;
    m.nodes.push_back(id.value);
    if (!layout.numbered) m.at.push_back(j);
    smoothing_neighbours(cx, layout, id, counts, m.pull);
    m.first.push_back(static_cast<uint32_t>(m.pull.size()));
  }
  return m;
}

/// Whether movable node `k` is off the boundary: all its neighbours pull it.
bool is_inner(const Complex& cx, const SmoothingLists& movable, uint32_t k) {
  return movable.first[k + 1] - movable.first[k] == cx.node(NodeId(movable.nodes[k])).nbrs.size();
}

/// What the thin plate bends: `inner`, the moving nodes off the boundary (by index into the
/// movable nodes), and `reads`, the nodes whose Laplacians a bend reads (the inner nodes and
/// their smoothing neighbours) with their own smoothing neighbours: late in a stream the moving
/// nodes are fewer than the unit cells, whose other Laplacians no step needs (−6% of the decode
/// of a prefix at 98%).
struct BendLists {
  std::vector<uint32_t> inner;
  SmoothingLists reads;
};

BendLists bend_lists(const Complex& cx, const NodeLayout& layout, const SmoothingLists& movable) {
  const size_t n = cx.node_count(), m = movable.nodes.size();
  BendLists b;
  for (uint32_t k = 0; k < m; ++k)
    if (is_inner(cx, movable, k)) b.inner.push_back(k);
  const std::vector<uint32_t>& at = movable.slots();
  std::vector<uint8_t> read(n, 0);  // by slot
  for (uint32_t k : b.inner) {
    read[at[k]] = 1;
    for (uint32_t j = movable.first[k]; j < movable.first[k + 1]; ++j) read[movable.pull[j]] = 1;
  }
  // A movable node's smoothing neighbours are already listed; only the others are found again
  // (smoothing_neighbours took 5% of a prefix's decode when every read node was).
  std::vector<uint32_t> index(n, ~uint32_t{0});  // by slot: the movable node's k
  for (uint32_t k = 0; k < m; ++k) index[at[k]] = k;
  std::vector<uint32_t> counts;
  for (uint32_t j = 0; j < n; ++j) {
    if (!read[j]) continue;
    const NodeId id(layout.node_at(j));
    b.reads.nodes.push_back(id.value);
    if (!layout.numbered) b.reads.at.push_back(j);
    if (const uint32_t k = index[j]; k != ~uint32_t{0})
      b.reads.pull.insert(b.reads.pull.end(), movable.pull.begin() + movable.first[k],
                          movable.pull.begin() + movable.first[k + 1]);
    else if (cx.node(id).nbrs.size() <= kMaxDegree)
      smoothing_neighbours(cx, layout, id, counts, b.reads.pull);
    b.reads.first.push_back(static_cast<uint32_t>(b.reads.pull.size()));
  }
  return b;
}

// Thin-plate pass (§6.1.1): Taubin's band keeps the low frequencies, and with them the long
// terraces of a coarse level (the rings of swirl_colorgradient at 3–5 bpv, docs/RESULTS.md §4).
// Steps of −¼ L²p move each node towards the surface of least bending through its box; along
// the surface normal only (a move across the surface carries the node's colour away from where
// its vertices are), with Nesterov's momentum: 200 accelerated steps reach what 2,000 plain
// ones do. The node-steps are capped (2^21: a 4 bpv prefix of the 100k painted sample decodes
// in 1.8× the time, 2.4× at 2^22, with the same levels on the shared meshes) so that a large
// level stays quick to draw, but no level takes fewer than 32 steps (format 9): under the cap
// alone a level of 600k nodes got 3, and the 1M sphere's levels at 2–4 bpv kept Taubin's
// terraces (SSIM 0.984 / 0.970 / 0.979, with 32 steps 0.995 / 0.992 / 0.994, for +32% of the
// prefix's decode; docs/RESULTS.md §4).
// Divisions truncate towards zero here: flooring biased every step by half a unit towards −∞,
// and the momentum turned that into a drift of every node by a tenth of its cell.
constexpr int kThinPlateSteps = 200;
constexpr int64_t kThinPlateMinSteps = 32;
constexpr int64_t kThinPlateBudget = int64_t{1} << 21;  // a level's steps × moving nodes, unless below the minimum
constexpr int kNormalEvery = 8;   // steps (Taubin's rounds too) between two estimates of the normals
constexpr int kNormalBits = 8;    // a normal is kept to 8 bits per component
constexpr int kCrossBits = 20;    // coordinates are shifted below 2^20 for the cross products
constexpr size_t kMaxNormalTris = size_t{1} << 16;
constexpr int64_t kThinPlateWindow = 4;  // a node's reach: its range over this, either way

/// The right shift of positions below 2^kCrossBits for node_normal(): p < 2^(B + 9).
int normal_shift(int position_bits) { return std::max(0, position_bits + 9 - kCrossBits); }

/// Each node's normal from its oriented records (kBoth ones count for neither side), from
/// positions `p` by slot shifted right by `shift`, scaled down to kNormalBits per component; 0 if
/// unknown.
template <typename Coord>
std::array<int64_t, 3> node_normal(const Complex& cx, const NodeLayout& layout, NodeId id, const std::vector<Coord>& p,
                                   int shift) {
  std::array<int64_t, 3> n{};
  const auto& tris = cx.node(id).tris;
  if (tris.size() > kMaxNormalTris) return n;
  for (TriId t : tris) {
    const Tri& r = cx.tri(t);
    if (r.orient != kSame && r.orient != kFlipped) continue;
    std::array<int64_t, 3> u, v;
    const Coord* c0 = &p[3 * size_t{layout.at(r.v[0].value)}];
    const Coord* c1 = &p[3 * size_t{layout.at(r.v[1].value)}];
    const Coord* c2 = &p[3 * size_t{layout.at(r.v[2].value)}];
    for (int a = 0; a < 3; ++a) {
      const int64_t o = c0[a] >> shift;
      u[a] = (c1[a] >> shift) - o;
      v[a] = (c2[a] >> shift) - o;
    }
    const int64_t sign = r.orient == kSame ? 1 : -1;
    n[0] += sign * (u[1] * v[2] - u[2] * v[1]);
    n[1] += sign * (u[2] * v[0] - u[0] * v[2]);
    n[2] += sign * (u[0] * v[1] - u[1] * v[0]);
  }
  const uint64_t top = std::max({std::abs(n[0]), std::abs(n[1]), std::abs(n[2])});
  const int down = std::max(0, static_cast<int>(std::bit_width(top)) - kNormalBits);
  for (auto& c : n) c /= int64_t{1} << down;
  return n;
}

/// The thin-plate pass over `p` (§6.1.1, by slot), in the movable nodes' bounds; nodes on a
/// boundary keep their Taubin positions (their curve is not a surface to bend).
template <typename Coord>
void thin_plate(const Complex& cx, const NodeLayout& layout, int position_bits, const SmoothingLists& movable,
                const BendLists& bend, const std::vector<Coord>& lowest, const std::vector<Coord>& highest,
                std::vector<Coord>& p) {
  const size_t n = cx.node_count(), m = movable.nodes.size();
  const std::vector<uint32_t>& at = movable.slots();
  const std::vector<uint32_t>& read_at = bend.reads.slots();
  const int steps = thin_plate_steps(m);
  const std::vector<uint32_t>& inner = bend.inner;
  const int shift = normal_shift(position_bits);
  std::vector<Coord> lap(3 * n), prev(p), normal(3 * m);
  // The umbrella Laplacian of node i on the three axes, in one pass over its neighbours (a pass
  // per axis read every neighbour list three times).
  auto laplacian = [&](const std::vector<Coord>& x, uint32_t i, const SmoothingLists& lists, uint32_t row) {
    std::array<int64_t, 3> sum{};
    const int64_t deg = lists.first[row + 1] - lists.first[row];
    if (deg == 0) return sum;
    for (uint32_t j = lists.first[row]; j < lists.first[row + 1]; ++j)
      for (int a = 0; a < 3; ++a) sum[a] += x[3 * lists.pull[j] + a];
    for (int a = 0; a < 3; ++a) sum[a] = sum[a] / deg - x[3 * i + a];
    return sum;
  };
  for (int step = 0; step < steps; ++step) {
    for_each_node(inner.size(), [&](size_t x) {  // Nesterov's extrapolation, (q − q_prev) × step / (step + 3)
      const uint32_t k = inner[x], i = at[k];
      for (int a = 0; a < 3; ++a) {
        const int64_t q = p[3 * i + a];
        p[3 * i + a] =
            std::clamp<int64_t>(q + (q - prev[3 * i + a]) * step / (step + 3), lowest[3 * k + a], highest[3 * k + a]);
        prev[3 * i + a] = q;
      }
    });
    if (step % kNormalEvery == 0)
      for_each_node(inner.size(), [&](size_t x) {
        const uint32_t k = inner[x];
        const auto v = node_normal(cx, layout, NodeId(movable.nodes[k]), p, shift);
        for (int a = 0; a < 3; ++a) normal[3 * k + a] = v[a];
      });
    for_each_node(bend.reads.nodes.size(), [&](size_t r) {
      const uint32_t i = read_at[r];
      const auto l = laplacian(p, i, bend.reads, static_cast<uint32_t>(r));
      for (int a = 0; a < 3; ++a) lap[3 * i + a] = l[a];
    });
    for_each_node(inner.size(), [&](size_t x) {
      const uint32_t k = inner[x], i = at[k];
      std::array<int64_t, 3> d = laplacian(lap, i, movable, k);
      for (int a = 0; a < 3; ++a) d[a] = -d[a] / 4;
      const Coord* nv = &normal[3 * k];
      const int64_t nn = nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2];
      if (nn == 0) return;
      const int64_t dn = d[0] * nv[0] + d[1] * nv[1] + d[2] * nv[2];
      for (int a = 0; a < 3; ++a)
        p[3 * i + a] = std::clamp<int64_t>(p[3 * i + a] + dn * nv[a] / nn, lowest[3 * k + a], highest[3 * k + a]);
    });
  }
}

}  // namespace

int taubin_rounds(size_t moving) {
  if (moving == 0) return 0;
  return static_cast<int>(
      std::min<int64_t>(kRounds, std::max(kMinRounds, kRoundBudget / static_cast<int64_t>(moving))));
}

int thin_plate_steps(size_t moving) {
  if (moving == 0) return 0;
  return static_cast<int>(
      std::min<int64_t>(kThinPlateSteps, std::max(kThinPlateMinSteps, kThinPlateBudget / static_cast<int64_t>(moving))));
}

namespace {

// Outline::kPushed and kThin (§6.1.2). A node on an open boundary stands for a patch of vertices whose
// outer row is the boundary, and its centroid, where placement starts and which it keeps to,
// lies inside the patch: drawn there, an outline shrinks by half a patch (swirl_colorgradient's
// square came out rounded and pinched at 2–4 bpv). Each node with two boundary neighbours moves
// out, across its boundary's tangent, by kPushNum / kPushDen of the inset of a square patch of
// its n vertices, (1 − 1/√n)/2 of its spacing to its boundary neighbours: the whole inset
// overshot on ragged scan outlines (frag_115; docs/RESULTS.md §4). The encoder asks for it only
// when the input has an open edge: the holes of a closed surface's coarse levels are no outline.
// Integers throughout, as the rest of placement; directions are kept to kDirectionBits.
constexpr int64_t kPushNum = 7, kPushDen = 10;
constexpr int kDirectionBits = 15;
constexpr int kPushBits = 26;  // differences of positions are shifted below 2^26 first

uint64_t isqrt(uint64_t x) {  // floor(√x): std::sqrt is exact below 2^52, the loops fix the rest
  auto r = static_cast<uint64_t>(std::sqrt(static_cast<double>(x)));
  while (r > 0 && r * r > x) --r;
  while ((r + 1) * (r + 1) <= x) ++r;
  return r;
}

/// `v` shifted right (arithmetic) until every component is below 2^bits in magnitude.
void shrink(std::array<int64_t, 3>& v, int bits) {
  const uint64_t top = std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
  const int down = std::max(0, static_cast<int>(std::bit_width(top)) - bits);
  for (auto& c : v) c >>= down;
}

/// The push of §6.1.2 for the boundary nodes without an outline point (`on_point`, by movable index).
template <typename Coord>
void push_boundary(const Complex& cx, const NodeLayout& layout, int position_bits, const SmoothingLists& lists,
                   const std::vector<uint8_t>& on_point, std::vector<Coord>& p) {
  const std::vector<Coord> from(p);
  const std::vector<uint32_t>& at = lists.slots();
  const int sh = std::max(0, position_bits + 10 - kPushBits);  // p < 2^(B + 10)
  auto diff = [&](uint32_t x, uint32_t y) {
    std::array<int64_t, 3> d;
    for (int a = 0; a < 3; ++a) d[a] = (int64_t{from[3 * x + a]} - int64_t{from[3 * y + a]}) >> sh;
    return d;
  };
  auto length = [](const std::array<int64_t, 3>& d) {
    return static_cast<int64_t>(isqrt(static_cast<uint64_t>(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])));
  };
  for_each_node(lists.nodes.size(), [&](size_t k) {
    const uint32_t node = lists.nodes[k], i = at[k];
    const auto& nbrs = cx.node(NodeId(node)).nbrs;
    if (on_point[k]) return;
    if (lists.first[k + 1] - lists.first[k] != 2 || nbrs.size() <= 2) return;  // not on one boundary
    const uint32_t b1 = lists.pull[lists.first[k]], b2 = lists.pull[lists.first[k] + 1];
    std::array<int64_t, 3> out{}, tangent = diff(b2, b1);
    for (NodeId x : nbrs) {
      const auto d = diff(i, layout.at(x.value));
      for (int a = 0; a < 3; ++a) out[a] += d[a];
    }
    shrink(out, kDirectionBits);
    shrink(tangent, kDirectionBits);
    const int64_t tt = tangent[0] * tangent[0] + tangent[1] * tangent[1] + tangent[2] * tangent[2];
    const int64_t ot = out[0] * tangent[0] + out[1] * tangent[1] + out[2] * tangent[2];
    if (tt > 0)
      for (int a = 0; a < 3; ++a) out[a] = out[a] * tt - tangent[a] * ot;
    shrink(out, kDirectionBits);
    const int64_t norm = length(out);
    const uint32_t n = cx.cells()[node].count;
    if (norm == 0 || n < 2) return;
    const int64_t root = static_cast<int64_t>(isqrt(uint64_t{n} << 16));  // 256 √n
    const int64_t spacing = (length(diff(b1, i)) + length(diff(b2, i))) / 2;
    const int64_t reach = spacing * kPushNum * (root - 256) / (2 * kPushDen * root);
    // Within the cell's box, not the centroid's interval (format 12): the outline lies at the
    // patch's edge, outside the slot of its centroid, and a node held in its slot stayed inside
    // (swirl_colorgradient at 2 bpv: SSIM 0.932, 0.944 clamped to the box; docs/RESULTS.md §4).
    const Box& box = cx.cells()[node].box;
    for (int a = 0; a < 3; ++a)
      p[3 * i + a] = std::clamp<int64_t>(int64_t{from[3 * i + a]} + (reach * out[a] / norm) * (int64_t{1} << sh),
                                         (2 * int64_t{box.lo[a]} + 1) * kPlacementScale,
                                         (2 * int64_t{box.hi[a]} - 1) * kPlacementScale);
  });
}

// Taubin's steps damped along the surface (format 13). A step pulls a node towards its
// neighbours' mean as much along the surface as across it. Along it, the node carries its
// vertices' colour or field value away from where they are (the thin plate moves along the
// normal only for the same reason), and in the few rounds of a large level it spends the
// steps on spacing the nodes out instead of taking the staircase away. So a node of at least
// kDampedCount vertices keeps each step's part along its normal and kTangentKeep /
// 2^kTangentShift of the rest. Over the 48 levels of bench/rd_claim.sh: ΔE ×0.955, the heat
// field's error ×0.87, SSIM −0.0003; the 1M sphere at 3% / 12% of its stream SSIM 0.966 /
// 0.983 → 0.985 / 0.995. Smaller nodes keep whole steps: their tangential smoothing is what
// hides the grid (damped too, the sphere at 40% fell from 0.991 to 0.978; from 4 vertices a
// node, ΔE ×0.957 and the heat ×0.88). With the normal part alone SSIM fell 0.005, with half the rest
// ΔE was ×0.97 (docs/RESULTS.md §4). The normals are the thin plate's (§6.1.1), renewed every
// kNormalEvery rounds, as unit vectors of kUnitBits, so that a step takes products and shifts
// (with divisions, a large level drew 30% slower).
constexpr int64_t kTangentKeep = 3;
constexpr int kTangentShift = 3;
constexpr int kUnitBits = 14;  // a unit normal's components fit an int16_t
constexpr uint32_t kDampedCount = 3;

int64_t rounded_shift(int64_t x, int bits) { return (x + (int64_t{1} << (bits - 1))) >> bits; }

/// Each movable node's unit normal in kUnitBits (docs/FORMAT.md §6.1), from positions `p`; 0 for
/// nodes of fewer than kDampedCount vertices, nodes on a boundary and where the normal is
/// unknown (their steps stay whole).
template <typename Coord>
void unit_normals(const Complex& cx, const NodeLayout& layout, int position_bits, const SmoothingLists& lists,
                  const std::vector<Coord>& p, std::vector<int16_t>& unit) {
  const int shift = normal_shift(position_bits);
  for_each_node(lists.nodes.size(), [&](size_t k) {
    const NodeId id(lists.nodes[k]);
    std::array<int64_t, 3> n{};
    if (cx.cells()[id.value].count >= kDampedCount && is_inner(cx, lists, static_cast<uint32_t>(k)))
      n = node_normal(cx, layout, id, p, shift);
    const auto length = static_cast<int64_t>(isqrt(static_cast<uint64_t>(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])));
    for (int a = 0; a < 3; ++a)
      unit[3 * k + a] = static_cast<int16_t>(length == 0 ? 0 : n[a] * (int64_t{1} << kUnitBits) / length);
  });
}

/// `step` with its part across the unit normal `u` kept and the rest damped.
void damp_tangent(const int16_t* u, std::array<int64_t, 3>& step) {
  if ((u[0] | u[1] | u[2]) == 0) return;
  const int64_t along = rounded_shift(step[0] * u[0] + step[1] * u[1] + step[2] * u[2], kUnitBits);
  for (int a = 0; a < 3; ++a) {
    const int64_t normal = rounded_shift(along * u[a], kUnitBits);
    step[a] = normal + rounded_shift((step[a] - normal) * kTangentKeep, kTangentShift);
  }
}

// Taubin's rounds between two holds of the centroid groups (and the last round holds them): held
// after every round, prefixes took 6–7% more time to decode, and every 8 rounds the levels lie 1%
// further from the input (RMS, docs/RESULTS.md §4); every 4, 0.2–0.4%.
constexpr int kHoldEvery = 4;

/// A node of a centroid group (docs/FORMAT.md §6.1.3) as Taubin's rounds hold it: its slot,
/// vertex count, negative for a node that holds an outline point (§5.8), which counts towards
/// the mean but keeps to its point, and its own interval.
struct GroupMember {
  uint32_t slot;
  int64_t count;
  CentroidBox interval;
};

/// The centroid groups' nodes, listed once for the rounds: the r-th group held, group[r]
/// (1-based), has members[first[r]] .. members[first[r + 1] − 1], so that each group is held
/// on its own.
struct GroupMembers {
  std::vector<GroupMember> members;
  std::vector<uint32_t> first, group;
};

GroupMembers group_members(const Complex& cx, const NodeLayout& layout) {
  GroupMembers m;
  if (cx.group_count() == 0) return m;
  // Groups in the order of their first node's slot, their nodes by slot: a hold then reads the
  // positions nearly in order (in the order groups were made, it took 6% of a prefix's decode).
  // Every group has nodes (the two children that made it, or their descendants), so each gets a rank.
  std::vector<uint32_t> rank(cx.group_count(), UINT32_MAX);
  uint32_t ranked = 0;
  m.first.assign(cx.group_count() + 1, 0);
  for (size_t j = 0; j < cx.node_count(); ++j) {
    const uint32_t g = cx.group_of(NodeId(layout.node_at(static_cast<uint32_t>(j))));
    if (g == 0) continue;
    if (rank[g - 1] == UINT32_MAX) rank[g - 1] = ranked++;
    ++m.first[rank[g - 1] + 1];
  }
  for (size_t r = 0; r < cx.group_count(); ++r) m.first[r + 1] += m.first[r];
  m.group.resize(cx.group_count());
  for (size_t g = 0; g < cx.group_count(); ++g) m.group[rank[g]] = static_cast<uint32_t>(g + 1);
  m.members.resize(m.first.back());
  std::vector<uint32_t> fill(m.first.begin(), m.first.end() - 1);
  for (size_t j = 0; j < cx.node_count(); ++j) {
    const NodeId id(layout.node_at(static_cast<uint32_t>(j)));
    const uint32_t g = cx.group_of(id);
    if (g == 0) continue;
    const int64_t count = cx.cells()[id.value].count;
    m.members[fill[rank[g - 1]]++] = {static_cast<uint32_t>(j),
                                      cx.outline_points().find(id) != nullptr ? -count : count, cx.centroid(id)};
  }
  return m;
}

/// Moves each centroid group (§6.1.3) by one shift, so that the mean of its vertices, each
/// node's position weighted by its count, lies in the group's interval; every moved node then
/// kept to its own interval. Smoothing draws a coarse level out of the surface where it bends
/// (the nodes of a thin part sit outside it, inflated); the group's centroid, coded before its
/// cell split in two that are not coded, says by how much, for no bits. Groups share no node,
/// so they are held on the cores.
template <typename Coord>
void hold_groups(const Complex& cx, const GroupMembers& m, std::vector<Coord>& p) {
  for_each_node(m.group.size(), [&](size_t r) {
    std::array<int64_t, 3> shift{};
    for (uint32_t k = m.first[r]; k < m.first[r + 1]; ++k)
      for (int a = 0; a < 3; ++a) shift[a] += std::abs(m.members[k].count) * p[3 * size_t{m.members[k].slot} + a];
    const CentroidBox& interval = cx.group_interval(m.group[r]);
    for (int a = 0; a < 3; ++a) {
      const int64_t mean = floor_div(shift[a], cx.group_vertices(m.group[r]));
      shift[a] = std::clamp(mean, interval.lo[a], interval.hi[a]) - mean;
    }
    for (uint32_t k = m.first[r]; k < m.first[r + 1]; ++k) {
      const GroupMember& x = m.members[k];
      if (x.count < 0) continue;
      Coord* q = &p[3 * size_t{x.slot}];
      for (int a = 0; a < 3; ++a)
        q[a] = static_cast<Coord>(std::clamp<int64_t>(q[a] + shift[a], x.interval.lo[a], x.interval.hi[a]));
    }
  });
}

/// place_nodes() with the positions, bounds and Laplacians kept as `Coord`; every sum, product
/// and step is computed in int64_t, so the result does not depend on it.
template <typename Coord>
std::vector<int64_t> place(const Complex& cx, const NodeLayout& layout, Placement mode, Outline outline,
                           int position_bits, const SmoothingLists& lists, std::vector<int64_t>* taubin, bool groups) {
  const size_t n = cx.node_count();
  const std::vector<uint32_t>& movable = lists.nodes;
  const std::vector<uint32_t>& at = lists.slots();
  const std::vector<uint32_t>& first = lists.first;
  const std::vector<uint32_t>& pull = lists.pull;
  const bool centroids = cx.has_centroids();
  // Where each movable node may go: its centroid's interval, or the grid points of its cell
  // (grid point g is at 2g + 1 in 2x units: a cell [lo, hi) holds 2 lo + 1 .. 2 hi − 1).
  // Positions by slot (node_layout.h).
  std::vector<Coord> p(3 * n), lowest(3 * movable.size()), highest(3 * movable.size());
  for (size_t i = 0; i < n; ++i) {
    Coord* q = &p[3 * size_t{layout.at(static_cast<uint32_t>(i))}];
    if (!centroids) {
      for (int a = 0; a < 3; ++a) q[a] = cx.cells()[i].box.center2(a) * kPlacementScale;
      continue;
    }
    const CentroidBox b = cx.centroid(NodeId(static_cast<uint32_t>(i)));
    for (int a = 0; a < 3; ++a) q[a] = b.lo[a] + (b.hi[a] - b.lo[a]) / 2;
  }
  for (size_t k = 0; k < movable.size(); ++k) {
    const uint32_t i = movable[k];
    const CentroidBox b = centroids ? cx.centroid(NodeId(i)) : CentroidBox{};
    const Box& box = cx.cells()[i].box;
    for (int a = 0; a < 3; ++a) {
      lowest[3 * k + a] = centroids ? b.lo[a] : (2 * int64_t{box.lo[a]} + 1) * kPlacementScale;
      highest[3 * k + a] = centroids ? b.hi[a] : (2 * int64_t{box.hi[a]} - 1) * kPlacementScale;
    }
  }

  // A boundary node that holds an outline point (§5.8) starts in its slot and keeps to it: the
  // encoder has said where its outline vertices are, and no push guesses it.
  std::vector<uint8_t> on_point(movable.size(), 0);
  if (cx.outline_points().enabled())
    for (size_t k = 0; k < movable.size(); ++k) {
      const uint32_t i = movable[k];
      const CentroidBox* b = cx.outline_points().find(NodeId(i));
      if (b == nullptr || is_inner(cx, lists, static_cast<uint32_t>(k))) continue;
      on_point[k] = 1;
      for (int a = 0; a < 3; ++a) {
        lowest[3 * k + a] = b->lo[a];
        highest[3 * k + a] = b->hi[a];
        p[3 * at[k] + a] = b->lo[a] + (b->hi[a] - b->lo[a]) / 2;
      }
    }

  std::vector<Coord> next(3 * movable.size());
  std::vector<int16_t> unit(3 * movable.size());
  const GroupMembers members = groups ? group_members(cx, layout) : GroupMembers{};
  const int rounds = taubin_rounds(movable.size());
  for (int round = 0; round < rounds; ++round) {
    if (round % kNormalEvery == 0) unit_normals(cx, layout, position_bits, lists, p, unit);
    for (const auto& fraction : kSteps) {
      // Plain copies: clang before 16 cannot capture a structured binding in a lambda.
      const int64_t num = fraction[0], den = fraction[1];
      // Jacobi steps: every node moves from the positions of the step before.
      for_each_node(movable.size(), [&](size_t k) {
        const uint32_t i = at[k];
        std::array<int64_t, 3> sum{};
        for (uint32_t m = first[k]; m < first[k + 1]; ++m)
          for (int a = 0; a < 3; ++a) sum[a] += p[3 * pull[m] + a];
        const int64_t deg = first[k + 1] - first[k];
        std::array<int64_t, 3> step;
        for (int a = 0; a < 3; ++a) step[a] = floor_div((floor_div(sum[a], deg) - p[3 * i + a]) * num, den);
        damp_tangent(&unit[3 * k], step);
        for (int a = 0; a < 3; ++a)
          next[3 * k + a] = std::clamp<int64_t>(p[3 * i + a] + step[a], lowest[3 * k + a], highest[3 * k + a]);
      });
      for_each_node(movable.size(), [&](size_t k) {
        for (int a = 0; a < 3; ++a) p[3 * at[k] + a] = next[3 * k + a];
      });
    }
    if (round % kHoldEvery == kHoldEvery - 1 || round + 1 == rounds) hold_groups(cx, members, p);
  }
  // Back to the nodes' own numbering.
  auto by_node = [&](std::vector<int64_t>& out) {
    out.resize(3 * n);
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) out[3 * i + a] = p[3 * size_t{layout.at(static_cast<uint32_t>(i))} + a];
  };
  if (outline != Outline::kKept) push_boundary(cx, layout, position_bits, lists, on_point, p);
  if (taubin) by_node(*taubin);
  if (mode == Placement::kThinPlate && !movable.empty()) {
    // The bending may move a node a quarter of its range either way from where Taubin's steps
    // left it: unbounded, it pushed a few coarse nodes of frag_115 to their cells' corners
    // (Hausdorff ×1.4 at 2 bpv; with the window as before, and nearly all of the SSIM gain).
    for (size_t k = 0; k < movable.size(); ++k)
      for (int a = 0; a < 3; ++a) {
        const int64_t reach = (highest[3 * k + a] - lowest[3 * k + a]) / kThinPlateWindow;
        const int64_t from = p[3 * at[k] + a];
        lowest[3 * k + a] = std::max<int64_t>(lowest[3 * k + a], from - reach);
        highest[3 * k + a] = std::min<int64_t>(highest[3 * k + a], from + reach);
      }
    thin_plate(cx, layout, position_bits, lists, bend_lists(cx, layout, lists), lowest, highest, p);
  }
  std::vector<int64_t> placed;
  by_node(placed);
  return placed;
}

// Coordinates in these units are below 2^(B + 9) (§6.1), and so are the Laplacians and bounds:
// at B ≤ 22 they fit an int32_t, and every pass streams half the bytes. Drawing a level of the
// 1M sphere past half its stream takes 0.60–0.69× the time in WASM, and a native decode of half
// its stream 0.79–0.86× the CPU time, with the same levels (docs/RESULTS.md §4).
constexpr int kInt32PositionBits = 22;

}  // namespace

std::vector<int64_t> place_nodes(const Complex& cx, Placement mode, Outline outline, int position_bits,
                                 std::vector<int64_t>* taubin, NodeOrder order, bool groups) {
  bool coarse = false;
  const NodeLayout layout = node_layout(cx, position_bits, order);
  const SmoothingLists movable = movable_nodes(cx, layout, coarse);
  // With coded centroids (§5.7) a node starts at the middle of its centroid's interval and stays
  // in it, even without neighbours to pull it.
  if (movable.nodes.empty() && !(cx.has_centroids() && coarse)) return {};
  return position_bits <= kInt32PositionBits
             ? place<int32_t>(cx, layout, mode, outline, position_bits, movable, taubin, groups)
             : place<int64_t>(cx, layout, mode, outline, position_bits, movable, taubin, groups);
}

}  // namespace salient::codec
