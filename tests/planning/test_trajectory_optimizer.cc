// TrajectoryOptimizer (DEP's ESDF-based refinement) against analytic scenes and explicit
// constraint checks:
// - a needless zigzag in open space (D constant, so the straight line is the optimum) gets
//   straight and faster; a straight path optimised for time alone comes back unchanged;
// - a path hugging a wall moves away from it when w_d dominates;
// - a one-voxel tube around the input and a corridor the robot box exactly fills leave almost no
//   feasible move: the result stays feasible and never has a higher objective;
// - short paths, colliding inputs and bad parameters;
// - determinism, and a property test over seeded random halls, paths and parameters where every
//   constraint (box, collision, sensor range and elevation, minimum segment length) and the
//   reported ratios are recomputed independently, for every algorithm.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/geometry/trajectory_time.h"
#include "dep/planning/trajectory_optimizer.h"
#include "optimizer_scenes.h"

namespace dep {
namespace {

constexpr double kTol = 1e-12;

const std::vector<OptimizerAlgorithm> kAllAlgorithms{
    OptimizerAlgorithm::kPatternSearch, OptimizerAlgorithm::kDirectL, OptimizerAlgorithm::kBobyqa,
    OptimizerAlgorithm::kSubplex, OptimizerAlgorithm::kCobyla};

TrajectoryOptimizer makeOptimizer(const test::OptimizerScene& s,
                                  const TrajectoryOptimizerParams& p = {},
                                  const CameraParams& sensor = {}) {
  return TrajectoryOptimizer(*s.collision, *s.esdf, RobotParams{}, MotionModelParams{}, sensor, p);
}

// Intermediate yaws along the outgoing segment (previous yaw when vertical), as the contract says.
std::vector<Pose> withTravelYaws(std::vector<Pose> w) {
  for (std::size_t i = 1; i + 1 < w.size(); ++i) {
    const Vec3 d = w[i + 1].position_m - w[i].position_m;
    w[i].yaw_rad = std::hypot(d.x(), d.y()) > 1e-9 ? std::atan2(d.y(), d.x()) : w[i - 1].yaw_rad;
  }
  return w;
}

double timeOf(const std::vector<Pose>& w) {
  return estimateTrajectoryTime_s(w.front(), std::vector<Pose>(w.begin() + 1, w.end()),
                                  RobotParams{}, MotionModelParams{});
}

double lengthOf(const std::vector<Pose>& w) {
  double l = 0.0;
  for (std::size_t i = 0; i + 1 < w.size(); ++i)
    l += (w[i + 1].position_m - w[i].position_m).norm();
  return l;
}

// Mean capped ESDF distance: every segment sampled at j / k (j < k, k = ceil(length / res)), plus
// the goal.
double meanDistanceOf(const test::OptimizerScene& s, const std::vector<Pose>& w, double cap) {
  const double res = s.map->resolution();
  double sum = 0.0;
  int count = 0;
  auto sample = [&](const Vec3& p) {
    sum += std::clamp(s.esdf->distance(p), 0.0, cap);
    ++count;
  };
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const Vec3 a = w[i].position_m;
    const Vec3 b = w[i + 1].position_m;
    const int k = std::max(1, static_cast<int>(std::ceil((b - a).norm() / res - 1e-9)));
    for (int j = 0; j < k; ++j) sample(a + (b - a) * (static_cast<double>(j) / k));
  }
  sample(w.back().position_m);
  return sum / count;
}

double elevationOf(const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  return std::atan2(std::abs(d.z()), std::hypot(d.x(), d.y()));
}

// Every guarantee of the contract, checked from scratch.
void expectValid(const test::OptimizerScene& s, const std::vector<Pose>& in,
                 const OptimizationResult& r, const TrajectoryOptimizerParams& p,
                 const CameraParams& sensor = {}) {
  const std::vector<Pose>& out = r.waypoints;
  ASSERT_EQ(out.size(), in.size());
  EXPECT_LE(r.evaluations, p.max_evaluations);
  EXPECT_LE(r.objective, r.initial_objective);
  EXPECT_DOUBLE_EQ(r.initial_objective, p.weight_time + p.weight_distance);
  if (in.empty()) return;
  // Start, goal and goal yaw unchanged.
  EXPECT_EQ(out.front().position_m, in.front().position_m);
  EXPECT_EQ(out.front().yaw_rad, in.front().yaw_rad);
  EXPECT_EQ(out.back().position_m, in.back().position_m);
  EXPECT_EQ(out.back().yaw_rad, in.back().yaw_rad);
  if (!r.improved) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      EXPECT_EQ(out[i].position_m, in[i].position_m) << "waypoint " << i;
      EXPECT_EQ(out[i].yaw_rad, in[i].yaw_rad) << "waypoint " << i;
    }
    EXPECT_EQ(r.time_ratio, 1.0);
    EXPECT_EQ(r.length_ratio, 1.0);
    EXPECT_EQ(r.distance_ratio, 1.0);
    EXPECT_EQ(r.objective, r.initial_objective);
    return;
  }
  EXPECT_LT(r.objective, r.initial_objective);
  const double half_vfov = 0.5 * sensor.vfov_deg * std::numbers::pi / 180.0;
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    const Vec3& a = out[i].position_m;
    const Vec3& b = out[i + 1].position_m;
    const double len0 = (in[i + 1].position_m - in[i].position_m).norm();
    const double elev0 = elevationOf(in[i].position_m, in[i + 1].position_m);
    EXPECT_TRUE(s.collision->segmentFree(a, b)) << "segment " << i << " collides";
    EXPECT_GE((b - a).norm(), std::min(p.min_segment_m, len0) - kTol) << "segment " << i;
    EXPECT_LE((b - a).norm(), std::max(sensor.range_m, len0) + kTol) << "segment " << i;
    EXPECT_LE(elevationOf(a, b), std::max(half_vfov, elev0) + kTol) << "segment " << i;
  }
  for (std::size_t i = 1; i + 1 < out.size(); ++i) {
    const Vec3 off = (out[i].position_m - in[i].position_m).cwiseAbs();
    EXPECT_TRUE((off.array() <= p.box_half_m.array() + kTol).all())
        << "waypoint " << i << " left its box by " << off.transpose();
  }
  // Yaws follow the direction of travel.
  const std::vector<Pose> expected = withTravelYaws(out);
  for (std::size_t i = 1; i + 1 < out.size(); ++i) EXPECT_EQ(out[i].yaw_rad, expected[i].yaw_rad);
  // The reported ratios and objective, recomputed.
  const std::vector<Pose> ref = withTravelYaws(in);
  const double tr = timeOf(out) / timeOf(ref);
  const double lr = lengthOf(out) / lengthOf(ref);
  const double dr =
      meanDistanceOf(s, out, p.distance_cap_m) / meanDistanceOf(s, ref, p.distance_cap_m);
  EXPECT_NEAR(r.time_ratio, tr, 1e-9);
  EXPECT_NEAR(r.length_ratio, lr, 1e-9);
  EXPECT_NEAR(r.distance_ratio, dr, 1e-9);
  EXPECT_NEAR(r.objective, p.weight_time * tr + p.weight_distance / dr, 1e-9);
}

