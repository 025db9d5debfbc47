// The encoder side: quantization, the kd-tree walk, the truth of each vertex split.
#include "salient/encoder.h"

#include "salient/decoder.h"

#include <algorithm>
#include <cmath>
#include <span>

#include <tbb/parallel_sort.h>

#include "bitstream/header.h"
#include "codec/event.h"
#include "codec/isolated_tree.h"
#include "codec/kd_encoder.h"
#include "codec/lod_mesh.h"
#include "kdtree/cell.h"
#include "properties/curvature.h"
#include "properties/property.h"
#include "properties/property_coder.h"

namespace salient {
namespace codec {

namespace {

/// The mean_slack written for a property (docs/FORMAT.md §5.6.1): `slack` (PropertyParams) for
/// components of up to kSlackBits bits, one more per bit above, at most kMaxMeanSlack. The
/// slack counts quantization units, so one slack for all gave a 16-bit scalar's coarse means 256
/// times the share of its range that 8-bit colours get, and a level paid for that precision in
/// vertices: colored_airplane's quality and color.ply's non-unit normals (16-bit scalars) took
/// 40–50% of a coarse level's bits. At 10 bits the heat field's error fell at every rate too
/// (docs/RESULTS.md §4, "Coarse means to a share of the range").
constexpr int kSlackBits = 10;
int coarse_mean_slack(const PropertyDescriptor& p, int slack) {
  if (slack == 0) return 0;  // exact means stay exact
  int widest = 0;
  for (uint8_t b : p.bits) widest = std::max<int>(widest, b);
  return std::min(kMaxMeanSlack, slack + std::max(0, widest - kSlackBits));
}

/// The encoder's symbol port for the shared event coder.
struct EncodeIO {
  entropy::RangeEncoder& enc;
  int bit(entropy::BitModel& m, int value) {
    enc.encode(value, m);
    return value;
  }
  int bit_p(uint32_t p0, int value) {
    enc.encode_p(value, p0);
    return value;
  }
  void adapt(entropy::BitModel& m, const entropy::BitModel& start, int bit) {
    m = start;
    m.update(bit);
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
  int64_t bounded(entropy::BoundedSignedGolomb& g, entropy::BoundedSignedBins& bins, int64_t value, int64_t lo,
                  int64_t hi) {
    g.encode(enc, bins, value, lo, hi);
    return value;
  }
  bool ok() const { return true; }
  void category(CostPart p) { category(static_cast<unsigned>(p)); }
  void category(unsigned c) { enc.set_category(c); }
  void fail(const char*) {}  // the truth always satisfies the rules
};

bool same_cycle(const std::array<NodeId, 3>& a, const std::array<NodeId, 3>& b) {
  for (int r = 0; r < 3; ++r)
    if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) return true;
  return false;
}

uint64_t pair_key(NodeId x, NodeId y) {
  const uint32_t lo = std::min(x.value, y.value), hi = std::max(x.value, y.value);
  return (uint64_t{lo} << 32) | hi;
}

constexpr uint64_t kMaxVertices = 1ull << 28;
// The smallest cube_size written: 2^30 / 2^-990 is still a finite double, and so is each cell.
constexpr double kMinCubeSize = 0x1p-990;

}  // namespace

size_t KdEncoder::mark_outline_vertices() {
  // An edge of one face: around vertex v, a neighbour w > v that one face alone shares with it.
  // A face and its opposite count twice, so a two-sided sheet is closed.
  std::vector<uint32_t> others;
  std::vector<uint8_t>& on = on_outline_;
  on.assign(vt_offset_.empty() ? 0 : vt_offset_.size() - 1, 0);
  for (uint32_t v = 0; v + 1 < vt_offset_.size(); ++v) {
    others.clear();
    for (uint32_t k = vt_offset_[v]; k < vt_offset_[v + 1]; ++k)
      for (uint32_t w : tris_[vt_list_[k]])
        if (w > v) others.push_back(w);
    std::sort(others.begin(), others.end());
    for (size_t i = 0; i < others.size(); ++i)
      if ((i == 0 || others[i - 1] != others[i]) && (i + 1 == others.size() || others[i + 1] != others[i]))
        on[v] = on[others[i]] = 1;
  }
  return static_cast<size_t>(std::count(on.begin(), on.end(), 1));
}

Status KdEncoder::prepare(const Mesh& mesh, const StreamParams& params, const EncoderOptions& options) {
  SALIENT_RETURN_IF_ERROR(params.validate());
  SALIENT_RETURN_IF_ERROR(options.validate());
  // The one validation (src/mesh): finite values, indices in range, counts within the decoder's
  // default limits, spans a double can hold; what passes has a header the decoder accepts.
  SALIENT_RETURN_IF_ERROR(validate(mesh, MeshLimits{kMaxVertices, DecoderLimits{}.max_triangles}));
  const size_t n = mesh.positions.size();
  header_ = StreamHeader{};
  header_.format_version = bitstream::kFormatVersion;
  header_.params = params;
  next_placement_check_ = params.placement == Placement::kAuto || params.drawn_means == DrawnMeans::kAuto
                              ? first_placement_level(n)
                              : UINT64_MAX;
  placement_error_ = {};
  shading_error_ = {};
  means_error_ = {};
  header_.vertex_count = n;

  // Quantization over the bounding cube (docs/FORMAT.md §2, origin and cube_size): grid point q
  // stands for the cell [q, q + 1) of side cube_size / 2^B, dequantized at its centre.
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  if (n > 0) lo = hi = mesh.positions[0];
  for (const Position& p : mesh.positions)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(extent > 0)) extent = 1;
  // A span too small for 2^B / cube_size to be a finite double is widened (FORMAT.md §2).
  extent = std::max(extent, kMinCubeSize);
  // The cube must end at a finite double on every axis: where lo + extent would overflow (an
  // axis near the largest double, a longer one elsewhere), the cube ends at hi instead.
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(lo[a] + extent)) lo[a] = hi[a] - extent;
  header_.origin = lo;
  header_.cube_size = extent;
  const uint32_t cells = 1u << params.position_bits;
  const double scale = cells / extent;
  qpos_.resize(n);
  for (size_t v = 0; v < n; ++v)
    for (int a = 0; a < 3; ++a) {
      const double g = std::floor((mesh.positions[v][a] - lo[a]) * scale);
      qpos_[v][a] = static_cast<uint32_t>(std::clamp(g, 0.0, static_cast<double>(cells - 1)));
    }

