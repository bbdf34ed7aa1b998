// Simulator micro-benchmarks (one thread). The depth-render targets are < 1 ms at 160x120 and
// < 5 ms at 640x480 on the paper's cafe world. Worlds come from $DEP_WORLDS_DIR (default
// ../shared/worlds); without them the cafe benchmarks are skipped and a synthetic room is used.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <vector>

#include "dep/core/paths.h"
#include "dep/geometry/trajectory_time.h"
#include "dep/sim/gazebo_loader.h"
#include "dep/sim/ground_truth.h"
#include "dep/sim/ray_scene.h"
#include "dep/sim/simulator.h"
#include "runtime_test_util.h"

namespace dep {
namespace {

// The cafe world, loaded once per process (nullptr if the worlds folder is absent).
const TriangleMesh* cafeMesh() {
  static const std::unique_ptr<TriangleMesh> mesh = []() -> std::unique_ptr<TriangleMesh> {
    const std::filesystem::path root = worldsDir(DEP_DEFAULT_WORLDS_DIR);
    const std::filesystem::path file = root / "worlds/drone_gazebo/cafe.world";
    if (!std::filesystem::exists(file)) return nullptr;
    GazeboLoadOptions opt;
    opt.model_paths = {root / "models"};
    return std::make_unique<TriangleMesh>(loadGazeboWorld(file, opt).static_mesh);
  }();
  return mesh.get();
}

const RayScene* cafeScene() {
  static const std::unique_ptr<RayScene> scene = []() -> std::unique_ptr<RayScene> {
    const TriangleMesh* m = cafeMesh();
    return m ? std::make_unique<RayScene>(*m) : nullptr;
  }();
  return scene.get();
}

// A furnished synthetic room (walls, floor, ceiling, 40 boxes): a stand-in without the worlds.
TriangleMesh syntheticRoom() {
  TriangleMesh m;
  test::addBox(&m, Aabb(Vec3(-5, -12, -0.2), Vec3(5, 12, 0)));
  test::addBox(&m, Aabb(Vec3(-5, -12, 2.8), Vec3(5, 12, 3.0)));
  test::addBox(&m, Aabb(Vec3(-5.2, -12, 0), Vec3(-5, 12, 2.8)));
  test::addBox(&m, Aabb(Vec3(5, -12, 0), Vec3(5.2, 12, 2.8)));
  test::addBox(&m, Aabb(Vec3(-5, -12.2, 0), Vec3(5, -12, 2.8)));
  test::addBox(&m, Aabb(Vec3(-5, 12, 0), Vec3(5, 12.2, 2.8)));
  Rng rng(1);
  for (int i = 0; i < 40; ++i) {
    const Vec3 c(rng.uniform(-4.5, 4.5), rng.uniform(-11.5, 11.5), 0.0);
    test::addBox(&m, Aabb(c + Vec3(-0.4, -0.4, 0), c + Vec3(0.4, 0.4, rng.uniform(0.5, 1.5))));
  }
  return m;
}

// Poses along the cafe's long axis at the paper's start height, yawing around.
std::vector<Pose> cafePoses() {
  std::vector<Pose> poses;
  for (int i = 0; i < 16; ++i) {
    Pose p;
    p.position_m = Vec3(0.3 - 0.2 * (i % 4), 6.0 - 1.0 * i, 1.0);
    p.yaw_rad = -std::numbers::pi + 2 * std::numbers::pi * i / 16.0;
    poses.push_back(p);
  }
  return poses;
}

void renderLoop(benchmark::State& state, const RayScene& scene, const CameraParams& params) {
  const CameraModel cam(params);
  const std::vector<Pose> poses = cafePoses();
  DepthImage img;
  std::size_t k = 0;
  for (auto _ : state) {
    scene.renderDepth(cam, poses[k++ % poses.size()], &img);
    benchmark::DoNotOptimize(img.depth_m.data());
  }
  state.SetItemsProcessed(state.iterations() * params.width_px * params.height_px);
  // Fraction of pixels with a return over the pose set (outside the timed loop).
  std::int64_t hits = 0;
  for (const Pose& p : poses) {
    scene.renderDepth(cam, p, &img);
    for (const float d : img.depth_m) hits += std::isfinite(d);
  }
  state.counters["hit_fraction"] =
      static_cast<double>(hits) /
      (static_cast<double>(poses.size()) * static_cast<double>(img.depth_m.size()));
}

CameraParams sizeParams(const benchmark::State& state) {
  CameraParams p = state.range(0) == 640 ? CameraParams::paper() : CameraParams{};
  return p;
}

void BM_RenderDepthCafe(benchmark::State& state) {
  const RayScene* scene = cafeScene();
  if (!scene) {
    state.SkipWithError("cafe world not found (set DEP_WORLDS_DIR)");
    return;
  }
  state.counters["triangles"] = static_cast<double>(scene->staticMesh().triangleCount());
  renderLoop(state, *scene, sizeParams(state));
}
BENCHMARK(BM_RenderDepthCafe)->Arg(160)->Arg(640)->Unit(benchmark::kMicrosecond);

// The same with five walker boxes around the poses (the dynamic scene and tile culling).
void BM_RenderDepthCafeWithWalkers(benchmark::State& state) {
  const RayScene* scene = cafeScene();
  if (!scene) {
    state.SkipWithError("cafe world not found (set DEP_WORLDS_DIR)");
    return;
  }
  RayScene& mutable_scene = const_cast<RayScene&>(*scene);
  std::vector<Aabb> boxes;
  for (int i = 0; i < 5; ++i) {
    const Vec3 base(-1.0 + 0.5 * i, 4.0 - 3.0 * i, 0.0);
    boxes.push_back(Aabb(base - Vec3(0.25, 0.25, 0), base + Vec3(0.25, 0.25, 1.8)));
  }
  mutable_scene.setDynamicBoxes(boxes);
  renderLoop(state, *scene, sizeParams(state));
  mutable_scene.setDynamicBoxes({});
}
BENCHMARK(BM_RenderDepthCafeWithWalkers)->Arg(160)->Arg(640)->Unit(benchmark::kMicrosecond);

void BM_RenderDepthSynthetic(benchmark::State& state) {
  static const RayScene scene(syntheticRoom());
  renderLoop(state, scene, sizeParams(state));
}
BENCHMARK(BM_RenderDepthSynthetic)->Arg(160)->Arg(640)->Unit(benchmark::kMicrosecond);

void BM_BuildCafeScene(benchmark::State& state) {
  const TriangleMesh* mesh = cafeMesh();
  if (!mesh) {
    state.SkipWithError("cafe world not found (set DEP_WORLDS_DIR)");
    return;
  }
  for (auto _ : state) {
    RayScene scene(*mesh);
    benchmark::DoNotOptimize(&scene);
  }
}
BENCHMARK(BM_BuildCafeScene)->Unit(benchmark::kMillisecond);

void BM_SetDynamicBoxes(benchmark::State& state) {
  static RayScene scene(syntheticRoom());
  std::vector<Aabb> boxes(static_cast<std::size_t>(state.range(0)));
  double t = 0.0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const double a = t + static_cast<double>(i);
      const Vec3 base(std::sin(a), std::cos(a), 0.0);
      boxes[i] = Aabb(base - Vec3(0.25, 0.25, 0), base + Vec3(0.25, 0.25, 1.8));
    }
    t += 0.01;
    scene.setDynamicBoxes(boxes);
  }
}
BENCHMARK(BM_SetDynamicBoxes)->Arg(5)->Arg(16)->Unit(benchmark::kMicrosecond);