std::vector<Vec3> positions(const std::vector<Pose>& w) {
  std::vector<Vec3> out;
  for (const Pose& p : w) out.push_back(p.position_m);
  return out;
}

// Open 10 x 6 x 3 m space without obstacles: every ESDF value is beyond the cap, so D is constant
// and only time matters; the straight line through the same x positions is the optimum.
class OpenSpace : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::boxScene(Aabb(Vec3(0, 0, 0), Vec3(10, 6, 3)), {});
    zigzag_.push_back({Vec3(1.0, 3.0, 1.5), 0.3});
    for (int i = 0; i < 6; ++i) {
      zigzag_.push_back({Vec3(2.0 + i, i % 2 == 0 ? 3.2 : 2.8, 1.5), 0.0});
    }
    zigzag_.push_back({Vec3(8.0, 3.0, 1.5), 1.0});
    zigzag_ = withTravelYaws(zigzag_);
    zigzag_.back().yaw_rad = 1.0;
  }
  test::OptimizerScene scene_;
  std::vector<Pose> zigzag_;
};

TEST_F(OpenSpace, ZigzagGetsStraightAndFaster) {
  const TrajectoryOptimizerParams p;
  const OptimizationResult r = makeOptimizer(scene_, p).optimize(zigzag_);
  expectValid(scene_, zigzag_, r, p);
  ASSERT_TRUE(r.improved);
  EXPECT_LT(r.time_ratio, 1.0);
  EXPECT_LT(r.length_ratio, 1.0);
  EXPECT_NEAR(r.distance_ratio, 1.0, 1e-12);
  // Close to the straight line, and to its time (the optimum).
  std::vector<Pose> straight = zigzag_;
  for (std::size_t i = 1; i + 1 < straight.size(); ++i) straight[i].position_m.y() = 3.0;
  straight = withTravelYaws(straight);
  const double optimum = timeOf(straight) / timeOf(zigzag_);
  EXPECT_LT(optimum, 0.99);  // the zigzag really is slower
  EXPECT_LE(r.time_ratio, optimum + 0.005);
  // The amplitude at least halves (kinks of a few cm cost almost no time: the motion model blends
  // corners within 5 cm, so the time oracle above is the sharper one).
  for (std::size_t i = 1; i + 1 < r.waypoints.size(); ++i) {
    EXPECT_NEAR(r.waypoints[i].position_m.y(), 3.0, 0.1) << "waypoint " << i;
    EXPECT_NEAR(r.waypoints[i].position_m.z(), 1.5, 0.1) << "waypoint " << i;
  }
}

