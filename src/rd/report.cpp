// rd_csv(), rd_json() and write_rd_report(): what `salient rd` leaves in its folder.
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "metrics/json_number.h"
#include "salient/io.h"
#include "salient/rd.h"

namespace salient {
namespace {

std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.6g}", v);
}

double bpv_of(const RdResult& r, uint64_t bytes) {
  return r.vertex_count ? 8.0 * static_cast<double>(bytes) / static_cast<double>(r.vertex_count) : 0.0;
}

}  // namespace

std::string rd_csv(const RdResult& result) {
  std::string s =
      "split,rate_bpv,bytes,vertices,faces,hausdorff,rms,color_dE,psnr,ssim,scalar_err,reference_of,dark_triangles\n";
  for (const std::vector<RdPoint>* rows : {&result.points, &result.references})
    for (const RdPoint& p : *rows) {
      s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p.reference ? "simplified" : split_mode_name(p.split),
                       rd_rate_label(p), p.bytes, p.vertices, p.faces, csv_number(p.hausdorff), csv_number(p.rms),
                       csv_number(p.color_dE), csv_number(p.psnr), csv_number(p.ssim), csv_number(p.scalar_err),
                       p.reference ? split_mode_name(p.split) : "", p.dark_triangles);
    }
  return s;
}

std::string rd_json(const RdResult& result) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["vertices"] = result.vertex_count;
  j["faces"] = result.triangle_count;
  j["position_bits"] = result.params.position_bits;
  j["color"] = color_space_name(result.params.properties.color);
  j["rates"] = result.rates;
  nlohmann::ordered_json streams = nlohmann::ordered_json::array();
  for (size_t s = 0; s < result.splits.size() && s < result.stream_bytes.size(); ++s) {
    streams.push_back({{"split", split_mode_name(result.splits[s])},
                       {"bytes", result.stream_bytes[s]},
                       {"bpv", bpv_of(result, result.stream_bytes[s])}});
  }
  j["streams"] = streams;
  auto point_json = [&](const RdPoint& p) {
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    if (p.reference) {
      o["split"] = "simplified";
      o["reference_of"] = split_mode_name(p.split);
      o["target_vertices"] = p.target_vertices;
    } else {
      o["split"] = split_mode_name(p.split);
    }
    if (p.full) {
      o["rate_bpv"] = "full";
    } else {
      o["rate_bpv"] = p.rate_bpv;
    }
    o["bytes"] = p.bytes;
    o["bpv"] = bpv_of(result, p.bytes);
    o["vertices"] = p.vertices;
    o["faces"] = p.faces;
    o["hausdorff"] = number_or_null(p.hausdorff);
    o["rms"] = number_or_null(p.rms);
    o["color_dE"] = number_or_null(p.color_dE);
    o["psnr"] = number_or_null(p.psnr);
    o["ssim"] = number_or_null(p.ssim);
    o["scalar_err"] = number_or_null(p.scalar_err);
    o["dark_triangles"] = p.dark_triangles;
    return o;
  };
  j["scalar"] = result.scalar.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(result.scalar);
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const RdPoint& p : result.points) points.push_back(point_json(p));
  j["points"] = points;
  nlohmann::ordered_json references = nlohmann::ordered_json::array();
  for (const RdPoint& p : result.references) references.push_back(point_json(p));
  j["references"] = references;
  if (result.draco) {
    j["draco"] = {{"bytes", result.draco->bytes},
                  {"bpv", result.draco->bpv},
                  {"qp", result.draco->position_bits},
                  {"cl", result.draco->compression_level}};
  } else {
    j["draco"] = nullptr;
  }
  return j.dump(2) + "\n";
}

Status write_rd_report(const RdResult& result, const std::string& dir) {
  std::vector<std::pair<std::string, std::vector<uint8_t>>> files;
  auto add_text = [&](const std::string& name, const std::string& text) {
    files.emplace_back(name, std::vector<uint8_t>(text.begin(), text.end()));
  };
  auto add_png = [&](const std::string& name, const RgbImage& image) -> Status {
    Expected<std::vector<uint8_t>> png = encode_png(image);
    if (!png) return png.status();
    files.emplace_back(name, std::move(*png));
    return Status::ok();
  };
  add_text("rd.csv", rd_csv(result));
  add_text("rd.json", rd_json(result));
  SALIENT_RETURN_IF_ERROR(add_png("rd_hausdorff.png", rd_plot(result, RdMetric::kHausdorff)));
  SALIENT_RETURN_IF_ERROR(add_png("rd_color_dE.png", rd_plot(result, RdMetric::kColorDeltaE)));
  SALIENT_RETURN_IF_ERROR(add_png("rd_ssim.png", rd_plot(result, RdMetric::kSsim)));
  if (!result.scalar.empty())
    SALIENT_RETURN_IF_ERROR(add_png("rd_scalar_err.png", rd_plot(result, RdMetric::kScalarError)));
  for (size_t r = 0; r <= result.rates.size() && r < result.points.size(); ++r) {
    const std::string label = rd_rate_label(result.points[r]);
    SALIENT_RETURN_IF_ERROR(add_png(fmt::format("side_by_side_{}.png", label), rd_side_by_side(result, r)));
  }

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status(StatusCode::kIo, fmt::format("{}: cannot create the folder: {}", dir, ec.message()));
  for (const auto& [name, bytes] : files)
    SALIENT_RETURN_IF_ERROR(write_file_atomic((std::filesystem::path(dir) / name).string(), bytes));
  return Status::ok();
}

}  // namespace salient
