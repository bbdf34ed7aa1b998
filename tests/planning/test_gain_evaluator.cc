// GainEvaluator against a brute-force evaluation (every unknown voxel of the grid tested for range,
// FoV through CameraModel::inFrustum, and occlusion by an exact segment / voxel-box test against
// every occupied voxel), on random and hall maps; hand-built scenes; yaw interpolation against an
// independent formula; and the update rule (nodes a map change can affect).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/gain_evaluator.h"
#include "planning_maps.h"

namespace dep {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// True if the closed segment [p, q] meets the closed box.
bool segmentHitsBox(const Vec3& p, const Vec3& q, const Aabb& box) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = q - p;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (p[a] < box.min[a] || p[a] > box.max[a]) return false;
      continue;
    }
    double e0 = (box.min[a] - p[a]) / d[a], e1 = (box.max[a] - p[a]) / d[a];
    if (e0 > e1) std::swap(e0, e1);
    t0 = std::max(t0, e0);
    t1 = std::min(t1, e1);
    if (t0 > t1) return false;
  }
  return true;
}

// The definition in gain_evaluator.h, evaluated directly from the origin `o`.
NodeGain bruteForce(const OccupancyMap& map, const Vec3& o, const CameraParams& cam,
                    const GainParams& gp) {
  const int n = gp.yaw_bins;
  const double tan_v = std::tan(0.5 * cam.vfov_deg * std::numbers::pi / 180.0);
  CameraParams gain_cam = cam;
  gain_cam.range_m = 1e6;  // range is tested separately, from o
  gain_cam.mount_offset_m = Vec3::Zero();
  const CameraModel camera(gain_cam);
  const VoxelBlockRange& r = map.range();
  const VoxelLattice& lat = map.lattice();
  std::vector<Aabb> occupied;
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    if (map.state(i) == VoxelState::kOccupied && lat.voxelBox(i).distance(o) <= gp.range_m + 1.0) {
      occupied.push_back(lat.voxelBox(i));
    }
  }
  std::vector<std::int64_t> per_bin(3 * static_cast<std::size_t>(n), 0);
  std::int64_t count[3] = {0, 0, 0};
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    if (map.state(i) != VoxelState::kUnknown) continue;
    const Vec3 c = lat.center(i);
    const Vec3 d = c - o;
    if (d.norm() > gp.range_m) continue;
    if (std::abs(d.z()) > tan_v * std::hypot(d.x(), d.y())) continue;
    bool visible = true;
    for (const Aabb& box : occupied) {
      if (segmentHitsBox(o, c, box)) {
        visible = false;
        break;
      }
    }
    if (!visible) continue;
    const VoxelClass vc = map.classify(i);
    const int cls =
        vc == VoxelClass::kUnknownSurface ? 2 : (vc == VoxelClass::kUnknownFrontier ? 1 : 0);
    ++count[cls];
    for (int b = 0; b < n; ++b) {
      const double yaw = kTwoPi * b / n;
      bool in = false;
      if (gp.fov_model == GainFovModel::kPinhole) {
        in = camera.inFrustum(Pose{o, yaw}, c);
      } else {
        in = std::abs(wrapAngle(std::atan2(d.y(), d.x()) - yaw)) <=
             0.5 * cam.hfov_deg * std::numbers::pi / 180.0;
      }
      if (in) ++per_bin[static_cast<std::size_t>(cls * n + b)];
    }
  }
  NodeGain g;
  const double w[3] = {gp.weight_normal, gp.weight_frontier, gp.weight_surface};
  g.normal = count[0];
  g.frontier = count[1];
  g.surface = count[2];
  g.total = w[0] * static_cast<double>(count[0]) + w[1] * static_cast<double>(count[1]) +
            w[2] * static_cast<double>(count[2]);
  for (int b = 0; b < n; ++b) {
    g.yaw_gains.push_back(w[0] * static_cast<double>(per_bin[static_cast<std::size_t>(b)]) +
                          w[1] * static_cast<double>(per_bin[static_cast<std::size_t>(n + b)]) +
                          w[2] * static_cast<double>(per_bin[static_cast<std::size_t>(2 * n + b)]));
  }
  return g;
}

void expectSameGain(const NodeGain& got, const NodeGain& want, const std::string& what) {
  EXPECT_EQ(got.normal, want.normal) << what;
  EXPECT_EQ(got.frontier, want.frontier) << what;
  EXPECT_EQ(got.surface, want.surface) << what;
  EXPECT_EQ(got.total, want.total) << what;
  EXPECT_EQ(got.yaw_gains, want.yaw_gains) << what;
}

