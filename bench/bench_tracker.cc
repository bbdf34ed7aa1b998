// Dynamic obstacle tracker micro-benchmarks (one thread): DynamicObstacleTracker::update on
// 160x120 (default) and 640x480 (paper) frames of a room with three walkers in view, as the
// session runs it (the masked frame is then integrated, outside the timed region), a static view
// for comparison, and the trajectory threat checks.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "dep/map/occupancy_map.h"
#include "dep/planning/obstacle_tracker.h"
#include "dep/sim/simulator.h"

namespace dep {
namespace {

void addBox(TriangleMesh* m, const Aabb& b) {
  Isometry3 at = Isometry3::Identity();
  at.translate(b.center());
  m->append(makeBoxMesh(b.size()), at);
}

// A 9 x 14 x 3 m room with a few boxes; the drone hovers at (1, 4, 1) looking along +x. With
// `walkers`, three people cross the view at 2-3.5 m.
Scenario room(const CameraParams& sensor, bool walkers) {
  Scenario s;
  s.name = "bench-tracker";
  s.source = "builtin:bench-tracker";
  s.bounds = Aabb(Vec3(-1, -3, 0), Vec3(8, 11, 3));
  s.sensor = sensor;
  s.start.position_m = Vec3(1, 4, 1);
  TriangleMesh& m = s.world.static_mesh;
  addBox(&m, Aabb(Vec3(-1.2, -3.2, -0.2), Vec3(8.2, 11.2, 0)));
  addBox(&m, Aabb(Vec3(-1.2, -3.2, 3), Vec3(8.2, 11.2, 3.2)));
  addBox(&m, Aabb(Vec3(-1.2, -3, 0), Vec3(-1, 11, 3)));
  addBox(&m, Aabb(Vec3(8, -3, 0), Vec3(8.2, 11, 3)));
  addBox(&m, Aabb(Vec3(-1, -3.2, 0), Vec3(8, -3, 3)));
  addBox(&m, Aabb(Vec3(-1, 11, 0), Vec3(8, 11.2, 3)));
  addBox(&m, Aabb(Vec3(4.5, 2.0, 0), Vec3(5.0, 2.5, 1.2)));
  addBox(&m, Aabb(Vec3(4.0, 5.5, 0.7), Vec3(5.2, 6.3, 0.75)));
  if (walkers) {
    const double xs[] = {2.3, 3.3, 4.3};
    for (int i = 0; i < 3; ++i) {
      WalkerSpec w;
      w.name = std::string(1, static_cast<char>('a' + i));
      w.waypoints_m = {Vec3(xs[i], 1.5 + 0.8 * i, 0), Vec3(xs[i], 7.0 - 0.6 * i, 0)};
      s.world.walkers.push_back(w);
    }
  }
  return s;
}

// A recorded stretch of the session loop: the map and tracker after a warm-up, then the frames.
struct Recording {
  std::optional<OccupancyMap> map;
  DynamicObstacleTracker tracker;
  CameraParams camera;
  std::vector<DepthImage> frames;
};

void applyMask(DepthImage& frame, const std::vector<std::uint8_t>& mask) {
  for (std::size_t k = 0; k < mask.size(); ++k) {
    if (mask[k]) frame.depth_m[k] = std::numeric_limits<float>::quiet_NaN();
  }
}

Recording record(const CameraParams& sensor, bool walkers) {
  const Scenario s = room(sensor, walkers);
  Simulator sim(s, 1);
  Recording rec;
  rec.camera = sensor;
  rec.map.emplace(OccupancyMapParams{}, s.bounds);
  std::vector<std::uint8_t> mask;
  const CameraModel& camera = sim.camera().model();
  // 3 s warm-up (the walkers get tracked), then 2 s recorded.
  while (sim.now_s() < 5.0) {
    auto frame = sim.tick();
    if (!frame) continue;
    if (sim.now_s() > 3.0) {
      rec.frames.push_back(*frame);
      continue;
    }
    (void)rec.tracker.update(*frame, camera, *rec.map, mask);
    applyMask(*frame, mask);
    rec.map->integrate(*frame, camera);
  }
  return rec;
}

// Replays the recording: update (timed) then mask + integrate (not timed), restarting from the
// warm-up state when the frames run out.
void replay(benchmark::State& state, const Recording& rec) {
  const CameraModel camera(rec.camera);
  std::optional<OccupancyMap> map;
  std::optional<DynamicObstacleTracker> tracker;
  std::vector<std::uint8_t> mask;
  std::size_t k = rec.frames.size();
  double dynamic = 0.0, masked = 0.0, confirmed = 0.0;
  DepthImage frame;
  for (auto _ : state) {
    if (k == rec.frames.size()) {
      state.PauseTiming();
      map.emplace(*rec.map);
      tracker.emplace(rec.tracker);
      k = 0;
      state.ResumeTiming();
    }
    const TrackerFrameStats st = tracker->update(rec.frames[k], camera, *map, mask);
    state.PauseTiming();
    dynamic += st.dynamic_points;
    masked += st.masked_pixels;
    confirmed += st.confirmed;
    frame = rec.frames[k++];
    applyMask(frame, mask);
    map->integrate(frame, camera);
    state.ResumeTiming();
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["dynamic_pts"] = dynamic / n;
  state.counters["masked_px"] = masked / n;
  state.counters["confirmed"] = confirmed / n;
}

void BM_TrackerUpdate_160x120_Walkers(benchmark::State& state) {
  static const Recording rec = record(CameraParams{}, true);
  replay(state, rec);
}
BENCHMARK(BM_TrackerUpdate_160x120_Walkers)->Unit(benchmark::kMicrosecond);

void BM_TrackerUpdate_640x480_Walkers(benchmark::State& state) {
  static const Recording rec = record(CameraParams::paper(), true);
  replay(state, rec);
}
BENCHMARK(BM_TrackerUpdate_640x480_Walkers)->Unit(benchmark::kMicrosecond);

void BM_TrackerUpdate_160x120_Static(benchmark::State& state) {
  static const Recording rec = record(CameraParams{}, false);
  replay(state, rec);
}
BENCHMARK(BM_TrackerUpdate_160x120_Static)->Unit(benchmark::kMicrosecond);

void BM_TrackerUpdate_640x480_Static(benchmark::State& state) {
  static const Recording rec = record(CameraParams::paper(), false);
  replay(state, rec);
}
BENCHMARK(BM_TrackerUpdate_640x480_Static)->Unit(benchmark::kMicrosecond);

// A fixed set of obstacles for the threat checks.
class FixedPredictor final : public ObstaclePredictor {
 public:
  explicit FixedPredictor(int n) {
    for (int i = 0; i < n; ++i) {
      TrackedObstacle o;
      o.id = i + 1;
      o.position_m = Vec3(2.0 + 0.7 * i, (i % 2 ? 3.0 : -3.0), 0.9);
      o.velocity_mps = Vec3(0.0, (i % 2 ? -0.8 : 0.8), 0.0);
      o.half_extent_m = Vec3(0.25, 0.25, 0.9);
      o.confirmed = true;
      obstacles_.push_back(o);
    }
  }
  [[nodiscard]] const std::vector<TrackedObstacle>& obstacles() const override {
    return obstacles_;
  }
  [[nodiscard]] Aabb predictBox(const TrackedObstacle& o, double time_s) const override {
    return tracker_.predictBox(o, time_s);
  }

 private:
  std::vector<TrackedObstacle> obstacles_;
  DynamicObstacleTracker tracker_;
};

// A 4 s horizon at 0.1 s against 8 obstacles, along a path that stays clear of them (the worst
// case: every sample is checked).
void BM_FindThreat_8Obstacles(benchmark::State& state) {
  const FixedPredictor pred(8);
  const ThreatParams params;
  const auto robot = [](double t) -> Vec3 { return {0.3 * t, 0.0, 2.5}; };
  for (auto _ : state) {
    benchmark::DoNotOptimize(findThreat(pred, robot, 0.0, Vec3(0.2, 0.2, 0.15), params));
  }
}
BENCHMARK(BM_FindThreat_8Obstacles);

void BM_SegmentThreatened_8Obstacles(benchmark::State& state) {
  const FixedPredictor pred(8);
  const ThreatParams params;
  for (auto _ : state) {
    benchmark::DoNotOptimize(segmentThreatened(pred, Vec3(0, 0, 2.5), Vec3(1.0, 0.5, 2.5), 0.0, 3.7,
                                               0.0, Vec3(0.2, 0.2, 0.15), params));
  }
}
BENCHMARK(BM_SegmentThreatened_8Obstacles);

}  // namespace
}  // namespace dep
