#include "dep/io/image.h"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "dep/core/config_error.h"

namespace dep {
namespace {

std::uint8_t toByte(double v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

// Piecewise-linear colour map through evenly spaced anchors.
template <std::size_t N>
Rgb sampleAnchors(const std::array<Rgb, N>& anchors, double t) {
  if (std::isnan(t)) return colors::kGray;
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(N - 1);
  const auto i = std::min(static_cast<std::size_t>(t), N - 2);
  return mixColor(anchors[i], anchors[i + 1], t - static_cast<double>(i));
}

constexpr std::array<Rgb, 9> kViridis{{{68, 1, 84},
                                       {71, 44, 122},
                                       {59, 81, 139},
                                       {44, 113, 142},
                                       {33, 145, 140},
                                       {39, 173, 129},
                                       {92, 200, 99},
                                       {170, 220, 50},
                                       {253, 231, 37}}};

constexpr std::array<Rgb, 11> kTurbo{{{48, 18, 59},
                                      {65, 69, 171},
                                      {70, 117, 237},
                                      {57, 162, 252},
                                      {27, 207, 212},
                                      {36, 236, 166},
                                      {97, 252, 108},
                                      {164, 252, 60},
                                      {240, 205, 58},
                                      {238, 103, 28},
                                      {122, 4, 3}}};

constexpr std::array<Rgb, 10> kCategorical{{{31, 119, 180},
                                            {255, 127, 14},
                                            {44, 160, 44},
                                            {214, 39, 40},
                                            {148, 103, 189},
                                            {140, 86, 75},
                                            {227, 119, 194},
                                            {127, 127, 127},
                                            {188, 189, 34},
                                            {23, 190, 207}}};

// 5x7 glyphs for ASCII 32..126, one byte per row (top first), bit 4 = leftmost column. Lower-case
// letters reuse the upper-case glyphs.
using Glyph = std::array<std::uint8_t, 7>;
constexpr std::array<Glyph, 95> kFont{{
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00},  // ' '
    {0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04},  // !
    {0x0A, 0x0A, 0x00, 0x00, 0x00, 0x00, 0x00},  // "
    {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A},  // #
    {0x04, 0x0F, 0x14, 0x0E, 0x05, 0x1E, 0x04},  // $
    {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03},  // %
    {0x0C, 0x12, 0x14, 0x08, 0x15, 0x12, 0x0D},  // &
    {0x04, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00},  // '
    {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02},  // (
    {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08},  // )
    {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00},  // *
    {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00},  // +
    {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08},  // ,
    {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00},  // -
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C},  // .
    {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00},  // /
    {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E},  // 0
    {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E},  // 1
    {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F},  // 2
    {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E},  // 3
    {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02},  // 4
    {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E},  // 5
    {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E},  // 6
    {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08},  // 7
    {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E},  // 8
    {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C},  // 9
    {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00},  // :
    {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x04, 0x08},  // ;
    {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02},  // <
    {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00},  // =
    {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08},  // >
    {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04},  // ?
    {0x0E, 0x11, 0x01, 0x0D, 0x15, 0x15, 0x0E},  // @
    {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11},  // A
    {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E},  // B
    {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E},  // C
    {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C},  // D
    {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F},  // E
    {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10},  // F
    {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F},  // G
    {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11},  // H
    {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E},  // I
    {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C},  // J
    {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11},  // K
    {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F},  // L
    {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11},  // M
    {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11},  // N
    {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E},  // O
    {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10},  // P
    {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D},  // Q
    {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11},  // R
    {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E},  // S
    {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04},  // T
    {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E},  // U
    {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04},  // V
    {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A},  // W
    {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11},  // X
    {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04},  // Y
    {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F},  // Z
    {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E},  // [
    {0x00, 0x10, 0x08, 0x04, 0x02, 0x01, 0x00},  // backslash
    {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E},  // ]
    {0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00},  // ^
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F},  // _
    {0x08, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00},  // `
}};
constexpr Glyph kBraceOpen{0x02, 0x04, 0x04, 0x08, 0x04, 0x04, 0x02};
constexpr Glyph kBar{0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04};
constexpr Glyph kBraceClose{0x08, 0x04, 0x04, 0x02, 0x04, 0x04, 0x08};
constexpr Glyph kTilde{0x00, 0x00, 0x08, 0x15, 0x02, 0x00, 0x00};
constexpr Glyph kUnknown{0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F};

