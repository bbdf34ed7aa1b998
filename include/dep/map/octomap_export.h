#pragma once
/// @file Export of an OccupancyMap to OctoMap's binary .bt format (for octovis and other tools).
/// No OctoMap types appear here; see octomap_conversion.h for building an octomap::OcTree.

#include <filesystem>

#include "dep/map/occupancy_map.h"

namespace dep {

/// Writes the known voxels of `map` to `path` as an OctoMap binary tree (.bt: same resolution,
/// free/occupied only, unknown voxels absent; voxels beyond OctoMap's key range, 2^15 voxels from
/// the origin, are left out). Writes a temporary file next to `path` and renames
/// it, so a failed write leaves nothing behind. Throws ConfigError naming the path if it cannot be
/// written.
void writeOctomapBinary(const OccupancyMap& map, const std::filesystem::path& path);

}  // namespace dep
