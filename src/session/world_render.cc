#include "dep/session/world_render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "dep/core/config_error.h"
#include "legend_rows.h"

namespace dep {
namespace {

constexpr Rgb kFloorColor{250, 250, 246};
constexpr Rgb kCutColor{40, 34, 56};
constexpr double kCutMarker = std::numeric_limits<double>::infinity();  // height of a cut column
constexpr Rgb kNoSurfaceColor{205, 205, 215};
constexpr Rgb kHatchColor{185, 185, 198};
constexpr Rgb kSliceOccupied{35, 35, 40};
constexpr Rgb kSliceFree{252, 252, 252};
constexpr Rgb kBoundsColor{210, 30, 140};
constexpr Rgb kStartColor{230, 30, 30};
constexpr Rgb kReachableTint{0, 190, 90};
constexpr double kReachableAlpha = 0.22;
constexpr double kSweptAlpha = 0.30;
constexpr int kSliceTilePx = 16;
constexpr double kDefaultCutAboveFloor_m = 2.0;
constexpr double kCutSlab_m = 2e-3;  // thickness of the slab whose geometry a height map cuts

using render_detail::formatNumber;
using render_detail::swatchWidth;

// Whole metres without decimals, anything else with one.
std::string formatLength(double v) {
  return formatNumber(v, std::abs(v - std::round(v)) < 0.05 ? 0 : 1);
}

std::string modeName(WalkerPathMode m) {
  return m == WalkerPathMode::kLoop ? "loop" : "back and forth";
}

// Categorical colours without the palette's red (the start marker) and grey (geometry).
Rgb walkerColor(int i) {
  static constexpr int kPick[8] = {0, 1, 2, 4, 6, 9, 5, 8};
  return categoricalColor(kPick[i % 8]);
}

// Colour for a surface at normalised height t in [0, 1]: low objects light, tall ones dark.
Rgb heightColor(double t) { return viridis(1.0 - 0.92 * std::clamp(t, 0.0, 1.0)); }

enum class EntryKind { kBounds, kStart, kWalker, kReachable, kOccupied, kCut };

struct LegendEntry {
  EntryKind kind;
  std::string text;
  Rgb color;
  int x = 0;  // placed position in the picture
  int y = 0;
};

struct Layout {
  WorldPixelMap map;
  int scale = 1;    // legend text scale
  int pad = 0;      // spacing unit [px]
  int title_y = 0;  // top of the title text
  int description_y = -1;
  std::vector<std::string> description_lines;  // word-wrapped to the picture width
  int footer_y = 0;                            // top of the footer band
  std::vector<LegendEntry> entries;
  std::string title;
  double cut_z = 0.0;
  double slice_z = 0.0;
};

Layout computeLayout(const Scenario& sc, const WorldRenderOptions& o) {
  o.validate();
  if (sc.bounds.empty()) throw ConfigError("bounds", "the scenario's bounds are empty");
  Layout L;
  const Vec3 size = sc.bounds.size();
  const double w_m = size.x() + 2.0 * o.margin_m;
  const double h_m = size.y() + 2.0 * o.margin_m;
  const auto map_w = static_cast<long long>(std::ceil(w_m / o.resolution_m - 1e-9));
  const auto map_h = static_cast<long long>(std::ceil(h_m / o.resolution_m - 1e-9));
  if (map_w * map_h > o.max_pixels)
    throw ConfigError("resolution_m", "the picture would have " + std::to_string(map_w) + " x " +
                                          std::to_string(map_h) + " map pixels, more than " +
                                          std::to_string(o.max_pixels) +
                                          "; use a coarser resolution");
  L.map.resolution_m = o.resolution_m;
  L.map.x_min_m = sc.bounds.min.x() - o.margin_m;
  L.map.y_max_m = sc.bounds.max.y() + o.margin_m;
  L.map.map_width_px = static_cast<int>(map_w);
  L.map.map_height_px = static_cast<int>(map_h);
  L.cut_z = o.cut_z_m.value_or(
      std::min(sc.bounds.min.z() + kDefaultCutAboveFloor_m, sc.bounds.max.z() - 0.01));
  L.slice_z = o.slice_z_m.value_or(sc.start.position_m.z());

  if (!o.show_legend) {
    L.map.image_width_px = L.map.map_width_px;
    L.map.image_height_px = L.map.map_height_px;
    return L;
  }

  const int s =
      o.text_scale > 0 ? o.text_scale : std::clamp(static_cast<int>(map_w / 450) + 1, 1, 3);
  L.scale = s;
  L.pad = 6 * s;
  L.title = o.title;
  if (L.title.empty())
    L.title = sc.name + "  " + formatLength(size.x()) + " x " + formatLength(size.y()) + " x " +
              formatLength(size.z()) + " m";

  const int title_s = s + 1;
  const int min_width = std::max(Image::textSize(L.title, title_s).x(), 330 * s) + 2 * L.pad;
  const int image_w = std::max(L.map.map_width_px + 2 * L.pad, min_width);
  L.title_y = L.pad;
  int y = L.title_y + kFontCellHeightPx * title_s;
  if (!sc.description.empty()) {
    L.description_lines = wrapText(sc.description, (image_w - 2 * L.pad) / (kFontCellWidthPx * s));
    y += L.pad / 2;
    L.description_y = y;
    y += kFontCellHeightPx * s * static_cast<int>(L.description_lines.size());
  }
  y += L.pad;
  L.map.offset_x_px = (image_w - L.map.map_width_px) / 2;
  L.map.offset_y_px = y;
  y += L.map.map_height_px + L.pad;
  L.footer_y = y;
  // Row 1: scale bar, colour bar, axes (drawn in renderWorldTopDown).
  y += 22 * s;

  if (o.show_bounds) L.entries.push_back({EntryKind::kBounds, "bounds", kBoundsColor});
  if (o.show_start) {
    const Vec3& p = sc.start.position_m;
    L.entries.push_back({EntryKind::kStart,
                         "start (" + formatNumber(p.x(), 1) + ", " + formatNumber(p.y(), 1) + ", " +
                             formatNumber(p.z(), 1) + ") yaw " +
                             formatNumber(sc.start.yaw_rad * 180.0 / std::numbers::pi, 0),
                         kStartColor});
  }
  if (o.mode == WorldRenderMode::kHeightMap)
    L.entries.push_back(
        {EntryKind::kCut, "solid at the cut height " + formatNumber(L.cut_z, 2) + " m", kCutColor});
  if (o.mode == WorldRenderMode::kOccupancySlice)
    L.entries.push_back({EntryKind::kOccupied, "occupied at z " + formatNumber(L.slice_z, 2) + " m",
                         kSliceOccupied});
  if (o.observable != nullptr)
    L.entries.push_back({EntryKind::kReachable, "reachable (coverage set)", kReachableTint});
  if (o.show_walkers) {
    int i = 0;
    for (const WalkerSpec& w : sc.world.walkers) {
      L.entries.push_back({EntryKind::kWalker,
                           w.name + " " + formatNumber(w.speed_mps, 1) + " m/s " + modeName(w.mode),
                           walkerColor(i)});
      ++i;
    }
  }
  y = render_detail::flowLegend(L.entries, image_w, L.pad, s, y);
  L.map.image_width_px = image_w;
  L.map.image_height_px = y;
  return L;
}

bool insideMap(const WorldPixelMap& m, int px, int py) {
  return px >= m.offset_x_px && py >= m.offset_y_px && px < m.offset_x_px + m.map_width_px &&
         py < m.offset_y_px + m.map_height_px;
}

constexpr double kSurfaceTol_m = 5e-4;

// Does the segment from `o` along unit `d` for length `len` cross triangle (a, b, c)? Double
// precision Moller-Trumbore; a segment in the triangle's plane does not cross it.
bool segmentCrossesTriangle(const Vec3& o, const Vec3& d, double len, const Vec3& a, const Vec3& b,
                            const Vec3& c) {
  const Vec3 e1 = b - a;
  const Vec3 e2 = c - a;
  const Vec3 pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) <= 1e-12 * e1.norm() * e2.norm()) return false;
  const Vec3 tv = o - a;
  const double u = tv.dot(pv) / det;
  const Vec3 qv = tv.cross(e1);
  const double v = d.dot(qv) / det;
  const double t = e2.dot(qv) / det;
  constexpr double kEps = 1e-9;
  return u >= -kEps && v >= -kEps && u + v <= 1.0 + kEps && t >= 0.0 && t <= len;
}

