// The option types of include/salient/params.h that both sides use; the encoder-only ones are
// in encoder_options.cpp.
#include "salient/params.h"

#include <charconv>
#include <string>

#include "salient/stream_info.h"

namespace salient {

const char* split_mode_name(SplitMode mode) {
  switch (mode) {
    case SplitMode::kMiddle: return "middle";
    case SplitMode::kData: return "data";
  }
  return "unknown";
}

Expected<SplitMode> parse_split_mode(const std::string& name) {
  if (name == "middle") return SplitMode::kMiddle;
  if (name == "data") return SplitMode::kData;
  return Status(StatusCode::kInvalidArgument, "unknown split mode '" + name + "' (known: middle, data)");
}

const char* refinement_order_name(RefinementOrder order) {
  switch (order) {
    case RefinementOrder::kLargest: return "largest";
    case RefinementOrder::kData: return "data";
  }
  return "unknown";
}

Expected<RefinementOrder> parse_refinement_order(const std::string& name) {
  if (name == "largest") return RefinementOrder::kLargest;
  if (name == "data") return RefinementOrder::kData;
  return Status(StatusCode::kInvalidArgument, "unknown refinement order '" + name + "' (known: largest, data)");
}

const char* placement_name(Placement placement) {
  switch (placement) {
    case Placement::kTaubin: return "taubin";
    case Placement::kThinPlate: return "thin-plate";
    case Placement::kAuto: return "auto";
  }
  return "unknown";
}

Expected<Placement> parse_placement(const std::string& name) {
  if (name == "taubin") return Placement::kTaubin;
  if (name == "thin-plate") return Placement::kThinPlate;
  if (name == "auto") return Placement::kAuto;
  return Status(StatusCode::kInvalidArgument, "unknown placement '" + name + "' (known: auto, taubin, thin-plate)");
}

const char* outline_name(Outline outline) {
  switch (outline) {
    case Outline::kKept: return "kept";
    case Outline::kPushed: return "pushed";
    case Outline::kThin: return "thin";
    case Outline::kAuto: return "auto";
  }
  return "unknown";
}

Expected<Outline> parse_outline(const std::string& name) {
  if (name == "kept") return Outline::kKept;
  if (name == "pushed") return Outline::kPushed;
  if (name == "thin") return Outline::kThin;
  if (name == "auto") return Outline::kAuto;
  return Status(StatusCode::kInvalidArgument, "unknown outline '" + name + "' (known: auto, kept, pushed, thin)");
}

const char* drawn_means_name(DrawnMeans drawn) {
  switch (drawn) {
    case DrawnMeans::kCell: return "cell";
    case DrawnMeans::kAtPlace: return "at-place";
    case DrawnMeans::kAuto: return "auto";
  }
  return "unknown";
}

Expected<DrawnMeans> parse_drawn_means(const std::string& name) {
  if (name == "cell") return DrawnMeans::kCell;
  if (name == "at-place") return DrawnMeans::kAtPlace;
  if (name == "auto") return DrawnMeans::kAuto;
  return Status(StatusCode::kInvalidArgument, "unknown drawn means '" + name + "' (known: auto, cell, at-place)");
}

Expected<int> parse_order_reach(const std::string& text) {
  if (text == "auto") return StreamParams::kOrderReachAuto;
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 0 || value > 31)
    return Status(StatusCode::kInvalidArgument, "order reach must be auto or in [0, 31], got '" + text + "'");
  return value;
}

const char* color_space_name(ColorSpace space) {
  switch (space) {
    case ColorSpace::kRgb8: return "rgb8";
    case ColorSpace::kLuv: return "luv";
  }
  return "unknown";
}

Expected<ColorSpace> parse_color_space(const std::string& name) {
  if (name == "rgb8") return ColorSpace::kRgb8;
  if (name == "luv") return ColorSpace::kLuv;
  return Status(StatusCode::kInvalidArgument, "unknown colour space '" + name + "' (known: luv, rgb8)");
}

