#pragma once
/// @file Conversion of an OccupancyMap to an octomap::OcTree.
/// REQUIRES OCTOMAP: including this header needs OctoMap's include directories and linking
/// ${OCTOMAP_LIBRARIES}; dep::map itself links OctoMap privately and does not pass it on.

#include <octomap/OcTree.h>

#include <memory>

#include "dep/map/occupancy_map.h"

namespace dep {

/// An OcTree with the map's resolution and sensor-model parameters holding every known voxel with
/// its log-odds (unknown voxels are absent; voxels beyond OctoMap's key range, 2^15 voxels from the
/// origin, are left out), inner nodes updated, not pruned.
[[nodiscard]] std::unique_ptr<octomap::OcTree> toOcTree(const OccupancyMap& map);

}  // namespace dep