// Signed change of the number of solids containing a ray along unit `dir` as it passes the
// surface point `hit`: +1 per triangle crossed there whose outward side (counter-clockwise
// winding, as every primitive and well-formed mesh has) faces against the ray (entering), -1 per
// triangle facing along it (leaving). Coincident faces of different solids (two walls ending at
// the same plane) each count. A ray through an edge shared by two triangles counts twice; the
// caller detects the imbalance and retries along another line. Crossings are looked for from
// `back_m` before `hit` to 2 * kSurfaceTol_m after it.
int solidCountChange(const RayScene& scene, const Vec3& hit, const Vec3& dir,
                     double back_m = 2.0 * kSurfaceTol_m) {
  const TriangleMesh& mesh = scene.staticMesh();
  const Vec3 from = hit - back_m * dir;
  int change = 0;
  for (const std::uint32_t k :
       scene.staticTrianglesNear(Aabb::fromCenterSize(hit, Vec3::Constant(4 * kSurfaceTol_m)))) {
    const auto t = mesh.triangle(k);
    if (!segmentCrossesTriangle(from, dir, back_m + 2.0 * kSurfaceTol_m, t[0], t[1], t[2]))
      continue;
    change += (t[1] - t[0]).cross(t[2] - t[0]).dot(dir) < 0.0 ? 1 : -1;
  }
  return change;
}