Vec3 randomIn(Rng& rng, const Aabb& b) {
  return {rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
          rng.uniform(b.min.z(), b.max.z())};
}

void compareOnMap(const OccupancyMap& map, const GainParams& gp, Rng& rng, int nodes,
                  const std::string& name) {
  const CameraParams cam;
  const GainEvaluator ev(map, cam, gp);
  std::int64_t seen = 0;
  for (int i = 0; i < nodes; ++i) {
    // Near the centre (the template and its ring inside the grid: the unchecked fast path),
    // anywhere inside, and near or beyond the grid's faces (the bounds-checked path).
    const Aabb centre = Aabb::fromCenterSize(map.bounds().center(), Vec3::Constant(0.6));
    const Vec3 p =
        randomIn(rng, i % 3 == 0 ? centre : map.bounds().inflated(i % 3 == 1 ? -0.2 : 0.5));
    const NodeGain got = ev.evaluate(p);
    const NodeGain want = bruteForce(map, ev.evaluationOrigin(p), cam, gp);
    expectSameGain(got, want, name + " node " + std::to_string(i));
    seen += want.normal + want.frontier + want.surface;
  }
  EXPECT_GT(seen, 0) << name << ": the comparison saw no voxel";
}

TEST(GainEvaluator, MatchesBruteForceOnRandomMaps) {
  Rng rng(31);
  // Tall enough that a node at the centre has its whole 1.5 m template inside the grid.
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(6, 6, 5)));
  GainParams gp;
  gp.range_m = 1.5;
  for (const auto& [p_free, p_occ] :
       {std::pair{0.3, 0.04}, std::pair{0.6, 0.1}, std::pair{0.0, 0.0}, std::pair{0.5, 0.0}}) {
    test::randomStates(map, rng, p_free, p_occ);
    for (const GainFovModel model : {GainFovModel::kPinhole, GainFovModel::kAngular}) {
      gp.fov_model = model;
      compareOnMap(map, gp, rng, 12, "random " + std::to_string(p_free));
    }
  }
}

TEST(GainEvaluator, MatchesBruteForceWithOtherBinsWeightsAndRange) {
  Rng rng(2);
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(8, 8, 7)));
  test::randomStates(map, rng, 0.4, 0.03);
  GainParams gp;
  gp.yaw_bins = 7;
  gp.range_m = 2.2;
  gp.weight_normal = 0.5;
  gp.weight_frontier = 3.0;
  gp.weight_surface = 10.0;
  compareOnMap(map, gp, rng, 6, "7 bins");
  gp = GainParams{};  // the defaults: 32 bins, 3 m
  compareOnMap(map, gp, rng, 4, "defaults");
}

TEST(GainEvaluator, MatchesBruteForceOnPartlyExploredHall) {
  Rng rng(12);
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(10, 8, 6)));
  const std::vector<char> truth = test::hallTruth(map, 40, rng);
  test::revealAround(map, truth, {Vec3(2, 2, 1.5), Vec3(5, 4, 3.0), Vec3(7, 6, 1)}, 2.5);
  GainParams gp;
  gp.range_m = 2.0;
  compareOnMap(map, gp, rng, 12, "hall");
}

