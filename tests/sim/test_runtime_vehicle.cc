// Vehicle and the trajectory time model: limits at every step, goal reached, yaw while
// translating, corner blending bounds, and measured time == estimate.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/geometry/trajectory_time.h"
#include "dep/sim/vehicle.h"
#include "runtime_test_util.h"

namespace dep {
namespace {

constexpr double kPi = std::numbers::pi;

struct Sample {
  double t;
  MotionState s;
};

// Steps until idle (or t_max); the first sample is the state before stepping.
std::vector<Sample> run(Vehicle& veh, double dt, double t_max = 600.0) {
  std::vector<Sample> out{{0.0, veh.state()}};
  double t = 0.0;
  while (!veh.idle() && t < t_max) {
    veh.step(dt);
    t += dt;
    out.push_back({t, veh.state()});
  }
  return out;
}

void expectWithinLimits(const std::vector<Sample>& s, const RobotParams& r, double dt) {
  constexpr double kTol = 1e-9;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const MotionState& x = s[i].s;
    ASSERT_LE(x.velocity_mps.norm(), r.max_speed_mps + kTol) << "t=" << s[i].t;
    ASSERT_LE(std::abs(x.yaw_rate_radps), r.max_yaw_rate_radps + kTol) << "t=" << s[i].t;
    if (i == 0) continue;
    const MotionState& p = s[i - 1].s;
    const double h = s[i].t - s[i - 1].t;
    ASSERT_LE((x.position_m - p.position_m).norm(), r.max_speed_mps * h + kTol) << "t=" << s[i].t;
    ASSERT_LE(std::abs(x.yaw_rad - p.yaw_rad), r.max_yaw_rate_radps * h + kTol) << "t=" << s[i].t;
    ASSERT_LE((x.velocity_mps - p.velocity_mps).norm(), r.max_accel_mps2 * h + kTol)
        << "t=" << s[i].t;
    ASSERT_LE(std::abs(x.yaw_rate_radps - p.yaw_rate_radps), r.max_yaw_accel_radps2 * h + kTol)
        << "t=" << s[i].t;
  }
  (void)dt;
}

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double distanceToPolyline(const Vec3& p, const std::vector<Vec3>& line) {
  double best = (p - line.front()).norm();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    best = std::min(best, distanceToSegment(p, line[i], line[i + 1]));
  }
  return best;
}

Pose pose(double x, double y, double z, double yaw = 0.0) {
  Pose p;
  p.position_m = Vec3(x, y, z);
  p.yaw_rad = yaw;
  return p;
}

TEST(TrajectoryTime, AnalyticStraightLineAndYaw) {
  const RobotParams r;
  // 1 m from rest to rest: 0.6 s up to 0.3 m/s (0.09 m), 0.82 m cruise, 0.6 s down.
  const double straight = 0.6 + 0.82 / 0.3 + 0.6;
  EXPECT_NEAR(estimateTrajectoryTime_s(pose(0, 0, 1), {pose(1, 0, 1)}, r), straight, 1e-9);
  // 90 deg in place: 0.5 s up to 0.8 rad/s (0.2 rad), cruise, 0.5 s down.
  const double yaw90 = 1.0 + (kPi / 2 - 0.4) / 0.8;
  EXPECT_NEAR(estimateTrajectoryTime_s(pose(0, 0, 1), {pose(0, 0, 1, kPi / 2)}, r), yaw90, 1e-9);
  // Translating and yawing together: the slower channel sets the time (here translation).
  EXPECT_NEAR(estimateTrajectoryTime_s(pose(0, 0, 1), {pose(1, 0, 1, kPi / 2)}, r), straight, 1e-9);
  // Yaw dominates a short hop with a large turn: the time of the 3 rad turn.
  const double yaw3 = 1.0 + (3.0 - 0.4) / 0.8;
  EXPECT_NEAR(estimateTrajectoryTime_s(pose(0, 0, 1), {pose(0.1, 0, 1, 3.0)}, r), yaw3, 1e-9);
  // Shortest turn: from 3 rad to -3 rad is 0.283 rad the other way, not 6 rad.
  EXPECT_LT(estimateTrajectoryTime_s(pose(0, 0, 1, 3.0), {pose(0, 0, 1, -3.0)}, r), 1.5);
  EXPECT_EQ(estimateTrajectoryTime_s(pose(0, 0, 1), {}, r), 0.0);
  const auto times = estimateWaypointTimes_s(pose(0, 0, 1), {pose(1, 0, 1), pose(2, 0, 1)}, r);
  ASSERT_EQ(times.size(), 2u);
  // Collinear waypoints: no slowdown, the middle one is passed at 1/0.3 s + 0.3 s (lag of the
  // ramp).
  EXPECT_NEAR(times[0], 0.6 + (1.0 - 0.09) / 0.3, 1e-9);
  EXPECT_NEAR(times[1], 0.6 + 1.82 / 0.3 + 0.6, 1e-9);
}