// For one horizontal line y = const, z = const: the x intervals inside at least one solid, found by
// walking every surface crossing of a ray along +x from beyond the mesh. Returns false when the
// crossings do not balance (open or inconsistently wound geometry), so the caller can fall back.
bool solidIntervalsAlongX(const RayScene& scene, double y, double z,
                          std::vector<std::pair<double, double>>* intervals) {
  intervals->clear();
  const Aabb mb = scene.staticMesh().bounds();
  if (mb.empty() || z < mb.min.z() || z > mb.max.z() || y < mb.min.y() || y > mb.max.y())
    return true;
  const Vec3 dir(1.0, 0.0, 0.0);
  const Vec3 origin(mb.min.x() - 1.0, y, z);
  const double t_end = mb.max.x() + 1.0 - origin.x();
  double t0 = 0.0;
  int inside = 0;
  double enter_x = 0.0;
  for (int guard = 0; guard < 100000 && t0 < t_end; ++guard) {
    const auto hit = scene.raycastStatic(origin + t0 * dir, dir, t_end - t0);
    if (!hit) break;
    const double t = t0 + *hit;
    // The window starts no earlier than this ray, so no crossing is counted twice.
    const int change =
        solidCountChange(scene, origin + t * dir, dir, std::min(2.0 * kSurfaceTol_m, *hit));
    const int before = inside;
    inside += change;
    if (inside < 0) return false;
    if (before == 0 && inside > 0) enter_x = origin.x() + t;
    if (before > 0 && inside == 0) intervals->emplace_back(enter_x, origin.x() + t);
    t0 = t + 2.0 * kSurfaceTol_m;
  }
  return inside == 0;
}

// Per map pixel at height z: 1 inside a solid, 0 not, -1 unknown (its row is inconsistent).
std::vector<std::int8_t> solidMask(const RayScene& scene, const WorldPixelMap& m, double z) {
  std::vector<std::int8_t> mask(static_cast<std::size_t>(m.map_width_px) * m.map_height_px, 0);
  std::vector<std::pair<double, double>> iv;
  for (int j = 0; j < m.map_height_px; ++j) {
    const double y = m.pixelCenterToWorld(0, m.offset_y_px + j, z).y();
    std::int8_t* row = mask.data() + static_cast<std::size_t>(j) * m.map_width_px;
    // A ray through a vertex or edge can miscount; another line through the same pixel row
    // almost surely does not.
    bool balanced = false;
    for (const double dy : {0.0, 0.17, -0.29, 0.37, -0.41}) {
      balanced = solidIntervalsAlongX(scene, y + dy * m.resolution_m, z, &iv);
      if (balanced) break;
    }
    if (!balanced) {
      std::fill(row, row + m.map_width_px, std::int8_t{-1});
      continue;
    }
    for (const auto& [x0, x1] : iv) {
      // Pixels whose centres lie in [x0, x1].
      const int i0 =
          std::max(0, static_cast<int>(std::ceil((x0 - m.x_min_m) / m.resolution_m - 0.5)));
      const int i1 =
          std::min(m.map_width_px - 1,
                   static_cast<int>(std::floor((x1 - m.x_min_m) / m.resolution_m - 0.5)));
      for (int i = i0; i <= i1; ++i) row[i] = 1;
    }
  }
  return mask;
}

