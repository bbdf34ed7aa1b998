// dep::Image: drawing primitives against brute-force oracles, colour maps, the font, and PNG
// files read back through libpng's own reader.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>

#include "dep/core/config_error.h"
#include "dep/io/image.h"

namespace dep {
namespace {
namespace fs = std::filesystem;

int countColor(const Image& img, Rgb c) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) n += img.pixel(x, y) == c;
  return n;
}

double segmentDistance(double px, double py, double x0, double y0, double x1, double y1) {
  const double dx = x1 - x0, dy = y1 - y0;
  const double t = std::clamp(((px - x0) * dx + (py - y0) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(px - x0 - t * dx, py - y0 - t * dy);
}

// A fresh folder per test under the system temp dir, removed afterwards.
class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("dep_test_image_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

// Reads an 8-bit RGB PNG with libpng's classic API (independent of dep::readPng).
bool readRgbPngWithLibpng(const std::string& path, int* w, int* h, std::vector<std::uint8_t>* rgb) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  const bool ok =
      png_get_bit_depth(png, info) == 8 && png_get_color_type(png, info) == PNG_COLOR_TYPE_RGB;
  *w = static_cast<int>(png_get_image_width(png, info));
  *h = static_cast<int>(png_get_image_height(png, info));
  rgb->assign(static_cast<std::size_t>(3) * *w * *h, 0);
  std::vector<png_bytep> rows(static_cast<std::size_t>(*h));
  for (int y = 0; y < *h; ++y) rows[y] = rgb->data() + static_cast<std::size_t>(3) * *w * y;
  if (ok) png_read_image(png, rows.data());
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return ok;
}

TEST(Image, ConstructionAndPixelAccess) {
  Image img(7, 5, colors::kBlue);
  EXPECT_EQ(img.width(), 7);
  EXPECT_EQ(img.height(), 5);
  EXPECT_EQ(img.data().size(), 7u * 5u * 3u);
  EXPECT_EQ(countColor(img, colors::kBlue), 35);
  img.setPixel(6, 4, colors::kRed);
  EXPECT_EQ(img.pixel(6, 4), colors::kRed);
  // Row-major, top row first, RGB interleaved.
  const std::size_t k = 3 * (4 * 7 + 6);
  EXPECT_EQ(img.data()[k], colors::kRed.r);
  EXPECT_EQ(img.data()[k + 1], colors::kRed.g);
  img.setPixel(7, 0, colors::kRed);   // outside: ignored
  img.setPixel(-1, 2, colors::kRed);  // outside: ignored
  EXPECT_EQ(countColor(img, colors::kRed), 1);
  EXPECT_THROW((void)img.pixel(7, 0), std::out_of_range);
  EXPECT_THROW(Image(-1, 3), std::invalid_argument);
  EXPECT_TRUE(Image().empty());
}

TEST(Image, FillRectIsInclusiveAndClipped) {
  Image img(10, 8);
  img.fillRect(2, 3, 4, 5, colors::kBlack);
  EXPECT_EQ(countColor(img, colors::kBlack), 9);
  EXPECT_EQ(img.pixel(2, 3), colors::kBlack);
  EXPECT_EQ(img.pixel(4, 5), colors::kBlack);
  EXPECT_EQ(img.pixel(5, 5), colors::kWhite);
  img.fill(colors::kWhite);
  img.fillRect(8, 6, 20, -3, colors::kBlack);  // reversed corners, clipped to x 8..9, y 0..6
  EXPECT_EQ(countColor(img, colors::kBlack), 2 * 7);
  img.fill(colors::kWhite);
  img.drawRect(0, 0, 9, 7, colors::kBlack, 2);
  EXPECT_EQ(countColor(img, colors::kBlack), 10 * 8 - 6 * 4);
}

TEST(Image, BlendMixesColours) {
  Image img(1, 1, colors::kBlack);
  img.blendPixel(0, 0, colors::kWhite, 0.5);
  EXPECT_NEAR(img.pixel(0, 0).r, 128, 1);
  img.blendPixel(0, 0, colors::kWhite, 1.0);
  EXPECT_EQ(img.pixel(0, 0), colors::kWhite);
  EXPECT_EQ(mixColor(colors::kBlack, colors::kWhite, 2.0), colors::kWhite);  // clamped
}

// Every set pixel's centre lies within the half thickness of the segment, and every pixel whose
// centre lies clearly inside is set (brute force over all pixels).
TEST(Image, ThickLineMatchesTheDistanceOracle) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> coord(-5.0, 45.0);
  for (int trial = 0; trial < 40; ++trial) {
    const double x0 = coord(gen), y0 = coord(gen), x1 = coord(gen), y1 = coord(gen);
    const double thickness = 1.0 + (trial % 5) * 1.5;
    Image img(40, 40);
    img.drawLine(x0, y0, x1, y1, colors::kBlack, thickness);
    const double r = std::max(0.5, thickness / 2);
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 40; ++x) {
        const double d = segmentDistance(x + 0.5, y + 0.5, x0, y0, x1, y1);
        const bool set = img.pixel(x, y) == colors::kBlack;
        if (d < r - 1e-9) {
          EXPECT_TRUE(set) << trial << " " << x << "," << y;
        }
        if (d > r + 1e-9) {
          EXPECT_FALSE(set) << trial << " " << x << "," << y;
        }
      }
    }
  }
}