  // Faces: a face with a repeated vertex has no orientation and no area, and an exact
  // duplicate adds nothing: both are dropped (and counted). Opposite faces are both kept.
  tris_.clear();
  {  // the sort keys go out of scope before curvature and the walk allocate
    std::vector<std::pair<std::array<uint32_t, 3>, uint32_t>> canon;
    canon.reserve(mesh.triangles.size());
    for (uint32_t f = 0; f < mesh.triangles.size(); ++f) {
      Triangle t = mesh.triangles[f];
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
      canon.push_back({t, f});
    }
    // The encoder's sorts run on the cores (TBB): each orders by a total order (here the face's
    // index breaks ties), so they give what std::sort gives; 5% of the 1M sphere's encode time.
    tbb::parallel_sort(canon.begin(), canon.end());
    std::vector<std::array<uint32_t, 3>> unordered;
    for (size_t i = 0; i < canon.size(); ++i) {
      if (i > 0 && canon[i].first == canon[i - 1].first) continue;
      tris_.push_back(mesh.triangles[canon[i].second]);
      auto u = canon[i].first;
      std::sort(u.begin(), u.end());
      unordered.push_back(u);
    }
    dropped_ = mesh.triangles.size() - tris_.size();
    tbb::parallel_sort(unordered.begin(), unordered.end());
    header_.triangle_count = std::unique(unordered.begin(), unordered.end()) - unordered.begin();
  }
  // Curvature first, while little else is allocated: its temporaries are freed before the walk's
  // arrays take their place and reuse the memory (peak: +5% over a colour-driven encode at 1M).
  curvature_.clear();
  if (params.split == SplitMode::kData)
    for (const DriveTerm& t : options.drive)
      if (t.kind == DriveTerm::Kind::kCurvature && curvature_.empty()) SALIENT_RETURN_IF_ERROR(compute_curvature(mesh));

  renumber_spatially();