TEST(Vehicle, RespectsLimitsReachesGoalAndMatchesEstimate) {
  const RobotParams r;
  Rng rng(2024);
  const Aabb region(Vec3(-2, -2, 0.5), Vec3(2, 2, 2));
  for (int trial = 0; trial < 25; ++trial) {
    const Pose start = pose(0, 0, 1, rng.uniform(-kPi, kPi));
    std::vector<Pose> wps;
    const int n = 1 + static_cast<int>(rng.uniformIndex(6));
    for (int i = 0; i < n; ++i) {
      Pose p;
      p.position_m = test::randomPoint(rng, region);
      p.yaw_rad = rng.uniform(-kPi, kPi);
      wps.push_back(p);
    }
    const double dt = trial % 2 == 0 ? 0.02 : 0.005;
    Vehicle veh(r, start);
    veh.setTrajectory(wps);
    const auto samples = run(veh, dt);
    ASSERT_TRUE(veh.idle()) << "trial " << trial;
    expectWithinLimits(samples, r, dt);
    // Goal reached exactly, at rest, with the goal's heading.
    EXPECT_NEAR((veh.pose().position_m - wps.back().position_m).norm(), 0.0, 1e-9);
    EXPECT_NEAR(wrapAngle(veh.pose().yaw_rad - wps.back().yaw_rad), 0.0, 1e-9);
    EXPECT_EQ(veh.velocity_mps().norm(), 0.0);
    EXPECT_EQ(veh.currentWaypoint(), wps.size());
    // The measured time (first step at which the vehicle is done) matches the estimate.
    const double est = estimateTrajectoryTime_s(start, wps, r);
    EXPECT_GE(samples.back().t, est - 1e-9);
    EXPECT_LT(samples.back().t, est + dt + 1e-9) << "trial " << trial;
    // Corner cutting is bounded by the tolerance.
    std::vector<Vec3> line{start.position_m};
    for (const Pose& p : wps) line.push_back(p.position_m);
    for (const Sample& s : samples) {
      ASSERT_LE(distanceToPolyline(s.s.position_m, line),
                MotionModelParams{}.corner_tolerance_m + 1e-9);
    }
  }
}

