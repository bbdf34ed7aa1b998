#pragma once
/// @file Shortest paths for the robot box through the map's known free space, on the voxel grid:
/// Dijkstra over voxel centres where the box fits (CollisionChecker::isFree), 26-connected, each
/// step's swept box checked (segmentFree). The frontier baseline's paths to frontiers, AEP's
/// global stage and the Oracle's tour legs use it; docs/planning.md.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "dep/core/types.h"
#include "dep/geometry/voxel_lattice.h"

namespace dep {

class CollisionChecker;
class OccupancyMap;

/// One search from a start position over the free-space grid of the checker's map.
/// Deterministic: ties are settled by linear voxel index.
class FreeSpaceSearch {
 public:
  /// Decides, for a voxel the search has just settled (its shortest distance final), whether to
  /// stop the search there. Called once per settled voxel, in order of distance.
  using StopAt = std::function<bool(const VoxelIndex& voxel, double distance_m)>;

  /// Runs Dijkstra from `start` (world [m]) over voxels whose centre is free for `checker`'s box,
  /// each step (to one of the 26 neighbours) taken only if the box sweeps free space, until
  /// `stop_at` returns true or `max_distance_m` is reached. The start itself need not be free:
  /// the robot may stand closer to a surface than the checked box allows, or have voxels in its
  /// box the camera has never seen (straight above or below it); the search then begins at the
  /// voxels next to it where the box fits, or, if there are none, at those two voxels away
  /// horizontally (at most one up or down) whose centre line from the start crosses no occupied
  /// voxel.
  /// O(V log V) in the voxels visited.
  FreeSpaceSearch(const CollisionChecker& checker, const Vec3& start, const StopAt& stop_at = {},
                  double max_distance_m = 1e9);

  /// The same search, stopping once every voxel of `targets` (on the grid; repeats count once)
  /// has been settled, at the first voxel settled if there are none. stoppedAt() is then the
  /// last target settled. Settles exactly what the constructor above does with a stop rule that
  /// counts the targets, without a call per settled voxel.
  FreeSpaceSearch(const CollisionChecker& checker, const Vec3& start,
                  const std::vector<VoxelIndex>& targets, double max_distance_m = 1e9);

  /// The voxel the search stopped at (where stop_at returned true), if any.
  [[nodiscard]] const std::optional<VoxelIndex>& stoppedAt() const { return stopped_; }
  /// True if `voxel` was settled (reached, distance final).
  [[nodiscard]] bool reached(const VoxelIndex& voxel) const;
  /// Shortest distance to `voxel` (settled), else +infinity.
  [[nodiscard]] double distance_m(const VoxelIndex& voxel) const;
  /// The path from the start position to `voxel`'s centre: the start, then voxel centres; empty
  /// if `voxel` was not settled.
  [[nodiscard]] std::vector<Vec3> pathTo(const VoxelIndex& voxel) const;
  /// Number of voxels settled.
  [[nodiscard]] std::size_t settledCount() const { return settled_; }

 private:
  // Sets up the per-voxel buffers; the public constructors then mark targets and run().
  struct Buffers {};
  FreeSpaceSearch(Buffers, const CollisionChecker& checker, const Vec3& start);
  void run(const CollisionChecker& checker, const StopAt& stop_at, double max_distance_m,
           std::int64_t targets_left);

  const OccupancyMap& map_;
  Vec3 start_;
  VoxelBlockRange range_;
  std::vector<float> dist_;           // per linear index; +inf if not reached
  std::vector<std::int32_t> parent_;  // per linear index; -1 for sources / unreached
  std::vector<std::uint8_t> flags_;  // per linear index: settled, box fit checked, box fits, target
  std::optional<VoxelIndex> stopped_;
  std::size_t settled_ = 0;
};

/// Shortens a polyline by skipping points (greedy: from each kept point, on along the path while
/// one free segment for `checker`'s box reaches the next point). Keeps both ends; the first
/// segment is kept as it is if it is not free (a start closer to a surface than the box allows).
/// O(n) segment checks.
[[nodiscard]] std::vector<Vec3> shortcutPath(const CollisionChecker& checker,
                                             const std::vector<Vec3>& path);

}  // namespace dep