TEST_F(OpenSpace, EveryAlgorithmShortensTheZigzag) {
  for (const OptimizerAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(std::string(toString(a)));
    TrajectoryOptimizerParams p;
    p.algorithm = a;
    const OptimizationResult r = makeOptimizer(scene_, p).optimize(zigzag_);
    expectValid(scene_, zigzag_, r, p);
    EXPECT_TRUE(r.improved);
    EXPECT_LT(r.time_ratio, 1.0);
  }
}

TEST_F(OpenSpace, StraightPathForTimeAloneComesBackUnchanged) {
  std::vector<Pose> straight;
  for (int i = 0; i < 6; ++i) straight.push_back({Vec3(1.0 + 1.1 * i, 3.0, 1.5), 0.0});
  straight.back().yaw_rad = 0.0;
  TrajectoryOptimizerParams p;
  p.weight_time = 1.0;
  p.weight_distance = 0.0;
  const OptimizationResult r = makeOptimizer(scene_, p).optimize(straight);
  expectValid(scene_, straight, r, p);
  EXPECT_FALSE(r.improved);
  EXPECT_GT(r.evaluations, 0);
}

TEST_F(OpenSpace, ShortPathsComeBackUnchanged) {
  const TrajectoryOptimizer opt = makeOptimizer(scene_);
  for (std::size_t n = 0; n <= 2; ++n) {
    SCOPED_TRACE(n);
    const std::vector<Pose> in(zigzag_.begin(), zigzag_.begin() + static_cast<long>(n));
    const OptimizationResult r = opt.optimize(in);
    EXPECT_FALSE(r.improved);
    EXPECT_TRUE(r.input_feasible);
    EXPECT_EQ(r.evaluations, 0);
    expectValid(scene_, in, r, opt.params());
  }
}

TEST_F(OpenSpace, NonFiniteInputComesBackUnchanged) {
  std::vector<Pose> in = zigzag_;
  in[2].position_m.x() = std::nan("");
  const OptimizationResult r = makeOptimizer(scene_).optimize(in);
  EXPECT_FALSE(r.input_feasible);
  EXPECT_FALSE(r.improved);
  EXPECT_EQ(r.evaluations, 0);
  EXPECT_TRUE(std::isnan(r.waypoints[2].position_m.x()));
}

