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
/// no occupied voxel, grown by the box and one voxel more (the surfaces next to it). This mirrors
/// the coverage reference of docs/simulator.md with unknown voxels taken as possibly free, so
/// `1 - unknown / region` estimates the coverage from the planner's own map. Unknown space
/// sealed off by seen surfaces, or behind gaps narrower than the box, is left out; an unseen
/// patch of a surface as large as the box lets the flood through to whatever lies behind it (the
/// inside of a solid, say), so the estimate errs low.
struct ReachableCensus {
  bool valid = false;        ///< false if no voxel next to the robot's is known free and clear
  std::int64_t region = 0;   ///< voxels of the grown region
  std::int64_t unknown = 0;  ///< its unknown voxels
  std::int64_t reached = 0;  ///< voxels the box centre reached

  /// 1 - unknown / region (0 when not valid).
  [[nodiscard]] double knownFraction() const {
    return valid && region > 0 ? 1.0 - static_cast<double>(unknown) / static_cast<double>(region)
                               : 0.0;
  }
};

/// Buffers a caller keeps between censuses of the same map, so that each does not allocate (and
/// fault in) grid-sized arrays again.
struct CensusScratch {
  std::vector<std::uint8_t> mask;
  std::vector<std::uint8_t> tmp;
  std::vector<std::int32_t> queue;
};

/// O(grid voxels): separable dilations and one flood fill.
[[nodiscard]] ReachableCensus censusReachable(const OccupancyMap& map, const Vec3& robot_m,
                                              const Vec3& box_half_m, CensusScratch& scratch);
/// The same with buffers of its own.
[[nodiscard]] ReachableCensus censusReachable(const OccupancyMap& map, const Vec3& robot_m,
                                              const Vec3& box_half_m);

}  // namespace dep
