// rd_sweep(): one encode per split mode, one decode and one evaluation per rate.
#include <algorithm>
#include <cmath>
#include <set>
#include <span>

#include <fmt/format.h>

#include "metrics/render.h"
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

  EvalOptions eval = options.eval;
  eval.keep_images = false;
  const size_t total = options.splits.size() * (result.rates.size() + 2);  // encode, rates, full
  size_t done = 0;
  auto step = [&](const std::string& what) {
    ++done;
    if (options.progress) options.progress(done, total, what);
  };

  Expected<RgbImage> original =
      metrics::render_mesh_view(mesh, mesh, options.picture_view, options.picture_size, eval.render_colors);
  if (!original) return original.status();
  result.original_picture = std::move(*original);

  for (SplitMode split : options.splits) {
    StreamParams params = options.params;
    params.split = split;
    params.order = options.order.value_or(default_order(split));
    EncoderOptions encoder = options.encoder;
    encoder.progress = false;  // the sweep reports its own progress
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
      p.vertices = decoded->mesh.vertex_count();
      p.faces = decoded->mesh.triangles.size();
      Expected<EvalResult> e = evaluate(mesh, decoded->mesh, eval);
      if (!e) return e.status();
      p.hausdorff = e->hausdorff;
      p.rms = e->rms;
      p.color_dE = e->color_dE;
      p.psnr = e->psnr;
      p.ssim = e->ssim;
      Expected<RgbImage> picture = metrics::render_mesh_view(decoded->mesh, mesh, options.picture_view,
                                                             options.picture_size, eval.render_colors);
      if (!picture) return picture.status();
      p.picture = std::move(*picture);
      result.points.push_back(std::move(p));
      const RdPoint& last = result.points.back();
      step(fmt::format("{}: {}", split_mode_name(split), last.full ? "full" : rd_rate_label(last) + " bpv"));
    }
  }
  return result;
}

}  // namespace salient