TEST(Vehicle, PassesIntermediateWaypointsWithinToleranceWithoutStopping) {
  const RobotParams r;
  const MotionModelParams model;
  const Pose start = pose(0, 0, 1);
  // A 30 deg turn, a 90 deg turn, a reversal, then the end.
  const Vec3 w0(2, 0, 1);
  const Vec3 w1 = w0 + 2.0 * Vec3(std::cos(kPi / 6), std::sin(kPi / 6), 0);
  const Vec3 w2 = w1 + 2.0 * Vec3(std::cos(2 * kPi / 3), std::sin(2 * kPi / 3), 0);
  const std::vector<Pose> wps = {pose(w0.x(), w0.y(), 1), pose(w1.x(), w1.y(), 1),
                                 pose(w2.x(), w2.y(), 1), pose(w1.x(), w1.y(), 1)};
  MotionState st;
  st.position_m = start.position_m;
  const TrajectoryProfile prof = TrajectoryProfile::fromWaypoints(r, model, st, wps);
  const auto& times = prof.waypointTimes_s();
  ASSERT_EQ(times.size(), wps.size());
  for (std::size_t i = 0; i + 1 < wps.size(); ++i) {
    double closest = 1e9;
    for (double t = times[i] - 1.0; t <= times[i] + 1.0; t += 1e-3) {
      closest = std::min(closest, (prof.sample(t).position_m - wps[i].position_m).norm());
    }
    EXPECT_LE(closest, model.corner_tolerance_m + 1e-3) << "waypoint " << i;
    EXPECT_NEAR((prof.sample(times[i]).position_m - wps[i].position_m).norm(), closest, 1e-3);
  }
  // Gentle 30 deg turn: full speed through the corner.
  EXPECT_NEAR(prof.sample(times[0]).velocity_mps.norm(), r.max_speed_mps, 1e-9);
  // 90 deg: r = tol cos45 / (1 - cos45), speed sqrt(a r), slower but not stopped.
  const double radius = model.corner_tolerance_m * std::cos(kPi / 4) / (1 - std::cos(kPi / 4));
  EXPECT_NEAR(prof.sample(times[1]).velocity_mps.norm(), std::sqrt(r.max_accel_mps2 * radius),
              1e-9);
  // Reversal: stops exactly on the waypoint.
  EXPECT_NEAR(prof.sample(times[2]).velocity_mps.norm(), 0.0, 1e-12);
  EXPECT_NEAR((prof.sample(times[2]).position_m - wps[2].position_m).norm(), 0.0, 1e-9);
  // The vehicle itself reports the waypoints passed in order.
  Vehicle veh(r, start);
  veh.setTrajectory(wps);
  std::size_t last = 0;
  double t = 0.0;
  while (!veh.idle()) {
    veh.step(0.02);
    t += 0.02;
    ASSERT_GE(veh.currentWaypoint(), last);
    last = veh.currentWaypoint();
    for (std::size_t i = 0; i < wps.size(); ++i) {
      if (t < times[i] - 1e-9) {
        EXPECT_LE(veh.currentWaypoint(), i);
      }
    }
  }
  EXPECT_EQ(last, wps.size());
}

TEST(Vehicle, ZeroToleranceStopsAtEveryWaypoint) {
  const RobotParams r;
  MotionModelParams model;
  model.corner_tolerance_m = 0.0;
  const std::vector<Pose> wps = {pose(1, 0, 1), pose(1, 1, 1)};
  MotionState st;
  st.position_m = Vec3(0, 0, 1);
  const TrajectoryProfile prof = TrajectoryProfile::fromWaypoints(r, model, st, wps);
  EXPECT_NEAR(prof.sample(prof.waypointTimes_s()[0]).velocity_mps.norm(), 0.0, 1e-12);
  EXPECT_NEAR(prof.duration_s(), 2 * (0.6 + 0.82 / 0.3 + 0.6), 1e-9);
}

TEST(Vehicle, YawsWhileTranslating) {
  const RobotParams r;
  Vehicle veh(r, pose(0, 0, 1));
  veh.setTrajectory({pose(2, 0, 1, kPi / 2)});
  const auto samples = run(veh, 0.02);
  const Sample& mid = samples[samples.size() / 2];
  EXPECT_GT(mid.s.velocity_mps.norm(), 0.2);
  EXPECT_GT(std::abs(mid.s.yaw_rate_radps), 0.05);
  // Yaw progresses with the position (proportionally, on a straight 4-D segment).
  const double progress = mid.s.position_m.x() / 2.0;
  EXPECT_NEAR(mid.s.yaw_rad / (kPi / 2), progress, 1e-9);
  EXPECT_NEAR(veh.distanceTravelled_m(), 2.0, 1e-9);
}

TEST(Vehicle, YawScanInPlace) {
  const RobotParams r;
  Vehicle veh(r, pose(1, 2, 1, 0.3));
  veh.commandYawScan(2 * kPi);
  EXPECT_FALSE(veh.idle());
  const auto samples = run(veh, 0.01);
  expectWithinLimits(samples, r, 0.01);
  for (const Sample& s : samples) ASSERT_EQ(s.s.position_m, Vec3(1, 2, 1));
  const double expected = 1.0 + (2 * kPi - 0.4) / 0.8;
  EXPECT_GE(samples.back().t, expected - 1e-9);
  EXPECT_LT(samples.back().t, expected + 0.01 + 1e-9);
  EXPECT_NEAR(veh.state().yaw_rad, 0.3 + 2 * kPi, 1e-9);
  EXPECT_NEAR(veh.pose().yaw_rad, 0.3, 1e-9);
  // Negative scans rotate the other way.
  veh.commandYawScan(-kPi);
  veh.step(0.5);
  EXPECT_LT(veh.yawRate_radps(), 0.0);
}