  vt_offset_.assign(n + 1, 0);
  for (const Triangle& t : tris_)
    for (uint32_t v : t) ++vt_offset_[v + 1];
  for (size_t v = 0; v < n; ++v) vt_offset_[v + 1] += vt_offset_[v];
  vt_list_.resize(vt_offset_[n]);
  std::vector<uint32_t> fill(vt_offset_.begin(), vt_offset_.end() - 1);
  for (uint32_t f = 0; f < tris_.size(); ++f)
    for (uint32_t v : tris_[f]) vt_list_[fill[v]++] = f;
  const size_t open = header_.params.outline == Outline::kKept ? 0 : mark_outline_vertices();
  if (header_.params.outline == Outline::kAuto) {
    // A surface that is mostly outline (a strip: color.ply, a sixth of its vertices) keeps its
    // cells in their order, and only its single vertices go ahead (docs/RESULTS.md §4).
    header_.params.outline = open == 0 ? Outline::kKept : (8 * open >= n ? Outline::kThin : Outline::kPushed);
  }
  // Outline points (FORMAT.md §5.8) only where there is an outline; the header has no field for
  // them without one.
  if (header_.params.outline == Outline::kKept || open == 0) header_.params.outline_bits = 0;
  if (header_.params.outline_bits == 0) on_outline_ = {};

  // Vertices that no kept face uses go to a tree of their own, after the surface's (FORMAT.md
  // §3.2), when there is a surface: perm_ holds the surface's vertices first.
  std::vector<uint8_t> used(n, tris_.empty() ? 1 : 0);
  for (const Triangle& t : tris_)
    for (uint32_t v : t) used[v] = 1;
  perm_.resize(n);
  for (uint32_t v = 0; v < n; ++v) perm_[v] = v;
  const uint32_t surface = static_cast<uint32_t>(
      std::stable_partition(perm_.begin(), perm_.end(), [&](uint32_t v) { return used[v] != 0; }) - perm_.begin());
  header_.isolated_count = n - surface;
  // An isolated vertex has no node until its tree starts (run()).
  vnode_.assign(n, NodeId{});
  for (uint32_t i = 0; i < surface; ++i) vnode_[perm_[i]] = NodeId(0);
  begin_.assign(n > 0 ? 1 : 0, 0);
  kdtree::Box root;
  root.hi = {cells, cells, cells};
  // Properties: each input attribute in one property, quantized; the root holds their sums.
  Expected<std::vector<PropertyDescriptor>> props = properties::describe_properties(mesh, params.properties);
  if (!props) return props.status();
  header_.properties = std::move(*props);
  stride_ = 0;
  for (const auto& p : header_.properties) stride_ += p.components();
  pq_.assign(n * stride_, 0);
  std::vector<uint64_t> root_sums;
  size_t offset = 0;
  std::vector<uint32_t> q;
  for (PropertyDescriptor& p : header_.properties) {
    properties::quantize_property(mesh, p, q);  // in input order
    const size_t c = p.components();
    p.root_sum.assign(c, 0);
    if (surface < n) p.isolated_sum.assign(c, 0);
    for (uint32_t input = 0; input < n; ++input) {
      const uint32_t v = internal_of_[input];
      std::vector<uint64_t>& sum = used[v] ? p.root_sum : p.isolated_sum;
      for (size_t j = 0; j < c; ++j) {
        pq_[v * stride_ + offset + j] = q[input * c + j];
        sum[j] += q[input * c + j];
      }
    }
    p.mean_slack = static_cast<uint8_t>(coarse_mean_slack(p, params.properties.mean_slack));
    root_sums.insert(root_sums.end(), p.root_sum.begin(), p.root_sum.end());
    offset += c;
  }
  cx_.reset(root, surface, root_sums);
  if (params.centroid_threshold > 0) cx_.enable_centroids(box_range(root));
  if (header_.params.outline_bits > 0 && cx_.node_count() > 0) cx_.outline_points().enable(NodeId(0), box_range(root));
  cx_.reserve(n, header_.triangle_count);  // the final sizes: no regrowth, no copies
  order_.reset(cx_, n > 0);
  models_ = SplitModels{};
  property_models_.reset(header_.properties);
  if (params.split == SplitMode::kData) SALIENT_RETURN_IF_ERROR(prepare_drive(options));
  if (params.order == RefinementOrder::kData) SALIENT_RETURN_IF_ERROR(prepare_order(options));
  order_.set_priority(header_);
  return Status::ok();
}

