#include "codec/lod_mesh.h"

#include <algorithm>

#include "codec/drawn_means.h"
#include "codec/level_flips.h"
#include "codec/node_layout.h"
#include "codec/placement.h"
#include "properties/property.h"

namespace salient::codec {

namespace {
// Images a record stands for: one per orientation bit. (Not std::popcount: without -mpopcnt
// that is a libgcc call per triangle.)
size_t images(uint8_t orient) { return (orient & kSame ? 1 : 0) + (orient & kFlipped ? 1 : 0); }
}  // namespace

LodSource::LodSource(const Complex& cx, const StreamHeader& header)
    : cx_(cx),
      header_(header),
      placed_(place_nodes(cx, header.params.placement, header.params.outline, header.params.position_bits)) {
  const BigVector<Tri>& tris = cx.tris();
  std::vector<Triangle> pairs;
  for (size_t i = 0; i < tris.size(); ++i) {
    triangles_ += images(tris[i].orient);
    if (tris[i].orient == kBoth && coarse_pair(cx, tris[i].v)) {
      pair_records_.push_back(i);
      pairs.push_back({tris[i].v[0].value, tris[i].v[1].value, tris[i].v[2].value});
    }
  }
  triangles_ -= pairs.size();
  if (!pairs.empty())
    pair_drawn_ = one_sided_pairs(pairs, cx.node_count(), [&](auto&& visit) {
      for (const Tri& t : tris)
        if (t.orient == kSame) visit({t.v[0].value, t.v[1].value, t.v[2].value});
        else if (t.orient == kFlipped) visit({t.v[0].value, t.v[2].value, t.v[1].value});
    });
  // Each vertex carries its cell's averages: the count-weighted means of the input values.
  size_t k = 0;
  // A level is flipped when some node stands for kFlipMinCount vertices or more (§6.4): never
  // the whole stream.
  for (size_t i = 0; i < cx.node_count() && !coarse_; ++i)
    coarse_ = cx.cell(NodeId(static_cast<uint32_t>(i))).count >= kFlipMinCount;
  for (const PropertyDescriptor& p : header.properties)
    if (p.kind != PropertyKind::kNormal) flip_components_ += p.components();
  if (coarse_) flip_data_.resize(cx.node_count() * flip_components_);
  size_t flip_first = 0;  // the property's first component among flip_data_'s
  for (const PropertyDescriptor& p : header.properties) {
    const size_t comps = p.components();
    std::vector<double> means(cx.node_count() * comps);
    for (size_t i = 0; i < cx.node_count(); ++i) {
      const auto id = NodeId(static_cast<uint32_t>(i));
      const double count = cx.cell(id).count;
      for (size_t j = 0; j < comps; ++j) means[i * comps + j] = static_cast<double>(cx.sums(id)[k + j]) / count;
    }
    if (coarse_ && p.kind != PropertyKind::kNormal) {
      // The cells' means over 2^bits, so that every component spans about [0, 1], times its
      // weight against the surface's term (§6.4); not the drawn means, which the encoder's
      // reconstruction does not know before it has chosen them.
      for (size_t j = 0; j < comps; ++j) {
        const double scale = kFlipDataWeight / static_cast<double>(uint64_t{1} << p.bits[j]);
        for (size_t i = 0; i < cx.node_count(); ++i)
          flip_data_[i * flip_components_ + flip_first + j] = means[i * comps + j] * scale;
      }
      flip_first += comps;
    }
    if (header.params.drawn_means == DrawnMeans::kAtPlace && !placed_.empty())
      draw_means_at_place(cx, placed_, comps, means);
    properties::property_type(p.kind)->dequantize(p, means, attributes_);
    k += comps;
  }
  if (coarse_) {
    std::vector<Triangle> drawn(triangles_);
    size_t cursor = 0;
    triangles(cursor, drawn);
    flip_edges(drawn);
    flipped_ = std::move(drawn);
  }
}

void LodSource::flip_edges(std::vector<Triangle>& triangles) const {
  if (!coarse_) return;
  // The nodes by their rank in the Morton order of their cells (§6.4), so that the flips walk
  // the surface rather than the decoder's numbering and find what they read in the caches.
  const size_t n = cx_.node_count();
  const NodeLayout rank = node_layout(cx_, header_.params.position_bits, NodeOrder::kSpatial);
  std::vector<uint8_t> counts(n);
  std::vector<int64_t> placed(3 * n);
  std::vector<double> data(n * flip_components_);
  for (uint32_t j = 0; j < n; ++j) {
    const NodeId id(rank.node_at(j));
    counts[j] = static_cast<uint8_t>(std::min<uint32_t>(cx_.cell(id).count, 255));
    for (int a = 0; a < 3; ++a)  // where §6.1 moves no node, every one is drawn at its centre
      placed[3 * j + a] = placed_.empty() ? cx_.cell(id).box.center2(a) * kPlacementScale : placed_[3 * id.value + a];
    std::copy_n(flip_data_.begin() + static_cast<std::ptrdiff_t>(id.value * flip_components_), flip_components_,
                data.begin() + static_cast<std::ptrdiff_t>(j * flip_components_));
  }
  // Sorted by a counting sort on the first rank, then each node's few in place.
  std::vector<uint32_t> start(n + 1, 0);
  for (Triangle& t : triangles) {
    for (uint32_t& u : t) u = rank.at(u);
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    ++start[t[0] + 1];
  }
  for (size_t j = 0; j < n; ++j) start[j + 1] += start[j];
  std::vector<Triangle> sorted(triangles.size());
  for (const Triangle& t : triangles) sorted[start[t[0]]++] = t;
  for (size_t j = 0, first = 0; j < n; first = start[j++])
    std::sort(sorted.begin() + static_cast<std::ptrdiff_t>(first),
              sorted.begin() + static_cast<std::ptrdiff_t>(start[j]));
  triangles.swap(sorted);
  flip_level_edges(triangles, placed, counts, data, flip_components_);
  for (Triangle& t : triangles)
    for (uint32_t& u : t) u = rank.node_at(u);
}

void LodSource::positions(size_t first, std::span<Position> out) const {
  const BigVector<Cell>& cells = cx_.cells();
  for (size_t i = 0; i < out.size(); ++i) {
    const size_t node = first + i;
    for (int a = 0; a < 3; ++a) {
      const double center2 = placed_.empty() ? static_cast<double>(cells[node].box.center2(a))
                                             : static_cast<double>(placed_[3 * node + a]) / kPlacementScale;
      out[i][a] = world_coordinate(header_, a, center2);
    }
  }
}

size_t LodSource::triangles(size_t& cursor, std::span<Triangle> out) const {
  if (!flipped_.empty()) {
    const size_t first = std::min(cursor, flipped_.size());
    const size_t n = std::min(out.size(), flipped_.size() - first);
    std::copy_n(flipped_.begin() + static_cast<std::ptrdiff_t>(first), n, out.begin());
    cursor = first + n;
    return n;
  }
  const BigVector<Tri>& tris = cx_.tris();
  size_t n = 0;
  for (; cursor < tris.size(); ++cursor) {
    const Tri& t = tris[cursor];
    if (t.orient == kBoth && !pair_records_.empty()) {
      const auto it = std::lower_bound(pair_records_.begin(), pair_records_.end(), cursor);
      if (it != pair_records_.end() && *it == cursor) {
        if (n + 1 > out.size()) break;
        out[n++] = pair_drawn_[it - pair_records_.begin()];
        continue;
      }
    }
    if (n + images(t.orient) > out.size()) break;
    const uint32_t a = t.v[0].value, b = t.v[1].value, c = t.v[2].value;
    if (t.orient & kSame) out[n++] = {a, b, c};
    if (t.orient & kFlipped) out[n++] = {a, c, b};
  }
  return n;
}

Mesh lod_mesh(const Complex& cx, const StreamHeader& header) {
  LodSource source(cx, header);
  Mesh mesh;
  mesh.positions.resize(source.vertex_count());
  source.positions(0, mesh.positions);
  mesh.triangles.resize(source.triangle_count());
  size_t cursor = 0;
  source.triangles(cursor, mesh.triangles);
  mesh.attributes = source.take_attributes();
  return mesh;
}

}  // namespace salient::codec
