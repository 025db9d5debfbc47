#include "salient/params.h"

#include <string>

#include "bitstream/header.h"
#include "salient/stream_info.h"

namespace salient {

const char* split_mode_name(SplitMode mode) {
  switch (mode) {
    case SplitMode::kMiddle: return "middle";
  }
  return "unknown";
}

Expected<SplitMode> parse_split_mode(const std::string& name) {
  if (name == "middle") return SplitMode::kMiddle;
  return Status(StatusCode::kInvalidArgument, "unknown split mode '" + name + "' (known: middle)");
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
    if (bits < 1 || bits > 24)
      return {StatusCode::kInvalidArgument, what + " bits must be in [1, 24], got " + std::to_string(bits)};
    return Status::ok();
  };
  for (int b : color_bits) SALIENT_RETURN_IF_ERROR(check("colour", b));
  SALIENT_RETURN_IF_ERROR(check("normal", normal_bits));
  SALIENT_RETURN_IF_ERROR(check("scalar", scalar_bits));
  for (const auto& [name, b] : scalar_bits_by_name) SALIENT_RETURN_IF_ERROR(check("scalar '" + name + "'", b));
  return Status::ok();
}

Status StreamParams::validate() const {
  SALIENT_RETURN_IF_ERROR(properties.validate());
  if (position_bits < 1 || position_bits > bitstream::kMaxPositionBits)
    return {StatusCode::kInvalidArgument,
            "position bits must be in [1, " + std::to_string(bitstream::kMaxPositionBits) + "], got " +
                std::to_string(position_bits)};
  return Status::ok();
}

const char* cost_part_name(CostPart part) {
  switch (part) {
    case CostPart::kGeometry: return "geometry";
    case CostPart::kConnectivity: return "connectivity";
    case CostPart::kOrientation: return "orientation";
    case CostPart::kCount: break;
  }
  return "unknown";
}

}  // namespace salient
