#pragma once
/// @file roadmap.png: a top-down picture of an explored map with a planner's roadmap, its goal
/// candidates, the flown path and the last planned path (like Fig. 1 of the DEP paper).

#include <optional>
#include <string>
#include <vector>

#include "dep/io/image.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/exploration_planner.h"
#include "dep/session/run_record.h"
#include "dep/session/world_render.h"

namespace dep {

/// Options of renderRoadmap. The defaults give a 20 px/m picture (4 px per 0.2 m voxel) with
/// everything drawn and a legend.
struct RoadmapRenderOptions {
  double pixels_per_m = 20;  ///< picture scale [px/m], default 20
  /// Height band of the voxels summarised per map column [m]: voxels whose centres lie in
  /// [min_z_m, max_z_m] count. Default min: 0.25 m above the map bounds' floor (bounds().min.z),
  /// so the observed floor does not darken every column. Default max: 2 m above that floor, at
  /// most the grid top, so ceilings and lintels do not hide the rooms.
  std::optional<double> min_z_m;
  std::optional<double> max_z_m;  ///< see min_z_m
  /// Gain at the top of the node colour map; default the largest node gain (1 if none is > 0).
  std::optional<double> max_gain;
  double node_radius_px = 3.0;      ///< roadmap node dot radius [px], default 3
  double edge_width_px = 1.0;       ///< roadmap edge line width [px], default 1
  double path_width_px = 3.0;       ///< flown path line width [px], default 3
  double last_path_width_px = 4.0;  ///< last planned path line width [px], default 4
  bool show_edges = true;           ///< roadmap edges, default on
  bool show_nodes = true;      ///< roadmap nodes coloured by gain and candidate rings, default on
  bool show_flown = true;      ///< the flown path with start and end markers, default on
  bool show_last_path = true;  ///< the last planned path, default on
  bool show_legend = true;     ///< title, statistics, scale bar, colour bars and legend, default on
  std::string title;           ///< empty: "roadmap"
  int text_scale = 0;          ///< legend font scale, 0 = automatic from the picture width
  long long max_pixels = 40'000'000;  ///< refuse map areas larger than this, default 40 Mpx

  Rgb free_color{250, 250, 245};          ///< known-free columns, default near white
  Rgb unknown_color{196, 200, 212};       ///< columns with no known voxel, default blue-grey
  Rgb occupied_low_color{132, 118, 104};  ///< occupied, topmost voxel at min_z_m (light brown)
  Rgb occupied_high_color{30, 28, 36};    ///< occupied, topmost voxel at max_z_m (near black)
  Rgb edge_color{120, 132, 160};          ///< roadmap edges, default slate
  Rgb zero_gain_color{150, 150, 150};     ///< nodes with gain <= 0 (or NaN), default grey
  Rgb candidate_color{0, 0, 0};           ///< rings around goal candidates, default black
  Rgb flown_color{215, 25, 45};           ///< flown path, default crimson
  Rgb last_path_color{245, 140, 20};      ///< last planned path, default orange

  /// Throws ConfigError naming the field for an impossible value (non-positive or non-finite
  /// scale, widths or radius; min_z_m >= max_z_m; max_gain <= 0; text_scale outside 0..8;
  /// max_pixels <= 0).
  void validate() const;
};

/// The colour of a roadmap node of `gain` when `max_gain` (> 0) is the top of the colour bar:
/// `options.zero_gain_color` for gain <= 0 or NaN, else viridis over [0.2, 1] of gain / max_gain
/// (clamped), from blue through green to yellow.
[[nodiscard]] Rgb roadmapGainColor(double gain, double max_gain,
                                   const RoadmapRenderOptions& options = {});

/// The colour of an occupied map column whose topmost occupied voxel centre (in the band) is
/// at `t` in [0, 1] of the way from min_z_m to max_z_m (clamped).
[[nodiscard]] Rgb roadmapOccupiedColor(double t, const RoadmapRenderOptions& options = {});

/// The layout renderRoadmap(map, data, flown, options) produces: the map area covers the map's
/// grid box (gridBox()) in x and y, ceil(size * pixels_per_m) pixels each way, north (+y) up;
/// without the legend it is the whole picture. Throws ConfigError as renderRoadmap does.
[[nodiscard]] WorldPixelMap roadmapPixelMap(const OccupancyMap& map, const PlannerData& data,
                                            const std::vector<TrajectorySample>& flown,
                                            const RoadmapRenderOptions& options = {});

/// A top-down picture of the explored map like the paper's Fig. 1. Each map pixel shows the voxel
/// column under its centre, over the height band: occupied (any occupied voxel; shaded by the
/// height of the topmost one, roadmapOccupiedColor), else free (any free voxel), else unknown.
/// On top, in this order: roadmap edges (thin lines), nodes (dots coloured by roadmapGainColor,
/// with a dark outline), goal candidates (rings), the flown path (x, y of the samples) with a
/// start dot and an end square, and the last planned path (data.last_path). With the legend: a
/// title, a statistics line, a scale bar, the occupied-height and gain colour bars and a key.
/// Deterministic. Throws ConfigError for bad options or a map area over options.max_pixels, and
/// std::out_of_range for an edge or candidate index outside data.nodes.
[[nodiscard]] Image renderRoadmap(const OccupancyMap& map, const PlannerData& data,
                                  const std::vector<TrajectorySample>& flown,
                                  const RoadmapRenderOptions& options = {});

}  // namespace dep