TEST(GainEvaluator, OneUnknownVoxelInFront) {
  // Everything free but one voxel 1 m ahead (+x) at the node's height: a frontier voxel (weight
  // 2), seen by the 9 bins within 51.6 degrees of yaw 0 (0, +-11.25, ..., +-45 degrees).
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(4, 4, 3)));
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) map.setState(r.fromLinear(k), VoxelState::kFree);
  const Vec3 node(1.1, 2.1, 1.1);
  map.setState(map.lattice().indexOf(node + Vec3(1.0, 0, 0)), VoxelState::kUnknown);
  const GainEvaluator ev(map, CameraParams{});
  const NodeGain g = ev.evaluate(node);
  EXPECT_EQ(g.frontier, 1);
  EXPECT_EQ(g.normal + g.surface, 0);
  EXPECT_EQ(g.total, 2.0);
  ASSERT_EQ(g.yaw_gains.size(), 32u);
  for (int b = 0; b < 32; ++b) {
    const bool in = b <= 4 || b >= 28;
    EXPECT_EQ(g.yaw_gains[static_cast<std::size_t>(b)], in ? 2.0 : 0.0) << "bin " << b;
  }
  EXPECT_DOUBLE_EQ(interpolateYawGain(g.yaw_gains, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(interpolateYawGain(g.yaw_gains, std::numbers::pi), 0.0);
}

TEST(GainEvaluator, WallOccludesAndHoleLetsThrough) {
  // Free up to a wall at x in [2.0, 2.2), unknown behind it, node at x = 1.1. The map reaches
  // 3.4 m below x = 0 so that the node's template lies inside the grid (the unchecked path).
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-3.4, -0.4, -2), Vec3(6, 6.6, 5)));
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    map.setState(i, i.x() < 10 ? VoxelState::kFree
                               : (i.x() == 10 ? VoxelState::kOccupied : VoxelState::kUnknown));
  }
  const Vec3 node(1.1, 3.1, 1.5);
  GainParams gp;
  gp.range_m = 3.0;
  const GainEvaluator ev(map, CameraParams{}, gp);
  EXPECT_EQ(ev.evaluate(node).total, 0.0);
  // A 2 x 2 voxel hole at the node's height straight ahead.
  for (int y = 15; y <= 16; ++y) {
    for (int z = 7; z <= 8; ++z) map.setState(VoxelIndex(10, y, z), VoxelState::kFree);
  }
  const NodeGain g = ev.evaluate(node);
  EXPECT_GT(g.total, 0.0);
  expectSameGain(g, bruteForce(map, ev.evaluationOrigin(node), CameraParams{}, gp), "hole");
  // Only cameras facing the hole see anything.
  EXPECT_GT(g.yaw_gains[0], 0.0);
  EXPECT_EQ(g.yaw_gains[16], 0.0);
  EXPECT_EQ(g.yaw_gains[8], 0.0);
}

TEST(GainEvaluator, OriginIsInTheNodesVoxel) {
  const OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-2, -2, -2), Vec3(2, 2, 2)));
  const GainEvaluator ev(map, CameraParams{});
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p = randomIn(rng, map.bounds());
    const Vec3 o = ev.evaluationOrigin(p);
    EXPECT_EQ(map.lattice().indexOf(o), map.lattice().indexOf(p));
    EXPECT_LT((o - map.lattice().center(map.lattice().indexOf(p))).norm(), 0.05 * 0.2);
  }
  EXPECT_GT(ev.candidateCount(), 1000u);
  EXPECT_GE(ev.templateSize(), ev.candidateCount());
}

TEST(GainEvaluator, PinholeBinsAreASubsetOfAngularBins) {
  Rng rng(5);
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(6, 6, 3)));
  test::randomStates(map, rng, 0.3, 0.03);
  GainParams pin, ang;
  ang.fov_model = GainFovModel::kAngular;
  const GainEvaluator ep(map, CameraParams{}, pin), ea(map, CameraParams{}, ang);
  for (int i = 0; i < 5; ++i) {
    const Vec3 p = randomIn(rng, map.bounds());
    const NodeGain gp = ep.evaluate(p), ga = ea.evaluate(p);
    EXPECT_EQ(gp.total, ga.total);  // the 360-degree gain does not depend on the model
    for (std::size_t b = 0; b < gp.yaw_gains.size(); ++b) {
      EXPECT_LE(gp.yaw_gains[b], ga.yaw_gains[b]);
      EXPECT_LE(ga.yaw_gains[b], ga.total);
    }
  }
}

// The interpolation written differently: a tent of width one bin around every bin centre.
double tentInterpolation(const std::vector<double>& g, double yaw) {
  const double step = kTwoPi / static_cast<double>(g.size());
  double sum = 0.0;
  for (std::size_t b = 0; b < g.size(); ++b) {
    const double off = std::abs(wrapAngle(yaw - step * static_cast<double>(b)));
    sum += g[b] * std::max(0.0, 1.0 - off / step);
  }
  return sum;
}

