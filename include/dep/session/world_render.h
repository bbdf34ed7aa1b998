#pragma once
/// @file Top-down pictures of a scenario: a height map or an occupancy slice of the static world,
/// with the walkers' paths, the start pose, the exploration bounds, a scale bar and a legend.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "dep/core/types.h"
#include "dep/io/image.h"
#include "dep/sim/ground_truth.h"
#include "dep/sim/ray_scene.h"
#include "dep/sim/scenario.h"

namespace dep {

/// What the background of a world picture shows.
enum class WorldRenderMode {
  kHeightMap,       ///< height of the first surface below the cut height (rays cast straight down)
  kOccupancySlice,  ///< solids and surfaces a thin horizontal slab at slice height cuts (black)
};

/// Options of renderWorldTopDown. Defaults give a 0.05 m/pixel height map with everything drawn.
struct WorldRenderOptions {
  WorldRenderMode mode = WorldRenderMode::kHeightMap;
  double resolution_m = 0.05;  ///< metres per pixel, default 0.05
  double margin_m = 0.5;       ///< world margin drawn around the bounds [m], default 0.5
  /// kHeightMap: the cut height [m]. Rays start here, so everything above (ceilings, lintels,
  /// roofs) is removed, and solids the cut goes through (walls) are drawn in one dark "cut"
  /// colour, as in an architectural floor plan. Default: 2 m above bounds.min.z (below door
  /// lintels), at most bounds.max.z - 0.01 m.
  std::optional<double> cut_z_m;
  /// kOccupancySlice: slab centre height [m]; default the start pose's height.
  std::optional<double> slice_z_m;
  double slice_thickness_m = 0.05;  ///< kOccupancySlice: slab thickness [m], default 0.05
  bool show_walkers = true;  ///< walker paths (swept footprint, centre line, arrows, start box)
  bool show_start = true;    ///< robot footprint at the start pose and its heading
  bool show_bounds = true;   ///< exploration bounds rectangle
  bool show_legend = true;   ///< title, scale bar, colour bar and legend bands
  /// If set (non-owning, must outlive the call), tints pixels over the voxels of O: reachable free
  /// space and the surfaces next to it (kHeightMap: any member in the voxel column;
  /// kOccupancySlice: the member at slice height), so rooms the robot cannot reach stand out.
  const ObservableSet* observable = nullptr;
  std::string title;   ///< empty: "<name>  <size x> x <size y> x <size z> m"
  int text_scale = 0;  ///< font scale of legend text; 0 = automatic from the picture width
  long long max_pixels = 40'000'000;  ///< refuse pictures larger than this, default 40 Mpx

  /// Throws ConfigError naming the field for an impossible value.
  void validate() const;
};

/// The affine map between world xy and picture pixels that one renderWorldTopDown call uses, so
/// callers can draw more (e.g. a flown trajectory) on top of the picture. North (+y) is up.
struct WorldPixelMap {
  double x_min_m = 0.0;        ///< world x at the left edge of the map area [m]
  double y_max_m = 0.0;        ///< world y at the top edge of the map area [m]
  double resolution_m = 0.05;  ///< metres per pixel
  int offset_x_px = 0;         ///< left edge of the map area in the picture [px]
  int offset_y_px = 0;         ///< top edge of the map area in the picture [px]
  int map_width_px = 0;        ///< map area width [px]
  int map_height_px = 0;       ///< map area height [px]
  int image_width_px = 0;      ///< whole picture width [px]
  int image_height_px = 0;     ///< whole picture height [px]

  /// Continuous picture coordinates of a world point (z ignored).
  [[nodiscard]] Eigen::Vector2d toPixel(const Vec3& p_world) const {
    return {offset_x_px + (p_world.x() - x_min_m) / resolution_m,
            offset_y_px + (y_max_m - p_world.y()) / resolution_m};
  }
  /// World xy of the centre of picture pixel (px, py), at height z_m.
  [[nodiscard]] Vec3 pixelCenterToWorld(int px, int py, double z_m) const {
    return {x_min_m + (px - offset_x_px + 0.5) * resolution_m,
            y_max_m - (py - offset_y_px + 0.5) * resolution_m, z_m};
  }
};

/// The layout renderWorldTopDown(scenario, ..., options) produces. Throws ConfigError (via
/// options.validate()) for bad options or a picture larger than options.max_pixels.
[[nodiscard]] WorldPixelMap worldPixelMap(const Scenario& scenario,
                                          const WorldRenderOptions& options);

/// Renders a top-down picture of `scenario` into `*out` (resized). `scene` must hold the
/// scenario's static mesh; only static triangles are drawn (dynamic boxes set on it are ignored;
/// walkers appear as their paths). Solids are told apart from free space by counting signed
/// surface crossings along each pixel row (outward = counter-clockwise winding); where a mesh is
/// open or inconsistently wound, only its surfaces are drawn. Deterministic; cost ~ one downward
/// ray and one exact box test per map pixel plus one ray per surface crossing per pixel row.
/// Throws ConfigError for bad options (see worldPixelMap).
void renderWorldTopDown(const Scenario& scenario, const RayScene& scene,
                        const WorldRenderOptions& options, Image* out);

}  // namespace dep
