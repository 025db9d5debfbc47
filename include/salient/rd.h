// Rate–distortion sweeps: encode a mesh once per split mode, decode prefixes of the stream at
// given rates, measure each level of detail against the input (metrics.h), and report the
// results as CSV, JSON, plots and side-by-side pictures (`salient rd`).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "salient/mesh.h"
#include "salient/metrics.h"
#include "salient/params.h"
#include "salient/status.h"

namespace salient {

struct RdOptions {
  std::vector<SplitMode> splits = {SplitMode::kMiddle};  // one stream each, in this order
  /// Bits per vertex of the full mesh (README, "Bits per vertex"): a rate R decodes the first
  /// max(floor(R × vertex_count / 8), header bytes) bytes. Sorted and deduplicated by the sweep;
  /// the whole stream is always measured too, as rate "full".
  std::vector<double> rates = {1, 2, 3, 4, 6, 8};
  StreamParams params;  // position bits, properties; `split` is replaced by each of `splits`
  /// The refinement order of every stream; unset: default_order() of each split mode.
  std::optional<RefinementOrder> order;
  EncoderOptions encoder;  // what drives the data-driven cut, its threshold (progress ignored)
  EvalOptions eval;     // how each level is measured (keep_images is ignored)
  int picture_size = 256;  // width = height of each panel of the side-by-side pictures
  int picture_view = 6;    // which view of EvalOptions (6: the diagonal (1,1,1))
  /// The reference line (issue 10): each decoded level below the full stream is matched by the
  /// input simplified to as many vertices by meshoptimizer's meshopt_simplify, its positions
  /// moved to their cells' centres on the stream's grid (as the full decode places them) and
  /// its vertices keeping their own attributes, measured the same way. Needs triangles; a point
  /// cloud gets none.
  bool reference = true;
  /// Called after each step (an encode or a measured level): steps done, steps in all, and
  /// what was just done. May be empty.
  std::function<void(size_t done, size_t total, const std::string& what)> progress;

  /// kInvalidArgument for no split modes, a repeated split mode, no rates, a rate that is not
  /// finite and positive, a picture_size outside 16..4096 or picture_view outside 0..9; and
  /// whatever params.validate() and eval.validate() say.
  Status validate() const;
};

/// One measured level of detail, or its simplifier reference.
struct RdPoint {
  /// The split mode of the stream decoded; for a reference, of the level whose vertex count it
  /// matches (its rate_bpv and bytes are that level's, so it is drawn at that level's rate).
  SplitMode split = SplitMode::kMiddle;
  bool reference = false;
  uint64_t target_vertices = 0;  // a reference's target: the matched level's vertex count
  bool full = false;     // the whole stream (rate "full"); rate_bpv is then the stream's bpv
  double rate_bpv = 0;   // the requested rate
  uint64_t bytes = 0;    // the prefix decoded (at most the stream's size)
  uint64_t vertices = 0; // of the level of detail
  uint64_t faces = 0;
  double hausdorff = 0;  // EvalResult's (relative to the input's bounding-box diagonal)
  double rms = 0;
  double color_dE = EvalResult::kNaN;
  double psnr = EvalResult::kNaN;  // +inf for identical views
  double ssim = EvalResult::kNaN;
  double scalar_err = EvalResult::kNaN;  // with RdOptions::eval.scalar
  uint64_t dark_triangles = 0;           // EvalResult's: wound against the surface around them
  RgbImage picture;  // the level rendered from RdOptions::picture_view, for the side-by-side
};

/// Draco's single-rate size for the same input (filled in by the caller, e.g. the CLI).
struct DracoReference {
  uint64_t bytes = 0;
  double bpv = 0;  // 8 × bytes / vertex_count of the full mesh
  int position_bits = 14;
  int compression_level = 10;
};

struct RdResult {
  uint64_t vertex_count = 0;    // of the full mesh, as in the stream header
  uint64_t triangle_count = 0;  // of the input
  StreamParams params;          // as given in RdOptions (split: the first split mode)
  std::vector<double> rates;    // sorted, deduplicated
  std::vector<SplitMode> splits;
  std::vector<uint64_t> stream_bytes;  // per split mode
  /// Split-major: for each split mode, one point per rate in `rates`, then the full stream.
  std::vector<RdPoint> points;
  /// Split-major too: for each split mode, one reference per rate (none for the full stream);
  /// empty without RdOptions::reference.
  std::vector<RdPoint> references;
  std::string scalar;         // RdOptions::eval.scalar: what scalar_err measures (empty: none)
  RgbImage original_picture;  // the input, rendered like RdPoint::picture
  std::optional<DracoReference> draco;
};

/// Runs the sweep. Errors: options.validate(), then encode()'s, decode()'s and evaluate()'s.
Expected<RdResult> rd_sweep(const Mesh& mesh, const RdOptions& options);

/// "full" for the full stream, else the rate as the shortest text that reads back ("1", "1.5").
std::string rd_rate_label(const RdPoint& point);

/// CSV text: a header line
/// "split,rate_bpv,bytes,vertices,faces,hausdorff,rms,color_dE,psnr,ssim,scalar_err,reference_of"
/// and one line per point, then one per reference, whose split is "simplified" and whose
/// reference_of is the split mode of the level it matches (empty for the levels); NaN is written
/// as an empty field, +inf PSNR as "inf".
std::string rd_csv(const RdResult& result);
/// JSON text (nlohmann-json): the input's counts, the rates, each split's stream size, every
/// point (NaN as null, +inf PSNR as 999 as in `salient eval --json`), the references (each with
/// "reference_of" and "target_vertices"), the scalar measured or null, and Draco's size or null.
std::string rd_json(const RdResult& result);

enum class RdMetric : uint8_t { kHausdorff, kColorDeltaE, kSsim, kScalarError };

constexpr int kRdPlotWidth = 800;
constexpr int kRdPlotHeight = 520;

/// A kRdPlotWidth × kRdPlotHeight plot of the metric against the rate: one line per split mode,
/// axes with tick labels, a legend, and Draco's rate as a dashed vertical line when known. Each
/// split mode's references are a dashed line of its colour with hollow markers.
/// Hausdorff uses a logarithmic axis when every value is positive.
RgbImage rd_plot(const RdResult& result, RdMetric metric);

/// The side-by-side picture for rate index `rate` (0..rates.size(); rates.size() is "full"):
/// the input, then each split mode's level, then (for a rate with references) the reference
/// matching the first split mode's level, left to right, each captioned above. Size: panels ×
/// picture_size + (panels − 1) × kRdPictureGap wide, kRdCaptionHeight + picture_size high.
constexpr int kRdPictureGap = 4;
constexpr int kRdCaptionHeight = 40;
RgbImage rd_side_by_side(const RdResult& result, size_t rate);

/// Writes rd.csv, rd.json, rd_hausdorff.png, rd_color_dE.png, rd_ssim.png, rd_scalar_err.png (when a
/// scalar was measured) and side_by_side_<rate label>.png into `dir` (created if needed). Everything is encoded in memory
/// first and each file is written atomically, so an error leaves no partial file behind.
Status write_rd_report(const RdResult& result, const std::string& dir);

}  // namespace salient