void KdEncoder::renumber_spatially() {
  // The walk visits a cell's vertices, their faces and their faces' corners at every split
  // (partition, derive_truth, the sums): in input order those are scattered over memory, and
  // encoding was bound by the cache misses. In Morton order of the grid points, x above y above
  // z as the middle cuts take them, a cell's vertices are mostly neighbours in memory: a 1M-vertex
  // sphere whose vertices were shuffled now encodes 2.3 times as fast (docs/RESULTS.md §2). The
  // numbering changes no coded symbol but one: where several vertices share a grid point, which
  // of them a virtual split peels off first (and so the property sums it codes) follows it.
  const size_t n = qpos_.size();
  const int shift = std::max(0, header_.params.position_bits - 21);  // 21 bits an axis in 64
  std::vector<std::pair<uint64_t, uint32_t>> key(n);
  for (uint32_t v = 0; v < n; ++v) {
    uint64_t k = 0;
    for (int b = 20; b >= 0; --b)
      for (int a = 0; a < 3; ++a) k = (k << 1) | ((qpos_[v][a] >> shift >> b) & 1u);
    key[v] = {k, v};
  }
  tbb::parallel_sort(key.begin(), key.end());  // ties in input order
  internal_of_.resize(n);
  std::vector<std::array<uint32_t, 3>> moved(n);
  for (uint32_t i = 0; i < n; ++i) {
    internal_of_[key[i].second] = i;
    moved[i] = qpos_[key[i].second];
  }
  qpos_ = std::move(moved);
  for (Triangle& t : tris_)
    for (uint32_t& v : t) v = internal_of_[v];
  // And the faces by their first corner, so that a vertex's faces are near its neighbours' (then
  // by their corners: a total order, for the parallel sort).
  tbb::parallel_sort(tris_.begin(), tris_.end(), [](const Triangle& a, const Triangle& b) {
    const uint32_t ma = std::min({a[0], a[1], a[2]}), mb = std::min({b[0], b[1], b[2]});
    return ma != mb ? ma < mb : a < b;
  });
  if (!curvature_.empty()) {
    std::vector<float> c(n);
    for (uint32_t v = 0; v < n; ++v) c[internal_of_[v]] = curvature_[v];
    curvature_ = std::move(c);
  }
}

std::vector<DriveTerm> KdEncoder::drive_terms(const EncoderOptions& options) {
  // The options' list, or the colour (paper §4).
  if (!options.drive.empty()) return options.drive;
  return {{DriveTerm::Kind::kColor, "", 1.0}};
}

Expected<size_t> KdEncoder::drive_property(const DriveTerm& t) const {
  const PropertyKind kind = t.kind == DriveTerm::Kind::kColor    ? PropertyKind::kColor
                            : t.kind == DriveTerm::Kind::kNormal ? PropertyKind::kNormal
                                                                 : PropertyKind::kScalar;
  for (size_t p = 0; p < header_.properties.size(); ++p)
    if (header_.properties[p].kind == kind &&
        (kind != PropertyKind::kScalar || header_.properties[p].sources[0].name == t.name))
      return p;
  return Status(StatusCode::kInvalidArgument,
                std::string("--drive: the mesh has no ") +
                    (kind == PropertyKind::kColor    ? "colour"
                     : kind == PropertyKind::kNormal ? "unit normals"
                                                     : "scalar '" + t.name + "'") +
                    " to drive the cut or the order");
}

Status KdEncoder::prepare_order(const EncoderOptions& options) {
  // Each coded property that drives takes its weight, in sixteenths, into its descriptor
  // (docs/FORMAT.md §2.1); curvature is not in the stream, so it steers by the bend of the
  // decoded surface instead (order_bend, §3.1).
  const std::vector<DriveTerm> terms = drive_terms(options);
  if (header_.params.order_reach == StreamParams::kOrderReachAuto) {
    const bool fields = !terms.empty() && std::all_of(terms.begin(), terms.end(), [](const DriveTerm& t) {
      return t.kind == DriveTerm::Kind::kScalar;
    });
    header_.params.order_reach = fields ? StreamParams::kScalarOrderReach : 0;
  }
  for (const DriveTerm& t : terms) {
    if (t.kind == DriveTerm::Kind::kCurvature) {
      header_.params.order_bend = static_cast<int>(std::clamp(std::lround(16 * t.weight), 0L, 255L));
      continue;
    }
    Expected<size_t> p = drive_property(t);
    if (!p) return p.status();
    header_.properties[*p].order_weight = static_cast<uint8_t>(std::clamp(std::lround(16 * t.weight), 0L, 255L));
  }
  return Status::ok();
}

