#include "dep/planning/profile_check.h"

#include <algorithm>
#include <vector>

#include "dep/map/occupancy_map.h"

namespace dep {

std::optional<ProfileExit> firstProfileExit(const CollisionChecker& checker,
                                            const TrajectoryProfile& profile, const Vec3& start,
                                            double max_speed_mps,
                                            const ProfileCheckOptions& options) {
  const bool start_free = checker.isFree(start);
  const OccupancyMap& map = checker.map();
  const VoxelLattice& lattice = map.lattice();
  const Vec3 reach = checker.halfExtent_m() + Vec3::Constant(lattice.resolution());
  const VoxelIndex lo = lattice.indexOf(start - reach);
  const VoxelIndex hi = lattice.indexOf(start + reach);
  const auto trusted = [&](const VoxelIndex& v) {
    return (v.array() >= lo.array()).all() && (v.array() <= hi.array()).all();
  };
  // A box that is not free may still hold nothing but trusted unknown voxels.
  std::vector<VoxelIndex> footprint;
  const auto fits = [&](const Vec3& p) {
    if (checker.isFree(p)) return true;
    if (!options.trust_start_surroundings || !map.bounds().contains(p)) return false;
    checker.footprintVoxels(p, footprint);
    return std::none_of(footprint.begin(), footprint.end(), [&](const VoxelIndex& v) {
      const VoxelState st = map.state(v);
      return st == VoxelState::kOccupied || (st == VoxelState::kUnknown && !trusted(v));
    });
  };
  const double dt = 0.05 / std::max(max_speed_mps, 1e-3);
  const double t0 = options.from_s;
  const double t1 = std::min(profile.duration_s(), t0 + options.horizon_s);
  for (double t = t0; t <= t1 + dt; t += dt) {
    const double ts = std::min(t, t1);
    const Vec3 p = profile.sample(ts).position_m;
    if (!start_free && (p - start).norm() < options.skip_near_start_m) continue;
    if (!fits(p)) return ProfileExit{ts, p};
  }
  return std::nullopt;
}

}  // namespace dep