// A 1 px line is 8-connected: every column (for a flat line) between the ends has a pixel.
TEST(Image, ThinLineHasNoGaps) {
  Image img(50, 50);
  img.drawLine(2.5, 3.5, 47.5, 20.5, colors::kBlack, 1.0);
  for (int x = 2; x <= 47; ++x) {
    int n = 0;
    for (int y = 0; y < 50; ++y) n += img.pixel(x, y) == colors::kBlack;
    EXPECT_GE(n, 1) << x;
    EXPECT_LE(n, 2) << x;
  }
  // Horizontal line through pixel centres: exactly that row.
  Image h(20, 5);
  h.drawLine(3.5, 2.5, 15.5, 2.5, colors::kBlack, 1.0);
  EXPECT_EQ(countColor(h, colors::kBlack), 13);
  for (int x = 3; x <= 15; ++x) EXPECT_EQ(h.pixel(x, 2), colors::kBlack);
}

TEST(Image, FilledCircleAreaAndSymmetry) {
  Image img(101, 101);
  img.fillCircle(50.5, 50.5, 30.0, colors::kBlack);
  const int n = countColor(img, colors::kBlack);
  EXPECT_NEAR(n, std::numbers::pi * 30.0 * 30.0,
              2 * std::numbers::pi * 30.0);  // within a perimeter's worth of pixels
  for (int y = 0; y < 101; ++y) {
    for (int x = 0; x < 101; ++x) {
      EXPECT_EQ(img.pixel(x, y), img.pixel(100 - x, y));
      EXPECT_EQ(img.pixel(x, y), img.pixel(y, x));
      if (img.pixel(x, y) == colors::kBlack) {
        EXPECT_LE(std::hypot(x + 0.5 - 50.5, y + 0.5 - 50.5), 30.0);
      }
    }
  }
  Image tiny(5, 5);
  tiny.fillCircle(2.2, 2.7, 0.0, colors::kBlack);  // a zero radius still marks its pixel
  EXPECT_EQ(tiny.pixel(2, 2), colors::kBlack);
  EXPECT_EQ(countColor(tiny, colors::kBlack), 1);
}

TEST(Image, PolygonMatchesRectAndTriangleArea) {
  Image a(30, 30), b(30, 30);
  a.fillPolygon({{5, 4}, {17, 4}, {17, 20}, {5, 20}}, colors::kBlack);
  b.fillRect(5, 4, 16, 19, colors::kBlack);  // pixel centres inside [5, 17) x [4, 20)
  EXPECT_EQ(a.data(), b.data());
  Image t(60, 60);
  t.fillPolygon({{0, 0}, {60, 0}, {0, 60}}, colors::kBlack);
  // Pixels whose centres satisfy x + y < 60: exactly 1770 of them.
  int expected = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 60; ++x) expected += (x + 0.5) + (y + 0.5) < 60.0;
  EXPECT_NEAR(countColor(t, colors::kBlack), expected, 60);
}

TEST(Image, ArrowHasAHead) {
  Image img(60, 30);
  img.drawArrow(5, 15.5, 55, 15.5, colors::kBlack, 1.0, 12.0);
  // The head is wider than the shaft near the tip, and the tip pixel is set.
  int shaft = 0, head = 0;
  for (int y = 0; y < 30; ++y) {
    shaft += img.pixel(20, y) == colors::kBlack;
    head += img.pixel(47, y) == colors::kBlack;
  }
  EXPECT_EQ(shaft, 1);
  EXPECT_GE(head, 5);
  EXPECT_EQ(img.pixel(54, 15), colors::kBlack);
}

TEST(Image, FarAwayAndNonFiniteCoordinatesAreClipped) {
  Image img(20, 10);
  img.drawLine(-1e12, 5.5, 1e12, 5.5, colors::kBlack, 1.0);
  EXPECT_EQ(countColor(img, colors::kBlack), 20);  // exactly row 5
  img.fill(colors::kWhite);
  img.fillCircle(1e15, 1e15, 1e16, colors::kBlack);  // covers everything
  EXPECT_EQ(countColor(img, colors::kBlack), 200);
  img.fill(colors::kWhite);
  const double nan = std::nan("");
  img.fillCircle(nan, 3, 2, colors::kBlack);
  img.drawLine(nan, 0, 5, 5, colors::kBlack, 3.0);
  img.fillPolygon({{-1e13, -1e13}, {1e13, -1e13}, {0, 1e13}}, colors::kBlack);
  EXPECT_GT(countColor(img, colors::kBlack), 0);  // the huge triangle covers the image
}