Status KdEncoder::prepare_drive(const EncoderOptions& options) {
  // Which properties drive the cut.
  const std::vector<DriveTerm> terms = drive_terms(options);
  constexpr size_t kComputed = SIZE_MAX;  // a term computed from the mesh, not a coded property
  std::vector<std::pair<size_t, double>> chosen;  // property index (or kComputed), weight
  for (const DriveTerm& t : terms) {
    if (t.kind == DriveTerm::Kind::kCurvature) {
      chosen.push_back({kComputed, t.weight});
      continue;
    }
    Expected<size_t> found = drive_property(t);
    if (!found) return found.status();
    chosen.push_back({*found, t.weight});
  }
  const size_t n = qpos_.size();
  drive_.positions = &qpos_;
  drive_.weights.clear();
  drive_.metric.assign(n * 3 * chosen.size(), 0.0f);
  std::vector<size_t> offset(header_.properties.size(), 0);
  for (size_t p = 1; p < header_.properties.size(); ++p) offset[p] = offset[p - 1] + header_.properties[p - 1].components();
  std::vector<double> mean(4);
  double out[properties::kMetricDims];
  for (size_t t = 0; t < chosen.size(); ++t) {
    drive_.weights.push_back(chosen[t].second);
    if (chosen[t].first == kComputed) {
      for (size_t v = 0; v < n; ++v) drive_.metric[(v * chosen.size() + t) * 3] = curvature_[v];
      continue;
    }
    const PropertyDescriptor& d = header_.properties[chosen[t].first];
    for (size_t v = 0; v < n; ++v) {
      for (size_t j = 0; j < d.components(); ++j) mean[j] = pq_[v * stride_ + offset[chosen[t].first] + j];
      properties::property_metric(d, mean.data(), out);
      for (int k = 0; k < 3; ++k) drive_.metric[(v * chosen.size() + t) * 3 + k] = static_cast<float>(out[k]);
    }
  }
  threshold_ = options.saliency_threshold;
  curvature_ = {};  // copied into the drive's metric
  return Status::ok();
}

Status KdEncoder::compute_curvature(const Mesh& mesh) {
  // Curvature (paper §4.3) from the input's own positions and the faces kept by prepare(), in
  // percent of its robust range: d = |K1 - K2| once both are clamped (properties/curvature.h).
  // Only its metric is kept; the stream never carries it.
  Expected<std::vector<double>> k = properties::max_principal_curvature(mesh.positions, tris_);
  if (!k) return {k.status().code(), "--drive curvature: " + k.status().message()};
  const double scale = properties::curvature_scale(*k, header_.cube_size);
  curvature_.resize(k->size());
  for (size_t v = 0; v < k->size(); ++v) curvature_[v] = static_cast<float>(properties::curvature_metric((*k)[v], scale));
  return Status::ok();
}

struct KdEncoder::Side {
  KdEncoder& e;
  const StreamHeader& header() const { return e.header_; }
  SplitModels& models() { return e.models_; }
  properties::PropertyModels& property_models() { return e.property_models_; }
  Complex& cx() { return e.cx_; }
  kdtree::Traversal& order() { return e.order_; }
  SplitDecisions& decisions() { return e.d_; }
  ConnectivityScratch& scratch() { return e.scratch_; }

  std::pair<int, int> plane(NodeId c) { return e.choose_plane(c); }
  uint32_t first_count(NodeId c, const kdtree::Cut& cut) { return e.partition(c, cut); }
  static Check check_geometry(const EncodeIO&) { return Check::kGo; }
  void derive_split(NodeId c, NodeId c2, uint32_t n1) { e.derive_split(c, c2, n1); }
  static bool code_properties_now(const EncodeIO&) { return true; }
  static Check check_split(const EncodeIO&) { return Check::kGo; }
  void split_applied(NodeId c, uint32_t n1) { e.begin_.push_back(e.begin_[c.value] + n1); }
};

