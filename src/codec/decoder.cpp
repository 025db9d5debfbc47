// The decoder side of every coding unit, and the streaming state machine (docs/FORMAT.md §4).
#include "salient/decoder.h"

#include <algorithm>
#include <limits>
#include <span>

#include "bitstream/header.h"
#include "complex/complex.h"
#include "codec/connectivity_coder.h"
#include "codec/event.h"
#include "codec/isolated_tree.h"
#include "codec/lod_mesh.h"
#include "codec/split_models.h"
#include "entropy/range_decoder.h"
#include "kdtree/cell.h"
#include "kdtree/traversal.h"
#include "properties/property_coder.h"

namespace salient {

namespace {

/// The decoder's symbol port for the shared event coder.
struct DecodeIO {
  entropy::RangeDecoder& dec;
  const char* error = nullptr;

  // Forced inline: the data-driven order's few more instructions in the traversal tipped GCC
  // into calling this out of line from the event skeleton, +5.4% instructions on a middle-cut
  // decode (callgrind, 100k painted sample); inline, the decode is back at version 4's count.
  [[gnu::always_inline]] int bit(entropy::BitModel& m, int /*truth*/) { return dec.decode(m); }
  int bit_p(uint32_t p0, int /*truth*/) { return dec.decode_p(p0); }
  void adapt(entropy::BitModel& m, const entropy::BitModel& start, int bit) { dec.update(m, start, bit); }
  template <int K>
  uint32_t tree(entropy::TreeModel<K>& t, uint32_t /*truth*/) {
    return t.decode(dec);
  }
  int64_t sgolomb(entropy::SignedGolombModel& g, int64_t /*truth*/) { return g.decode(dec); }
  int64_t bounded(entropy::BoundedSignedGolomb& g, entropy::BoundedSignedBins& bins, int64_t /*truth*/, int64_t lo,
                  int64_t hi) {
    return g.decode(dec, bins, lo, hi);
  }
  bool ok() const { return !error && !dec.overrun(); }
  void category(CostPart p) { category(static_cast<unsigned>(p)); }
  void category(unsigned c) { dec.set_category(c); }
  void fail(const char* why) {
    if (!error) error = why;
  }
};

}  // namespace

struct ProgressiveDecoder::State {
  DecoderLimits limits;
  std::vector<uint8_t> buffer;  // every byte fed so far: header, then payload
  bool has_header = false;
  StreamHeader header;
  bool started = false;
  bool complete = false;
  Status error;
  uint64_t events = 0;
  uint64_t event_limit = std::numeric_limits<uint64_t>::max();

  entropy::RangeDecoder dec;
  entropy::ModelUndoLog undo;
  codec::SplitModels models;
  properties::PropertyModels property_models;
  codec::Complex cx;
  kdtree::Traversal order;
  codec::SplitDecisions d;
  codec::ConnectivityScratch scratch;
  CostReport cost;

