// bench_map: depth-frame integration (DEP vs OctoMap), ESDF updates, dense vs hashed voxel storage.
// Frames are rendered analytically from cluttered rooms (tests/map/analytic_scene.h), so the
// numbers do not depend on the simulator.

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "analytic_scene.h"
#include "dep/geometry/dda.h"
#include "dep/map/esdf.h"
#include "dep/map/occupancy_map.h"
#include "dep/map/reachable_census.h"

namespace dep {
namespace {

constexpr int kFrames = 16;

// A 10 x 8 x 3 m room with 40 boxes and 10 spheres, and kFrames poses looking around it.
struct RoomFrames {
  test::AnalyticScene scene;
  Aabb bounds;
  CameraModel camera;
  std::vector<DepthImage> frames;

  explicit RoomFrames(const CameraParams& params)
      : scene(test::clutteredHall(Vec3(0.0, 0.0, 0.0), Vec3(10.0, 8.0, 3.0), 40, 7)),
        bounds(Vec3(0.0, 0.0, 0.0), Vec3(10.0, 8.0, 3.0)),
        camera(params) {
    Rng rng(11);
    while (static_cast<int>(frames.size()) < kFrames) {
      const Pose pose{Vec3(rng.uniform(1.0, 9.0), rng.uniform(1.0, 7.0), rng.uniform(0.8, 2.2)),
                      rng.uniform(-std::numbers::pi, std::numbers::pi)};
      bool clear = true;
      for (const Aabb& box : scene.boxes) clear = clear && box.distance(pose.position_m) > 0.3;
      if (clear) frames.push_back(scene.render(camera, pose));
    }
  }
};

const RoomFrames& room640() {
  static const RoomFrames f(CameraParams::paper());
  return f;
}
const RoomFrames& room160() {
  static const RoomFrames f(CameraParams{});
  return f;
}

void integrate(benchmark::State& state, const RoomFrames& f) {
  OccupancyMap map(OccupancyMapParams{}, f.bounds);
  MapUpdate update;
  std::size_t i = 0;
  std::int64_t rays = 0;
  for (auto _ : state) {
    map.integrate(f.frames[i++ % f.frames.size()], f.camera, update);
    rays += update.voxels_updated;
    benchmark::DoNotOptimize(update.state_changes);
  }
  state.counters["voxel_updates_per_frame"] =
      static_cast<double>(rays) / static_cast<double>(state.iterations());
}
void BM_Integrate640x480(benchmark::State& state) { integrate(state, room640()); }
void BM_Integrate160x120(benchmark::State& state) { integrate(state, room160()); }
BENCHMARK(BM_Integrate640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Integrate160x120)->Unit(benchmark::kMicrosecond);

octomap::Pointcloud toCloud(const DepthImage& image, const CameraModel& camera) {
  octomap::Pointcloud cloud;
  const Isometry3 t = camera.cameraToWorld(image.body_pose);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const double d = image.at(u, v);
      const Vec3 ray = t.linear() * camera.pixelRay(u, v);
      const Vec3 p = std::isfinite(d)
                         ? Vec3(t.translation() + d * ray)
                         : Vec3(t.translation() + (2.0 * camera.range_m() / ray.norm()) * ray);
      cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                      static_cast<float>(p.z()));
    }
  }
  return cloud;
}

void octomapInsert(benchmark::State& state, const RoomFrames& f, bool discretize) {
  std::vector<octomap::Pointcloud> clouds;
  std::vector<octomap::point3d> origins;
  for (const DepthImage& image : f.frames) {
    clouds.push_back(toCloud(image, f.camera));
    const Vec3 o = f.camera.cameraToWorld(image.body_pose).translation();
    origins.emplace_back(static_cast<float>(o.x()), static_cast<float>(o.y()),
                         static_cast<float>(o.z()));
  }
  octomap::OcTree tree(0.2);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % clouds.size();
    tree.insertPointCloud(clouds[k], origins[k], f.camera.range_m(), false, discretize);
  }
}
void BM_OctomapInsert640x480(benchmark::State& state) { octomapInsert(state, room640(), false); }
void BM_OctomapInsert160x120(benchmark::State& state) { octomapInsert(state, room160(), false); }
void BM_OctomapInsertDiscretized640x480(benchmark::State& state) {
  octomapInsert(state, room640(), true);
}
BENCHMARK(BM_OctomapInsert640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapInsert160x120)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapInsertDiscretized640x480)->Unit(benchmark::kMillisecond);