uint64_t KdEncoder::run(entropy::RangeEncoder& enc, uint64_t max_events,
                        const std::function<void(uint64_t, uint64_t)>& progress) {
  EncodeIO io{enc};
  uint64_t events = 0;
  while (true) {
    const NodeId c = order_.peek();
    if (!c.valid()) {
      // Before the event limit, as in the decoder: the isolated tree starts right after the
      // surface's last event (docs/FORMAT.md §3.2).
      const NodeId root = start_isolated_tree(cx_, order_, property_models_, header_);
      if (!root.valid()) {
        choose_placement();
        break;
      }
      begin_.push_back(static_cast<uint32_t>(header_.vertex_count - header_.isolated_count));
      for (uint32_t i = begin_.back(); i < perm_.size(); ++i) vnode_[perm_[i]] = root;
      continue;
    }
    if (events >= max_events) break;
    if (progress && (events & 0xffff) == 0) progress(std::min<uint64_t>(cx_.node_count(), qpos_.size()), qpos_.size());
    // The decoder's cache hints for the events 3, 6 and 12 places on (decoder.cpp): the counts'
    // contexts read the neighbours' cells, scattered over the node arrays, as they do there.
    const std::span<const NodeId> coming = order_.coming();
    if (coming.size() > 12) cx_.prefetch_node(coming[12]);
    if (coming.size() > 6) cx_.prefetch_neighbour_list(coming[6]);
    if (coming.size() > 3) cx_.prefetch_neighbour_cells(coming[3]);
    ++events;
    code_event(Side{*this}, io, c);
    if (cx_.node_count() >= next_placement_check_) [[unlikely]] measure_placement();
  }
  if (progress) progress(qpos_.size(), qpos_.size());
  return events;
}

std::pair<int, int> KdEncoder::choose_plane(NodeId c) {
  const Cell& p = cx_.cell(c);
  if (header_.params.split != SplitMode::kData ||
      !kdtree::data_cut_allowed(p.count, header_.vertex_count, header_.params.data_share))
    return {3, 0};
  const auto vox = kdtree::voxels_per_axis(p.box, p.count, header_.vertex_count, header_.params.position_bits,
                                           header_.params.nmax);
  if (vox[0] < 2 && vox[1] < 2 && vox[2] < 2) return {3, 0};
  const kdtree::PlaneChoice best =
      saliency_.most_salient_plane(p.box, vox, perm_.data() + begin_[c.value], p.count, drive_);
  // Below the threshold no plane is worth its bits: the middle cut, signalled (paper §3.1).
  if (best.axis < 0 || best.saliency < threshold_) return {3, 0};
  // Along a smooth ramp every plane across it scores alike: then cut that axis at its centre,
  // which keeps cells on the dyadic grid where positions share bits (our addition).
  if (best.saliency < kCentreGain * best.centre_saliency[best.axis]) return {best.axis, best.centre_index[best.axis]};
  return {best.axis, best.index};
}

uint32_t KdEncoder::partition(NodeId c, const kdtree::Cut& cut) {
  auto* first = perm_.data() + begin_[c.value];
  auto* mid = std::partition(first, first + cx_.cell(c).count,
                             [&](uint32_t v) { return qpos_[v][cut.axis] < cut.position; });
  return static_cast<uint32_t>(mid - first);
}

void KdEncoder::derive_split(NodeId c, NodeId c2, uint32_t n1) {
  const uint32_t b = begin_[c.value], n = cx_.cell(c).count;
  for (uint32_t i = b + n1; i < b + n; ++i) vnode_[perm_[i]] = c2;
  derive_truth(c, c2, b, b + n);
  if (cx_.has_centroids()) {  // the truth of §5.7: coordinates in 2x units, 2q + 1
    d_.position_sum1 = d_.position_sum2 = {};
    for (uint32_t i = b; i < b + n; ++i)
      for (int a = 0; a < 3; ++a)
        (i < b + n1 ? d_.position_sum1 : d_.position_sum2)[a] += 2 * uint64_t{qpos_[perm_[i]][a]} + 1;
  }
  if (cx_.outline_points().find(c) != nullptr) {  // the truth of §5.8, over the outline's vertices
    d_.outline_count1 = d_.outline_count2 = 0;
    d_.outline_sum1 = d_.outline_sum2 = {};
    for (uint32_t i = b; i < b + n; ++i) {
      const uint32_t v = perm_[i];
      if (!on_outline_[v]) continue;
      ++(i < b + n1 ? d_.outline_count1 : d_.outline_count2);
      for (int a = 0; a < 3; ++a) (i < b + n1 ? d_.outline_sum1 : d_.outline_sum2)[a] += 2 * uint64_t{qpos_[v][a]} + 1;
    }
  }
  // The exact sums: the property coder codes them to the children's precision (FORMAT §5.6).
  d_.sums1.assign(stride_, 0);
  d_.sums2.assign(stride_, 0);
  for (uint32_t i = b; i < b + n; ++i) {
    std::vector<uint64_t>& sums = i < b + n1 ? d_.sums1 : d_.sums2;
    for (size_t k = 0; k < stride_; ++k) sums[k] += pq_[size_t{perm_[i]} * stride_ + k];
  }
}