TEST(YawGain, InterpolationWrapsAround) {
  std::vector<double> g(32);
  Rng rng(3);
  for (double& x : g) x = rng.uniform(0.0, 100.0);
  const double step = kTwoPi / 32;
  // Exactly on bins, halfway, and across the wrap from bin 31 to bin 0.
  for (int b = 0; b < 32; ++b)
    EXPECT_NEAR(interpolateYawGain(g, b * step), g[static_cast<std::size_t>(b)], 1e-9);
  EXPECT_NEAR(interpolateYawGain(g, 0.5 * step), 0.5 * (g[0] + g[1]), 1e-9);
  EXPECT_NEAR(interpolateYawGain(g, 31.5 * step), 0.5 * (g[31] + g[0]), 1e-9);
  EXPECT_NEAR(interpolateYawGain(g, -0.5 * step), 0.5 * (g[31] + g[0]), 1e-9);
  EXPECT_NEAR(interpolateYawGain(g, kTwoPi - 1e-15), g[0], 1e-9);
  EXPECT_NEAR(interpolateYawGain(g, -1e-17), g[0], 1e-9);
  EXPECT_NEAR(interpolateYawGain(g, kTwoPi), g[0], 1e-9);
  EXPECT_NEAR(interpolateYawGain(g, 7 * kTwoPi + 3 * step), g[3], 1e-9);
  for (int i = 0; i < 2000; ++i) {
    const double yaw = rng.uniform(-20.0, 20.0);
    EXPECT_NEAR(interpolateYawGain(g, yaw), tentInterpolation(g, yaw), 1e-9) << yaw;
  }
  EXPECT_EQ(interpolateYawGain({}, 1.0), 0.0);
  EXPECT_EQ(interpolateYawGain({5.0}, 2.0), 5.0);
  RoadmapNode n;
  EXPECT_EQ(gainAtYaw(n, 0.3), 0.0);
  n.yaw_gains = g;
  EXPECT_EQ(gainAtYaw(n, 0.3), interpolateYawGain(g, 0.3));
}

TEST(YawGain, BestBin) {
  const YawGain best = bestYawBin({1.0, 5.0, 3.0, 5.0});
  EXPECT_EQ(best.bin, 1);
  EXPECT_EQ(best.gain, 5.0);
  EXPECT_DOUBLE_EQ(best.yaw_rad, 0.5 * std::numbers::pi);
  EXPECT_EQ(bestYawBin({}).gain, 0.0);
}

TEST(GainEvaluator, UpdateRuleNeverMissesAChangedNode) {
  Rng rng(77);
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(12, 10, 6)));
  test::randomStates(map, rng, 0.4, 0.03);
  GainParams gp;
  gp.range_m = 2.0;
  const GainEvaluator ev(map, CameraParams{}, gp);
  EXPECT_GT(ev.influenceRadius_m(), gp.range_m);
  EXPECT_LT(ev.influenceRadius_m(), gp.range_m + 3 * std::sqrt(3.0) * map.resolution());
  Roadmap rm;
  for (int i = 0; i < 150; ++i) rm.addNode(randomIn(rng, map.bounds()));
  for (NodeId id = 0; id < 150; ++id) ev.evaluateNode(rm, id, 1.0);
  int changed_total = 0;
  for (int trial = 0; trial < 10; ++trial) {
    // Change a random small box of voxels.
    const VoxelIndex lo = map.lattice().indexOf(randomIn(rng, map.bounds()));
    MapUpdate update;
    for (int dz = 0; dz < 2; ++dz) {
      for (int dy = 0; dy < 3; ++dy) {
        for (int dx = 0; dx < 3; ++dx) {
          const VoxelIndex i = lo + VoxelIndex(dx, dy, dz);
          const auto s = static_cast<VoxelState>(rng.uniformIndex(3));
          map.setState(i, s, update);
        }
      }
    }
    const std::vector<NodeId> affected = ev.nodesAffectedBy(rm, update.changed_box);
    ASSERT_TRUE(std::is_sorted(affected.begin(), affected.end()));
    // Exactly the nodes within the influence radius of the box.
    std::vector<NodeId> within;
    for (NodeId id = 0; id < 150; ++id) {
      if (update.changed_box.distance(rm.node(id).position_m) <= ev.influenceRadius_m()) {
        within.push_back(id);
      }
    }
    if (!update.empty()) {
      EXPECT_EQ(affected, within);
    }
    // Every node whose gain actually changed is among them.
    for (NodeId id = 0; id < 150; ++id) {
      const NodeGain g = ev.evaluate(rm.node(id).position_m);
      if (g.total != rm.node(id).gain || g.yaw_gains != rm.node(id).yaw_gains) {
        ++changed_total;
        EXPECT_TRUE(std::binary_search(affected.begin(), affected.end(), id)) << "node " << id;
      }
    }
    const std::size_t marked = ev.markNodesAffectedBy(rm, update);
    EXPECT_EQ(marked, update.empty() ? 0u : affected.size());
    for (const NodeId id : affected) {
      if (!update.empty()) {
        EXPECT_TRUE(rm.node(id).needs_update);
      }
      ev.evaluateNode(rm, id, 2.0);
      EXPECT_FALSE(rm.node(id).needs_update);
    }
  }
  EXPECT_GT(changed_total, 0);
  EXPECT_TRUE(ev.nodesAffectedBy(rm, Aabb()).empty());
}