// Fallback for rows whose crossings do not balance: true if the first surface below `p` is left
// (its outward side faces down), i.e. p is inside the solid it belongs to.
bool firstSurfaceBelowIsExit(const RayScene& scene, const Vec3& p, double t_max) {
  const Vec3 down(0.0, 0.0, -1.0);
  const auto t = scene.raycastStatic(p, down, t_max);
  return t && solidCountChange(scene, p + *t * down, down) < 0;
}

// Per map pixel: 1 if the horizontal slab [z - thickness/2, z + thickness/2] over the pixel holds
// static geometry: a surface crossing it (exact box test) or the inside of a solid.
std::vector<std::uint8_t> occupiedAt(const Scenario& sc, const RayScene& scene,
                                     const WorldPixelMap& m, double z, double thickness_m) {
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(m.map_width_px) * m.map_height_px, 0);
  const double t_max = z - (sc.bounds.min.z() - 1.0);
  const std::vector<std::int8_t> solid = solidMask(scene, m, z);
  const TriangleMesh& mesh = scene.staticMesh();
  const double r = m.resolution_m;
  const double z0 = z - 0.5 * thickness_m;
  const double z1 = z + 0.5 * thickness_m;
  const auto pixelBox = [&](int i0, int j0, int i1, int j1) {
    // Map pixels [i0, i1) x [j0, j1); row j grows southwards.
    return Aabb(Vec3(m.x_min_m + i0 * r, m.y_max_m - j1 * r, z0),
                Vec3(m.x_min_m + i1 * r, m.y_max_m - j0 * r, z1));
  };
  for (int tj = 0; tj < m.map_height_px; tj += kSliceTilePx) {
    for (int ti = 0; ti < m.map_width_px; ti += kSliceTilePx) {
      const int ti1 = std::min(ti + kSliceTilePx, m.map_width_px);
      const int tj1 = std::min(tj + kSliceTilePx, m.map_height_px);
      const std::vector<std::uint32_t> cand = scene.staticTrianglesNear(pixelBox(ti, tj, ti1, tj1));
      for (int j = tj; j < tj1; ++j) {
        for (int i = ti; i < ti1; ++i) {
          const std::size_t k = static_cast<std::size_t>(j) * m.map_width_px + i;
          bool hit = false;
          if (!cand.empty()) {
            // Shrunk a little in x and y so a face lying on a pixel border marks one side only.
            Aabb box = pixelBox(i, j, i + 1, j + 1);
            box.min.head<2>().array() += 1e-4 * r;
            box.max.head<2>().array() -= 1e-4 * r;
            for (const std::uint32_t t : cand) {
              const auto tri = mesh.triangle(t);
              if (triangleIntersectsBox(tri[0], tri[1], tri[2], box)) {
                hit = true;
                break;
              }
            }
          }
          // Inside a solid: a thick wall's core, which no surface crosses.
          if (!hit && solid[k] != 0)
            hit = solid[k] == 1 ||
                  firstSurfaceBelowIsExit(
                      scene, m.pixelCenterToWorld(m.offset_x_px + i, m.offset_y_px + j, z), t_max);
          occ[k] = hit ? 1 : 0;
        }
      }
    }
  }
  return occ;
}

