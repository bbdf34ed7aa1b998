#pragma once
/// @file How much of the space a robot could still get to is unknown: the planner's own estimate
/// of how far an exploration has got, from its map only.

#include <cstdint>
#include <vector>

#include "dep/core/types.h"
#include "dep/map/occupancy_map.h"

namespace dep {

/// The space a robot box could still get to, as far as the map knows: a 6-connected flood from
/// the robot's voxel through voxels (free or unknown) where the box centred on the voxel covers
/// no occupied voxel (CensusOptions says how unknown voxels next to occupied ones and the grid's
/// edge count), grown by the box and one voxel more (the surfaces next to it). This mirrors
/// the coverage reference of docs/simulator.md with unknown voxels taken as possibly free, so
/// `1 - unknown / region` estimates the coverage from the planner's own map. Unknown space
/// sealed off by seen surfaces, or behind gaps narrower than the box, is left out; an unseen
/// patch of a surface larger than the closing seals lets the flood through to whatever lies
/// behind it (the inside of a solid, say), so the estimate errs low.
struct ReachableCensus {
  bool valid = false;        ///< false if no voxel next to the robot's is known free and clear
  std::int64_t region = 0;   ///< voxels of the grown region
  std::int64_t unknown = 0;  ///< its unknown voxels
  std::int64_t reached = 0;  ///< voxels the box centre reached
  /// With CensusOptions::report_sealed: the region the census has without the closing (the open
  /// region; the grid rule applies to both), its unknown voxels, the voxels of it this region
  /// leaves out and how many of those are known free.
  std::int64_t open_region = 0;
  std::int64_t open_unknown = 0;
  std::int64_t sealed = 0;
  std::int64_t sealed_free = 0;

  /// 1 - unknown / region (0 when not valid).
  [[nodiscard]] double knownFraction() const {
    return valid && region > 0 ? 1.0 - static_cast<double>(unknown) / static_cast<double>(region)
                               : 0.0;
  }
  /// The same for the open region (0 without report_sealed).
  [[nodiscard]] double openKnownFraction() const {
    return valid && open_region > 0
               ? 1.0 - static_cast<double>(open_unknown) / static_cast<double>(open_region)
               : 0.0;
  }
};

/// How the census reads the map.
struct CensusOptions {
  /// Unknown voxels within this many voxels (in each axis) of an occupied one count as occupied:
  /// a surface seen in part is taken to go on over its unseen edge. This seals unseen patches of
  /// a surface up to twice as wide (the floor under the start, a strip of rock wall seen edge-on),
  /// which otherwise let the flood into the inside of solids and everything behind them. Known
  /// free voxels are never closed, so a doorway that has been seen through stays open. 0 = off.
  int close_unknown_voxels = 1;
  /// The box must lie inside the grid, as the planners' collision checker requires; otherwise a
  /// box half below the floor's voxel layer would slip under walls.
  bool box_inside_grid = true;
  /// Also take the census without the closing (the open census), and report what the closing cut
  /// off (ReachableCensus::sealed, sealed_free). Doubles the cost. The grid rule is not a guess (no
  /// robot box leaves the grid), so the open census keeps box_inside_grid.
  bool report_sealed = false;
  /// Unknown voxels under an occupied one, down to the grid's bottom layer with no known voxel
  /// between, count as occupied: what stands on the floor is solid down to it. An object seen
  /// from above or from the side but never below (a stage, a seating tier, a piano, the foot of
  /// a rock wall hidden by rubble) then does not let the flood in through an unseen face and on
  /// through the unseen floor under it. The occupied voxel must have been seen from above (a
  /// known free voxel over it or over a neighbouring column), so a ceiling over an unseen room
  /// closes nothing. A column with a known voxel under the unknown run (the floor seen under a
  /// table) is left as it is. false = off.
  bool close_feet = false;
  /// The same upwards: unknown voxels over an occupied one seen from below, up to the grid's top
  /// layer with no known voxel between, count as occupied (the space above a roof). false = off.
  bool close_tops = false;
  /// With close_feet (close_tops): a free voxel that some ray has ended in
  /// (OccupancyMap::everHit) caps a run as an occupied one does. A surface lying inside its voxel
  /// layer (a stage's top at 0.9 m, in the 0.8-1.0 m layer) is hit by the rays that end on it and
  /// missed by those that graze over it, so a seen top is a patchwork of occupied and free voxels
  /// whose free ones would open the solid under it. false = off.
  bool hit_caps = false;
  /// With close_feet (close_tops): a column unknown from the grid's bottom (top) at least as far
  /// as a run closed within this many columns sideways (any direction, a square) is closed as
  /// far. A seen top goes on under an unseen strip next to it: a walkway whose strip along the
  /// back wall was never seen otherwise lets the flood down into the solid under it. 0 = off.
  int close_reach_voxels = 0;
  /// The open census of report_sealed keeps close_feet and close_tops, so that only what the
  /// closing by close_unknown_voxels cuts off is reported as sealed. false = the open census
  /// drops them too.
  bool open_keeps_columns = false;
};

/// Buffers a caller keeps between censuses of the same map, so that each does not allocate (and
/// fault in) grid-sized arrays again.
struct CensusScratch {
  std::vector<std::uint8_t> mask;
  std::vector<std::uint8_t> tmp;
  std::vector<std::int32_t> queue;
  std::vector<std::uint8_t> open;              ///< the open region, with report_sealed
  std::vector<std::int32_t> first_known;       ///< per column, with close_feet or close_tops
  std::vector<std::int32_t> first_known_wide;  ///< the same with close_reach_voxels
};

/// O(grid voxels): separable dilations and one flood fill.
[[nodiscard]] ReachableCensus censusReachable(const OccupancyMap& map, const Vec3& robot_m,
                                              const Vec3& box_half_m, CensusScratch& scratch,
                                              const CensusOptions& options = {});
/// The same with buffers of its own.
[[nodiscard]] ReachableCensus censusReachable(const OccupancyMap& map, const Vec3& robot_m,
                                              const Vec3& box_half_m,
                                              const CensusOptions& options = {});

}  // namespace dep
