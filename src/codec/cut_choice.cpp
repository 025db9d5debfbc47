// The encoder's choice of cut policy (EncoderOptions::choose_data_cuts). Data-driven cuts put
// planes on colour borders, but which policy draws the best coarse levels depends on the mesh:
// the off-centre cells they leave cost colored_airplane's and b9_training's levels colour and
// monkey2's its shape, deeper cuts give color.ply colour for shape (docs/RESULTS.md §4). The
// encoder knows each vertex's value and place, so it runs each policy to the rates a viewer shows
// first and keeps the nearest. No format change: the policies differ in the header's data_share
// and in the encoder's threshold.
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include <tbb/task_group.h>

#include "bitstream/header.h"
#include "codec/kd_encoder.h"

namespace salient::codec {

template <class Value>
double KdEncoder::dispersion(const Value& value) const {
  double error = 0;
  for (uint32_t c = 0; c < cx_.node_count(); ++c) {
    const uint32_t b = begin_[c], count = cx_.cell(NodeId(c)).count;
    if (count < 2) continue;  // a single vertex is its own mean
    std::array<double, 3> mean{0, 0, 0};
    for (uint32_t i = b; i < b + count; ++i) {
      const std::array<double, 3> x = value(perm_[i]);
      for (int k = 0; k < 3; ++k) mean[k] += x[k];
    }
    for (double& m : mean) m /= count;
    for (uint32_t i = b; i < b + count; ++i) {
      const std::array<double, 3> x = value(perm_[i]);
      error += std::sqrt((x[0] - mean[0]) * (x[0] - mean[0]) + (x[1] - mean[1]) * (x[1] - mean[1]) +
                         (x[2] - mean[2]) * (x[2] - mean[2]));
    }
  }
  return qpos_.empty() ? 0 : error / static_cast<double>(qpos_.size());
}

double KdEncoder::drive_dispersion() const {
  const size_t terms = static_cast<size_t>(drive_.terms());
  double error = 0;
  for (size_t t = 0; t < terms; ++t)
    error += drive_.weights[t] * dispersion([&](uint32_t v) {
               const float* x = &drive_.metric[(size_t{v} * terms + t) * 3];
               return std::array<double, 3>{x[0], x[1], x[2]};
             });
  return error;
}

double KdEncoder::position_dispersion() const {
  return dispersion([&](uint32_t v) {
    return std::array<double, 3>{double(qpos_[v][0]), double(qpos_[v][1]), double(qpos_[v][2])};
  });
}

namespace {

// Rates of docs/RESULTS.md §4's levels, where a viewer shows a stream for longest. Not 6: on a
// smooth 1M-vertex painted sample (7.8 bpv in all) the walk to 6 bpv is most of the encode, and
// without it every shared mesh chooses as with it.
constexpr std::array<double, 3> kProbeRates = {2, 3, 4};
// Another policy must come 3% nearer than the given one (geometric mean over the probes). The
// measure ignores where the level draws its vertices and colours; it ranked swirl's policies
// wrongly by 2.5% (its levels without data cuts measure 0.975 and render ΔE ×1.018), and those of
// colored_airplane (0.964), b9_training (0.941) and color.ply (0.931) as the renders do.
constexpr double kMargin = 0.97;
// Events run between two looks at the byte count (a few bytes at most).
constexpr uint64_t kChunk = 16;

struct Candidate {
  StreamParams params;
  EncoderOptions options;
  double score = 0;  // sum over the probes of log(drive dispersion) + log(position dispersion)
};

// One policy's encoder, run to each probe rate in turn (or to its end).
struct Run {
  KdEncoder kd;
  entropy::RangeEncoder enc;
  uint64_t events = 0;
  bool ended = false;

  void run_to(uint64_t payload_bytes) {
    while (!ended && enc.bytes_so_far() < payload_bytes) {
      const uint64_t done = kd.run(enc, kChunk);
      events += done;
      ended = done < kChunk;
    }
  }
};

// Runs `c` to the probe rates and sets its score; the encoder is left at the last probe.
Expected<std::unique_ptr<Run>> probe(const Mesh& mesh, Candidate& c) {
  auto r = std::make_unique<Run>();
  SALIENT_RETURN_IF_ERROR(r->kd.prepare(mesh, c.params, c.options));
  const double n = static_cast<double>(r->kd.header().vertex_count);
  const double header = static_cast<double>(bitstream::write_header(r->kd.header()).size());
  c.score = 0;
  for (double rate : kProbeRates) {
    r->run_to(static_cast<uint64_t>(std::max(0.0, std::ceil(rate * n / 8 - header))));
    c.score += std::log(r->kd.drive_dispersion() + 1e-9) + std::log(r->kd.position_dispersion() + 1e-9);
  }
  return r;
}

}  // namespace

Expected<EncodeResult> encode_choosing_cuts(const Mesh& mesh, const StreamParams& params, const EncoderOptions& options) {
  std::array<Candidate, 3> c{Candidate{params, options}, Candidate{params, options}, Candidate{params, options}};
  c[0].params.data_share = std::min<uint32_t>(params.data_share * 4, 65536);
  c[1].options.saliency_threshold = std::numeric_limits<double>::infinity();
  for (Candidate& x : c) {
    x.options.choose_data_cuts = false;
    x.options.progress = nullptr;
  }
  // The other two side by side, then the given policy beside the nearer of them (two encoders'
  // memory at most); whichever is kept goes on from its last probe to the end.
  std::array<std::unique_ptr<Run>, 3> run;
  std::array<Status, 2> probed;
  tbb::task_group both;
  for (int k = 0; k < 2; ++k)
    both.run([&, k] {
      Expected<std::unique_ptr<Run>> r = probe(mesh, c[k]);
      if (r) run[k] = std::move(*r);
      probed[k] = r ? Status::ok() : r.status();
    });
  both.wait();
  for (const Status& s : probed) SALIENT_RETURN_IF_ERROR(s);
  const int nearer = c[0].score <= c[1].score ? 0 : 1;
  run[1 - nearer].reset();
  Expected<std::unique_ptr<Run>> given = probe(mesh, c[2]);
  if (!given) return given.status();
  run[2] = std::move(*given);
  const double bar = c[2].score + static_cast<double>(kProbeRates.size()) * std::log(kMargin);
  const int best = c[nearer].score < bar ? nearer : 2;
  std::unique_ptr<Run> r = std::move(run[best]);
  for (std::unique_ptr<Run>& other : run) other.reset();
  if (!r->ended) r->events += r->kd.run(r->enc, UINT64_MAX, options.progress);
  EncodeResult out = finish_stream(r->kd, r->enc, r->events);
  out.data_cuts = std::isfinite(c[best].options.saliency_threshold);
  out.data_cuts_chosen = true;
  if (options.verify) SALIENT_RETURN_IF_ERROR(verify_stream(out.bytes, r->kd));
  return out;
}

}  // namespace salient::codec