TEST_F(OpenSpace, DeterministicForEveryAlgorithm) {
  for (const OptimizerAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(std::string(toString(a)));
    TrajectoryOptimizerParams p;
    p.algorithm = a;
    const OptimizationResult r1 = makeOptimizer(scene_, p).optimize(zigzag_);
    const OptimizationResult r2 = makeOptimizer(scene_, p).optimize(zigzag_);
    ASSERT_EQ(r1.waypoints.size(), r2.waypoints.size());
    for (std::size_t i = 0; i < r1.waypoints.size(); ++i) {
      EXPECT_EQ(r1.waypoints[i].position_m, r2.waypoints[i].position_m);
      EXPECT_EQ(r1.waypoints[i].yaw_rad, r2.waypoints[i].yaw_rad);
    }
    EXPECT_EQ(r1.objective, r2.objective);
    EXPECT_EQ(r1.evaluations, r2.evaluations);
  }
}

// A wall filling y > 4.0 m at every height; the path runs along it at y = 3.6 (centre 0.5 m
// from the nearest wall voxel centre, below the 1 m cap), so moving away raises D.
TEST(TrajectoryOptimizer, WallHuggingPathMovesAway) {
  const test::OptimizerScene s = test::boxScene(Aabb(Vec3(0, 0, 0), Vec3(10, 6, 3)),
                                                {Aabb(Vec3(-1, 4.0, -1), Vec3(11, 7, 4))});
  std::vector<Pose> in;
  for (int i = 0; i < 8; ++i) in.push_back({Vec3(1.0 + i, 3.6, 1.5), 0.0});
  TrajectoryOptimizerParams p;
  p.weight_time = 0.05;
  p.weight_distance = 0.95;
  for (const OptimizerAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(std::string(toString(a)));
    p.algorithm = a;
    const OptimizationResult r = makeOptimizer(s, p).optimize(in);
    expectValid(s, in, r, p);
    ASSERT_TRUE(r.improved);
    EXPECT_GT(r.distance_ratio, 1.05);
    double mean_y = 0.0;
    for (std::size_t i = 1; i + 1 < in.size(); ++i) {
      EXPECT_LE(r.waypoints[i].position_m.y(), 3.6 + kTol) << "waypoint " << i << " moved closer";
      mean_y += r.waypoints[i].position_m.y() / static_cast<double>(in.size() - 2);
    }
    EXPECT_LT(mean_y, 3.5);
  }
  // The default search uses the whole box: the middle waypoints end at its far side.
  p.algorithm = OptimizerAlgorithm::kPatternSearch;
  const OptimizationResult r = makeOptimizer(s, p).optimize(in);
  EXPECT_GT(r.distance_ratio, 1.2);
  for (std::size_t i = 2; i + 2 < in.size(); ++i) {
    EXPECT_NEAR(r.waypoints[i].position_m.y(), 3.6 - p.box_half_m.y(), 0.03) << "waypoint " << i;
  }
}

// Everything occupied except the voxels the input path sweeps: a tube with walls all around.
TEST(TrajectoryOptimizer, TubeAroundTheInputStaysFeasible) {
  test::OptimizerScene s;
  const Aabb bounds(Vec3(0, 0, 0), Vec3(10, 6, 3));
  s.map = std::make_unique<OccupancyMap>(OccupancyMapParams{}, bounds);
  const VoxelBlockRange& range = s.map->range();
  for (std::int64_t k = 0; k < range.count(); ++k) {
    s.map->setState(range.fromLinear(k), VoxelState::kOccupied);
  }
  std::vector<Pose> in{{Vec3(1.0, 3.0, 1.5), 0.0}, {Vec3(2.0, 3.4, 1.7), 0.0},
                       {Vec3(3.1, 2.7, 1.3), 0.0}, {Vec3(4.0, 3.3, 1.6), 0.0},
                       {Vec3(5.2, 2.9, 1.4), 0.0}, {Vec3(6.1, 3.5, 1.5), 0.0},
                       {Vec3(7.0, 3.0, 1.5), -0.5}};
  in = withTravelYaws(in);
  in.back().yaw_rad = -0.5;
  const test::OptimizerScene probe = test::boxScene(bounds, {});  // for its sweep only
  std::vector<VoxelIndex> swept;
  for (std::size_t i = 0; i + 1 < in.size(); ++i) {
    probe.collision->sweptVoxels(in[i].position_m, in[i + 1].position_m, swept);
    for (const VoxelIndex& v : swept) s.map->setState(v, VoxelState::kFree);
  }
  s.finish();
  ASSERT_TRUE(s.collision->pathFree(positions(in)));
  for (const OptimizerAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(std::string(toString(a)));
    TrajectoryOptimizerParams p;
    p.algorithm = a;
    const OptimizationResult r = makeOptimizer(s, p).optimize(in);
    EXPECT_TRUE(r.input_feasible);
    expectValid(s, in, r, p);
  }
}