Status PropertyParams::validate() const {
  auto check = [](const std::string& what, int bits) -> Status {
    if (bits < 1 || bits > kMaxPropertyBits)
      return {StatusCode::kInvalidArgument, what + " bits must be in [1, " + std::to_string(kMaxPropertyBits) +
                                                "], got " + std::to_string(bits)};
    return Status::ok();
  };
  for (int b : color_bits) SALIENT_RETURN_IF_ERROR(check("colour", b));
  SALIENT_RETURN_IF_ERROR(check("normal", normal_bits));
  SALIENT_RETURN_IF_ERROR(check("scalar", scalar_bits));
  for (const auto& [name, b] : scalar_bits_by_name) SALIENT_RETURN_IF_ERROR(check("scalar '" + name + "'", b));
  if (mean_slack < 0 || mean_slack > kMaxMeanSlack)
    return {StatusCode::kInvalidArgument,
            "mean slack must be in [0, " + std::to_string(kMaxMeanSlack) + "], got " + std::to_string(mean_slack)};
  return Status::ok();
}

Status StreamParams::validate() const {
  SALIENT_RETURN_IF_ERROR(properties.validate());
  if (nmax < 2 || nmax > 16) return {StatusCode::kInvalidArgument, "nmax must be in [2, 16], got " + std::to_string(nmax)};
  if (data_share < 1 || data_share > 65536)
    return {StatusCode::kInvalidArgument, "data share must be in [1, 65536], got " + std::to_string(data_share)};
  if (order_gain < 1 || order_gain > 32)
    return {StatusCode::kInvalidArgument, "order gain must be in [1, 32], got " + std::to_string(order_gain)};
  if (order_bend < 0 || order_bend > 255)
    return {StatusCode::kInvalidArgument, "order bend weight must be in [0, 255], got " + std::to_string(order_bend)};
  if (order_reach < kOrderReachAuto || order_reach > 31)
    return {StatusCode::kInvalidArgument, "order reach must be auto or in [0, 31], got " + std::to_string(order_reach)};
  if (order_step < 1 || order_step > 255)
    return {StatusCode::kInvalidArgument, "order step must be in [1, 255], got " + std::to_string(order_step)};
  if (placement != Placement::kTaubin && placement != Placement::kThinPlate && placement != Placement::kAuto)
    return {StatusCode::kInvalidArgument, "unknown placement " + std::to_string(static_cast<int>(placement))};
  if (outline != Outline::kKept && outline != Outline::kPushed && outline != Outline::kThin && outline != Outline::kAuto)
    return {StatusCode::kInvalidArgument, "unknown outline " + std::to_string(static_cast<int>(outline))};
  if (drawn_means != DrawnMeans::kCell && drawn_means != DrawnMeans::kAtPlace && drawn_means != DrawnMeans::kAuto)
    return {StatusCode::kInvalidArgument, "unknown drawn means " + std::to_string(static_cast<int>(drawn_means))};
  if (centroid_threshold == 1 || centroid_threshold > (uint32_t{1} << 28))
    return {StatusCode::kInvalidArgument,
            "centroid threshold must be 0 (off) or in [2, 2^28], got " + std::to_string(centroid_threshold)};
  if (outline_bits < 0 || outline_bits > 8)
    return {StatusCode::kInvalidArgument, "outline bits must be in [0, 8], got " + std::to_string(outline_bits)};
  if (centroid_bits < 1 || centroid_bits > 8)
    return {StatusCode::kInvalidArgument, "centroid bits must be in [1, 8], got " + std::to_string(centroid_bits)};
  if (position_bits < 1 || position_bits > kMaxPositionBits)
    return {StatusCode::kInvalidArgument,
            "position bits must be in [1, " + std::to_string(kMaxPositionBits) + "], got " +
                std::to_string(position_bits)};
  return Status::ok();
}

const char* cost_part_name(CostPart part) {
  switch (part) {
    case CostPart::kGeometry: return "geometry";
    case CostPart::kConnectivity: return "connectivity";
    case CostPart::kOrientation: return "orientation";
    case CostPart::kPlanes: return "planes";
    case CostPart::kCount: break;
  }
  return "unknown";
}

}  // namespace salient