TEST(Vehicle, StopBrakesAtTheAccelerationLimit) {
  const RobotParams r;
  Vehicle veh(r, pose(0, 0, 1));
  veh.setTrajectory({pose(10, 0, 1)});
  for (int i = 0; i < 200; ++i) veh.step(0.02);  // cruising at 0.3 m/s
  ASSERT_NEAR(veh.velocity_mps().norm(), 0.3, 1e-9);
  const Vec3 at_stop = veh.pose().position_m;
  veh.stop();
  EXPECT_TRUE(veh.waypoints().empty());
  const auto samples = run(veh, 0.02);
  expectWithinLimits(samples, r, 0.02);
  EXPECT_NEAR(samples.back().t, 0.6, 0.02 + 1e-9);
  EXPECT_NEAR((veh.pose().position_m - at_stop).norm(), 0.09, 1e-9);
  EXPECT_TRUE(veh.idle());
  // Stopping at rest, or an empty trajectory, is a no-op.
  veh.stop();
  EXPECT_TRUE(veh.idle());
  veh.setTrajectory({});
  EXPECT_TRUE(veh.idle());
}

TEST(Vehicle, ReplanningInFlightKeepsVelocityContinuous) {
  const RobotParams r;
  Rng rng(77);
  for (int trial = 0; trial < 10; ++trial) {
    Vehicle veh(r, pose(0, 0, 1));
    veh.setTrajectory({pose(5, 1, 1.5, 1.0)});
    std::vector<Sample> all{{0.0, veh.state()}};
    double t = 0.0;
    const int steps = 20 + static_cast<int>(rng.uniformIndex(200));
    for (int i = 0; i < steps; ++i) {
      veh.step(0.02);
      t += 0.02;
      all.push_back({t, veh.state()});
    }
    // A new plan in any direction (here often backwards) from the moving state.
    const Pose goal(
        pose(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0.5, 2), rng.uniform(-3, 3)));
    veh.setTrajectory({goal});
    while (!veh.idle() && t < 300) {
      veh.step(0.02);
      t += 0.02;
      all.push_back({t, veh.state()});
    }
    expectWithinLimits(all, r, 0.02);
    EXPECT_NEAR((veh.pose().position_m - goal.position_m).norm(), 0.0, 1e-9);
  }
}

TEST(Vehicle, TurnsAtOnceWhenCommandedAgainEveryFrame) {
  // Flying +x at full speed, the vehicle is sent every 0.1 s (a replan per camera frame) to a
  // point 1.2 m to its left. It must be turning from the first command: each new command starts
  // from the state the last one reached, so a start that first ran on straight would never turn.
  const RobotParams r;
  Vehicle veh(r, pose(0, 0, 1));
  veh.setTrajectory({pose(20, 0, 1)});
  std::vector<Sample> all{{0.0, veh.state()}};
  double t = 0.0;
  const auto stepFor = [&](double duration_s) {
    for (double end = t + duration_s - 1e-9; t < end;) {
      veh.step(0.02);
      t += 0.02;
      all.push_back({t, veh.state()});
    }
  };
  stepFor(3.0);
  ASSERT_NEAR(veh.velocity_mps().norm(), r.max_speed_mps, 1e-9);
  const Vec3 target = veh.pose().position_m + Vec3(0.0, 1.2, 0.0);
  const double x0 = veh.pose().position_m.x();
  for (int frame = 0; frame < 30; ++frame) {
    veh.setTrajectory({pose(target.x(), target.y(), target.z())});
    stepFor(0.1);
  }
  expectWithinLimits(all, r, 0.02);
  // 3 s later the vehicle is well on its way left and has not run on along x.
  EXPECT_GT(veh.pose().position_m.y(), 0.5);
  EXPECT_LT(veh.pose().position_m.x() - x0, 0.4);
}

