// renderWorldTopDown on analytic scenes: boxes must appear at exactly the pixels their footprints
// cover, the cut and slice rules must classify solids correctly, and the overlays must land where
// the world-to-pixel map says.
#include <gtest/gtest.h>

#include <cmath>

#include "dep/core/config_error.h"
#include "dep/session/world_render.h"
#include "dep/sim/triangle_mesh.h"

namespace dep {
namespace {

void addBox(TriangleMesh* mesh, const Vec3& lo, const Vec3& hi, double yaw_rad = 0.0) {
  mesh->append(makeBoxMesh(hi - lo), makeIsometry(0.5 * (lo + hi), Vec3(0, 0, yaw_rad)));
}

// Bounds [0,10] x [0,6] x [0,3]; a floor plane; a 1 m cube on the floor at x 2.5..3.5,
// y 1.5..2.5; a full-height wall x 7.0..7.2, y 1..5; a table top (thin slab at 0.7..0.75 m)
// at x 4..5, y 4..5 on nothing (floating: its underside is what a slice below it sees).
Scenario analyticScenario() {
  Scenario s;
  s.name = "analytic";
  s.bounds = Aabb(Vec3(0, 0, 0), Vec3(10, 6, 3));
  s.start.position_m = Vec3(1.0, 4.0, 1.0);
  s.start.yaw_rad = 0.0;
  TriangleMesh& m = s.world.static_mesh;
  m.append(makePlaneMesh(Vec3::UnitZ(), 11.0, 7.0), makeIsometry(Vec3(5, 3, 0), Vec3::Zero()));
  addBox(&m, Vec3(2.5, 1.5, 0.0), Vec3(3.5, 2.5, 1.0));
  addBox(&m, Vec3(7.0, 1.0, 0.0), Vec3(7.2, 5.0, 3.0));
  addBox(&m, Vec3(4.0, 4.0, 0.7), Vec3(5.0, 5.0, 0.75));
  return s;
}

WorldRenderOptions bare() {
  WorldRenderOptions o;
  o.resolution_m = 0.05;
  o.margin_m = 0.0;
  o.show_legend = false;
  o.show_walkers = false;
  o.show_start = false;
  o.show_bounds = false;
  return o;
}

// The pixel whose centre is the world point (x, y) under a bare layout (no margin, no legend).
Rgb at(const Image& img, double x, double y) {
  return img.pixel(static_cast<int>(std::floor(x / 0.05)),
                   static_cast<int>(std::floor((6.0 - y) / 0.05)));
}

TEST(WorldRender, LayoutMapsWorldToPixels) {
  const Scenario s = analyticScenario();
  const WorldPixelMap m = worldPixelMap(s, bare());
  EXPECT_EQ(m.map_width_px, 200);
  EXPECT_EQ(m.map_height_px, 120);
  EXPECT_EQ(m.image_width_px, 200);
  EXPECT_EQ(m.image_height_px, 120);
  const Eigen::Vector2d p = m.toPixel(Vec3(2.5, 1.5, 0));
  EXPECT_DOUBLE_EQ(p.x(), 50.0);
  EXPECT_DOUBLE_EQ(p.y(), 90.0);  // north up
  const Vec3 c = m.pixelCenterToWorld(50, 89, 1.0);
  EXPECT_NEAR(c.x(), 2.525, 1e-12);
  EXPECT_NEAR(c.y(), 1.525, 1e-12);
  // With the legend and a margin the map moves inside a larger picture.
  WorldRenderOptions o = bare();
  o.show_legend = true;
  o.margin_m = 0.5;
  const WorldPixelMap L = worldPixelMap(s, o);
  EXPECT_EQ(L.map_width_px, 220);
  EXPECT_GT(L.offset_y_px, 0);
  EXPECT_GT(L.image_height_px, L.offset_y_px + L.map_height_px);
  EXPECT_GE(L.image_width_px, L.offset_x_px + L.map_width_px);
  const Eigen::Vector2d q = L.toPixel(Vec3(-0.5, 6.5, 0));
  EXPECT_DOUBLE_EQ(q.x(), L.offset_x_px);
  EXPECT_DOUBLE_EQ(q.y(), L.offset_y_px);
}

TEST(WorldRender, HeightMapShowsTheCubeAtItsFootprint) {
  const Scenario s = analyticScenario();
  const RayScene scene(s.world.static_mesh);
  Image img;
  renderWorldTopDown(s, scene, bare(), &img);
  ASSERT_EQ(img.width(), 200);
  ASSERT_EQ(img.height(), 120);
  const Rgb floor = at(img, 1.0, 1.0);
  const Rgb cube = at(img, 3.0, 2.0);
  const Rgb wall = at(img, 7.1, 3.0);
  const Rgb table = at(img, 4.5, 4.5);
  EXPECT_NE(cube, floor);
  EXPECT_NE(wall, floor);
  EXPECT_NE(wall, cube);
  EXPECT_NE(table, cube);  // 0.75 m and 1 m tops get different colours
  // Brute force over all pixels: inside the cube's footprint (one pixel in from its edge, where
  // the outline darkening may differ) every pixel has the cube's colour; far from every object,
  // every pixel is floor.
  for (int j = 0; j < img.height(); ++j) {
    for (int i = 0; i < img.width(); ++i) {
      const double x = (i + 0.5) * 0.05, y = 6.0 - (j + 0.5) * 0.05;
      const bool in_cube = x > 2.5 && x < 3.5 && y > 1.5 && y < 2.5;
      const bool in_cube_core = x > 2.55 && x < 3.45 && y > 1.55 && y < 2.45;
      const bool in_wall = x > 7.0 && x < 7.2 && y > 1.0 && y < 5.0;
      const bool in_table = x > 4.0 && x < 5.0 && y > 4.0 && y < 5.0;
      const Rgb c = img.pixel(i, j);
      if (in_cube_core) {
        EXPECT_EQ(c, cube) << i << "," << j;
      }
      if (in_cube) {
        EXPECT_NE(c, floor) << i << "," << j;
      }
      if (in_wall) {
        EXPECT_EQ(c, wall) << i << "," << j;  // a cut solid has one flat colour
      }
      if (in_table) {
        EXPECT_NE(c, floor) << i << "," << j;
      }
      if (!in_cube && !in_wall && !in_table) {
        EXPECT_EQ(c, floor) << i << "," << j;
      }
    }
  }
  // The cube spans exactly pixel columns 50..69.
  EXPECT_EQ(img.pixel(49, 80), floor);
  EXPECT_NE(img.pixel(50, 80), floor);
  EXPECT_NE(img.pixel(69, 80), floor);
  EXPECT_EQ(img.pixel(70, 80), floor);
}

TEST(WorldRender, CutHeightDecidesWhatIsCut) {
  const Scenario s = analyticScenario();
  const RayScene scene(s.world.static_mesh);
  WorldRenderOptions o = bare();
  o.cut_z_m = 0.5;  // below the table top and through the cube
  Image low;
  renderWorldTopDown(s, scene, o, &low);
  EXPECT_EQ(at(low, 3.0, 2.0), at(low, 7.1, 3.0));  // both cut: same "cut" colour
  EXPECT_EQ(at(low, 4.5, 4.5), at(low, 1.0, 1.0));  // the table top is above the cut: floor
  // A cut above everything shows tops, nothing is cut.
  o.cut_z_m = 3.5;
  Image high;
  renderWorldTopDown(s, scene, o, &high);
  EXPECT_NE(at(high, 3.0, 2.0), at(high, 7.1, 3.0));
  EXPECT_NE(at(high, 3.0, 2.0), at(low, 3.0, 2.0));
}

TEST(WorldRender, SliceFillsSolidsItCuts) {
  const Scenario s = analyticScenario();
  const RayScene scene(s.world.static_mesh);
  WorldRenderOptions o = bare();
  o.mode = WorldRenderMode::kOccupancySlice;
  o.slice_z_m = 0.5;
  Image img;
  renderWorldTopDown(s, scene, o, &img);
  const Rgb free = at(img, 1.0, 1.0);
  const Rgb occ = at(img, 3.0, 2.0);  // the cube's core: no surface there, filled as inside
  EXPECT_NE(free, occ);
  EXPECT_EQ(at(img, 7.1, 3.0), occ);
  EXPECT_EQ(at(img, 4.5, 4.5), free);  // the table top is above the slice
  int occupied = 0;
  for (int j = 0; j < img.height(); ++j)
    for (int i = 0; i < img.width(); ++i) occupied += img.pixel(i, j) == occ;
  EXPECT_EQ(occupied, 20 * 20 + 4 * 80);  // cube 1 x 1 m, wall 0.2 x 4 m at 0.05 m/px
  // Above the cube only the wall remains.
  o.slice_z_m = 1.5;
  renderWorldTopDown(s, scene, o, &img);
  EXPECT_EQ(at(img, 3.0, 2.0), free);
  EXPECT_EQ(at(img, 7.1, 3.0), occ);
  // A slab through the table top catches its thin slab as surface.
  o.slice_z_m = 0.72;
  renderWorldTopDown(s, scene, o, &img);
  EXPECT_EQ(at(img, 4.5, 4.5), occ);
}

TEST(WorldRender, RotatedAndOverlappingSolidsAreFilled) {
  Scenario s = analyticScenario();
  TriangleMesh& m = s.world.static_mesh;
  m = TriangleMesh();
  // A floor the boxes stand on: their bottom faces coincide with it.
  m.append(makePlaneMesh(Vec3::UnitZ(), 11.0, 7.0), makeIsometry(Vec3(5, 3, 0), Vec3::Zero()));
  // Two overlapping boxes (one rotated 30 deg) and a box touching the first: the union is filled.
  addBox(&m, Vec3(2, 2, 0), Vec3(4, 3, 2));
  addBox(&m, Vec3(3, 1.5, 0), Vec3(5, 3.5, 2), 0.5236);
  addBox(&m, Vec3(2, 3, 0), Vec3(4, 4, 2));  // shares the face y = 3 with the first
  // Two walls ending in the same plane x = 8 (as merged maze walls do), and one touching it.
  addBox(&m, Vec3(6, 1, 0), Vec3(8, 1.5, 2));
  addBox(&m, Vec3(7.8, 0.5, 0), Vec3(8, 2, 2));
  addBox(&m, Vec3(8, 1, 0), Vec3(8.5, 1.5, 2));
  const RayScene scene(m);
  WorldRenderOptions o = bare();
  o.mode = WorldRenderMode::kOccupancySlice;
  o.slice_z_m = 1.0;
  Image img;
  renderWorldTopDown(s, scene, o, &img);
  const Rgb occ = at(img, 3.0, 2.5);
  const Rgb free = at(img, 8.0, 5.0);
  ASSERT_NE(occ, free);
  for (const auto& [x, y] : {std::pair{2.2, 2.2},
                             {3.5, 2.5},
                             {4.5, 2.5},
                             {3.0, 3.0},
                             {3.0, 3.8},
                             {6.5, 1.25},
                             {7.9, 1.25},
                             {7.9, 0.7},
                             {8.2, 1.25}})
    EXPECT_EQ(at(img, x, y), occ) << x << "," << y;
  for (const auto& [x, y] : {std::pair{1.8, 2.5}, {6.0, 2.5}, {3.0, 4.2}, {8.7, 1.25}, {7.0, 0.7}})
    EXPECT_EQ(at(img, x, y), free) << x << "," << y;
}

TEST(WorldRender, OverlaysLandWhereTheMapSays) {
  Scenario s = analyticScenario();
  WalkerSpec w;
  w.name = "w";
  w.waypoints_m = {Vec3(1.0, 5.5, 0.0), Vec3(6.0, 5.5, 0.0)};
  s.world.walkers.push_back(w);
  const RayScene scene(s.world.static_mesh);
  WorldRenderOptions o = bare();
  Image plain;
  renderWorldTopDown(s, scene, o, &plain);
  o.show_walkers = true;
  o.show_start = true;
  o.show_bounds = true;
  Image over;
  renderWorldTopDown(s, scene, o, &over);
  EXPECT_NE(at(over, 3.5, 5.5), at(plain, 3.5, 5.5));  // the walker's path
  EXPECT_NE(at(over, 1.0, 4.0), at(plain, 1.0, 4.0));  // the start marker
  EXPECT_NE(over.pixel(0, 60), plain.pixel(0, 60));    // the bounds outline on the map's edge
  EXPECT_EQ(at(over, 5.0, 1.0), at(plain, 5.0, 1.0));  // untouched elsewhere
  // The walker's swept footprint (0.5 m wide) reaches 0.25 m either side of its path, no more.
  EXPECT_NE(at(over, 3.5, 5.5 + 0.2), at(plain, 3.5, 5.5 + 0.2));
  EXPECT_EQ(at(over, 3.5, 5.5 - 0.3), at(plain, 3.5, 5.5 - 0.3));
}

TEST(WorldRender, ObservableSetTintsOnlyItsColumns) {
  const Scenario s = analyticScenario();
  const RayScene scene(s.world.static_mesh);
  ObservableSet O;
  O.lattice = VoxelLattice(0.2);
  O.range = VoxelBlockRange::covering(O.lattice, s.bounds);
  O.member.assign(static_cast<std::size_t>(O.range.count()), 0);
  const VoxelIndex v(5, 20, 5);  // x 1.0..1.2, y 4.0..4.2
  O.member[static_cast<std::size_t>(O.range.linear(v))] = 1;
  O.voxels = {v};
  O.free_count = 1;
  WorldRenderOptions o = bare();
  Image plain, tinted;
  renderWorldTopDown(s, scene, o, &plain);
  o.observable = &O;
  renderWorldTopDown(s, scene, o, &tinted);
  int changed = 0;
  for (int j = 0; j < plain.height(); ++j)
    for (int i = 0; i < plain.width(); ++i) changed += plain.pixel(i, j) != tinted.pixel(i, j);
  EXPECT_EQ(changed, 4 * 4);  // one 0.2 m voxel column = 4 x 4 pixels
  EXPECT_NE(at(tinted, 1.1, 4.1), at(plain, 1.1, 4.1));
}

TEST(WorldRender, DeterministicAndWithLegend) {
  Scenario s = analyticScenario();
  s.description = "a test scene with a cube, a wall and a table";
  const RayScene scene(s.world.static_mesh);
  WorldRenderOptions o;
  Image a, b;
  renderWorldTopDown(s, scene, o, &a);
  renderWorldTopDown(s, scene, o, &b);
  EXPECT_EQ(a.data(), b.data());
  const WorldPixelMap m = worldPixelMap(s, o);
  EXPECT_EQ(a.width(), m.image_width_px);
  EXPECT_EQ(a.height(), m.image_height_px);
  // The header band holds dark title pixels.
  int dark = 0;
  for (int y = 0; y < m.offset_y_px; ++y)
    for (int x = 0; x < a.width(); ++x) dark += a.pixel(x, y) == colors::kBlack;
  EXPECT_GT(dark, 50);
}

TEST(WorldRender, RejectsBadOptions) {
  const Scenario s = analyticScenario();
  const RayScene scene(s.world.static_mesh);
  Image img;
  WorldRenderOptions o;
  o.resolution_m = 0.0;
  EXPECT_THROW(renderWorldTopDown(s, scene, o, &img), ConfigError);
  o = WorldRenderOptions();
  o.resolution_m = 1e-4;  // 10^5 x 6 * 10^4 pixels
  EXPECT_THROW(renderWorldTopDown(s, scene, o, &img), ConfigError);
  o = WorldRenderOptions();
  o.cut_z_m = std::nan("");
  EXPECT_THROW(renderWorldTopDown(s, scene, o, &img), ConfigError);
  o = WorldRenderOptions();
  o.margin_m = -1.0;
  EXPECT_THROW((void)worldPixelMap(s, o), ConfigError);
}

}  // namespace
}  // namespace dep