// A straight corridor the 0.4 m wide robot box exactly fills in y (0.4 m of free voxels) with
// 0.1 m of play in z; the input zigzags in z within that play and is unevenly spaced.
TEST(TrajectoryOptimizer, CorridorWithoutLateralPlayStaysFeasible) {
  const Aabb bounds(Vec3(0, 0, 0), Vec3(10, 4, 3));
  const Aabb free_box(Vec3(0.4, 1.8, 1.2), Vec3(9.6, 2.2, 1.6));
  test::OptimizerScene s;
  s.map = std::make_unique<OccupancyMap>(OccupancyMapParams{}, bounds);
  const VoxelBlockRange& range = s.map->range();
  for (std::int64_t k = 0; k < range.count(); ++k) {
    const VoxelIndex v = range.fromLinear(k);
    s.map->setState(v, free_box.contains(s.map->lattice().center(v)) ? VoxelState::kFree
                                                                     : VoxelState::kOccupied);
  }
  s.finish();
  std::vector<Pose> in;
  const double xs[] = {1.0, 1.8, 3.0, 3.7, 5.0, 6.2, 7.0, 8.5};
  for (int i = 0; i < 8; ++i) in.push_back({Vec3(xs[i], 2.0, i % 2 == 0 ? 1.36 : 1.44), 0.0});
  in = withTravelYaws(in);
  ASSERT_TRUE(s.collision->pathFree(positions(in)));
  for (const OptimizerAlgorithm a : kAllAlgorithms) {
    SCOPED_TRACE(std::string(toString(a)));
    TrajectoryOptimizerParams p;
    p.algorithm = a;
    const OptimizationResult r = makeOptimizer(s, p).optimize(in);
    expectValid(s, in, r, p);
    for (const Pose& w : r.waypoints) EXPECT_EQ(w.position_m.y(), 2.0);
  }
}

TEST(TrajectoryOptimizer, CollidingInputComesBackUnchanged) {
  const test::OptimizerScene s =
      test::boxScene(Aabb(Vec3(0, 0, 0), Vec3(10, 6, 3)), {Aabb(Vec3(4, 0, 0), Vec3(4.4, 6, 3))});
  std::vector<Pose> in;
  for (int i = 0; i < 6; ++i) in.push_back({Vec3(1.0 + 1.2 * i, 3.0, 1.5), 0.0});
  const OptimizationResult r = makeOptimizer(s).optimize(in);
  EXPECT_FALSE(r.input_feasible);
  EXPECT_FALSE(r.improved);
  EXPECT_EQ(r.evaluations, 0);
  for (std::size_t i = 0; i < in.size(); ++i)
    EXPECT_EQ(r.waypoints[i].position_m, in[i].position_m);
}