// ESDF after one 160x120 frame on a 40 x 30 x 3 m map: a lawnmower flight through a cluttered
// hall, every frame seeing new space (the map and field restart when the path is exhausted, so
// no measured frame is a revisit).
const std::vector<DepthImage>& hallFrames(const CameraModel& camera) {
  static const std::vector<DepthImage> frames = [&] {
    const test::AnalyticScene hall =
        test::clutteredHall(Vec3(0.0, 0.0, 0.0), Vec3(40.0, 30.0, 3.0), 400, 3);
    std::vector<DepthImage> out;
    for (int lane = 0; lane < 5; ++lane) {
      const double y = 3.0 + 6.0 * lane;
      const bool east = lane % 2 == 0;
      for (int i = 0; i < 90; ++i) {
        const double x = east ? 1.5 + 0.4 * i : 38.5 - 0.4 * i;
        // Looking along the lane, sweeping about 60 degrees left and right.
        const double yaw = (east ? 0.0 : std::numbers::pi) + 1.0 * std::sin(0.3 * i);
        out.push_back(hall.render(camera, {Vec3(x, y, 1.5), yaw}));
      }
    }
    return out;
  }();
  return frames;
}

void BM_EsdfUpdateAfter160x120Frame(benchmark::State& state) {
  const CameraModel camera{CameraParams{}};
  const Aabb bounds(Vec3(0.0, 0.0, 0.0), Vec3(40.0, 30.0, 3.0));
  const std::vector<DepthImage>& frames = hallFrames(camera);
  auto map = std::make_unique<OccupancyMap>(OccupancyMapParams{}, bounds);
  auto esdf = std::make_unique<Esdf>(*map);
  MapUpdate update;
  std::size_t i = 0;
  std::int64_t recomputed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (i == frames.size()) {
      map = std::make_unique<OccupancyMap>(OccupancyMapParams{}, bounds);
      esdf = std::make_unique<Esdf>(*map);
      i = 0;
    }
    map->integrate(frames[i++], camera, update);
    state.ResumeTiming();
    recomputed += esdf->update(*map, update).count();
  }
  state.counters["voxels_recomputed"] =
      static_cast<double>(recomputed) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_EsdfUpdateAfter160x120Frame)->Unit(benchmark::kMicrosecond);

void BM_EsdfFullRecompute40x30x3(benchmark::State& state) {
  const CameraModel camera{CameraParams{}};
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0.0, 0.0, 0.0), Vec3(40.0, 30.0, 3.0)));
  for (const DepthImage& frame : hallFrames(camera)) map.integrate(frame, camera);
  Esdf esdf(map);
  for (auto _ : state) esdf.recompute(map);
}
BENCHMARK(BM_EsdfFullRecompute40x30x3)->Unit(benchmark::kMillisecond);

// DEP's stop check runs this once per planning iteration (with open_too: the closed and the
// open census; with feet_tops: unknown runs between an occupied voxel and the grid's bottom or
// top closed too, in both): 40 x 30 x 3 m is 450,000 voxels, the size of the office scenario's
// grid.
void BM_ReachableCensus40x30x3(benchmark::State& state) {
  const CameraModel camera{CameraParams{}};
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0.0, 0.0, 0.0), Vec3(40.0, 30.0, 3.0)));
  for (const DepthImage& frame : hallFrames(camera)) map.integrate(frame, camera);
  const Vec3 robot(20.0, 15.0, 1.5);
  const Vec3 half(0.2, 0.2, 0.15);
  CensusScratch scratch;  // as the planner keeps it
  CensusOptions options;  // closing by one voxel; the planner's adds the rest (args 1, 1)
  options.report_sealed = state.range(0) != 0;
  options.close_feet = options.close_tops = options.open_keeps_columns = state.range(1) != 0;
  options.close_reach_voxels = static_cast<int>(state.range(2));
  if (!censusReachable(map, robot, half, scratch, options).valid)
    state.SkipWithError("no free voxel at the robot");
  for (auto _ : state)
    benchmark::DoNotOptimize(censusReachable(map, robot, half, scratch, options));
}
BENCHMARK(BM_ReachableCensus40x30x3)
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({1, 1, 0})
    ->Args({1, 1, 2})
    ->Args({1, 1, 4})
    ->ArgNames({"open_too", "feet_tops", "reach"})
    ->Unit(benchmark::kMillisecond);

