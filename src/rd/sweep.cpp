// rd_sweep(): one encode per split mode, one decode and one evaluation per rate.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <span>
#include <string>

#include <fmt/format.h>

#include "metrics/render.h"
#include "rd/reference.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "salient/rd.h"

namespace salient {

Status RdOptions::validate() const {
  if (splits.empty()) return Status(StatusCode::kInvalidArgument, "rd: no split mode given");
  std::set<SplitMode> seen;
  for (SplitMode s : splits)
    if (!seen.insert(s).second)
      return Status(StatusCode::kInvalidArgument, fmt::format("rd: split mode '{}' given twice", split_mode_name(s)));
  if (rates.empty()) return Status(StatusCode::kInvalidArgument, "rd: no rate given");
  for (double r : rates)
    if (!std::isfinite(r) || r <= 0)
      return Status(StatusCode::kInvalidArgument, fmt::format("rd: a rate must be a positive number, not {}", r));
  if (picture_size < 16 || picture_size > 4096)
    return Status(StatusCode::kInvalidArgument, fmt::format("rd: picture size must be in 16..4096, not {}", picture_size));
  if (picture_view < 0 || picture_view >= metrics::kMaxViews)
    return Status(StatusCode::kInvalidArgument, fmt::format("rd: picture view must be in 0..9, not {}", picture_view));
  SALIENT_RETURN_IF_ERROR(params.validate());
  return eval.validate();
}

std::string rd_rate_label(const RdPoint& point) { return point.full ? "full" : fmt::format("{}", point.rate_bpv); }

namespace {

// The pictures of a measured scalar field on a mesh without colours: grey shading shows only
// the shape, and the side-by-side pictures are where a user looks for the isotherms (issue 10,
// item 6). The field goes on a blue–white–red ramp over the input's range, the same for every
// level. Empty `name` when there is nothing to paint.
struct FieldRamp {
  std::string name;
  double lo = 0, hi = 0;
};

FieldRamp field_ramp(const Mesh& input, const EvalOptions& eval) {
  FieldRamp ramp;
  const VertexAttribute* field = eval.scalar.empty() ? nullptr : input.find_attribute(eval.scalar);
  if (!field || field->values.empty() || input.find_attribute("red")) return ramp;
  const auto [lo, hi] = std::minmax_element(field->values.begin(), field->values.end());
  if (!std::isfinite(*lo) || !std::isfinite(*hi)) return ramp;
  ramp = {eval.scalar, *lo, *hi};
  return ramp;
}

// The picture of `m`, painted by `ramp` when it names a field that `m` has.
Expected<RgbImage> picture(const Mesh& m, const Mesh& frame, const FieldRamp& ramp, bool colors, const RdOptions& options) {
  const VertexAttribute* field = ramp.name.empty() ? nullptr : m.find_attribute(ramp.name);
  if (!field) return metrics::render_mesh_view(m, frame, options.picture_view, options.picture_size, colors);
  // Blue (59, 76, 192) at the lowest value, light grey (221, 221, 221) half way, red (180, 4, 38)
  // at the highest: Moreland's diverging "cool to warm" end and middle colours.
  constexpr std::array<std::array<double, 3>, 3> kStops = {{{59, 76, 192}, {221, 221, 221}, {180, 4, 38}}};
  Mesh painted = m;
  std::array<VertexAttribute, 3> rgb{{{"red", ScalarType::kUInt8, {}}, {"green", ScalarType::kUInt8, {}},
                                      {"blue", ScalarType::kUInt8, {}}}};
  const double span = ramp.hi > ramp.lo ? ramp.hi - ramp.lo : 1.0;
  for (double v : field->values) {
    const double t = std::isfinite(v) ? 2.0 * std::clamp((v - ramp.lo) / span, 0.0, 1.0) : 1.0;
    const int k = t < 1.0 ? 0 : 1;
    for (int c = 0; c < 3; ++c) rgb[c].values.push_back(std::round(kStops[k][c] + (t - k) * (kStops[k + 1][c] - kStops[k][c])));
  }
  for (VertexAttribute& a : rgb) painted.attributes.push_back(std::move(a));
  return metrics::render_mesh_view(painted, frame, options.picture_view, options.picture_size, true);
}

// Fills p's counts, metrics and picture: `level` against the input, as evaluate() measures it.
Status measure(const Mesh& input, const Mesh& level, const EvalOptions& eval, const RdOptions& options,
               const FieldRamp& ramp, RdPoint& p) {
  p.vertices = level.vertex_count();
  p.faces = level.triangles.size();
  Expected<EvalResult> e = evaluate(input, level, eval);
  if (!e) return e.status();
  p.hausdorff = e->hausdorff;
  p.rms = e->rms;
  p.color_dE = e->color_dE;
  p.psnr = e->psnr;
  p.ssim = e->ssim;
  p.dark_triangles = e->dark_triangles;
  p.scalar_err = e->scalar_err;
  Expected<RgbImage> drawn = picture(level, input, ramp, eval.render_colors, options);
  if (!drawn) return drawn.status();
  p.picture = std::move(*drawn);
  return Status::ok();
}

// Moves each vertex to the centre of its cell of the stream's position grid, as the encoder
// quantizes and the decoder places the full mesh's vertices (docs/FORMAT.md, header: origin,
// cube_size, position_bits). The reference then differs from a level only in which vertices
// it keeps and how it joins them: unquantized, its SSIM gap would include the grid's own
// error, which no level can close (swirl at --qp 10: the full stream's SSIM is 0.966).
void snap_to_stream_grid(Mesh& m, const StreamHeader& h) {
  const double cells = std::ldexp(1.0, h.params.position_bits), step = h.cube_size / cells;
  for (Position& p : m.positions)
    for (int a = 0; a < 3; ++a) {
      const double q = std::clamp(std::floor((p[a] - h.origin[a]) / step), 0.0, cells - 1);
      p[a] = h.origin[a] + (q + 0.5) * step;
    }
}

}  // namespace

Expected<RdResult> rd_sweep(const Mesh& mesh, const RdOptions& options) {
  SALIENT_RETURN_IF_ERROR(options.validate());
  RdResult result;
  result.rates = options.rates;
  std::sort(result.rates.begin(), result.rates.end());
  result.rates.erase(std::unique(result.rates.begin(), result.rates.end()), result.rates.end());
  result.splits = options.splits;
  result.triangle_count = mesh.triangles.size();
  result.params = options.params;
  result.params.split = options.splits.front();
  result.scalar = options.eval.scalar;
  const bool references = options.reference && !mesh.triangles.empty();

  EvalOptions eval = options.eval;
  eval.keep_images = false;
  // Per split: the encode, each rate and the full stream, and each rate's reference.
  const size_t total = options.splits.size() * (result.rates.size() * (references ? 2 : 1) + 2);
  size_t done = 0;
  auto step = [&](const std::string& what) {
    ++done;
    if (options.progress) options.progress(done, total, what);
  };

  const FieldRamp ramp = field_ramp(mesh, eval);
  Expected<RgbImage> original = picture(mesh, mesh, ramp, eval.render_colors, options);
  if (!original) return original.status();
  result.original_picture = std::move(*original);
  // Levels of equal vertex count (often middle and data at a low rate) share one reference.
  std::map<uint64_t, RdPoint> reference_of_count;

  for (SplitMode split : options.splits) {
    StreamParams params = options.params;
    params.split = split;
    params.order = options.order.value_or(default_order(split));
    EncoderOptions encoder = options.encoder;
    encoder.progress = nullptr;  // the sweep reports its own progress
    Expected<EncodeResult> encoded = encode(mesh, params, encoder);
    if (!encoded) return encoded.status();
    const std::span<const uint8_t> stream(encoded->bytes);
    Expected<StreamHeader> header = read_header(stream);
    if (!header) return header.status();
    result.vertex_count = header->vertex_count;
    result.stream_bytes.push_back(stream.size());
    step(fmt::format("{}: encoded", split_mode_name(split)));

    for (size_t i = 0; i <= result.rates.size(); ++i) {
      RdPoint p;
      p.split = split;
      p.full = i == result.rates.size();
      if (p.full) {
        p.bytes = stream.size();
        p.rate_bpv = header->vertex_count ? 8.0 * static_cast<double>(p.bytes) / header->vertex_count : 0.0;
      } else {
        p.rate_bpv = result.rates[i];
        const double b = std::floor(p.rate_bpv * static_cast<double>(header->vertex_count) / 8.0);
        const uint64_t budget = b >= static_cast<double>(stream.size()) ? stream.size() : static_cast<uint64_t>(b);
        p.bytes = std::max<uint64_t>(budget, header->header_bytes);
      }
      DecodeOptions decode_options;
      decode_options.track_cost = false;
      decode_options.max_bytes = p.bytes;
      Expected<DecodeResult> decoded = decode(stream, decode_options);
      if (!decoded) return decoded.status();
      SALIENT_RETURN_IF_ERROR(measure(mesh, decoded->mesh, eval, options, ramp, p));
      result.points.push_back(std::move(p));
      const RdPoint& last = result.points.back();
      step(fmt::format("{}: {}", split_mode_name(split), last.full ? "full" : rd_rate_label(last) + " bpv"));
      if (!references || last.full) continue;

      auto cached = reference_of_count.find(last.vertices);
      if (cached == reference_of_count.end()) {
        // A level of fewer than 3 vertices (the header alone) has no triangle to simplify to.
        Expected<rd::SimplifiedMesh> simplified =
            rd::simplify_to_vertex_count(mesh, std::max<uint64_t>(last.vertices, 3));
        if (!simplified) return simplified.status();
        snap_to_stream_grid(simplified->mesh, *header);
        RdPoint r;
        SALIENT_RETURN_IF_ERROR(measure(mesh, simplified->mesh, eval, options, ramp, r));
        cached = reference_of_count.emplace(last.vertices, std::move(r)).first;
      }
      RdPoint r = cached->second;
      r.reference = true;
      r.split = split;
      r.rate_bpv = last.rate_bpv;
      r.bytes = last.bytes;
      r.target_vertices = last.vertices;
      result.references.push_back(std::move(r));
      step(fmt::format("{}: {} bpv reference", split_mode_name(split), rd_rate_label(last)));
    }
  }
  return result;
}

}  // namespace salient
