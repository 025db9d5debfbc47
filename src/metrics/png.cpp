// The one translation unit that compiles stb_image_write (Debian's libstb-dev).
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include "salient/metrics.h"

namespace salient {
namespace {

void append(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<uint8_t>*>(context);
  const auto* bytes = static_cast<const uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

Expected<std::vector<uint8_t>> encode_png(const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 3) {
    return Status(StatusCode::kInvalidArgument, "encode_png: the image size does not match its pixels");
  }
  std::vector<uint8_t> out;
  if (!stbi_write_png_to_func(&append, &out, image.width, image.height, 3, image.rgb.data(), image.width * 3)) {
    return Status(StatusCode::kLimitExceeded, "encode_png: stb_image_write failed");
  }
  return out;
}

}  // namespace salient
