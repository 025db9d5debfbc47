// rd_plot() and rd_side_by_side(): the pictures of `salient rd`, drawn on rd::Canvas.
#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "rd/canvas.h"
#include "salient/rd.h"

namespace salient {
namespace {

using rd::Canvas;
using rd::Color;

constexpr Color kWhite{255, 255, 255};
constexpr Color kBlack{0, 0, 0};
constexpr Color kGridGrey{225, 225, 225};
constexpr Color kAxisGrey{90, 90, 90};
constexpr Color kDracoRed{200, 30, 30};
constexpr double kReferenceDash = 5;  // the references' lines: dashes shorter than Draco's 6
// One colour per split mode (matplotlib's first "tab10" colours, chosen for contrast).
constexpr Color kSeriesColors[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {148, 103, 189}};

double metric_value(const RdPoint& p, RdMetric m) {
  switch (m) {
    case RdMetric::kHausdorff: return p.hausdorff;
    case RdMetric::kColorDeltaE: return p.color_dE;
    case RdMetric::kSsim: return p.ssim;
    case RdMetric::kScalarError: return p.scalar_err;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The rate a point was decoded at, from the bytes it used: 8 × bytes / vertex_count.
double point_bpv(const RdResult& r, const RdPoint& p) {
  return r.vertex_count ? 8.0 * static_cast<double>(p.bytes) / static_cast<double>(r.vertex_count) : 0.0;
}

// A "nice" step (1, 2 or 5 × 10^k) giving about `count` intervals over `range`.
double nice_step(double range, int count) {
  const double raw = range / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

std::string tick_label(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < step * 1e-6) v = 0;
  return fmt::format("{:.{}f}", v, decimals);
}

struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  double map(double v, double p0, double p1) const {  // value -> pixel, p0 at lo, p1 at hi
    const double t = log ? (std::log10(v) - lo) / (hi - lo) : (v - lo) / (hi - lo);
    return p0 + t * (p1 - p0);
  }
};

struct Tick {
  double value;
  std::string label;  // empty for a minor tick
};

std::vector<Tick> linear_ticks(Axis& a) {
  const double step = nice_step(a.hi - a.lo, 6);
  a.lo = std::floor(a.lo / step + 1e-9) * step;
  a.hi = std::ceil(a.hi / step - 1e-9) * step;
  std::vector<Tick> ticks;
  for (double v = a.lo; v <= a.hi + step * 1e-6; v += step) ticks.push_back({v, tick_label(v, step)});
  return ticks;
}

// Decades labelled "1e-3"; 2 and 5 labelled too when the axis spans at most two decades.
std::vector<Tick> log_ticks(const Axis& a) {
  std::vector<Tick> ticks;
  const bool dense = a.hi - a.lo <= 2;
  for (int e = static_cast<int>(a.lo); e < static_cast<int>(a.hi) + 1; ++e)
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (std::log10(v) > a.hi + 1e-9) break;
      const bool labelled = m == 1 || (dense && (m == 2 || m == 5));
      ticks.push_back({v, labelled ? fmt::format("{}e{}", m, e) : std::string()});
    }
  return ticks;
}

Color series_color(size_t split_index) { return kSeriesColors[split_index % std::size(kSeriesColors)]; }

// A split mode's marker; hollow (a white core) for its references.
void series_marker(Canvas& c, double x, double y, size_t split_index, bool reference) {
  c.marker(x, y, static_cast<int>(split_index), 5, series_color(split_index));
  if (reference) c.marker(x, y, static_cast<int>(split_index), 2.5, kWhite);
}

const char* metric_title(RdMetric m) {
  switch (m) {
    case RdMetric::kHausdorff: return "Hausdorff distance / bounding-box diagonal";
    case RdMetric::kColorDeltaE: return "mean colour error (CIE76 dE)";
    case RdMetric::kSsim: return "SSIM of 10 rendered views";
    case RdMetric::kScalarError: return "scalar error / range";
  }
  return "";
}

}  // namespace

RgbImage rd_plot(const RdResult& result, RdMetric metric) {
  Canvas c(kRdPlotWidth, kRdPlotHeight, kWhite);
  const int left = 96, right = kRdPlotWidth - 30, top = 64, bottom = kRdPlotHeight - 70;

  const std::string title = std::string(metric_title(metric)) + " against rate";
  c.text((kRdPlotWidth - Canvas::text_width(title, 2)) / 2.0, 16, title, 2, kBlack);
  const std::string xlabel = "rate (bits per vertex of the full mesh)";
  c.text((left + right - Canvas::text_width(xlabel, 2)) / 2.0, bottom + 40, xlabel, 2, kBlack);

  // Series: one per split mode, then one per split mode's references (drawn at the rate of the
  // level each matches), points in order of rate.
  struct Series {
    std::string name;
    size_t split_index;  // colour and marker
    bool reference;      // dashed, hollow markers
    std::vector<std::pair<double, double>> xy;
  };
  std::vector<Series> series;
  double xmax = 0, ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  bool all_positive = true;
  for (size_t index = 0; index < 2 * result.splits.size(); ++index) {
    const size_t split_index = index % result.splits.size();
    const bool reference = index >= result.splits.size();
    const SplitMode s = result.splits[split_index];
    const std::string name = split_mode_name(s);
    Series se{reference ? "simplified to " + name + "'s count" : name, split_index, reference, {}};
    for (const RdPoint& p : reference ? result.references : result.points) {
      if (p.split != s) continue;
      const double x = point_bpv(result, p), y = metric_value(p, metric);
      xmax = std::max(xmax, x);
      if (!std::isfinite(y)) continue;
      se.xy.emplace_back(x, y);
      ymin = std::min(ymin, y), ymax = std::max(ymax, y);
      all_positive = all_positive && y > 0;
    }
    std::sort(se.xy.begin(), se.xy.end());
    if (!reference || !se.xy.empty()) series.push_back(std::move(se));
  }
  if (result.draco) xmax = std::max(xmax, result.draco->bpv);

  Axis xa;
  xa.hi = xmax > 0 ? xmax * 1.05 : 1;
  const std::vector<Tick> xticks = linear_ticks(xa);

  // Frame and x ticks are drawn whatever the data.
  auto px = [&](double x) { return xa.map(x, left, right); };
  for (const Tick& t : xticks) {
    const double x = px(t.value);
    c.line(x, top, x, bottom, 1, kGridGrey);
    c.line(x, bottom, x, bottom + 6, 1, kAxisGrey);
    c.text(x - Canvas::text_width(t.label, 2) / 2.0, bottom + 12, t.label, 2, kBlack);
  }

  const bool have_data = std::isfinite(ymin);
  if (!have_data) {
    const std::string msg = metric == RdMetric::kColorDeltaE   ? "no colours: nothing to plot"
                            : metric == RdMetric::kScalarError ? "no scalar: nothing to plot"
                                                               : "no data to plot";
    c.text((left + right - Canvas::text_width(msg, 2)) / 2.0, (top + bottom) / 2.0, msg, 2, kAxisGrey);
  }

  Axis ya;
  std::vector<Tick> yticks;
  if (have_data) {
    if (metric == RdMetric::kHausdorff && all_positive) {
      ya.log = true;
      ya.lo = std::floor(std::log10(ymin) + 1e-9);
      ya.hi = std::ceil(std::log10(ymax) - 1e-9);
      if (ya.hi <= ya.lo) ya.hi = ya.lo + 1;
      yticks = log_ticks(ya);
    } else {
      if (metric == RdMetric::kSsim) ymax = std::max(ymax, 1.0);
      if (metric != RdMetric::kSsim) ymin = std::min(ymin, 0.0);
      if (ymax - ymin < 1e-12) ymin -= 0.5, ymax += 0.5;
      ya.lo = ymin, ya.hi = ymax;
      yticks = linear_ticks(ya);
    }
  }
  auto py = [&](double y) { return ya.map(y, bottom, top); };
  for (const Tick& t : yticks) {
    const double y = py(t.value);
    if (!t.label.empty()) {
      c.line(left, y, right, y, 1, kGridGrey);
      c.text(left - 10 - Canvas::text_width(t.label, 2), y - Canvas::text_height(2) / 2.0, t.label, 2, kBlack);
      c.line(left - 6, y, left, y, 1, kAxisGrey);
    } else {
      c.line(left - 3, y, left, y, 1, kAxisGrey);
    }
  }
  // The axes.
  c.line(left, top, left, bottom, 1.5, kAxisGrey);
  c.line(left, bottom, right, bottom, 1.5, kAxisGrey);
  if (ya.log) c.text(left, top - 20, "(logarithmic axis)", 1, kAxisGrey);

  if (result.draco) {
    const double x = px(result.draco->bpv);
    c.line(x, top, x, bottom, 2, kDracoRed, 6);
  }
  if (have_data) {
    for (const Series& se : series) {
      const auto& xy = se.xy;
      for (size_t i = 1; i < xy.size(); ++i)
        c.line(px(xy[i - 1].first), py(xy[i - 1].second), px(xy[i].first), py(xy[i].second), 2.5,
               series_color(se.split_index), se.reference ? kReferenceDash : 0);
      for (const auto& [x, y] : xy) series_marker(c, px(x), py(y), se.split_index, se.reference);
    }
  }

  // Legend: the split modes, then Draco.
  std::vector<std::string> entries;
  const size_t legend_series = have_data ? series.size() : 0;  // no lines drawn, none listed
  for (size_t s = 0; s < legend_series; ++s) entries.push_back(series[s].name);
  if (result.draco)
    entries.push_back(fmt::format("draco -qp {} -cl {}: {:.2f} bpv", result.draco->position_bits,
                                  result.draco->compression_level, result.draco->bpv));
  if (entries.empty()) return c.take();
  int text_w = 0;
  for (const std::string& e : entries) text_w = std::max(text_w, Canvas::text_width(e, 2));
  const int row = 24, lw = 40 + text_w + 16, lh = static_cast<int>(entries.size()) * row + 10;
  // Of the four corners, the one whose box covers the fewest points of the drawn lines (ties:
  // top-right first), so the legend hides as little data as it can.
  const int corners[4][2] = {{right - lw - 10, top + 10},
                             {left + 10, top + 10},
                             {right - lw - 10, bottom - lh - 10},
                             {left + 10, bottom - lh - 10}};
  int lx = corners[0][0], ly = corners[0][1];
  size_t best = SIZE_MAX;
  for (const auto& corner : corners) {
    size_t covered = 0;
    auto inside = [&](double x, double y) {
      return x >= corner[0] - 4 && x <= corner[0] + lw + 4 && y >= corner[1] - 4 && y <= corner[1] + lh + 4;
    };
    for (size_t s = 0; s < legend_series; ++s) {
      const auto& xy = series[s].xy;
      for (size_t i = 0; i < xy.size(); ++i) {
        const double x1 = px(xy[i].first), y1 = py(xy[i].second);
        const double x0 = i ? px(xy[i - 1].first) : x1, y0 = i ? py(xy[i - 1].second) : y1;
        for (int k = 0; k <= 50; ++k) covered += inside(x0 + (x1 - x0) * k / 50.0, y0 + (y1 - y0) * k / 50.0);
      }
    }
    if (covered < best) best = covered, lx = corner[0], ly = corner[1];
  }
  c.fill_rect(lx, ly, lx + lw, ly + lh, kWhite);
  c.line(lx, ly, lx + lw, ly, 1, kAxisGrey);
  c.line(lx, ly + lh, lx + lw, ly + lh, 1, kAxisGrey);
  c.line(lx, ly, lx, ly + lh, 1, kAxisGrey);
  c.line(lx + lw, ly, lx + lw, ly + lh, 1, kAxisGrey);
  for (size_t i = 0; i < entries.size(); ++i) {
    const double y = ly + 5 + row * (i + 0.5);
    if (i < legend_series) {
      const Series& se = series[i];
      c.line(lx + 8, y, lx + 32, y, 2.5, series_color(se.split_index), se.reference ? kReferenceDash : 0);
      series_marker(c, lx + 20, y, se.split_index, se.reference);
    } else {
      c.line(lx + 8, y, lx + 32, y, 2, kDracoRed, 6);
    }
    c.text(lx + 40, y - Canvas::text_height(2) / 2.0, entries[i], 2, kBlack);
  }
  return c.take();
}

RgbImage rd_side_by_side(const RdResult& result, size_t rate) {
  const int size = result.original_picture.width;
  // The reference matching the first split mode's level at this rate, when there is one.
  const RdPoint* reference =
      rate < result.rates.size() && rate < result.references.size() ? &result.references[rate] : nullptr;
  const int panels = 1 + static_cast<int>(result.splits.size()) + (reference ? 1 : 0);
  Canvas c(panels * size + (panels - 1) * kRdPictureGap, kRdCaptionHeight + size, {40, 40, 40});
  auto panel = [&](int i, const RgbImage& img, const std::string& line1, const std::string& line2) {
    const int x = i * (size + kRdPictureGap);
    c.blit(img, x, kRdCaptionHeight);
    c.text(x + 6, 3, line1, 2, kWhite);
    c.text(x + 6, 22, line2, 2, {200, 200, 200});
  };
  panel(0, result.original_picture, "original",
        fmt::format("{} v, {} f", result.vertex_count, result.triangle_count));
  const size_t per_split = result.rates.size() + 1;
  for (size_t s = 0; s < result.splits.size(); ++s) {
    const size_t index = s * per_split + rate;
    if (index >= result.points.size()) break;
    const RdPoint& p = result.points[index];
    const std::string what = p.full ? "full" : rd_rate_label(p) + " bpv";
    panel(static_cast<int>(s) + 1, p.picture, fmt::format("{}, {}", split_mode_name(p.split), what),
          fmt::format("{} v, {} f", p.vertices, p.faces));
  }
  if (reference)
    panel(panels - 1, reference->picture, "simplified (meshopt)",
          fmt::format("{} v, {} f", reference->vertices, reference->faces));
  return c.take();
}

}  // namespace salient