TEST(GainEvaluator, InfluenceRadiusBoundsEveryChange) {
  // Single-voxel changes near the edge of the gain sphere, on a free map with scattered unknown
  // and occupied voxels: whenever the gain changes, the node is reported as affected.
  Rng rng(13);
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(8, 8, 8)));
  test::randomStates(map, rng, 0.9, 0.02);
  GainParams gp;
  gp.range_m = 2.0;
  const GainEvaluator ev(map, CameraParams{}, gp);
  int changed = 0, changed_near_edge = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Roadmap rm;
    const NodeId id =
        rm.addNode(Vec3(rng.uniform(3.5, 4.5), rng.uniform(3.5, 4.5), rng.uniform(3.5, 4.5)));
    const Vec3 p = rm.node(id).position_m;
    const NodeGain before = ev.evaluate(p);
    // A voxel whose centre lies 1.7 - 2.6 m from the node, in a random direction.
    Vec3 dir(rng.normal(0, 1), rng.normal(0, 0.3), rng.normal(0, 1));
    dir.normalize();
    const VoxelIndex v = map.lattice().indexOf(p + dir * rng.uniform(1.7, 2.6));
    const VoxelState old_state = map.state(v);
    MapUpdate update;
    map.setState(v, old_state == VoxelState::kUnknown ? VoxelState::kFree : VoxelState::kUnknown,
                 update);
    const NodeGain after = ev.evaluate(p);
    if (after.total != before.total || after.yaw_gains != before.yaw_gains) {
      ++changed;
      const double d = update.changed_box.distance(p);
      changed_near_edge += d > gp.range_m - 0.2 ? 1 : 0;
      EXPECT_LE(d, ev.influenceRadius_m());
      EXPECT_EQ(ev.nodesAffectedBy(rm, update.changed_box), std::vector<NodeId>{id});
    }
    map.setState(v, old_state);
  }
  EXPECT_GT(changed, 20);
  EXPECT_GT(changed_near_edge, 0);

  // The farthest kind of influence, built on purpose: the node at the back corner of its voxel, an
  // unknown voxel 10 voxels ahead (just inside the 2 m range) and its far neighbour turning
  // occupied (frontier -> surface). That neighbour's box is 2.2 m from the node.
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) map.setState(r.fromLinear(k), VoxelState::kFree);
  const Vec3 p(20 * 0.2 + 1e-6, 20.5 * 0.2, 20.5 * 0.2);
  map.setState(VoxelIndex(30, 20, 20), VoxelState::kUnknown);
  Roadmap rm;
  rm.addNode(p);
  const NodeGain before = ev.evaluate(p);
  EXPECT_EQ(before.frontier, 1);
  MapUpdate update;
  map.setState(VoxelIndex(31, 20, 20), VoxelState::kOccupied, update);
  const NodeGain after = ev.evaluate(p);
  EXPECT_EQ(after.surface, 1);
  EXPECT_NEAR(update.changed_box.distance(p), 2.2, 1e-5);
  EXPECT_EQ(ev.nodesAffectedBy(rm, update.changed_box), std::vector<NodeId>{0});
}

TEST(GainEvaluator, ParamsValidation) {
  const OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(2, 2, 2)));
  auto message = [&](const GainParams& gp, const CameraParams& cam = {}) {
    try {
      const GainEvaluator ev(map, cam, gp);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  GainParams gp;
  gp.yaw_bins = 0;
  EXPECT_NE(message(gp).find("gain.yaw_bins"), std::string::npos);
  gp = {};
  gp.weight_surface = -1;
  EXPECT_NE(message(gp).find("gain.weight_surface"), std::string::npos);
  gp = {};
  gp.range_m = 4.5;  // above the 4 m sensor
  EXPECT_NE(message(gp).find("gain.range_m"), std::string::npos);
  CameraParams far;
  far.range_m = 30.0;
  gp.range_m = 15.0;  // 75 voxels of radius at 0.2 m
  EXPECT_NE(message(gp, far).find("gain.range_m"), std::string::npos);
  EXPECT_EQ(message(GainParams{}), "no error");
}

}  // namespace
}  // namespace dep