void renderHeightMap(const Scenario& sc, const RayScene& scene, const Layout& L, Image* img) {
  const WorldPixelMap& m = L.map;
  const int w = m.map_width_px;
  const int h = m.map_height_px;
  const double z_low = sc.bounds.min.z() - 1.0;
  const double t_max = L.cut_z - z_low;
  const Vec3 down(0.0, 0.0, -1.0);
  std::vector<double> height(static_cast<std::size_t>(w) * h,
                             std::numeric_limits<double>::quiet_NaN());
  // Columns where the cut goes through geometry (a wall's inside, or a surface such as a
  // single-sided wall of a mesh) are drawn as cut.
  const std::vector<std::uint8_t> cut = occupiedAt(sc, scene, m, L.cut_z, kCutSlab_m);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * w + i;
      if (cut[k]) {
        height[k] = kCutMarker;
        continue;
      }
      const Vec3 o = m.pixelCenterToWorld(m.offset_x_px + i, m.offset_y_px + j, L.cut_z);
      if (const auto t = scene.raycastStatic(o, down, t_max)) height[k] = L.cut_z - *t;
    }
  }
  const double z0 = sc.bounds.min.z();
  const double span = std::max(L.cut_z - z0, 1e-6);
  const auto at = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= w || j >= h) return std::numeric_limits<double>::quiet_NaN();
    return height[static_cast<std::size_t>(j) * w + i];
  };
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double z = at(i, j);
      Rgb c;
      if (std::isnan(z)) {
        c = ((i + j) / 4) % 4 == 0 ? kHatchColor : kNoSurfaceColor;
      } else if (z == kCutMarker) {
        c = kCutColor;
      } else {
        const double t = (z - z0) / span;
        c = t < 0.02 ? kFloorColor : heightColor(t);
        // Outline: darken the upper side of every step higher than 15 cm, so object edges read.
        double drop = 0.0;
        for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const double zn = at(i + di, j + dj);
          if (!std::isnan(zn) && zn != kCutMarker) drop = std::max(drop, z - zn);
        }
        if (drop > 0.15) c = mixColor(c, colors::kBlack, 0.45);
      }
      img->setPixel(m.offset_x_px + i, m.offset_y_px + j, c);
    }
  }
}

void renderSlice(const Scenario& sc, const RayScene& scene, const Layout& L, double thickness_m,
                 Image* img) {
  const WorldPixelMap& m = L.map;
  const std::vector<std::uint8_t> occ = occupiedAt(sc, scene, m, L.slice_z, thickness_m);
  for (int j = 0; j < m.map_height_px; ++j)
    for (int i = 0; i < m.map_width_px; ++i)
      img->setPixel(
          m.offset_x_px + i, m.offset_y_px + j,
          occ[static_cast<std::size_t>(j) * m.map_width_px + i] ? kSliceOccupied : kSliceFree);
}

void tintReachable(const ObservableSet& O, const Layout& L, bool slice_only, Image* img) {
  const WorldPixelMap& m = L.map;
  const VoxelBlockRange& R = O.range;
  if (R.count() == 0) return;
  const int slice_k = O.lattice.indexOf(Vec3(0.0, 0.0, L.slice_z)).z();
  std::vector<std::uint8_t> column(static_cast<std::size_t>(R.dims.x()) * R.dims.y(), 0);
  for (const VoxelIndex& v : O.voxels) {
    if (slice_only && v.z() != slice_k) continue;
    const VoxelIndex l = v - R.min;
    column[static_cast<std::size_t>(l.y()) * R.dims.x() + l.x()] = 1;
  }
  for (int j = 0; j < m.map_height_px; ++j) {
    for (int i = 0; i < m.map_width_px; ++i) {
      const int px = m.offset_x_px + i;
      const int py = m.offset_y_px + j;
      const VoxelIndex v = O.lattice.indexOf(m.pixelCenterToWorld(px, py, 0.0));
      const int lx = v.x() - R.min.x();
      const int ly = v.y() - R.min.y();
      if (lx < 0 || ly < 0 || lx >= R.dims.x() || ly >= R.dims.y()) continue;
      if (column[static_cast<std::size_t>(ly) * R.dims.x() + lx] != 0)
        img->blendPixel(px, py, kReachableTint, kReachableAlpha);
    }
  }
}

// Convex hull (monotone chain), counter-clockwise.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Pixels inside the union of polygons, blended with colour c.
void blendPolygons(const std::vector<std::vector<Eigen::Vector2d>>& polys, Rgb c, double alpha,
                   Image* img) {
  Image mask(img->width(), img->height(), colors::kBlack);
  for (const auto& poly : polys) mask.fillPolygon(poly, colors::kWhite);
  for (int y = 0; y < img->height(); ++y)
    for (int x = 0; x < img->width(); ++x)
      if (mask.pixel(x, y).r != 0) img->blendPixel(x, y, c, alpha);
}