const Glyph& glyphFor(char ch) {
  if (ch >= 'a' && ch <= 'z') ch = static_cast<char>(ch - 'a' + 'A');
  switch (ch) {
    case '{':
      return kBraceOpen;
    case '|':
      return kBar;
    case '}':
      return kBraceClose;
    case '~':
      return kTilde;
    default:
      break;
  }
  if (ch >= ' ' && ch <= '`') return kFont[static_cast<std::size_t>(ch - ' ')];
  return kUnknown;
}

// floor(v) clamped to [lo, hi] before the cast (NaN gives lo), so far-away or non-finite
// coordinates neither overflow nor make loops run over pixels outside the image.
int floorClamped(double v, int lo, int hi) {
  if (!(v >= lo)) return lo;
  if (v >= hi) return hi;
  return static_cast<int>(std::floor(v));
}

double distanceToSegment(double px, double py, double x0, double y0, double x1, double y1) {
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  const double len2 = dx * dx + dy * dy;
  double t = 0.0;
  if (len2 > 0.0) t = std::clamp(((px - x0) * dx + (py - y0) * dy) / len2, 0.0, 1.0);
  const double ex = px - (x0 + t * dx);
  const double ey = py - (y0 + t * dy);
  return std::sqrt(ex * ex + ey * ey);
}

}  // namespace

Rgb mixColor(const Rgb& a, const Rgb& b, double t) {
  t = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0);
  return {toByte(a.r + (b.r - a.r) * t), toByte(a.g + (b.g - a.g) * t),
          toByte(a.b + (b.b - a.b) * t)};
}

Rgb viridis(double t) { return sampleAnchors(kViridis, t); }
Rgb turbo(double t) { return sampleAnchors(kTurbo, t); }

Rgb grayRamp(double t) {
  if (std::isnan(t)) return colors::kGray;
  const std::uint8_t v = toByte(255.0 * std::clamp(t, 0.0, 1.0));
  return {v, v, v};
}

Rgb categoricalColor(int i) {
  const int n = static_cast<int>(kCategorical.size());
  return kCategorical[static_cast<std::size_t>(((i % n) + n) % n)];
}

Image::Image(int width, int height, Rgb fill_color) : width_(width), height_(height) {
  if (width < 0 || height < 0) throw std::invalid_argument("Image: negative size");
  data_.resize(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  fill(fill_color);
}

Rgb Image::pixel(int x, int y) const {
  if (!contains(x, y)) throw std::out_of_range("Image::pixel outside the image");
  const std::size_t k = 3 * (static_cast<std::size_t>(y) * width_ + x);
  return {data_[k], data_[k + 1], data_[k + 2]};
}

void Image::setPixel(int x, int y, Rgb c) {
  if (!contains(x, y)) return;
  const std::size_t k = 3 * (static_cast<std::size_t>(y) * width_ + x);
  data_[k] = c.r;
  data_[k + 1] = c.g;
  data_[k + 2] = c.b;
}

void Image::blendPixel(int x, int y, Rgb c, double alpha) {
  if (!contains(x, y)) return;
  setPixel(x, y, mixColor(pixel(x, y), c, alpha));
}

void Image::fill(Rgb c) {
  for (std::size_t k = 0; k < data_.size(); k += 3) {
    data_[k] = c.r;
    data_[k + 1] = c.g;
    data_[k + 2] = c.b;
  }
}

void Image::fillRect(int x0, int y0, int x1, int y1, Rgb c) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_ - 1);
  y1 = std::min(y1, height_ - 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) setPixel(x, y, c);
}

void Image::drawRect(int x0, int y0, int x1, int y1, Rgb c, int thickness_px) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  const int t = std::max(thickness_px, 1) - 1;
  fillRect(x0, y0, x1, std::min(y0 + t, y1), c);
  fillRect(x0, std::max(y1 - t, y0), x1, y1, c);
  fillRect(x0, y0, std::min(x0 + t, x1), y1, c);
  fillRect(std::max(x1 - t, x0), y0, x1, y1, c);
}

void Image::fillCircle(double cx, double cy, double radius_px, Rgb c) {
  const double r = std::max(radius_px, 0.0);
  const int x0 = floorClamped(cx - r, -1, width_);
  const int x1 = floorClamped(cx + r, -1, width_);
  const int y0 = floorClamped(cy - r, -1, height_);
  const int y1 = floorClamped(cy + r, -1, height_);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - cx;
      const double dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= r * r) setPixel(x, y, c);
    }
  }
  setPixel(floorClamped(cx, -1, width_), floorClamped(cy, -1, height_), c);
}

