#include "dep/session/roadmap_render.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "dep/core/config_error.h"
#include "legend_rows.h"

namespace dep {
namespace {

constexpr double kDefaultFloorSkip_m = 0.25;
constexpr double kDefaultBandTop_m = 2.0;
constexpr Rgb kOutlineColor{35, 35, 40};
constexpr Rgb kFrameColor{150, 150, 150};

using render_detail::formatNumber;
using render_detail::swatchWidth;

// Up to three significant decimals for gains, which range from below 1 to thousands.
std::string formatGain(double g) { return formatNumber(g, g >= 100.0 ? 0 : (g >= 10.0 ? 1 : 2)); }

enum class EntryKind { kFree, kUnknown, kEdge, kNodes, kCandidate, kFlown, kStart, kEnd, kLast };

struct LegendEntry {
  EntryKind kind;
  std::string text;
  int x = 0;
  int y = 0;
};

struct Layout {
  WorldPixelMap map;
  int scale = 1;
  int pad = 0;
  int title_y = 0;
  std::string title;
  int stats_y = 0;
  std::vector<std::string> stats_lines;
  int footer_y = 0;
  std::vector<LegendEntry> entries;
  int kz_lo = 0;  // voxel layers summarised, inclusive
  int kz_hi = -1;
  double z_lo_m = 0.0;  // centres of those layers
  double z_hi_m = 0.0;
  double max_gain = 1.0;
};

constexpr int kColorBarWidth = 110;  // per font scale

double flownLength_m(const std::vector<TrajectorySample>& flown) {
  double len = 0.0;
  for (std::size_t i = 1; i < flown.size(); ++i)
    len += (flown[i].pose.position_m - flown[i - 1].pose.position_m).norm();
  return len;
}

// One paragraph for the roadmap, one for the flight (each word-wrapped on its own).
std::vector<std::string> statsParagraphs(const PlannerData& d,
                                         const std::vector<TrajectorySample>& flown,
                                         const RoadmapRenderOptions& o, double max_gain) {
  std::string s = std::to_string(d.nodes.size()) + " nodes, " + std::to_string(d.edges.size()) +
                  " edges, " + std::to_string(d.candidates.size()) + " goal candidates";
  if (o.max_gain)
    s += ", gain colours up to " + formatGain(max_gain);
  else if (!d.nodes.empty())
    s += ", max gain " + formatGain(max_gain);
  std::vector<std::string> out{s};
  if (!flown.empty())
    out.push_back("flown " + formatNumber(flownLength_m(flown), 1) + " m in " +
                  formatNumber(flown.back().time_s - flown.front().time_s, 1) + " s");
  return out;
}

void checkIndices(const PlannerData& d) {
  const std::size_t n = d.nodes.size();
  for (std::size_t i = 0; i < d.edges.size(); ++i) {
    if (d.edges[i].first >= n || d.edges[i].second >= n)
      throw std::out_of_range("renderRoadmap: edge " + std::to_string(i) +
                              " refers to a node >= " + std::to_string(n));
  }
  for (std::size_t i = 0; i < d.candidates.size(); ++i) {
    if (d.candidates[i] >= n)
      throw std::out_of_range("renderRoadmap: candidate " + std::to_string(i) +
                              " refers to a node >= " + std::to_string(n));
  }
}

Layout computeLayout(const OccupancyMap& map, const PlannerData& data,
                     const std::vector<TrajectorySample>& flown, const RoadmapRenderOptions& o) {
  o.validate();
  checkIndices(data);
  Layout L;
  const Aabb grid = map.gridBox();
  const Vec3 size = grid.size();
  const auto map_w = static_cast<long long>(std::ceil(size.x() * o.pixels_per_m - 1e-9));
  const auto map_h = static_cast<long long>(std::ceil(size.y() * o.pixels_per_m - 1e-9));
  if (map_w * map_h > o.max_pixels)
    throw ConfigError("pixels_per_m", "the picture would have " + std::to_string(map_w) + " x " +
                                          std::to_string(map_h) + " map pixels, more than " +
                                          std::to_string(o.max_pixels) + "; use a smaller scale");
  L.map.resolution_m = 1.0 / o.pixels_per_m;
  L.map.x_min_m = grid.min.x();
  L.map.y_max_m = grid.max.y();
  L.map.map_width_px = static_cast<int>(std::max(map_w, 1LL));
  L.map.map_height_px = static_cast<int>(std::max(map_h, 1LL));

  // Voxel layers whose centres lie in the height band.
  const double res = map.resolution();
  const double floor_z = map.bounds().min.z();
  const double lo = o.min_z_m.value_or(floor_z + kDefaultFloorSkip_m);
  const double hi = o.max_z_m.value_or(std::min(floor_z + kDefaultBandTop_m, grid.max.z()));
  const VoxelBlockRange& R = map.range();
  L.kz_lo = std::max(R.min.z(), static_cast<int>(std::ceil(lo / res - 0.5 - 1e-9)));
  L.kz_hi =
      std::min(R.min.z() + R.dims.z() - 1, static_cast<int>(std::floor(hi / res - 0.5 + 1e-9)));
  L.z_lo_m = (L.kz_lo + 0.5) * res;
  L.z_hi_m = (L.kz_hi + 0.5) * res;

  double g_max = 0.0;
  for (const PlannerData::Node& n : data.nodes)
    if (std::isfinite(n.gain)) g_max = std::max(g_max, n.gain);
  L.max_gain = o.max_gain.value_or(g_max > 0.0 ? g_max : 1.0);

  if (!o.show_legend) {
    L.map.image_width_px = L.map.map_width_px;
    L.map.image_height_px = L.map.map_height_px;
    return L;
  }

  const int s =
      o.text_scale > 0 ? o.text_scale : std::clamp(static_cast<int>(map_w / 450) + 1, 1, 3);
  L.scale = s;
  L.pad = 6 * s;
  L.title = o.title.empty() ? "roadmap" : o.title;
  const int title_s = s + 1;
  const int row1_w = static_cast<int>(0.22 * L.map.map_width_px) + 40 * s +
                     Image::textSize("occupiedgain", s).x() + 2 * (kColorBarWidth * s + 23 * s);
  const int image_w =
      std::max({L.map.map_width_px + 2 * L.pad, row1_w + 2 * L.pad,
                Image::textSize(L.title, title_s).x() + 2 * L.pad, 330 * s + 2 * L.pad});
  L.title_y = L.pad;
  int y = L.title_y + kFontCellHeightPx * title_s + L.pad / 2;
  L.stats_y = y;
  for (const std::string& p : statsParagraphs(data, flown, o, L.max_gain))
    for (std::string& line : wrapText(p, (image_w - 2 * L.pad) / (kFontCellWidthPx * s)))
      L.stats_lines.push_back(std::move(line));
  y += kFontCellHeightPx * s * static_cast<int>(L.stats_lines.size()) + L.pad;
  L.map.offset_x_px = (image_w - L.map.map_width_px) / 2;
  L.map.offset_y_px = y;
  y += L.map.map_height_px + L.pad;
  L.footer_y = y;
  y += 22 * s;  // row 1: scale bar and colour bars

  L.entries.push_back({EntryKind::kFree, "known free"});
  L.entries.push_back({EntryKind::kUnknown, "unknown"});
  if (o.show_edges) L.entries.push_back({EntryKind::kEdge, "roadmap edge"});
  if (o.show_nodes) {
    L.entries.push_back({EntryKind::kNodes, "node (colour: gain, grey: 0)"});
    L.entries.push_back({EntryKind::kCandidate, "goal candidate"});
  }
  if (o.show_flown) {
    L.entries.push_back({EntryKind::kFlown, "flown path"});
    L.entries.push_back({EntryKind::kStart, "start"});
    L.entries.push_back({EntryKind::kEnd, "end"});
  }
  if (o.show_last_path) L.entries.push_back({EntryKind::kLast, "last planned path"});
  y = render_detail::flowLegend(L.entries, image_w, L.pad, s, y);
  L.map.image_width_px = image_w;
  L.map.image_height_px = y;
  return L;
}

// One colour per voxel column of the map (x fastest), summarised over the band.
std::vector<Rgb> columnColors(const OccupancyMap& map, const Layout& L,
                              const RoadmapRenderOptions& o) {
  const VoxelBlockRange& R = map.range();
  const std::uint8_t* state = map.stateData();
  const double span = std::max(L.z_hi_m - L.z_lo_m, 1e-9);
  std::vector<Rgb> out(static_cast<std::size_t>(R.dims.x()) * R.dims.y(), o.unknown_color);
  for (int ly = 0; ly < R.dims.y(); ++ly) {
    for (int lx = 0; lx < R.dims.x(); ++lx) {
      bool any_free = false;
      int top = -1;
      for (int kz = L.kz_lo; kz <= L.kz_hi; ++kz) {
        const VoxelIndex v(R.min.x() + lx, R.min.y() + ly, kz);
        const auto st = static_cast<VoxelState>(state[R.linear(v)]);
        if (st == VoxelState::kOccupied) top = kz;
        if (st == VoxelState::kFree) any_free = true;
      }
      Rgb& c = out[static_cast<std::size_t>(ly) * R.dims.x() + lx];
      if (top >= 0)
        c = roadmapOccupiedColor(((top + 0.5) * map.resolution() - L.z_lo_m) / span, o);
      else if (any_free)
        c = o.free_color;
    }
  }
  return out;
}

void drawBackground(const OccupancyMap& map, const Layout& L, const RoadmapRenderOptions& o,
                    Image* img) {
  const WorldPixelMap& m = L.map;
  const VoxelBlockRange& R = map.range();
  const std::vector<Rgb> cols = L.kz_hi >= L.kz_lo ? columnColors(map, L, o) : std::vector<Rgb>{};
  const VoxelLattice& lat = map.lattice();
  const double z_mid = 0.5 * (map.gridBox().min.z() + map.gridBox().max.z());
  for (int j = 0; j < m.map_height_px; ++j) {
    for (int i = 0; i < m.map_width_px; ++i) {
      const int px = m.offset_x_px + i;
      const int py = m.offset_y_px + j;
      const VoxelIndex v = lat.indexOf(m.pixelCenterToWorld(px, py, z_mid));
      const int lx = v.x() - R.min.x();
      const int ly = v.y() - R.min.y();
      Rgb c = o.unknown_color;
      if (!cols.empty() && lx >= 0 && ly >= 0 && lx < R.dims.x() && ly < R.dims.y())
        c = cols[static_cast<std::size_t>(ly) * R.dims.x() + lx];
      img->setPixel(px, py, c);
    }
  }
}

void drawNodeDot(Image* img, double x, double y, double r, Rgb c) {
  img->fillCircle(x, y, r + 1.0, kOutlineColor);
  img->fillCircle(x, y, r, c);
}

// Markers get a dark outline but no white halo: a halo would cut the path where it leaves them.
void drawStartMarker(Image* img, double x, double y, double r, Rgb c) {
  img->fillCircle(x, y, r, kOutlineColor);
  img->fillCircle(x, y, r - 1.5, c);
}

void drawEndMarker(Image* img, double x, double y, double r, Rgb c) {
  const auto fill = [&](double h, Rgb col) {
    img->fillPolygon({{x - h, y - h}, {x + h, y - h}, {x + h, y + h}, {x - h, y + h}}, col);
  };
  fill(r, kOutlineColor);
  fill(r - 1.5, c);
}

double markerRadius(const RoadmapRenderOptions& o) { return std::max(5.0, 1.8 * o.path_width_px); }

void drawOverlays(const PlannerData& data, const std::vector<TrajectorySample>& flown,
                  const Layout& L, const RoadmapRenderOptions& o, Image* img) {
  const WorldPixelMap& m = L.map;
  std::vector<Eigen::Vector2d> node_px;
  node_px.reserve(data.nodes.size());
  for (const PlannerData::Node& n : data.nodes) node_px.push_back(m.toPixel(n.position_m));

  if (o.show_edges) {
    for (const auto& [a, b] : data.edges)
      img->drawLine(node_px[a].x(), node_px[a].y(), node_px[b].x(), node_px[b].y(), o.edge_color,
                    o.edge_width_px);
  }
  if (o.show_nodes) {
    // Low gains first, so the nodes worth flying to stay on top where dots overlap.
    std::vector<std::size_t> order(data.nodes.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const auto key = [&](std::size_t i) {
      const double g = data.nodes[i].gain;
      return std::isfinite(g) ? g : -1.0;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    for (const std::size_t i : order)
      drawNodeDot(img, node_px[i].x(), node_px[i].y(), o.node_radius_px,
                  roadmapGainColor(data.nodes[i].gain, L.max_gain, o));
    for (const std::size_t i : data.candidates)
      img->drawCircle(node_px[i].x(), node_px[i].y(), o.node_radius_px + 3.0, o.candidate_color,
                      1.5);
  }
  if (o.show_flown && !flown.empty()) {
    std::vector<Eigen::Vector2d> line;
    line.reserve(flown.size());
    for (const TrajectorySample& s : flown) line.push_back(m.toPixel(s.pose.position_m));
    img->drawPolyline(line, colors::kWhite, o.path_width_px + 2.0);
    img->drawPolyline(line, o.flown_color, o.path_width_px);
    const double r = markerRadius(o);
    drawStartMarker(img, line.front().x(), line.front().y(), r, o.flown_color);
    drawEndMarker(img, line.back().x(), line.back().y(), r - 0.5, o.flown_color);
  }
  if (o.show_last_path && data.last_path.size() >= 1) {
    std::vector<Eigen::Vector2d> line;
    for (const Pose& p : data.last_path) line.push_back(m.toPixel(p.position_m));
    img->drawPolyline(line, kOutlineColor, o.last_path_width_px + 2.0);
    img->drawPolyline(line, o.last_path_color, o.last_path_width_px);
    for (const Eigen::Vector2d& p : line)
      drawNodeDot(img, p.x(), p.y(), 0.5 * o.last_path_width_px + 1.0, o.last_path_color);
  }
}

void drawFooter(const Layout& L, const RoadmapRenderOptions& o, Image* img) {
  const int s = L.scale;
  const WorldPixelMap& m = L.map;
  const int y = L.footer_y;
  int x = L.pad;
  x += drawScaleBar(img, x, y, m.resolution_m, 0.22 * m.map_width_px * m.resolution_m, s) + 16 * s;
  const int bar_y = y + kScaleBarOffsetPx * s;
  // Axes: +x to the right, +y up.
  img->drawArrow(x, bar_y + 3 * s, x + 14 * s, bar_y + 3 * s, colors::kBlack, s, 5 * s);
  img->drawArrow(x, bar_y + 3 * s, x, bar_y + 3 * s - 16 * s, colors::kBlack, s, 5 * s);
  img->drawText(x + 16 * s, bar_y - s, "x", colors::kBlack, s);
  img->drawText(x + 2 * s, bar_y - 14 * s, "y", colors::kBlack, s);
  x += 30 * s;
  // Each colour bar: its name level with the bar, the values at its ends above it.
  const int bar_w = kColorBarWidth * s;
  const auto colorBar = [&](const std::string& name, const std::string& lo, const std::string& hi,
                            const auto& color_at) {
    img->drawText(x, bar_y - s, name, colors::kBlack, s);
    x += Image::textSize(name, s).x() + 4 * s;
    img->drawText(x, y, lo, colors::kBlack, s);
    img->drawText(x + bar_w - Image::textSize(hi, s).x(), y, hi, colors::kBlack, s);
    drawColorBar(img, x, bar_y - s, x + bar_w, bar_y + 4 * s, color_at);
    x += bar_w + 16 * s;
  };
  colorBar("occupied", formatNumber(L.z_lo_m, 1), formatNumber(L.z_hi_m, 1) + " m",
           [&](double t) { return roadmapOccupiedColor(t, o); });
  if (o.show_nodes)
    colorBar("gain", "0", formatGain(L.max_gain),
             [&](double t) { return t <= 0.0 ? o.zero_gain_color : roadmapGainColor(t, 1.0, o); });

  for (const LegendEntry& e : L.entries) {
    const int sx = e.x;
    const int sy = e.y + s;
    const int sw = swatchWidth(s);
    const int sh = 7 * s;
    const double cy = sy + 0.5 * sh;
    switch (e.kind) {
      case EntryKind::kFree:
        img->fillRect(sx, sy, sx + sw, sy + sh, o.free_color);
        img->drawRect(sx, sy, sx + sw, sy + sh, kFrameColor);
        break;
      case EntryKind::kUnknown:
        img->fillRect(sx, sy, sx + sw, sy + sh, o.unknown_color);
        break;
      case EntryKind::kEdge:
        img->drawLine(sx, cy, sx + sw, cy, o.edge_color, std::max(1.0, o.edge_width_px * s));
        break;
      case EntryKind::kNodes: {
        const double r = std::min(o.node_radius_px, 2.0 * s);
        drawNodeDot(img, sx + 0.15 * sw, cy, r, o.zero_gain_color);
        drawNodeDot(img, sx + 0.5 * sw, cy, r, roadmapGainColor(0.5, 1.0, o));
        drawNodeDot(img, sx + 0.85 * sw, cy, r, roadmapGainColor(1.0, 1.0, o));
        break;
      }
      case EntryKind::kCandidate: {
        const double r = std::min(o.node_radius_px, 2.0 * s);
        drawNodeDot(img, sx + 0.5 * sw, cy, r, roadmapGainColor(1.0, 1.0, o));
        img->drawCircle(sx + 0.5 * sw, cy, r + 3.0, o.candidate_color, 1.5);
        break;
      }
      case EntryKind::kFlown:
        img->drawLine(sx, cy, sx + sw, cy, o.flown_color, o.path_width_px);
        break;
      case EntryKind::kStart:
        drawStartMarker(img, sx + 0.5 * sw, cy, std::min(markerRadius(o), 4.0 * s), o.flown_color);
        break;
      case EntryKind::kEnd:
        drawEndMarker(img, sx + 0.5 * sw, cy, std::min(markerRadius(o), 4.0 * s) - 0.5,
                      o.flown_color);
        break;
      case EntryKind::kLast:
        img->drawLine(sx, cy, sx + sw, cy, kOutlineColor, o.last_path_width_px + 2.0);
        img->drawLine(sx, cy, sx + sw, cy, o.last_path_color, o.last_path_width_px);
        break;
    }
    img->drawText(sx + sw + 4 * s, e.y + s, e.text, colors::kBlack, s);
  }
}

bool insideMap(const WorldPixelMap& m, int px, int py) {
  return px >= m.offset_x_px && py >= m.offset_y_px && px < m.offset_x_px + m.map_width_px &&
         py < m.offset_y_px + m.map_height_px;
}

}  // namespace

void RoadmapRenderOptions::validate() const {
  requirePositive(pixels_per_m, "pixels_per_m");
  if (min_z_m) requireFinite(*min_z_m, "min_z_m");
  if (max_z_m) requireFinite(*max_z_m, "max_z_m");
  if (min_z_m && max_z_m && !(*min_z_m < *max_z_m))
    throw ConfigError("min_z_m", "expected min_z_m < max_z_m, got " + formatNumber(*min_z_m, 3) +
                                     " and " + formatNumber(*max_z_m, 3));
  if (max_gain) requirePositive(*max_gain, "max_gain");
  requirePositive(node_radius_px, "node_radius_px");
  requirePositive(edge_width_px, "edge_width_px");
  requirePositive(path_width_px, "path_width_px");
  requirePositive(last_path_width_px, "last_path_width_px");
  if (text_scale < 0 || text_scale > 8)
    throw ConfigError("text_scale",
                      "expected 0 (automatic) to 8, got " + std::to_string(text_scale));
  if (max_pixels <= 0) throw ConfigError("max_pixels", "expected a positive pixel count");
}

Rgb roadmapGainColor(double gain, double max_gain, const RoadmapRenderOptions& options) {
  if (!(gain > 0.0) || !(max_gain > 0.0)) return options.zero_gain_color;
  // The dark bottom of viridis is left out: it would read as occupied space.
  return viridis(0.2 + 0.8 * std::min(gain / max_gain, 1.0));
}

Rgb roadmapOccupiedColor(double t, const RoadmapRenderOptions& options) {
  return mixColor(options.occupied_low_color, options.occupied_high_color,
                  std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0));
}

WorldPixelMap roadmapPixelMap(const OccupancyMap& map, const PlannerData& data,
                              const std::vector<TrajectorySample>& flown,
                              const RoadmapRenderOptions& options) {
  return computeLayout(map, data, flown, options).map;
}

Image renderRoadmap(const OccupancyMap& map, const PlannerData& data,
                    const std::vector<TrajectorySample>& flown,
                    const RoadmapRenderOptions& options) {
  const Layout L = computeLayout(map, data, flown, options);
  Image img(L.map.image_width_px, L.map.image_height_px, colors::kWhite);
  drawBackground(map, L, options, &img);
  drawOverlays(data, flown, L, options, &img);
  if (options.show_legend) {
    const WorldPixelMap& m = L.map;
    // Clear whatever the overlays drew outside the map area, then frame it.
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x)
        if (!insideMap(m, x, y)) img.setPixel(x, y, colors::kWhite);
    img.drawRect(m.offset_x_px - 1, m.offset_y_px - 1, m.offset_x_px + m.map_width_px,
                 m.offset_y_px + m.map_height_px, colors::kGray);
    const int s = L.scale;
    img.drawText(L.pad, L.title_y, L.title, colors::kBlack, s + 1);
    for (std::size_t i = 0; i < L.stats_lines.size(); ++i)
      img.drawText(L.pad, L.stats_y + static_cast<int>(i) * kFontCellHeightPx * s, L.stats_lines[i],
                   colors::kDarkGray, s);
    drawFooter(L, options, &img);
  }
  return img;
}

}  // namespace dep
