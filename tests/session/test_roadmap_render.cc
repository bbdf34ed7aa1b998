// renderRoadmap (roadmap.png) on maps built voxel by voxel: every column colour, node, edge and
// path must land on the pixels the layout says, with the documented colours; and one real map,
// the built-in cafe flown along scenarios/paths/cafe_tour.csv.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/io/scenario_loader.h"
#include "dep/session/fly_session.h"
#include "dep/session/outputs.h"
#include "dep/session/roadmap_render.h"

namespace dep {
namespace {

// 0.2 m voxels over [0, 4] x [0, 3] x [0, 3]: default band = layers 1..9 (centres 0.3..1.9 m).
OccupancyMap makeMap(const Aabb& bounds = Aabb(Vec3(0, 0, 0), Vec3(4, 3, 3))) {
  OccupancyMapParams p;
  p.resolution_m = 0.2;
  return OccupancyMap(p, bounds);
}

RoadmapRenderOptions bare() {
  RoadmapRenderOptions o;
  o.show_legend = false;
  return o;
}

// The pixel whose centre is nearest to world point p (x, y).
Rgb pixelAt(const Image& img, const WorldPixelMap& m, const Vec3& p) {
  const Eigen::Vector2d q = m.toPixel(p);
  return img.pixel(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
}

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

::testing::AssertionResult sameColor(Rgb got, Rgb want) {
  if (got == want) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "got (" << int(got.r) << "," << int(got.g) << "," << int(got.b) << "), want ("
         << int(want.r) << "," << int(want.g) << "," << int(want.b) << ")";
}

TEST(RoadmapRender, ImageSizeFollowsGridBoxAndScale) {
  // Bounds grow to whole voxels: x [-1.1, 3.0] -> [-1.2, 3.0] (4.2 m), y [0.5, 2.9] -> [0.4, 3.0].
  const OccupancyMap map = makeMap(Aabb(Vec3(-1.1, 0.5, 0), Vec3(3.0, 2.9, 3)));
  ASSERT_NEAR(map.gridBox().size().x(), 4.2, 1e-9);
  ASSERT_NEAR(map.gridBox().size().y(), 2.6, 1e-9);
  RoadmapRenderOptions o = bare();
  for (const auto& [ppm, w, h] : {std::tuple{20.0, 84, 52}, {7.5, 32, 20}, {1.0, 5, 3}}) {
    o.pixels_per_m = ppm;
    const Image img = renderRoadmap(map, {}, {}, o);
    EXPECT_EQ(img.width(), w) << ppm;
    EXPECT_EQ(img.height(), h) << ppm;
    const WorldPixelMap m = roadmapPixelMap(map, {}, {}, o);
    EXPECT_EQ(m.map_width_px, w);
    EXPECT_EQ(m.offset_x_px, 0);
    EXPECT_DOUBLE_EQ(m.x_min_m, map.gridBox().min.x());
    EXPECT_DOUBLE_EQ(m.y_max_m, map.gridBox().max.y());
  }
  // With the legend the map area keeps its size and the picture grows around it.
  o.pixels_per_m = 20;
  o.show_legend = true;
  const Image img = renderRoadmap(map, {}, {}, o);
  const WorldPixelMap m = roadmapPixelMap(map, {}, {}, o);
  EXPECT_EQ(m.map_width_px, 84);
  EXPECT_EQ(m.map_height_px, 52);
  EXPECT_EQ(img.width(), m.image_width_px);
  EXPECT_EQ(img.height(), m.image_height_px);
  EXPECT_GT(m.offset_y_px, 0);
  EXPECT_GT(img.height(), m.offset_y_px + m.map_height_px);
}

TEST(RoadmapRender, ColumnsShowFreeOccupiedUnknownOverTheBand) {
  OccupancyMap map = makeMap();
  const VoxelLattice& lat = map.lattice();
  const RoadmapRenderOptions o = bare();
  // Column (2,2): occupied at layer 3 (centre 0.7 m) -> t = (0.7 - 0.3) / 1.6 = 0.25.
  map.setState({2, 2, 3}, VoxelState::kOccupied);
  map.setState({2, 2, 2}, VoxelState::kFree);
  // Column (4,2): occupied at layers 1 and 9 -> the top one (1.9 m) gives the high colour.
  map.setState({4, 2, 1}, VoxelState::kOccupied);
  map.setState({4, 2, 9}, VoxelState::kOccupied);
  // Column (6,2): only layer 1 occupied -> the low colour.
  map.setState({6, 2, 1}, VoxelState::kOccupied);
  // Column (8,2): free in the band.
  map.setState({8, 2, 5}, VoxelState::kFree);
  // Column (10,2): the floor (layer 0) and the ceiling (layer 12) occupied, free in between:
  // both lie outside the default band, so the column reads free.
  map.setState({10, 2, 0}, VoxelState::kOccupied);
  map.setState({10, 2, 12}, VoxelState::kOccupied);
  map.setState({10, 2, 4}, VoxelState::kFree);
  // Column (12,2): only the floor known -> unknown in the band.
  map.setState({12, 2, 0}, VoxelState::kOccupied);
  // Column (14,2): never observed.
  const Image img = renderRoadmap(map, {}, {}, o);
  const WorldPixelMap m = roadmapPixelMap(map, {}, {}, o);
  const auto at = [&](int ix, int iy) { return pixelAt(img, m, lat.center({ix, iy, 0})); };
  EXPECT_TRUE(sameColor(at(2, 2), mixColor(o.occupied_low_color, o.occupied_high_color, 0.25)));
  EXPECT_TRUE(sameColor(at(4, 2), o.occupied_high_color));
  EXPECT_TRUE(sameColor(at(6, 2), o.occupied_low_color));
  EXPECT_TRUE(sameColor(at(8, 2), o.free_color));
  EXPECT_TRUE(sameColor(at(10, 2), o.free_color));
  EXPECT_TRUE(sameColor(at(12, 2), o.unknown_color));
  EXPECT_TRUE(sameColor(at(14, 2), o.unknown_color));

  // Every pixel of a voxel's 4 x 4 footprint shows its column, and nothing else does.
  int occupied_px = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      occupied_px += img.pixel(x, y) == mixColor(o.occupied_low_color, o.occupied_high_color, 0.25);
  EXPECT_EQ(occupied_px, 16);

  // A band from the floor up makes the floor columns occupied (low colour at 0.1 m).
  RoadmapRenderOptions low = o;
  low.min_z_m = 0.0;
  low.max_z_m = 1.0;
  const Image img2 = renderRoadmap(map, {}, {}, low);
  const auto at2 = [&](int ix, int iy) { return pixelAt(img2, m, lat.center({ix, iy, 0})); };
  EXPECT_TRUE(sameColor(at2(12, 2), low.occupied_low_color));
  // Layers 0..4 (centres 0.1..0.9): column (4,2)'s layer 9 is outside, layer 1 at t = 0.25.
  EXPECT_TRUE(
      sameColor(at2(4, 2), mixColor(low.occupied_low_color, low.occupied_high_color, 0.25)));
}

TEST(RoadmapRender, NodesEdgesAndCandidatesUseTheGainColours) {
  OccupancyMap map = makeMap();
  for (int x = 0; x < 20; ++x)
    for (int y = 0; y < 15; ++y) map.setState({x, y, 5}, VoxelState::kFree);
  PlannerData d;
  d.nodes = {{Vec3(0.5, 0.5, 1), 0.0},
             {Vec3(3.5, 0.5, 1), 5.0},
             {Vec3(3.5, 2.5, 1), 10.0},
             {Vec3(0.5, 2.5, 1), std::nan("")}};
  d.edges = {{0, 1}};
  d.candidates = {2};
  const RoadmapRenderOptions o = bare();
  const Image img = renderRoadmap(map, d, {}, o);
  const WorldPixelMap m = roadmapPixelMap(map, d, {}, o);
  EXPECT_TRUE(sameColor(pixelAt(img, m, d.nodes[0].position_m), o.zero_gain_color));
  EXPECT_TRUE(sameColor(pixelAt(img, m, d.nodes[1].position_m), viridis(0.6)));
  EXPECT_TRUE(sameColor(pixelAt(img, m, d.nodes[2].position_m), viridis(1.0)));
  EXPECT_TRUE(sameColor(pixelAt(img, m, d.nodes[3].position_m), o.zero_gain_color));
  // The edge's midpoint, and a free pixel off the edge.
  EXPECT_TRUE(sameColor(pixelAt(img, m, Vec3(2.0, 0.5, 1)), o.edge_color));
  EXPECT_TRUE(sameColor(pixelAt(img, m, Vec3(2.0, 1.5, 1)), o.free_color));
  // The candidate ring: radius node_radius + 3 px around node 2, 1.5 px thick.
  const Eigen::Vector2d c = m.toPixel(d.nodes[2].position_m);
  const double r = o.node_radius_px + 3.0;
  EXPECT_TRUE(sameColor(img.pixel(static_cast<int>(c.x() - r), static_cast<int>(c.y())),
                        o.candidate_color));
  EXPECT_FALSE(img.pixel(static_cast<int>(c.x() - 1.5 * r), static_cast<int>(c.y())) ==
               o.candidate_color);
  // A fixed top of the colour map rescales the colours.
  RoadmapRenderOptions fixed = o;
  fixed.max_gain = 20.0;
  const Image img2 = renderRoadmap(map, d, {}, fixed);
  EXPECT_TRUE(sameColor(pixelAt(img2, m, d.nodes[2].position_m), viridis(0.6)));
  EXPECT_TRUE(sameColor(roadmapGainColor(30.0, 20.0), viridis(1.0)));
  EXPECT_TRUE(sameColor(roadmapGainColor(-1.0, 20.0), o.zero_gain_color));
}

TEST(RoadmapRender, FlownAndLastPathsLandOnTheirPixels) {
  OccupancyMap map = makeMap();
  std::vector<TrajectorySample> flown;
  for (int i = 0; i <= 30; ++i) {
    TrajectorySample s;
    s.time_s = 0.1 * i;
    s.pose.position_m = Vec3(0.5 + 0.1 * i, 1.0, 1.0);  // (0.5, 1) -> (3.5, 1)
    flown.push_back(s);
  }
  PlannerData d;
  d.last_path = {Pose{Vec3(2.0, 0.3, 1.0), 0.0}, Pose{Vec3(2.0, 2.7, 1.0), 0.0}};
  const RoadmapRenderOptions o = bare();
  const Image img = renderRoadmap(map, d, flown, o);
  const WorldPixelMap m = roadmapPixelMap(map, d, flown, o);
  // Along the flown line, away from the markers and the crossing.
  for (const double x : {1.2, 1.5, 2.6, 2.9})
    EXPECT_TRUE(sameColor(pixelAt(img, m, Vec3(x, 1.0, 1)), o.flown_color)) << x;
  // Start and end marker centres (inner fill in the path colour).
  EXPECT_TRUE(sameColor(pixelAt(img, m, flown.front().pose.position_m), o.flown_color));
  EXPECT_TRUE(sameColor(pixelAt(img, m, flown.back().pose.position_m), o.flown_color));
  // The last planned path, drawn on top: also at the crossing with the flown path.
  for (const double y : {0.8, 1.0, 1.6, 2.2})
    EXPECT_TRUE(sameColor(pixelAt(img, m, Vec3(2.0, y, 1)), o.last_path_color)) << y;
  // Off both paths: unknown background.
  EXPECT_TRUE(sameColor(pixelAt(img, m, Vec3(1.0, 2.5, 1)), o.unknown_color));
  // Turning them off leaves the background.
  RoadmapRenderOptions off = o;
  off.show_flown = false;
  off.show_last_path = false;
  const Image img2 = renderRoadmap(map, d, flown, off);
  EXPECT_TRUE(sameColor(pixelAt(img2, m, Vec3(1.5, 1.0, 1)), o.unknown_color));
  EXPECT_TRUE(sameColor(pixelAt(img2, m, Vec3(2.0, 1.6, 1)), o.unknown_color));
}

TEST(RoadmapRender, LegendKeepsTheMapPixelsWhereTheLayoutSays) {
  OccupancyMap map = makeMap();
  map.setState({3, 4, 5}, VoxelState::kOccupied);
  PlannerData d;
  d.nodes = {{Vec3(2.1, 1.5, 1), 4.0}};
  RoadmapRenderOptions o;  // legend on
  const Image img = renderRoadmap(map, d, {}, o);
  const WorldPixelMap m = roadmapPixelMap(map, d, {}, o);
  EXPECT_GT(m.offset_x_px, 0);
  EXPECT_TRUE(sameColor(pixelAt(img, m, map.lattice().center({3, 4, 5})),
                        roadmapOccupiedColor((1.1 - 0.3) / 1.6, o)));
  EXPECT_TRUE(sameColor(pixelAt(img, m, d.nodes[0].position_m), viridis(1.0)));
  // Deterministic.
  EXPECT_EQ(renderRoadmap(map, d, {}, o).data(), img.data());
}

TEST(RoadmapRender, BadOptionsAreConfigErrors) {
  const OccupancyMap map = makeMap();
  const auto err = [&](const RoadmapRenderOptions& o) {
    return errorOf([&] { (void)renderRoadmap(map, {}, {}, o); });
  };
  RoadmapRenderOptions o;
  o.pixels_per_m = 0;
  EXPECT_NE(err(o).find("pixels_per_m"), std::string::npos) << err(o);
  o.pixels_per_m = std::nan("");
  EXPECT_NE(err(o).find("pixels_per_m"), std::string::npos) << err(o);
  o.pixels_per_m = 1e5;  // 4e5 x 3e5 pixels
  EXPECT_NE(err(o).find("more than"), std::string::npos) << err(o);
  o = {};
  o.min_z_m = 1.0;
  o.max_z_m = 1.0;
  EXPECT_NE(err(o).find("min_z_m"), std::string::npos) << err(o);
  o = {};
  o.max_gain = 0.0;
  EXPECT_NE(err(o).find("max_gain"), std::string::npos) << err(o);
  o = {};
  o.node_radius_px = -1;
  EXPECT_NE(err(o).find("node_radius_px"), std::string::npos) << err(o);
  o = {};
  o.path_width_px = 0;
  EXPECT_NE(err(o).find("path_width_px"), std::string::npos) << err(o);
  o = {};
  o.text_scale = 9;
  EXPECT_NE(err(o).find("text_scale"), std::string::npos) << err(o);
  o = {};
  EXPECT_EQ(err(o), "(no ConfigError)");
  // Indices outside the node list are a programming error, not user input.
  PlannerData d;
  d.nodes = {{Vec3(1, 1, 1), 1.0}};
  d.edges = {{0, 1}};
  EXPECT_THROW((void)renderRoadmap(map, d, {}, o), std::out_of_range);
  d.edges.clear();
  d.candidates = {3};
  EXPECT_THROW((void)renderRoadmap(map, d, {}, o), std::out_of_range);
}

// The picture helpers moved from world_render.cc into image.h for both pictures.
TEST(ImageHelpers, ScaleBarAndWrap) {
  EXPECT_DOUBLE_EQ(niceScaleLength_m(0.05), 0.1);
  EXPECT_DOUBLE_EQ(niceScaleLength_m(3.7), 2.0);
  EXPECT_DOUBLE_EQ(niceScaleLength_m(5.0), 5.0);
  EXPECT_DOUBLE_EQ(niceScaleLength_m(1e4), 500.0);
  Image img(100, 30, colors::kWhite);
  // 0.05 m/px, at most 2.3 m -> a 2 m bar of 40 px from x = 5, kScaleBarOffsetPx rows down.
  const int w = drawScaleBar(&img, 5, 2, 0.05, 2.3, 1);
  EXPECT_EQ(w, 40);
  const int bar_y = 2 + kScaleBarOffsetPx;
  for (int x = 5; x <= 45; ++x) EXPECT_TRUE(img.pixel(x, bar_y + 1) == colors::kBlack) << x;
  EXPECT_TRUE(img.pixel(46, bar_y + 1) == colors::kWhite);
  EXPECT_TRUE(img.pixel(4, bar_y + 1) == colors::kWhite);
  EXPECT_EQ(wrapText("aaa bbb  ccc dddddddddddd", 8),
            (std::vector<std::string>{"aaa bbb", "ccc", "dddddddd", "dddd"}));
  EXPECT_TRUE(wrapText("   ", 8).empty());
}

// The real thing: the built-in cafe mapped by flying its tour, a fake roadmap of random nodes on
// free voxels. Writes the picture to $DEP_ROADMAP_EXAMPLE_PNG if set (for looking at it).
TEST(RoadmapRenderExample, CafeTour) {
  const Scenario sc = loadScenario("cafe", {});
  FlyOptions fo;
  fo.path = readWaypointsCsv(std::filesystem::path(DEP_SOURCE_DIR) / "scenarios" / "paths" /
                             "cafe_tour.csv");
  fo.seed = 1;
  const FlyResult fly = runFly(sc, fo);
  ASSERT_TRUE(fly.map);
  const OccupancyMap& map = *fly.map;

  // Random nodes on free voxels at flight heights, edges to near neighbours, gain from the
  // unknown voxels around each node (a crude stand-in for the planner's gain).
  Rng rng(7);
  PlannerData d;
  const VoxelBlockRange& R = map.range();
  for (int tries = 0; d.nodes.size() < 300 && tries < 200000; ++tries) {
    const VoxelIndex v(R.min.x() + static_cast<int>(rng.uniformIndex(R.dims.x())),
                       R.min.y() + static_cast<int>(rng.uniformIndex(R.dims.y())),
                       static_cast<int>(rng.uniformIndex(4)) + 5);
    if (map.state(v) != VoxelState::kFree) continue;
    double gain = 0.0;
    for (int dx = -5; dx <= 5; ++dx)
      for (int dy = -5; dy <= 5; ++dy)
        for (int dz = -3; dz <= 3; ++dz)
          gain += map.state(VoxelIndex(v + VoxelIndex(dx, dy, dz))) == VoxelState::kUnknown;
    d.nodes.push_back({map.lattice().center(v), gain < 20 ? 0.0 : gain});
  }
  ASSERT_EQ(d.nodes.size(), 300u);
  for (std::size_t i = 0; i < d.nodes.size(); ++i)
    for (std::size_t j = i + 1; j < d.nodes.size(); ++j)
      if ((d.nodes[i].position_m - d.nodes[j].position_m).head<2>().norm() < 1.3)
        d.edges.emplace_back(i, j);
  for (std::size_t i = 0; i < d.nodes.size(); i += 37) d.candidates.push_back(i);
  const std::vector<TrajectorySample>& flown = fly.record.trajectory;
  ASSERT_GT(flown.size(), 10u);
  const std::size_t mid = flown.size() / 2;
  for (std::size_t k = mid; k < flown.size() && d.last_path.size() < 6; k += 15)
    d.last_path.push_back(flown[k].pose);

  RoadmapRenderOptions o;
  o.title = "cafe - fake roadmap over a flown map";
  const Image img = renderRoadmap(map, d, flown, o);
  const WorldPixelMap m = roadmapPixelMap(map, d, flown, o);
  EXPECT_EQ(m.map_width_px, 400);  // 20 m at 20 px/m
  EXPECT_EQ(m.map_height_px, 200);
  // Without overlays, every map pixel is free, unknown or occupied, and the map is mostly known.
  RoadmapRenderOptions plain = o;
  plain.show_edges = plain.show_nodes = plain.show_flown = plain.show_last_path = false;
  const Image bg = renderRoadmap(map, d, flown, plain);
  int free_px = 0, unknown_px = 0, occupied_px = 0;
  for (int y = m.offset_y_px; y < m.offset_y_px + m.map_height_px; ++y) {
    for (int x = m.offset_x_px; x < m.offset_x_px + m.map_width_px; ++x) {
      const Rgb c = bg.pixel(x, y);
      free_px += c == o.free_color;
      unknown_px += c == o.unknown_color;
      occupied_px += c != o.free_color && c != o.unknown_color;
    }
  }
  const int total = m.map_width_px * m.map_height_px;
  EXPECT_GT(free_px, total / 2);
  EXPECT_GT(occupied_px, total / 50);
  EXPECT_GT(unknown_px, 0);
  EXPECT_LT(unknown_px, total / 4);
  // The highest-gain node is drawn last, so (paths off) its centre pixel has the top colour.
  std::size_t best = 0;
  for (std::size_t i = 0; i < d.nodes.size(); ++i)
    if (d.nodes[i].gain > d.nodes[best].gain) best = i;
  RoadmapRenderOptions nodes_only = o;
  nodes_only.show_flown = nodes_only.show_last_path = false;
  EXPECT_TRUE(
      sameColor(pixelAt(renderRoadmap(map, d, flown, nodes_only), m, d.nodes[best].position_m),
                viridis(1.0)));
  if (const char* out = std::getenv("DEP_ROADMAP_EXAMPLE_PNG")) img.writePng(out);
}

}  // namespace
}  // namespace dep