// Dense vs hashed storage: the same per-frame free-space ray set (rays to each distinct end
// voxel of a 640x480 frame) applied as log-odds updates to a dense array (with a stamp array for
// the once-per-frame rule) and to std::unordered_map (with a per-frame hash set).
struct RaySet {
  VoxelLattice lattice{0.2};
  Vec3 origin;
  std::vector<Vec3> ends;
};
RaySet raySet() {
  const RoomFrames& f = room640();
  RaySet s;
  const DepthImage& image = f.frames[0];
  const Isometry3 t = f.camera.cameraToWorld(image.body_pose);
  s.origin = t.translation();
  std::unordered_map<std::uint64_t, bool> seen;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const double d = image.at(u, v);
      if (!std::isfinite(d)) continue;
      const Vec3 p = t * (d * f.camera.pixelRay(u, v));
      const VoxelIndex i = s.lattice.indexOf(p);
      const std::uint64_t key = (static_cast<std::uint64_t>(i.x() + 4096) << 42) |
                                (static_cast<std::uint64_t>(i.y() + 4096) << 21) |
                                static_cast<std::uint64_t>(i.z() + 4096);
      if (seen.emplace(key, true).second) s.ends.push_back(s.lattice.center(i));
    }
  }
  return s;
}

void BM_FreeRaysDenseGrid(benchmark::State& state) {
  const RaySet rays = raySet();
  const VoxelBlockRange range = VoxelBlockRange::covering(rays.lattice, room640().bounds);
  std::vector<float> log_odds(static_cast<std::size_t>(range.count()), 0.0f);
  std::vector<std::uint32_t> stamp(log_odds.size(), 0u);
  std::uint32_t frame = 0;
  for (auto _ : state) {
    ++frame;
    for (const Vec3& end : rays.ends) {
      traverseSegment(rays.lattice, rays.origin, end, [&](const VoxelIndex& i) {
        if (!range.contains(i)) return;
        const std::int64_t k = range.linear(i);
        if (stamp[k] == frame) return;
        stamp[k] = frame;
        log_odds[k] = std::max(log_odds[k] - 0.405f, -2.0f);
      });
    }
    benchmark::DoNotOptimize(log_odds.data());
  }
  state.counters["rays"] = static_cast<double>(rays.ends.size());
}
void BM_FreeRaysHashMap(benchmark::State& state) {
  const RaySet rays = raySet();
  std::unordered_map<std::uint64_t, float> log_odds;
  std::unordered_map<std::uint64_t, std::uint32_t> stamp;
  std::uint32_t frame = 0;
  for (auto _ : state) {
    ++frame;
    for (const Vec3& end : rays.ends) {
      traverseSegment(rays.lattice, rays.origin, end, [&](const VoxelIndex& i) {
        const std::uint64_t key = (static_cast<std::uint64_t>(i.x() + 4096) << 42) |
                                  (static_cast<std::uint64_t>(i.y() + 4096) << 21) |
                                  static_cast<std::uint64_t>(i.z() + 4096);
        std::uint32_t& s = stamp[key];
        if (s == frame) return;
        s = frame;
        float& l = log_odds[key];
        l = std::max(l - 0.405f, -2.0f);
      });
    }
    benchmark::DoNotOptimize(log_odds.size());
  }
  state.counters["rays"] = static_cast<double>(rays.ends.size());
}
BENCHMARK(BM_FreeRaysDenseGrid)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FreeRaysHashMap)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dep