TEST(Vehicle, ReplanningEveryFrameStaysWithinTheLimits) {
  const RobotParams r;
  Rng rng(78);
  for (int trial = 0; trial < 10; ++trial) {
    Vehicle veh(r, pose(0, 0, 1));
    std::vector<Sample> all{{0.0, veh.state()}};
    double t = 0.0;
    for (int frame = 0; frame < 100; ++frame) {
      // Mostly small changes of mind, now and then a new goal anywhere (often behind).
      const bool jump = rng.uniform(0, 1) < 0.1;
      const Vec3 p = veh.pose().position_m;
      const Pose goal = jump ? pose(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(0.5, 2),
                                    rng.uniform(-3, 3))
                             : pose(p.x() + rng.uniform(-1, 1), p.y() + rng.uniform(-1, 1),
                                    std::clamp(p.z() + rng.uniform(-0.3, 0.3), 0.5, 2.0),
                                    veh.pose().yaw_rad + rng.uniform(-0.5, 0.5));
      veh.setTrajectory({goal});
      for (int i = 0; i < 5; ++i) {
        veh.step(0.02);
        t += 0.02;
        all.push_back({t, veh.state()});
      }
    }
    expectWithinLimits(all, r, 0.02);
  }
}

TEST(Vehicle, ATrajectoryBackReplacedEveryFrameBrakesAtOnce) {
  // An escape from a person ahead: the vehicle flies +x at full speed, and every frame (0.1 s) is
  // sent back to a point 1 m behind it, keeping its yaw. It must brake at once: at the limit it
  // stops within 0.6 s and 0.09 m. (A profile that first flew on at speed before the turn would
  // be replaced before the turn every time, and the vehicle would fly on at 0.3 m/s.)
  const RobotParams r;
  Vehicle veh(r, pose(0, 0, 1));
  veh.setTrajectory({pose(10, 0, 1)});
  for (int i = 0; i < 500 && veh.velocity_mps().x() < r.max_speed_mps - 1e-6; ++i) veh.step(0.02);
  ASSERT_NEAR(veh.velocity_mps().x(), r.max_speed_mps, 1e-6);
  const double x0 = veh.pose().position_m.x();
  std::vector<Sample> all{{0.0, veh.state()}};
  double t = 0.0;
  for (int frame = 0; frame < 10; ++frame) {
    const Vec3 p = veh.pose().position_m;
    veh.setTrajectory({pose(p.x() - 1.0, p.y(), p.z(), veh.pose().yaw_rad)});
    for (int i = 0; i < 5; ++i) {
      veh.step(0.02);
      t += 0.02;
      all.push_back({t, veh.state()});
    }
  }
  const double v0 = r.max_speed_mps;
  const double braking_m = v0 * v0 / (2.0 * r.max_accel_mps2);
  EXPECT_LT(veh.pose().position_m.x() - x0, 1.05 * braking_m);
  EXPECT_LT(veh.velocity_mps().x(), 0.0) << "not on its way back after 1 s";
  expectWithinLimits(all, r, 0.02);
}

TEST(Vehicle, DeterministicAndValidated) {
  const RobotParams r;
  Vehicle a(r, pose(0, 0, 1));
  Vehicle b(r, pose(0, 0, 1));
  const std::vector<Pose> wps = {pose(1, 1, 1, 1), pose(2, 0, 1.5, -2), pose(0, 0, 1, 0)};
  a.setTrajectory(wps);
  b.setTrajectory(wps);
  for (int i = 0; i < 500; ++i) {
    a.step(0.02);
    b.step(0.02);
    ASSERT_EQ(a.pose().position_m, b.pose().position_m);
    ASSERT_EQ(a.pose().yaw_rad, b.pose().yaw_rad);
  }
  RobotParams bad;
  bad.max_speed_mps = 0.0;
  EXPECT_THROW(Vehicle(bad, Pose{}), ConfigError);
  MotionModelParams bad_model;
  bad_model.corner_tolerance_m = -1;
  EXPECT_THROW(Vehicle(r, Pose{}, bad_model), ConfigError);
}

}  // namespace
}  // namespace dep
