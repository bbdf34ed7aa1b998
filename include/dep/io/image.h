#pragma once
/// @file An 8-bit RGB raster with a few drawing primitives, colour maps, a built-in 5x7 bitmap
/// font and PNG input/output (libpng, hidden behind this header).
///
/// Pixel coordinates: x grows to the right, y grows downwards, pixel (0, 0) is the top-left one.
/// Continuous coordinates (the `double` overloads) put pixel (i, j) over [i, i+1) x [j, j+1), so
/// its centre is (i + 0.5, j + 0.5). Drawing outside the image is clipped silently.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dep {

/// An 8-bit sRGB colour.
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;

  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// A few named colours for pictures.
namespace colors {
inline constexpr Rgb kWhite{255, 255, 255};
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kGray{128, 128, 128};
inline constexpr Rgb kLightGray{215, 215, 215};
inline constexpr Rgb kDarkGray{64, 64, 64};
inline constexpr Rgb kRed{220, 40, 40};
inline constexpr Rgb kGreen{30, 160, 60};
inline constexpr Rgb kBlue{40, 90, 220};
inline constexpr Rgb kOrange{245, 140, 20};
inline constexpr Rgb kMagenta{200, 40, 200};
inline constexpr Rgb kCyan{20, 180, 200};
}  // namespace colors

/// Linear interpolation between two colours, t in [0, 1] (clamped).
[[nodiscard]] Rgb mixColor(const Rgb& a, const Rgb& b, double t);
/// The viridis colour map (dark blue -> green -> yellow); t in [0, 1], clamped; NaN gives grey.
[[nodiscard]] Rgb viridis(double t);
/// The turbo colour map (blue -> green -> red); t in [0, 1], clamped; NaN gives grey.
[[nodiscard]] Rgb turbo(double t);
/// Grey ramp, 0 = black, 1 = white; t clamped; NaN gives mid grey.
[[nodiscard]] Rgb grayRamp(double t);
/// The i-th colour of a palette of 10 well-separated categorical colours (cycles for i >= 10).
[[nodiscard]] Rgb categoricalColor(int i);

/// Height of the built-in font's glyphs at scale 1 [px] (5x7 glyphs in a 6x8 cell).
inline constexpr int kFontCellHeightPx = 8;
/// Advance per character at scale 1 [px].
inline constexpr int kFontCellWidthPx = 6;