void Image::drawCircle(double cx, double cy, double radius_px, Rgb c, double thickness_px) {
  const double half = std::max(thickness_px * 0.5, 0.5);
  const double outer = radius_px + half;
  const double inner = std::max(radius_px - half, 0.0);
  const int x0 = floorClamped(cx - outer, -1, width_);
  const int x1 = floorClamped(cx + outer, -1, width_);
  const int y0 = floorClamped(cy - outer, -1, height_);
  const int y1 = floorClamped(cy + outer, -1, height_);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - cx;
      const double dy = y + 0.5 - cy;
      const double d2 = dx * dx + dy * dy;
      if (d2 <= outer * outer && d2 >= inner * inner) setPixel(x, y, c);
    }
  }
}

void Image::drawLine(double x0, double y0, double x1, double y1, Rgb c, double thickness_px) {
  const double r = std::max(thickness_px * 0.5, 0.5);
  const int ix0 = floorClamped(std::min(x0, x1) - r, 0, width_);
  const int ix1 = floorClamped(std::max(x0, x1) + r, -1, width_ - 1);
  const int iy0 = floorClamped(std::min(y0, y1) - r, 0, height_);
  const int iy1 = floorClamped(std::max(y0, y1) + r, -1, height_ - 1);
  for (int y = iy0; y <= iy1; ++y)
    for (int x = ix0; x <= ix1; ++x)
      if (distanceToSegment(x + 0.5, y + 0.5, x0, y0, x1, y1) <= r) setPixel(x, y, c);
}

void Image::drawPolyline(const std::vector<Eigen::Vector2d>& points, Rgb c, double thickness_px,
                         bool closed) {
  if (points.size() == 1) fillCircle(points[0].x(), points[0].y(), thickness_px * 0.5, c);
  for (std::size_t i = 1; i < points.size(); ++i)
    drawLine(points[i - 1].x(), points[i - 1].y(), points[i].x(), points[i].y(), c, thickness_px);
  if (closed && points.size() > 2)
    drawLine(points.back().x(), points.back().y(), points[0].x(), points[0].y(), c, thickness_px);
}

