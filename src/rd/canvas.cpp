#include "rd/canvas.h"

#include <algorithm>
#include <cmath>
#include <vector>

// stb_easy_font defines every function static; this file uses only some of them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

namespace salient::rd {

Canvas::Canvas(int width, int height, Color background) {
  image_.width = width;
  image_.height = height;
  image_.rgb.resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < image_.rgb.size(); i += 3) std::copy(background.begin(), background.end(), &image_.rgb[i]);
}

void Canvas::pixel(int x, int y, Color c) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
  std::copy(c.begin(), c.end(), &image_.rgb[(static_cast<size_t>(y) * image_.width + x) * 3]);
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Color c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, image_.width), y1 = std::min(y1, image_.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) pixel(x, y, c);
}

void Canvas::disc(double cx, double cy, double r, Color c) {
  const int x0 = static_cast<int>(std::floor(cx - r)), x1 = static_cast<int>(std::ceil(cx + r));
  const int y0 = static_cast<int>(std::floor(cy - r)), y1 = static_cast<int>(std::ceil(cy + r));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= r * r) pixel(x, y, c);
    }
}

void Canvas::line(double x0, double y0, double x1, double y1, double width, Color c, double dash) {
  // Discs stamped every half pixel along the segment: simple, and round at the joints.
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(length * 2)));
  const double r = std::max(0.5, width / 2);
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    if (dash > 0 && std::fmod(t * length, 2 * dash) >= dash) continue;
    disc(x0 + t * (x1 - x0), y0 + t * (y1 - y0), r, c);
  }
}

void Canvas::marker(double cx, double cy, int kind, double r, Color c) {
  switch (kind % 4) {
    case 0:
      disc(cx, cy, r, c);
      break;
    case 1:
      fill_rect(static_cast<int>(std::lround(cx - r)), static_cast<int>(std::lround(cy - r)),
                static_cast<int>(std::lround(cx + r)), static_cast<int>(std::lround(cy + r)), c);
      break;
    default: {
      // Triangle (pointing up) or diamond: pixels whose centres lie inside the shape.
      const int x0 = static_cast<int>(std::floor(cx - r)), x1 = static_cast<int>(std::ceil(cx + r));
      const int y0 = static_cast<int>(std::floor(cy - r)), y1 = static_cast<int>(std::ceil(cy + r));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double dx = std::abs(x + 0.5 - cx), dy = y + 0.5 - cy;
          const bool inside = kind % 4 == 2 ? (dy <= r && dy >= -r && dx <= (dy + r) / 2)
                                            : (dx + std::abs(dy) <= r * 1.2);
          if (inside) pixel(x, y, c);
        }
    }
  }
}

void Canvas::blit(const RgbImage& img, int x, int y) {
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const uint8_t* p = &img.rgb[(static_cast<size_t>(j) * img.width + i) * 3];
      pixel(x + i, y + j, {p[0], p[1], p[2]});
    }
}

namespace {

// One quad of stb_easy_font's vertex buffer: 4 vertices of x, y, z (float) and an RGBA colour.
struct FontVertex {
  float x, y, z;
  uint8_t rgba[4];
};
static_assert(sizeof(FontVertex) == 16);

}  // namespace

void Canvas::text(double x, double y, const std::string& s, int scale, Color c) {
  std::string copy = s;  // stb_easy_font takes a non-const char*
  std::vector<FontVertex> quads(copy.size() * 64 + 64);  // ~270 bytes per character documented
  const int n = stb_easy_font_print(0, 0, copy.data(), nullptr, quads.data(),
                                    static_cast<int>(quads.size() * sizeof(FontVertex)));
  for (int q = 0; q < n; ++q) {
    const FontVertex* v = &quads[static_cast<size_t>(q) * 4];
    const double qx0 = std::min({v[0].x, v[1].x, v[2].x, v[3].x}), qx1 = std::max({v[0].x, v[1].x, v[2].x, v[3].x});
    const double qy0 = std::min({v[0].y, v[1].y, v[2].y, v[3].y}), qy1 = std::max({v[0].y, v[1].y, v[2].y, v[3].y});
    fill_rect(static_cast<int>(std::lround(x + qx0 * scale)), static_cast<int>(std::lround(y + qy0 * scale)),
              static_cast<int>(std::lround(x + qx1 * scale)), static_cast<int>(std::lround(y + qy1 * scale)), c);
  }
}

int Canvas::text_width(const std::string& s, int scale) {
  std::string copy = s;
  return stb_easy_font_width(copy.data()) * scale;
}

int Canvas::text_height(int scale) { return 8 * scale; }

}  // namespace salient::rd