/// An RGB image, row-major, top row first, 3 bytes per pixel. Copyable value type.
class Image {
 public:
  /// An empty 0x0 image.
  Image() = default;
  /// A width x height image filled with `fill`; throws std::invalid_argument for negative sizes.
  Image(int width, int height, Rgb fill = colors::kWhite);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] bool empty() const { return width_ == 0 || height_ == 0; }
  [[nodiscard]] bool contains(int x, int y) const {
    return x >= 0 && y >= 0 && x < width_ && y < height_;
  }
  /// Interleaved RGB bytes, size 3 * width * height.
  [[nodiscard]] const std::vector<std::uint8_t>& data() const { return data_; }

  /// The colour at (x, y); throws std::out_of_range outside the image.
  [[nodiscard]] Rgb pixel(int x, int y) const;
  /// Sets (x, y) to c; ignored outside the image.
  void setPixel(int x, int y, Rgb c);
  /// Blends c over (x, y) with opacity alpha in [0, 1]; ignored outside the image.
  void blendPixel(int x, int y, Rgb c, double alpha);
  /// Fills the whole image.
  void fill(Rgb c);

  /// Fills the pixels x in [x0, x1], y in [y0, y1] (inclusive, either order, clipped).
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);
  /// Outline of the rectangle [x0, x1] x [y0, y1] (inclusive), `thickness_px` >= 1 pixels inwards.
  void drawRect(int x0, int y0, int x1, int y1, Rgb c, int thickness_px = 1);
  /// Sets every pixel whose centre lies within radius_px of (cx, cy) (continuous coordinates); at
  /// least the pixel containing the centre is set.
  void fillCircle(double cx, double cy, double radius_px, Rgb c);
  /// A ring of the given line thickness centred on the circle of radius_px.
  void drawCircle(double cx, double cy, double radius_px, Rgb c, double thickness_px = 1.0);
  /// A segment of width `thickness_px` with round caps: sets every pixel whose centre lies within
  /// max(thickness_px / 2, 0.5) of the segment, so a 1 px line is 8-connected without gaps.
  void drawLine(double x0, double y0, double x1, double y1, Rgb c, double thickness_px = 1.0);
  /// Consecutive segments through `points` (continuous coordinates); closed adds last->first.
  void drawPolyline(const std::vector<Eigen::Vector2d>& points, Rgb c, double thickness_px = 1.0,
                    bool closed = false);
  /// Fills a simple polygon (even-odd rule, pixel centres).
  void fillPolygon(const std::vector<Eigen::Vector2d>& points, Rgb c);
  /// A line from (x0, y0) to (x1, y1) with a filled triangular head of length head_px at the end.
  void drawArrow(double x0, double y0, double x1, double y1, Rgb c, double thickness_px = 1.0,
                 double head_px = 8.0);
  /// Draws text with the built-in 5x7 font, top-left corner of the first cell at (x, y), each font
  /// pixel scaled to scale x scale image pixels. Letters are drawn upper-case; characters the font
  /// lacks show as a box. '\n' starts a new line.
  void drawText(int x, int y, std::string_view text, Rgb c, int scale = 1);
  /// Size in pixels that drawText would cover for `text` at `scale` (width of the longest line).
  [[nodiscard]] static Eigen::Vector2i textSize(std::string_view text, int scale = 1);
  /// Copies `src` with its top-left corner at (x, y), clipped.
  void blit(const Image& src, int x, int y);

  /// Writes an 8-bit RGB PNG. Writes to a temporary file beside `path` and renames it, so a failed
  /// write never leaves a half-written picture. Throws ConfigError naming the path on failure.
  void writePng(const std::string& path) const;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> data_;
};

/// Greedy word wrap of `text` into lines of at most `columns` characters (at least 8); words
/// longer than a line are cut. Runs of spaces collapse; an empty text gives no lines.
[[nodiscard]] std::vector<std::string> wrapText(const std::string& text, int columns);

/// The largest of 0.1, 0.2, 0.5, 1, 2, 5, ..., 200, 500 m that is <= max_m (0.1 m if none is):
/// a round length for a scale bar.
[[nodiscard]] double niceScaleLength_m(double max_m);

/// Rows below the top of a scale bar's label at which drawScaleBar puts the bar, per font scale.
inline constexpr int kScaleBarOffsetPx = 10;

/// Draws a black scale bar for a picture of `m_per_px` metres per pixel: its label ("2 m") with
/// the top-left corner at (x, y), and kScaleBarOffsetPx * scale rows lower a bar of
/// niceScaleLength_m(max_length_m) with end ticks, 3 * scale rows thick. Returns the width it
/// covers [px] (the longer of bar and label).
int drawScaleBar(Image* img, int x, int y, double m_per_px, double max_length_m, int scale);

/// Draws a horizontal colour bar filling [x0, x1] x [y0, y1] (inclusive): column x shows
/// `color_at((x - x0) / (x1 - x0))`, framed in grey. Ignored if x1 <= x0.
template <class ColorAt>
void drawColorBar(Image* img, int x0, int y0, int x1, int y1, ColorAt&& color_at) {
  if (x1 <= x0) return;
  for (int x = x0; x <= x1; ++x)
    img->fillRect(x, y0, x, y1, color_at(static_cast<double>(x - x0) / (x1 - x0)));
  img->drawRect(x0, y0, x1, y1, colors::kGray);
}

/// Reads a PNG (any bit depth or colour type; alpha is composited over white) into an RGB image.
/// Throws ConfigError naming the path if it cannot be read.
[[nodiscard]] Image readPng(const std::string& path);

}  // namespace dep