std::vector<Vec3> walkerRoute(const WalkerSpec& w) {
  std::vector<Vec3> route = w.waypoints_m;
  if (w.mode == WalkerPathMode::kLoop && route.size() > 2) route.push_back(route.front());
  return route;
}

void drawArrowHead(const Eigen::Vector2d& at, const Eigen::Vector2d& dir, double size, Rgb c,
                   Image* img) {
  const Eigen::Vector2d u = dir.normalized();
  const Eigen::Vector2d n(-u.y(), u.x());
  const Eigen::Vector2d tip = at + 0.5 * size * u;
  const Eigen::Vector2d base = at - 0.5 * size * u;
  img->fillPolygon({tip, base + 0.5 * size * n, base - 0.5 * size * n}, c);
}

void drawWalkers(const Scenario& sc, const Layout& L, Image* img) {
  const WorldPixelMap& m = L.map;
  const double px_per_m = 1.0 / m.resolution_m;
  const double line_w = std::max(2.0, 0.06 * px_per_m);
  const double head = std::max(9.0, 0.45 * px_per_m);
  int index = 0;
  for (const WalkerSpec& w : sc.world.walkers) {
    const Rgb c = walkerColor(index++);
    const std::vector<Vec3> route = walkerRoute(w);
    if (route.empty()) continue;
    const double hx = 0.5 * w.size_m.x();
    const double hy = 0.5 * w.size_m.y();
    const auto footprint = [&](const Vec3& p) {
      std::vector<Eigen::Vector2d> corners;
      for (const double sx : {-hx, hx})
        for (const double sy : {-hy, hy}) corners.push_back(m.toPixel(p + Vec3(sx, sy, 0.0)));
      return corners;
    };
    // Swept footprint: the axis-aligned body box slides along each straight segment.
    std::vector<std::vector<Eigen::Vector2d>> swept;
    for (std::size_t i = 0; i + 1 < route.size(); ++i) {
      std::vector<Eigen::Vector2d> pts = footprint(route[i]);
      const std::vector<Eigen::Vector2d> b = footprint(route[i + 1]);
      pts.insert(pts.end(), b.begin(), b.end());
      swept.push_back(convexHull(pts));
    }
    blendPolygons(swept, c, kSweptAlpha, img);
    std::vector<Eigen::Vector2d> line;
    for (const Vec3& p : route) line.push_back(m.toPixel(p));
    img->drawPolyline(line, colors::kWhite, line_w + 2.0);
    img->drawPolyline(line, c, line_w);
    for (std::size_t i = 0; i + 1 < route.size(); ++i) {
      const Eigen::Vector2d a = line[i];
      const Eigen::Vector2d b = line[i + 1];
      if ((b - a).norm() < 1e-9) continue;
      // A two-point loop is a back-and-forth walk: both directions are drawn.
      if (w.mode == WalkerPathMode::kLoop && w.waypoints_m.size() > 2) {
        drawArrowHead(0.5 * (a + b), b - a, head, c, img);
      } else {
        drawArrowHead(a + 0.62 * (b - a), b - a, head, c, img);
        drawArrowHead(a + 0.38 * (b - a), a - b, head, c, img);
      }
    }
    for (const Eigen::Vector2d& p : line) img->fillCircle(p.x(), p.y(), line_w, c);
    // The body at its first waypoint, where it starts.
    const std::vector<Eigen::Vector2d> body = convexHull(footprint(route.front()));
    img->fillPolygon(body, c);
    img->drawPolyline(body, colors::kBlack, 1.0, true);
    const Eigen::Vector2d label = m.toPixel(route.front() + Vec3(hx + 0.1, hy + 0.1, 0.0));
    const int s = L.scale;
    // A white halo keeps the name readable without hiding the paths under it.
    const int lx = static_cast<int>(label.x());
    const int ly = static_cast<int>(label.y());
    for (const auto& [dx, dy] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}})
      img->drawText(lx + dx, ly + dy, w.name, colors::kWhite, s);
    img->drawText(lx, ly, w.name, c, s);
  }
}