void KdEncoder::derive_truth(NodeId c, NodeId c2, uint32_t begin, uint32_t end) {
  // Every image of an input face that touches the two children says which preimages exist.
  const Node& p = cx_.node(c);
  for (size_t j = 0; j < p.nbrs.size(); ++j) cx_.mark(p.nbrs[j]) = static_cast<uint32_t>(j + 1);
  // A sorted array, not a hash map: it is built at every split, mostly of a dozen triangles,
  // and a map's node per entry was an allocation each.
  tri_keys_.clear();
  for (size_t i = 0; i < p.tris.size(); ++i) {
    const auto xy = cx_.others(p.tris[i], c);
    tri_keys_.push_back({pair_key(xy[0], xy[1]), static_cast<uint32_t>(i)});
  }
  std::sort(tri_keys_.begin(), tri_keys_.end());
  auto child_of = [&](NodeId v) { return v == c ? 1 : (v == c2 ? 2 : 0); };
  for (uint32_t k = begin; k < end; ++k) {
    const uint32_t v = perm_[k];
    for (uint32_t e = vt_offset_[v]; e < vt_offset_[v + 1]; ++e) {
      const Triangle& f = tris_[vt_list_[e]];
      const std::array<NodeId, 3> img = {vnode_[f[0]], vnode_[f[1]], vnode_[f[2]]};
      for (int a = 0; a < 3; ++a) {
        const NodeId u = img[a], w = img[(a + 1) % 3];
        if (u == w) continue;
        const int cu = child_of(u), cw = child_of(w);
        if (cu && cw) {
          d_.e12 = true;
        } else if (cu || cw) {
          const NodeId x = cu ? w : u;
          d_.nbr_state[cx_.mark(x) - 1] |= static_cast<uint8_t>(cu ? cu : cw);
        }
      }
      if (img[0] == img[1] || img[1] == img[2] || img[0] == img[2]) continue;
      const int inside = (child_of(img[0]) != 0) + (child_of(img[1]) != 0) + (child_of(img[2]) != 0);
      if (inside == 2) {
        NodeId x;
        for (NodeId u : img)
          if (!child_of(u)) x = u;
        const uint8_t o = same_cycle({c, c2, x}, img) ? kSame : kFlipped;
        d_.new_tri[cx_.mark(x) - 1] |= o;
      } else {
        NodeId ci, x, y;
        for (int a = 0; a < 3; ++a)
          if (child_of(img[a])) {
            ci = img[a];
            x = img[(a + 1) % 3];
            y = img[(a + 2) % 3];
          }
        // The image c'xy of an input face exists as a triangle of c (the walk's invariant).
        const uint32_t i =
            std::lower_bound(tri_keys_.begin(), tri_keys_.end(), std::pair<uint64_t, uint32_t>{pair_key(x, y), 0})
                ->second;
        std::array<NodeId, 3> rec = cx_.tri(p.tris[i]).v;
        for (auto& r : rec)
          if (r == c) r = ci;
        const uint8_t o = same_cycle(rec, img) ? kSame : kFlipped;
        (ci == c ? d_.child1 : d_.child2)[i] |= o;
      }
    }
  }
  for (NodeId x : p.nbrs) cx_.mark(x) = 0;
}

