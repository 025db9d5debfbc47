// A small raster canvas for the rate–distortion plots and captions: filled rectangles and
// discs, thick and dashed lines, markers, and ASCII text.
//
// Why drawn here: the plots are a few polylines, markers and labels on fixed-size images, and
// the one Debian-packaged route that fits (gnuplot as a subprocess) would make the library
// depend on an external program at run time, with its own temporary files and failure modes.
// Text comes from stb_easy_font (libstb-dev, already used for PNG), so no font is written here.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "salient/metrics.h"

namespace salient::rd {

using Color = std::array<uint8_t, 3>;

class Canvas {
 public:
  Canvas(int width, int height, Color background);

  int width() const { return image_.width; }
  int height() const { return image_.height; }
  const RgbImage& image() const { return image_; }
  RgbImage take() { return std::move(image_); }

  void pixel(int x, int y, Color c);  // ignored outside the canvas
  void fill_rect(int x0, int y0, int x1, int y1, Color c);  // [x0, x1) × [y0, y1), clipped
  void disc(double cx, double cy, double r, Color c);
  /// A line of the given width (round caps); with dash > 0, drawn dash pixels on, dash off.
  void line(double x0, double y0, double x1, double y1, double width, Color c, double dash = 0);
  /// Marker kinds 0..3: disc, square, triangle, diamond; `r` is about half the size.
  void marker(double cx, double cy, int kind, double r, Color c);
  /// Copies `img` with its top-left corner at (x, y), clipped.
  void blit(const RgbImage& img, int x, int y);

  /// ASCII text with its top-left corner at (x, y), each font pixel drawn as scale × scale.
  void text(double x, double y, const std::string& s, int scale, Color c);
  static int text_width(const std::string& s, int scale);
  static int text_height(int scale);

 private:
  RgbImage image_;
};

}  // namespace salient::rd