std::vector<Eigen::Vector2d> robotFootprint(const Scenario& sc, const WorldPixelMap& m,
                                            const Vec3& at) {
  const double hx = 0.5 * sc.robot.size_m.x();
  const double hy = 0.5 * sc.robot.size_m.y();
  const double cy = std::cos(sc.start.yaw_rad);
  const double sy = std::sin(sc.start.yaw_rad);
  std::vector<Eigen::Vector2d> pts;
  for (const auto& [bx, by] : {std::pair{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}})
    pts.push_back(m.toPixel(at + Vec3(cy * bx - sy * by, sy * bx + cy * by, 0.0)));
  return pts;
}

void drawStart(const Scenario& sc, const WorldPixelMap& m, Image* img) {
  const Vec3& p = sc.start.position_m;
  const double px_per_m = 1.0 / m.resolution_m;
  const Eigen::Vector2d c = m.toPixel(p);
  const double ring = std::max(0.6 * px_per_m, 8.0);
  img->drawCircle(c.x(), c.y(), ring, colors::kWhite, 4.0);
  img->drawCircle(c.x(), c.y(), ring, kStartColor, 2.0);
  const std::vector<Eigen::Vector2d> body = robotFootprint(sc, m, p);
  img->fillPolygon(body, kStartColor);
  img->drawPolyline(body, colors::kBlack, 1.0, true);
  const double len = std::max(1.0 * px_per_m, 14.0);
  const Eigen::Vector2d tip =
      c + len * Eigen::Vector2d(std::cos(sc.start.yaw_rad), -std::sin(sc.start.yaw_rad));
  img->drawArrow(c.x(), c.y(), tip.x(), tip.y(), colors::kWhite, 5.0, std::max(10.0, 0.3 * len));
  img->drawArrow(c.x(), c.y(), tip.x(), tip.y(), kStartColor, 2.5, std::max(8.0, 0.25 * len));
}

void drawBounds(const Scenario& sc, const Layout& L, Image* img) {
  const Eigen::Vector2d a = L.map.toPixel(sc.bounds.min);
  const Eigen::Vector2d b = L.map.toPixel(sc.bounds.max);
  const double t = std::max(1.5, 0.5 * L.scale + 1.0);
  img->drawPolyline({{a.x(), a.y()}, {b.x(), a.y()}, {b.x(), b.y()}, {a.x(), b.y()}}, kBoundsColor,
                    t, true);
}

void drawFooter(const Scenario& sc, const WorldRenderOptions& o, const Layout& L, Image* img) {
  const int s = L.scale;
  const WorldPixelMap& m = L.map;
  int x = L.pad;
  const int y = L.footer_y;
  x += drawScaleBar(img, x, y, m.resolution_m, 0.22 * m.map_width_px * m.resolution_m, s) + 16 * s;
  const int bar_y = y + kScaleBarOffsetPx * s;
  // Axes: +x to the right, +y up.
  const int ax = x;
  const int ay = bar_y + 3 * s;
  img->drawArrow(ax, ay, ax + 14 * s, ay, colors::kBlack, s, 5 * s);
  img->drawArrow(ax, ay, ax, ay - 16 * s, colors::kBlack, s, 5 * s);
  img->drawText(ax + 16 * s, ay - 4 * s, "x", colors::kBlack, s);
  img->drawText(ax + 2 * s, ay - 17 * s, "y", colors::kBlack, s);
  x += 30 * s;
  if (o.mode == WorldRenderMode::kHeightMap) {
    const double z0 = sc.bounds.min.z();
    const std::string lo = formatNumber(z0, 1);
    const std::string hi = formatNumber(L.cut_z, 1) + " m";
    img->drawText(x, y, "height " + lo, colors::kBlack, s);
    const int bar_w = 110 * s;
    for (int i = 0; i <= bar_w; ++i) {
      const double t = static_cast<double>(i) / bar_w;
      const Rgb c = t < 0.02 ? kFloorColor : heightColor(t);
      img->fillRect(x + i, bar_y - s, x + i, bar_y + 4 * s, c);
    }
    img->drawRect(x, bar_y - s, x + bar_w, bar_y + 4 * s, colors::kGray);
    img->drawText(x + bar_w - Image::textSize(hi, s).x(), y, hi, colors::kBlack, s);
  }
  for (const LegendEntry& e : L.entries) {
    const int sx = e.x;
    const int sy = e.y + s;
    const int sw = swatchWidth(s);
    const int sh = 7 * s;
    switch (e.kind) {
      case EntryKind::kBounds:
        img->drawRect(sx, sy, sx + sw, sy + sh, e.color, std::max(1, s));
        break;
      case EntryKind::kStart:
        img->fillRect(sx + sw / 4, sy, sx + 3 * sw / 4, sy + sh, e.color);
        img->drawRect(sx + sw / 4, sy, sx + 3 * sw / 4, sy + sh, colors::kBlack);
        break;
      case EntryKind::kWalker:
        img->fillRect(sx, sy, sx + sw, sy + sh, mixColor(colors::kWhite, e.color, kSweptAlpha));
        img->drawLine(sx, sy + 0.5 * sh, sx + sw, sy + 0.5 * sh, e.color, 2.0 * s);
        break;
      case EntryKind::kReachable:
        img->fillRect(sx, sy, sx + sw, sy + sh, mixColor(colors::kWhite, e.color, kReachableAlpha));
        break;
      case EntryKind::kOccupied:
      case EntryKind::kCut:
        img->fillRect(sx, sy, sx + sw, sy + sh, e.color);
        break;
    }
    img->drawText(sx + sw + 4 * s, e.y + s, e.text, colors::kBlack, s);
  }
}

}  // namespace