  Status run();
  /// When no event is left: starts the isolated tree (docs/FORMAT.md §3.2) and returns true, or
  /// ends the stream, complete or (with `error` set) corrupt. Out of line: it runs once a
  /// stream, and keeps the event loop as it was.
  [[gnu::noinline]] bool next_tree();
  /// False, with `error` set, if the stream is corrupt. (A bool, not a Status: this runs once
  /// per event, and a Status, with its string, is built and tested each time.)
  bool decode_event(codec::NodeId c, DecodeIO& io);
  /// The decoder's side of the event skeleton (codec/event.h).
  struct Side;
  /// The checks before applying a split: bytes, errors, the header's counts.
  codec::Check check_split(const DecodeIO& io);
  Status fail_corrupt(const std::string& why) {
    error = Status(StatusCode::kCorruptData, why, static_cast<int64_t>(header.header_bytes + dec.position()));
    return error;
  }
  bool corrupt(const char* why) {
    (void)fail_corrupt(why);
    return false;
  }
};

ProgressiveDecoder::ProgressiveDecoder(DecoderLimits limits) : state_(std::make_unique<State>()) {
  state_->limits = limits;
}
ProgressiveDecoder::~ProgressiveDecoder() = default;

bool ProgressiveDecoder::has_header() const { return state_->has_header; }
const StreamHeader& ProgressiveDecoder::header() const { return state_->header; }
uint64_t ProgressiveDecoder::events_decoded() const { return state_->events; }
bool ProgressiveDecoder::complete() const { return state_->complete; }
const CostReport& ProgressiveDecoder::cost() const { return state_->cost; }
uint64_t ProgressiveDecoder::bytes_consumed() const {
  if (!state_->has_header) return 0;
  return state_->header.header_bytes +
         std::min<uint64_t>(state_->dec.position(), state_->header.payload_bytes);
}

void ProgressiveDecoder::set_event_limit(uint64_t max_events) { state_->event_limit = max_events; }
void ProgressiveDecoder::set_cost_tracking(bool on) { state_->dec.set_cost_tracking(on); }

Mesh ProgressiveDecoder::current_mesh() const {
  if (!state_->has_header) return {};
  return codec::lod_mesh(state_->cx, state_->header);
}

std::unique_ptr<MeshSource> ProgressiveDecoder::current_source() const {
  return std::make_unique<codec::LodSource>(state_->cx, state_->header);
}

Status ProgressiveDecoder::feed(std::span<const uint8_t> bytes) {
  State& s = *state_;
  if (!s.error.is_ok()) return s.error;
  s.buffer.insert(s.buffer.end(), bytes.begin(), bytes.end());
  if (!s.has_header) {
    Expected<StreamHeader> h = bitstream::parse_header(s.buffer, s.limits);
    if (!h) {
      if (h.status().code() == StatusCode::kTruncated) return Status::ok();  // wait for more
      s.error = h.status();
      return s.error;
    }
    s.header = *h;
    s.has_header = true;
    const uint32_t root_size = 1u << s.header.params.position_bits;
    kdtree::Box root;
    root.hi = {root_size, root_size, root_size};
    std::vector<uint64_t> root_sums;
    for (const PropertyDescriptor& p : s.header.properties)
      root_sums.insert(root_sums.end(), p.root_sum.begin(), p.root_sum.end());
    // The surface tree first; the isolated tree's root is added when it is done (§3.2).
    s.cx.reset(root, static_cast<uint32_t>(s.header.vertex_count - s.header.isolated_count), root_sums);
    if (s.header.params.centroid_threshold > 0) s.cx.enable_centroids(codec::box_range(root));
    if (s.header.params.outline_bits > 0 && s.cx.node_count() > 0)
      s.cx.outline_points().enable(codec::NodeId(0), codec::box_range(root));
    s.property_models.reset(s.header.properties);
    // Room for the whole mesh, but never more than the payload could plausibly describe
    // (a hostile header must not make us reserve gigabytes): 64 per payload byte.
    const uint64_t plausible = 64 * s.header.payload_bytes + 1024;
    s.cx.reserve(static_cast<size_t>(std::min(s.header.vertex_count, plausible)),
                 static_cast<size_t>(std::min(s.header.triangle_count, plausible)));
    s.order.reset(s.cx, s.header.vertex_count > 0);
    s.order.set_priority(s.header);
    if (s.header.vertex_count > 0 && s.header.payload_bytes < 4) return s.fail_corrupt("payload too short");
  }
  const uint64_t total = uint64_t{s.header.header_bytes} + s.header.payload_bytes;
  if (s.buffer.size() > total) {
    s.error = Status(StatusCode::kCorruptData,
                     std::to_string(s.buffer.size() - total) + " bytes after the end of the stream",
                     static_cast<int64_t>(total));
    return s.error;
  }
  return s.run();
}

Status ProgressiveDecoder::State::run() {
  const size_t avail = buffer.size() - header.header_bytes;
  const bool final_data = avail == header.payload_bytes;
  if (header.vertex_count == 0) {
    complete = final_data;
    return Status::ok();
  }
  dec.set_input(buffer.data() + header.header_bytes, avail);
  if (!started) {
    if (avail < 4) return Status::ok();
    dec.start();
    started = true;
  }
  dec.set_undo_log(final_data ? nullptr : &undo);
  DecodeIO io{dec};
  while (!complete) {
    // The events to come: the first is this one (peek()), those 3, 6 and 12 places on are
    // prefetched (queued ids are always valid).
    const std::span<const codec::NodeId> coming = order.coming();
    if (coming.empty()) {
      // Before the event limit: the isolated tree starts right after the surface's last event
      // (docs/FORMAT.md §3.2), whatever stops the decode.
      if (next_tree()) continue;
      if (!error.is_ok()) return error;
      break;
    }
    if (events >= event_limit) break;
    const codec::NodeId c = coming[0];
    if (coming.size() > 12) cx.prefetch_node(coming[12]);
    if (coming.size() > 6) cx.prefetch_neighbour_list(coming[6]);
    if (coming.size() > 3) cx.prefetch_neighbour_cells(coming[3]);
    if (final_data) {
      if (!decode_event(c, io)) return error;
      if (dec.overrun()) return fail_corrupt("stream ends inside an event");
    } else {
      const entropy::RangeDecoder::Checkpoint checkpoint = dec.save();
      undo.clear();
      if (!decode_event(c, io)) return error;
      if (dec.overrun()) {
        // The event needs bytes that have not arrived: undo it and wait (transactional events).
        dec.restore(checkpoint);
        undo.rollback();
        break;
      }
    }
    ++events;
  }
  for (size_t i = 0; i < cost.bits.size(); ++i) cost.bits[i] = dec.cost()[i];
  cost.property_bits.resize(header.properties.size());
  for (size_t p = 0; p < header.properties.size(); ++p) cost.property_bits[p] = dec.cost()[property_category(p)];
  return Status::ok();
}

bool ProgressiveDecoder::State::next_tree() {
  if (codec::start_isolated_tree(cx, order, property_models, header).valid()) return true;
  if (cx.tri_count() != header.triangle_count)
    (void)fail_corrupt("stream gives " + std::to_string(cx.tri_count()) + " triangles, header says " +
                       std::to_string(header.triangle_count));
  else
    complete = true;
  return false;
}

struct ProgressiveDecoder::State::Side {
  State& s;
  const StreamHeader& header() const { return s.header; }
  codec::SplitModels& models() { return s.models; }
  properties::PropertyModels& property_models() { return s.property_models; }
  codec::Complex& cx() { return s.cx; }
  kdtree::Traversal& order() { return s.order; }
  codec::SplitDecisions& decisions() { return s.d; }
  codec::ConnectivityScratch& scratch() { return s.scratch; }