TEST(Image, TextStaysInsideItsBox) {
  const Eigen::Vector2i size = Image::textSize("AB\nC", 2);
  EXPECT_EQ(size.x(), 2 * kFontCellWidthPx * 2);
  EXPECT_EQ(size.y(), 2 * kFontCellHeightPx * 2);
  Image img(40, 40);
  img.drawText(3, 4, "AB\nC", colors::kBlack, 2);
  int inside = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      if (img.pixel(x, y) != colors::kBlack) continue;
      ++inside;
      EXPECT_GE(x, 3);
      EXPECT_LT(x, 3 + size.x());
      EXPECT_GE(y, 4);
      EXPECT_LT(y, 4 + size.y());
    }
  }
  EXPECT_GT(inside, 20);
  // Lower case draws as upper case; a space draws nothing; an unknown character draws a box.
  Image lower(20, 10), upper(20, 10), space(20, 10), odd(20, 10);
  lower.drawText(0, 0, "xy", colors::kBlack);
  upper.drawText(0, 0, "XY", colors::kBlack);
  space.drawText(0, 0, " ", colors::kBlack);
  odd.drawText(0, 0, "\x01", colors::kBlack);
  EXPECT_EQ(lower.data(), upper.data());
  EXPECT_EQ(countColor(space, colors::kBlack), 0);
  EXPECT_EQ(countColor(odd, colors::kBlack), 5 * 2 + 5 * 2);  // the outline of a 5x7 box
}

TEST(Image, ColourMaps) {
  EXPECT_EQ(viridis(0.0), (Rgb{68, 1, 84}));
  EXPECT_EQ(viridis(1.0), (Rgb{253, 231, 37}));
  EXPECT_EQ(viridis(-3.0), viridis(0.0));
  EXPECT_EQ(viridis(7.0), viridis(1.0));
  EXPECT_EQ(viridis(std::nan("")), colors::kGray);
  EXPECT_EQ(turbo(0.0), (Rgb{48, 18, 59}));
  EXPECT_EQ(turbo(1.0), (Rgb{122, 4, 3}));
  EXPECT_EQ(grayRamp(0.0), colors::kBlack);
  EXPECT_EQ(grayRamp(1.0), colors::kWhite);
  // Viridis gets brighter along the map.
  double last = -1.0;
  for (int i = 0; i <= 20; ++i) {
    const Rgb c = viridis(i / 20.0);
    const double luma = 0.3 * c.r + 0.59 * c.g + 0.11 * c.b;
    EXPECT_GT(luma, last);
    last = luma;
  }
  EXPECT_NE(categoricalColor(0), categoricalColor(1));
  EXPECT_EQ(categoricalColor(10), categoricalColor(0));
  EXPECT_EQ(categoricalColor(-1), categoricalColor(9));
}

TEST(ImagePng, RoundTripThroughLibpng) {
  TempDir dir;
  std::mt19937 gen(11);
  Image img(37, 23);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      img.setPixel(x, y,
                   {static_cast<std::uint8_t>(gen()), static_cast<std::uint8_t>(gen()),
                    static_cast<std::uint8_t>(gen())});
  const std::string path = (dir.path() / "random.png").string();
  img.writePng(path);
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;
  ASSERT_TRUE(readRgbPngWithLibpng(path, &w, &h, &rgb));
  EXPECT_EQ(w, 37);
  EXPECT_EQ(h, 23);
  EXPECT_EQ(rgb, img.data());
  EXPECT_EQ(readPng(path).data(), img.data());
  // No temporary file is left beside the picture.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(ImagePng, OverwritesAnExistingPicture) {
  TempDir dir;
  const std::string path = (dir.path() / "p.png").string();
  Image(4, 4, colors::kRed).writePng(path);
  Image(6, 2, colors::kGreen).writePng(path);
  const Image back = readPng(path);
  EXPECT_EQ(back.width(), 6);
  EXPECT_EQ(back.pixel(5, 1), colors::kGreen);
}

TEST(ImagePng, ErrorsNameThePath) {
  TempDir dir;
  const std::string bad = (dir.path() / "no_such_folder" / "x.png").string();
  try {
    Image(3, 3).writePng(bad);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "no_such_folder"));
  EXPECT_THROW(Image().writePng((dir.path() / "empty.png").string()), ConfigError);
  const std::string missing = (dir.path() / "missing.png").string();
  try {
    (void)readPng(missing);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const fs::path not_png = dir.path() / "text.png";
  std::FILE* f = std::fopen(not_png.c_str(), "w");
  std::fputs("not a png", f);
  std::fclose(f);
  EXPECT_THROW((void)readPng(not_png.string()), ConfigError);
}

}  // namespace
}  // namespace dep