Mesh KdEncoder::image_mesh() const {
  // The level's vertices as the decoder draws them; the triangles are the input's, below.
  LodSource source(cx_, header_);
  Mesh m;
  m.positions.resize(source.vertex_count());
  source.positions(0, m.positions);
  m.attributes = source.take_attributes();
  std::vector<std::array<uint32_t, 3>> faces;
  for (const Triangle& f : tris_) {
    std::array<uint32_t, 3> t = {vnode_[f[0]].value, vnode_[f[1]].value, vnode_[f[2]].value};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  // A coarse face present in both orientations is drawn once, as the decoder draws it (§6.2).
  std::vector<uint8_t> two_sided(faces.size());
  std::vector<Triangle> pairs, kept;
  for (size_t i = 0; i < faces.size(); ++i) {
    const Triangle& t = faces[i];
    two_sided[i] = std::binary_search(faces.begin(), faces.end(), Triangle{t[0], t[2], t[1]});
    if (!two_sided[i] || !coarse_pair(cx_, {NodeId(t[0]), NodeId(t[1]), NodeId(t[2])})) kept.push_back(t);
    else if (t[1] < t[2]) pairs.push_back(t);
  }
  const std::vector<Triangle> drawn = one_sided_pairs(pairs, cx_.node_count(), [&](auto&& visit) {
    for (size_t i = 0; i < faces.size(); ++i)
      if (!two_sided[i]) visit(faces[i]);
  });
  kept.insert(kept.end(), drawn.begin(), drawn.end());
  source.flip_edges(kept);  // as the decoder draws a coarse level (§6.4)
  for (Triangle& t : kept) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(kept.begin(), kept.end());
  m.triangles = std::move(kept);
  return m;
}

namespace {

std::vector<std::array<uint32_t, 3>> face_set(const std::vector<Triangle>& triangles) {
  std::vector<std::array<uint32_t, 3>> faces;
  faces.reserve(triangles.size());
  for (Triangle t : triangles) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  return faces;
}

Status self_check_failed(const std::string& what) {
  return {StatusCode::kInternal, "encoder self-check: the stream decodes to " + what + " than the encoder's own mesh"};
}

}  // namespace

Status verify_stream(const std::vector<uint8_t>& bytes, const KdEncoder& kd) {
  Expected<DecodeResult> decoded = decode(bytes);
  if (!decoded)
    return {StatusCode::kInternal, "encoder self-check: the stream does not decode: " + decoded.status().to_string()};
  if (!decoded->complete) return self_check_failed("fewer events");
  const Mesh image = kd.image_mesh();
  const Mesh& out = decoded->mesh;
  if (out.positions != image.positions) return self_check_failed("other positions");
  if (out.attributes.size() != image.attributes.size()) return self_check_failed("other attributes");
  for (size_t a = 0; a < out.attributes.size(); ++a)
    if (out.attributes[a].name != image.attributes[a].name || out.attributes[a].values != image.attributes[a].values)
      return self_check_failed("other values of attribute '" + image.attributes[a].name + "'");
  if (face_set(out.triangles) != face_set(image.triangles)) return self_check_failed("other triangles");
  return Status::ok();
}

EncodeResult finish_stream(KdEncoder& kd, entropy::RangeEncoder& enc, uint64_t events) {
  EncodeResult r;
  r.event_count = events;
  for (size_t i = 0; i < r.cost.bits.size(); ++i) r.cost.bits[i] = enc.cost()[i];
  for (size_t p = 0; p < kd.header().properties.size(); ++p)
    r.cost.property_bits.push_back(enc.cost()[property_category(p)]);
  std::vector<uint8_t> payload = kd.header().vertex_count > 0 ? enc.finish() : std::vector<uint8_t>{};
  StreamHeader h = kd.header();
  h.payload_bytes = payload.size();
  r.bytes = bitstream::write_header(h);
  r.bytes.insert(r.bytes.end(), payload.begin(), payload.end());
  r.dropped_triangles = kd.dropped_triangles();
  return r;
}

}  // namespace codec

Expected<EncodeResult> encode(const Mesh& mesh, const StreamParams& params, const EncoderOptions& options) {
  SALIENT_RETURN_IF_ERROR(options.validate());
  // A curvature term is not drawn by any level, so the choice has nothing to measure it by; and
  // each policy would compute the curvature again (bench/data_encode_speed.sh: 3.8× the
  // middle-cut encode when it chose).
  const bool curvature = std::any_of(options.drive.begin(), options.drive.end(),
                                     [](const DriveTerm& t) { return t.kind == DriveTerm::Kind::kCurvature; });
  if (params.split == SplitMode::kData && options.choose_data_cuts && !curvature)
    return codec::encode_choosing_cuts(mesh, params, options);
  codec::KdEncoder kd;
  SALIENT_RETURN_IF_ERROR(kd.prepare(mesh, params, options));
  entropy::RangeEncoder enc;
  EncodeResult r = codec::finish_stream(kd, enc, kd.run(enc, UINT64_MAX, options.progress));
  r.data_cuts = params.split == SplitMode::kData && std::isfinite(options.saliency_threshold);
  if (options.verify) SALIENT_RETURN_IF_ERROR(codec::verify_stream(r.bytes, kd));
  return r;
}

}  // namespace salient