// Random halls known only near the path, random DEP-like paths (some segments steeper than the
// camera's half vertical FoV, some longer than the sensor range or shorter than min_segment_m,
// which the contract then loosens to the input's own value) and random parameters.
TEST(TrajectoryOptimizer, RandomInstancesKeepEveryConstraint) {
  int improved = 0;
  int instances = 0;
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    const Aabb bounds(Vec3(0, 0, 0), Vec3(10, 8, 3));
    OccupancyMap full(OccupancyMapParams{}, bounds);
    const std::vector<char> truth = test::hallTruth(full, 12, rng);
    test::revealAround(full, truth, {bounds.center()}, 1e9);
    const CollisionChecker full_cc(full, RobotParams{});
    std::vector<Pose> in;
    const int n = 3 + static_cast<int>(rng.uniformIndex(8));
    if (!test::randomPath(full_cc, rng, n, 0.8, in, 1.0)) continue;
    test::OptimizerScene s;
    s.map = std::make_unique<OccupancyMap>(OccupancyMapParams{}, bounds);
    test::revealAround(*s.map, truth, positions(in), 2.0);
    s.finish();
    if (!s.collision->pathFree(positions(in))) continue;
    ++instances;
    TrajectoryOptimizerParams p;
    p.weight_time = rng.uniform(0.0, 1.0);
    p.weight_distance = 1.0 - p.weight_time;
    p.box_half_m = Vec3(rng.uniform(0.1, 0.5), rng.uniform(0.1, 0.5), rng.uniform(0.1, 0.5));
    p.min_segment_m = rng.uniform(0.3, 1.0);
    p.max_evaluations = 150;
    CameraParams sensor;
    sensor.range_m = rng.uniform(1.0, 4.0);
    sensor.vfov_deg = rng.uniform(40.0, 90.0);
    for (const OptimizerAlgorithm a : kAllAlgorithms) {
      SCOPED_TRACE(std::string(toString(a)));
      p.algorithm = a;
      const OptimizationResult r = makeOptimizer(s, p, sensor).optimize(in);
      EXPECT_TRUE(r.input_feasible);
      expectValid(s, in, r, p, sensor);
      if (a == OptimizerAlgorithm::kPatternSearch && r.improved) ++improved;
    }
  }
  EXPECT_GE(instances, 15);
  // The default search finds something on most instances (the input is rarely a local optimum).
  EXPECT_GE(improved, instances * 3 / 4);
}

TEST(TrajectoryOptimizer, BadParamsNameTheField) {
  const test::OptimizerScene s = test::boxScene(Aabb(Vec3(0, 0, 0), Vec3(4, 4, 3)), {});
  struct Case {
    std::function<void(TrajectoryOptimizerParams&)> set;
    std::string field;
  };
  const std::vector<Case> cases{
      {[](auto& p) { p.weight_time = -0.1; }, "optimizer.weight_time"},
      {[](auto& p) { p.weight_distance = std::nan(""); }, "optimizer.weight_distance"},
      {[](auto& p) { p.weight_time = p.weight_distance = 0.0; }, "optimizer.weight_time"},
      {[](auto& p) { p.box_half_m.x() = 0.0; }, "optimizer.box_half_m.x"},
      {[](auto& p) { p.box_half_m.z() = 6.0; }, "optimizer.box_half_m.z"},
      {[](auto& p) { p.max_evaluations = 0; }, "optimizer.max_evaluations"},
      {[](auto& p) { p.min_segment_m = -1.0; }, "optimizer.min_segment_m"},
      {[](auto& p) { p.distance_cap_m = 0.0; }, "optimizer.distance_cap_m"},
      {[](auto& p) { p.min_step_m = 0.0; }, "optimizer.min_step_m"},
      {[](auto& p) { p.algorithm = static_cast<OptimizerAlgorithm>(42); }, "optimizer.algorithm"},
  };
  for (const Case& c : cases) {
    TrajectoryOptimizerParams p;
    c.set(p);
    try {
      static_cast<void>(makeOptimizer(s, p));
      ADD_FAILURE() << "no ConfigError for " << c.field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
    }
  }
  CameraParams sensor;
  sensor.range_m = -1.0;
  EXPECT_THROW(makeOptimizer(s, {}, sensor), ConfigError);
  RobotParams robot;
  robot.max_speed_mps = 0.0;
  EXPECT_THROW(TrajectoryOptimizer(*s.collision, *s.esdf, robot, MotionModelParams{},
                                   CameraParams{}, TrajectoryOptimizerParams{}),
               ConfigError);
}

TEST(TrajectoryOptimizer, AlgorithmNamesRoundTrip) {
  for (const OptimizerAlgorithm a : kAllAlgorithms) {
    EXPECT_EQ(optimizerAlgorithmFromString(toString(a)), a);
  }
  EXPECT_FALSE(optimizerAlgorithmFromString("gurobi").has_value());
  EXPECT_EQ(TrajectoryOptimizerParams{}.algorithm, OptimizerAlgorithm::kPatternSearch);
}

}  // namespace
}  // namespace dep