  static std::pair<int, int> plane(codec::NodeId) { return {0, 0}; }
  static uint32_t first_count(codec::NodeId, const kdtree::Cut&) { return 0; }
  codec::Check check_geometry(const DecodeIO& io) {
    if (s.dec.overrun()) return codec::Check::kWait;
    if (!io.error) return codec::Check::kGo;
    s.corrupt(io.error);
    return codec::Check::kCorrupt;
  }
  static void derive_split(codec::NodeId, codec::NodeId, uint32_t) {}
  static bool code_properties_now(const DecodeIO& io) { return !io.error; }
  codec::Check check_split(const DecodeIO& io) { return s.check_split(io); }
  static void split_applied(codec::NodeId, uint32_t) {}
};

bool ProgressiveDecoder::State::decode_event(codec::NodeId c, DecodeIO& io) {
  return codec::code_event(Side{*this}, io, c);
}

codec::Check ProgressiveDecoder::State::check_split(const DecodeIO& io) {
  if (dec.overrun()) return codec::Check::kWait;
  const char* why = io.error;
  if (!why) {
    size_t added_tris = 0;
    for (size_t j = 0; j < d.new_tri.size(); ++j) added_tris += d.new_tri[j] != codec::kNone;
    for (size_t i = 0; i < d.child1.size(); ++i)
      added_tris += d.child1[i] != codec::kNone && d.child2[i] != codec::kNone;
    size_t added_edges = d.e12 ? 1 : 0;
    for (uint8_t st : d.nbr_state) added_edges += st == 3;
    if (cx.tri_count() + added_tris > header.triangle_count) {
      why = "more triangles than the header's triangle_count";
    } else if (cx.edge_count() + added_edges > 3 * header.triangle_count) {
      why = "more edges than the triangles allow";
    }
  }
  if (!why) return codec::Check::kGo;
  corrupt(why);
  return codec::Check::kCorrupt;
}

Expected<StreamHeader> read_header(std::span<const uint8_t> bytes, const DecoderLimits& limits) {
  return bitstream::parse_header(bytes, limits);
}

namespace {
/// A decoder and the source reading its state, kept alive together by DecodeResult::source.
struct DecodedSource {
  std::unique_ptr<ProgressiveDecoder> decoder;
  std::unique_ptr<MeshSource> source;  // destroyed first
};
}  // namespace

Expected<DecodeResult> decode(std::span<const uint8_t> bytes, const DecodeOptions& options) {
  auto owned = std::make_unique<ProgressiveDecoder>(options.limits);
  ProgressiveDecoder& decoder = *owned;
  decoder.set_event_limit(options.max_events);
  decoder.set_cost_tracking(options.track_cost);
  const size_t used = static_cast<size_t>(std::min<uint64_t>(bytes.size(), options.max_bytes));
  if (options.progress) {
    // Feeding in steps gives the same events: an event waits until all its bytes are there.
    const size_t step = std::max<size_t>(used / 100, size_t{1} << 16);
    for (size_t fed = 0; fed < used;) {
      const size_t n = std::min(step, used - fed);
      SALIENT_RETURN_IF_ERROR(decoder.feed(bytes.subspan(fed, n)));
      fed += n;
      options.progress(fed, used);
    }
  } else {
    SALIENT_RETURN_IF_ERROR(decoder.feed(bytes.first(used)));
  }
  if (!decoder.has_header()) return Status(StatusCode::kTruncated, "input ends inside the stream header", 0);
  DecodeResult r;
  r.header = decoder.header();
  r.events = decoder.events_decoded();
  r.bytes_used = decoder.bytes_consumed();
  r.complete = decoder.complete();
  r.cost = decoder.cost();
  if (options.build_mesh) {
    r.mesh = decoder.current_mesh();
  } else {
    auto both = std::make_shared<DecodedSource>();
    both->source = decoder.current_source();
    both->decoder = std::move(owned);
    r.source = std::shared_ptr<const MeshSource>(both, both->source.get());  // shares ownership of both
  }
  return r;
}

}  // namespace salient