// The per-physics-step clearance metric: exact robot-box distance to the static geometry.
void BM_StaticClearanceCafe(benchmark::State& state) {
  const RayScene* scene = cafeScene();
  if (!scene) {
    state.SkipWithError("cafe world not found (set DEP_WORLDS_DIR)");
    return;
  }
  Rng rng(3);
  std::vector<Aabb> boxes;
  for (int i = 0; i < 256; ++i) {
    const Vec3 c(rng.uniform(-4.5, 4.5), rng.uniform(-11.5, 11.5), rng.uniform(0.5, 2.0));
    boxes.push_back(Aabb::fromCenterSize(c, Vec3(0.4, 0.4, 0.3)));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scene->distanceToStatic(boxes[k++ % boxes.size()], 4.0));
  }
}
BENCHMARK(BM_StaticClearanceCafe)->Unit(benchmark::kMicrosecond);

void BM_GroundTruthCafe(benchmark::State& state) {
  const RayScene* scene = cafeScene();
  if (!scene) {
    state.SkipWithError("cafe world not found (set DEP_WORLDS_DIR)");
    return;
  }
  const Aabb bounds(Vec3(-5.2, -12.3, 0.0), Vec3(5.2, 12.3, 3.0));
  std::int64_t members = 0;
  for (auto _ : state) {
    const GroundTruth truth(*scene, RobotParams{}, bounds, 0.2);
    const ObservableSet o = truth.observableSet(Vec3(0.3, 6.0, 1.0));
    members = o.free_count + o.occupied_count;
    benchmark::DoNotOptimize(members);
  }
  state.counters["O_voxels"] = static_cast<double>(members);
}
BENCHMARK(BM_GroundTruthCafe)->Unit(benchmark::kMillisecond);

void BM_TrajectoryEstimate(benchmark::State& state) {
  Rng rng(5);
  std::vector<Pose> wps(static_cast<std::size_t>(state.range(0)));
  for (Pose& p : wps) {
    p.position_m = Vec3(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0.5, 2));
    p.yaw_rad = rng.uniform(-3, 3);
  }
  const RobotParams robot;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimateTrajectoryTime_s(Pose{}, wps, robot));
  }
}
BENCHMARK(BM_TrajectoryEstimate)->Arg(2)->Arg(10)->Arg(50);

// One physics step of the simulator at 50 Hz with five walkers (frames included at their rate).
void BM_SimulatorTickCafe(benchmark::State& state) {
  const TriangleMesh* mesh = cafeMesh();
  if (!mesh) {
    state.SkipWithError("cafe world not found (set DEP_WORLDS_DIR)");
    return;
  }
  Scenario s;
  s.name = "cafe";
  s.bounds = Aabb(Vec3(-5.2, -12.3, 0.0), Vec3(5.2, 12.3, 3.0));
  s.start.position_m = Vec3(0.3, 6.0, 1.0);
  s.world.static_mesh = *mesh;
  if (state.range(0) == 640) s.sensor = CameraParams::paper();
  for (int i = 0; i < 5; ++i) {
    WalkerSpec w;
    w.name = "p" + std::to_string(i);
    w.waypoints_m = {Vec3(-3.5 + 1.5 * i, 2.0, 0.0), Vec3(-3.5 + 1.5 * i, -8.0, 0.0)};
    s.world.walkers.push_back(w);
  }
  Simulator sim(s, 1);
  sim.vehicle().commandYawScan(1e6);
  for (auto _ : state) benchmark::DoNotOptimize(sim.tick());
}
BENCHMARK(BM_SimulatorTickCafe)->Arg(160)->Arg(640)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dep