void Image::fillPolygon(const std::vector<Eigen::Vector2d>& points, Rgb c) {
  if (points.size() < 3) return;
  double ymin = points[0].y();
  double ymax = ymin;
  for (const auto& p : points) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  const int y0 = floorClamped(ymin, 0, height_);
  const int y1 = floorClamped(ymax, -1, height_ - 1);
  std::vector<double> xs;
  for (int y = y0; y <= y1; ++y) {
    const double sy = y + 0.5;
    xs.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d& a = points[i];
      const Eigen::Vector2d& b = points[(i + 1) % points.size()];
      // Half-open rule so a vertex on the scan line is counted once.
      if ((a.y() <= sy && b.y() > sy) || (b.y() <= sy && a.y() > sy))
        xs.push_back(a.x() + (sy - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Pixels whose centres lie in [xs[k], xs[k+1]).
      // ceil(v) == -floor(-v).
      const int xa = -floorClamped(-(xs[k] - 0.5), -width_ - 1, 1);
      const int xb = -floorClamped(-(xs[k + 1] - 0.5), -width_ - 1, 1) - 1;
      for (int x = xa; x <= xb; ++x) setPixel(x, y, c);
    }
  }
}

void Image::drawArrow(double x0, double y0, double x1, double y1, Rgb c, double thickness_px,
                      double head_px) {
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  const double len = std::sqrt(dx * dx + dy * dy);
  if (len <= 0.0) {
    fillCircle(x1, y1, thickness_px * 0.5, c);
    return;
  }
  const double ux = dx / len;
  const double uy = dy / len;
  const double head = std::min(head_px, len);
  const double bx = x1 - ux * head;
  const double by = y1 - uy * head;
  drawLine(x0, y0, bx, by, c, thickness_px);
  const double half_w = 0.5 * head;
  fillPolygon(
      {{x1, y1}, {bx - uy * half_w, by + ux * half_w}, {bx + uy * half_w, by - ux * half_w}}, c);
}

void Image::drawText(int x, int y, std::string_view text, Rgb c, int scale) {
  scale = std::max(scale, 1);
  int cx = x;
  int cy = y;
  for (const char ch : text) {
    if (ch == '\n') {
      cx = x;
      cy += kFontCellHeightPx * scale;
      continue;
    }
    const Glyph& g = glyphFor(ch);
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if ((g[static_cast<std::size_t>(row)] >> (4 - col)) & 1)
          fillRect(cx + col * scale, cy + row * scale, cx + (col + 1) * scale - 1,
                   cy + (row + 1) * scale - 1, c);
    cx += kFontCellWidthPx * scale;
  }
}

Eigen::Vector2i Image::textSize(std::string_view text, int scale) {
  scale = std::max(scale, 1);
  int longest = 0;
  int current = 0;
  int lines = 1;
  for (const char ch : text) {
    if (ch == '\n') {
      ++lines;
      current = 0;
    } else {
      longest = std::max(longest, ++current);
    }
  }
  return {longest * kFontCellWidthPx * scale, lines * kFontCellHeightPx * scale};
}

void Image::blit(const Image& src, int x, int y) {
  for (int sy = 0; sy < src.height(); ++sy)
    for (int sx = 0; sx < src.width(); ++sx) setPixel(x + sx, y + sy, src.pixel(sx, sy));
}

void Image::writePng(const std::string& path) const {
  if (empty()) throw ConfigError(path, "cannot write an empty image");
  namespace fs = std::filesystem;
  // The temporary lives in the same folder so the rename is atomic; the pid keeps concurrent
  // writers of the same picture apart.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(width_);
  img.height = static_cast<png_uint_32>(height_);
  img.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_file(&img, tmp.c_str(), 0, data_.data(),
                                         static_cast<png_int_32>(3 * width_), nullptr);
  if (ok == 0) {
    const std::string why = img.message;
    png_image_free(&img);
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw ConfigError(path, "cannot write PNG: " + why);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw ConfigError(path, "cannot write PNG: " + ec.message());
  }
}

Image readPng(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&img, path.c_str()) == 0) {
    const std::string why = img.message;
    png_image_free(&img);
    throw ConfigError(path, "cannot read PNG: " + why);
  }
  img.format = PNG_FORMAT_RGB;
  const int w = static_cast<int>(img.width);
  const int h = static_cast<int>(img.height);
  std::vector<std::uint8_t> buffer(PNG_IMAGE_SIZE(img));
  png_color white{255, 255, 255};
  if (png_image_finish_read(&img, &white, buffer.data(), 0, nullptr) == 0) {
    const std::string why = img.message;
    png_image_free(&img);
    throw ConfigError(path, "cannot read PNG: " + why);
  }
  Image out(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t k = 3 * (static_cast<std::size_t>(y) * w + x);
      out.setPixel(x, y, {buffer[k], buffer[k + 1], buffer[k + 2]});
    }
  }
  return out;
}

std::vector<std::string> wrapText(const std::string& text, int columns) {
  const auto cols = static_cast<std::size_t>(std::max(columns, 8));
  std::vector<std::string> lines;
  std::string line;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ') ++j;
    std::string word = text.substr(i, j - i);
    i = j;
    if (word.empty()) break;
    while (word.size() > cols) {
      if (!line.empty()) lines.push_back(line);
      lines.push_back(word.substr(0, cols));
      word = word.substr(cols);
      line.clear();
    }
    if (line.empty()) {
      line = word;
    } else if (line.size() + 1 + word.size() <= cols) {
      line += " " + word;
    } else {
      lines.push_back(line);
      line = word;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

double niceScaleLength_m(double max_m) {
  double best = 0.1;
  for (const double v : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0})
    if (v <= max_m) best = v;
  return best;
}

int drawScaleBar(Image* img, int x, int y, double m_per_px, double max_length_m, int scale) {
  const int s = scale;
  const double len_m = niceScaleLength_m(max_length_m);
  const int len_px = static_cast<int>(std::lround(len_m / m_per_px));
  char label[32];
  std::snprintf(label, sizeof(label), "%.*f m", len_m < 1.0 ? 1 : 0, len_m);
  img->drawText(x, y, label, colors::kBlack, s);
  const int bar_y = y + kScaleBarOffsetPx * s;
  img->fillRect(x, bar_y, x + len_px, bar_y + 3 * s - 1, colors::kBlack);
  img->fillRect(x, bar_y - 2 * s, x + s - 1, bar_y + 3 * s - 1, colors::kBlack);
  img->fillRect(x + len_px - s + 1, bar_y - 2 * s, x + len_px, bar_y + 3 * s - 1, colors::kBlack);
  return std::max(len_px, Image::textSize(label, s).x());
}

}  // namespace dep