void WorldRenderOptions::validate() const {
  requirePositive(resolution_m, "resolution_m");
  requireNonNegative(margin_m, "margin_m");
  requirePositive(slice_thickness_m, "slice_thickness_m");
  if (cut_z_m) requireFinite(*cut_z_m, "cut_z_m");
  if (slice_z_m) requireFinite(*slice_z_m, "slice_z_m");
  if (text_scale < 0 || text_scale > 8)
    throw ConfigError("text_scale",
                      "expected 0 (automatic) to 8, got " + std::to_string(text_scale));
  if (max_pixels <= 0) throw ConfigError("max_pixels", "expected a positive pixel count");
}

WorldPixelMap worldPixelMap(const Scenario& scenario, const WorldRenderOptions& options) {
  return computeLayout(scenario, options).map;
}

void renderWorldTopDown(const Scenario& scenario, const RayScene& scene,
                        const WorldRenderOptions& options, Image* out) {
  const Layout L = computeLayout(scenario, options);
  *out = Image(L.map.image_width_px, L.map.image_height_px, colors::kWhite);
  if (options.mode == WorldRenderMode::kHeightMap)
    renderHeightMap(scenario, scene, L, out);
  else
    renderSlice(scenario, scene, L, options.slice_thickness_m, out);
  if (options.observable != nullptr)
    tintReachable(*options.observable, L, options.mode == WorldRenderMode::kOccupancySlice, out);
  if (options.show_bounds) drawBounds(scenario, L, out);
  if (options.show_walkers) drawWalkers(scenario, L, out);
  if (options.show_start) drawStart(scenario, L.map, out);
  if (options.show_legend) {
    // Frame the map area and clear anything drawn over the bands around it.
    const WorldPixelMap& m = L.map;
    for (int y = 0; y < out->height(); ++y)
      for (int x = 0; x < out->width(); ++x)
        if (!insideMap(m, x, y)) out->setPixel(x, y, colors::kWhite);
    out->drawRect(m.offset_x_px - 1, m.offset_y_px - 1, m.offset_x_px + m.map_width_px,
                  m.offset_y_px + m.map_height_px, colors::kGray);
    const int s = L.scale;
    out->drawText(L.pad, L.title_y, L.title, colors::kBlack, s + 1);
    for (std::size_t i = 0; i < L.description_lines.size(); ++i)
      out->drawText(L.pad, L.description_y + static_cast<int>(i) * kFontCellHeightPx * s,
                    L.description_lines[i], colors::kDarkGray, s);
    drawFooter(scenario, options, L, out);
  }
}

}  // namespace dep
