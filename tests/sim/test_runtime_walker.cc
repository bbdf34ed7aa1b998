// Walkers: positions at known times (loop, back-and-forth), turn times, start delay, step-size
// independence, kIgnore vs kYield, validation.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "dep/core/config_error.h"
#include "dep/sim/walker.h"

namespace dep {
namespace {

constexpr double kPi = std::numbers::pi;
const Vec3 kFar(100, 100, 1);

WalkerSpec line(double speed, double turn_rate) {
  WalkerSpec s;
  s.name = "w";
  s.waypoints_m = {Vec3(0, 0, 0), Vec3(4, 0, 0)};
  s.speed_mps = speed;
  s.turn_rate_radps = turn_rate;
  return s;
}

// Advances `w` to absolute time t in steps of dt (the last step shortened).
void advanceTo(Walker& w, double t, double dt, const Vec3& drone = kFar) {
  while (w.time_s() < t - 1e-12) w.step(std::min(dt, t - w.time_s()), drone);
}

TEST(Walker, BackAndForthPositionsAtKnownTimes) {
  // 4 m at 1 m/s, then a half turn at pi/2 rad/s (2 s): one cycle is 4 + 2 + 4 + 2 = 12 s.
  Walker w(line(1.0, kPi / 2));
  EXPECT_EQ(w.position_m(), Vec3(0, 0, 0));
  EXPECT_NEAR(w.yaw_rad(), 0.0, 1e-12);  // faces wp1
  struct Expect {
    double t;
    double x;
  };
  const Expect table[] = {{1.0, 1.0},  {2.5, 2.5},  {4.0, 4.0},  {5.0, 4.0},
                          {6.0, 4.0},  {7.0, 3.0},  {10.0, 0.0}, {11.0, 0.0},
                          {12.0, 0.0}, {13.5, 1.5}, {25.0, 1.0}};
  for (const Expect& e : table) {
    advanceTo(w, e.t, 0.02);
    EXPECT_NEAR(w.position_m().x(), e.x, 1e-9) << "t=" << e.t;
    EXPECT_NEAR(w.position_m().y(), 0.0, 1e-12);
  }
  // Mid-turn at t = 29 (turn from 28 to 30): heading is halfway round.
  advanceTo(w, 29.0, 0.02);
  EXPECT_NEAR(std::abs(wrapAngle(w.yaw_rad())), kPi / 2, 1e-9);
  EXPECT_EQ(w.velocity_mps(), Vec3::Zero());
  advanceTo(w, 31.0, 0.02);
  EXPECT_NEAR(std::abs(wrapAngle(w.yaw_rad())), kPi, 1e-9);
  EXPECT_NEAR(w.velocity_mps().x(), -1.0, 1e-12);
}

TEST(Walker, LoopPositionsAndInstantTurns) {
  WalkerSpec s;
  s.name = "square";
  s.waypoints_m = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(0, 2, 0)};
  s.mode = WalkerPathMode::kLoop;
  s.speed_mps = 1.0;
  s.turn_rate_radps = kPi / 2;  // 90 deg corners take 1 s: a lap is 4 * (2 + 1) = 12 s
  Walker w(s);
  advanceTo(w, 2.5, 0.05);
  EXPECT_TRUE(w.position_m().isApprox(Vec3(2, 0, 0)));
  EXPECT_NEAR(w.yaw_rad(), kPi / 4, 1e-9);  // halfway through the first corner
  advanceTo(w, 4.0, 0.05);
  EXPECT_NEAR((w.position_m() - Vec3(2, 1, 0)).norm(), 0.0, 1e-9);
  advanceTo(w, 11.0, 0.05);
  EXPECT_NEAR((w.position_m() - Vec3(0, 0, 0)).norm(), 0.0, 1e-9);  // closes the loop to wp0
  advanceTo(w, 13.0, 0.05);
  EXPECT_NEAR((w.position_m() - Vec3(1, 0, 0)).norm(), 0.0, 1e-9);

  // turn_rate 0: instant turns, a lap is 8 s.
  s.turn_rate_radps = 0.0;
  Walker fast(s);
  advanceTo(fast, 9.0, 0.1);
  EXPECT_NEAR((fast.position_m() - Vec3(1, 0, 0)).norm(), 0.0, 1e-9);
}

TEST(Walker, StartDelayAndStepSizeIndependence) {
  WalkerSpec s = line(0.8, 2.0);
  s.start_delay_s = 1.5;
  Walker a(s);
  advanceTo(a, 1.5, 0.02);
  EXPECT_EQ(a.position_m(), Vec3(0, 0, 0));
  advanceTo(a, 2.5, 0.02);
  EXPECT_NEAR(a.position_m().x(), 0.8, 1e-9);
  Walker b(s);
  Walker c(s);
  for (double t = 0.0; t < 40.0; t += 0.7) {
    advanceTo(b, t, 0.7);
    advanceTo(c, t, 0.013);
    ASSERT_NEAR((b.position_m() - c.position_m()).norm(), 0.0, 1e-9) << "t=" << t;
  }
}

TEST(Walker, SingleWaypointStandsStill) {
  WalkerSpec s;
  s.name = "statue";
  s.waypoints_m = {Vec3(1, 2, 0)};
  s.behaviour = WalkerBehaviour::kYield;
  EXPECT_NO_THROW(s.validate("walkers[0]"));
  Walker w(s);
  for (int i = 0; i < 100; ++i) w.step(0.1, Vec3(1.2, 2.2, 1));
  EXPECT_EQ(w.position_m(), Vec3(1, 2, 0));
  EXPECT_EQ(w.velocity_mps(), Vec3::Zero());
  EXPECT_EQ(w.yieldCount(), 0);
  EXPECT_NEAR(w.time_s(), 10.0, 1e-9);
}

TEST(Walker, BoxHasItsBaseAtThePosition) {
  Walker w(line(1.0, 1.0));
  const Aabb b = w.box();
  EXPECT_TRUE(b.min.isApprox(Vec3(-0.25, -0.25, 0.0)));
  EXPECT_TRUE(b.max.isApprox(Vec3(0.25, 0.25, 1.8)));
}

TEST(Walker, IgnoreNeverReacts) {
  Walker reference(line(0.8, 2.0));
  Walker w(line(0.8, 2.0));
  // The drone hovers right beside the path on the left, where kYield would fire.
  const Vec3 drone(2.0, 0.5, 1.0);
  for (int i = 0; i < 2000; ++i) {
    reference.step(0.02, kFar);
    w.step(0.02, drone);
    ASSERT_EQ(w.position_m(), reference.position_m());
  }
  EXPECT_EQ(w.yieldCount(), 0);
}

TEST(Walker, YieldFiresOnceOnTheLeftAndTurnsBack) {
  WalkerSpec s = line(0.8, 2.0);
  s.behaviour = WalkerBehaviour::kYield;
  // Drone on the right of the outbound leg: never fires there.
  {
    Walker w(s);
    Walker ref(line(0.8, 2.0));
    for (int i = 0; i < 200; ++i) {  // 4 s: the outbound leg up to x = 3.2
      w.step(0.02, Vec3(2.0, -0.5, 1.0));
      ref.step(0.02, kFar);
    }
    EXPECT_EQ(w.yieldCount(), 0);
    EXPECT_EQ(w.position_m(), ref.position_m());
  }
  Walker w(s);
  const Vec3 drone(2.0, 0.5, 1.0);  // left of the outbound leg (heading +x, left is +y)
  double max_x = 0.0;
  double t = 0.0;
  while (w.position_m().x() > 1e-12 || t < 1.0) {
    w.step(0.02, drone);
    t += 0.02;
    max_x = std::max(max_x, w.position_m().x());
    ASSERT_LE(w.yieldCount(), 1);
    ASSERT_LT(t, 30.0);
  }
  // It fired once it came within 1 m (x > 2 - sqrt(0.75) = 1.134), then walked back to wp0.
  EXPECT_EQ(w.yieldCount(), 1);
  EXPECT_GT(max_x, 2.0 - std::sqrt(0.75));
  EXPECT_LT(max_x, 2.0 - std::sqrt(0.75) + 0.8 * 0.02 + 1e-9);
  EXPECT_EQ(w.position_m(), Vec3(0, 0, 0));
  // Having reached wp0 it heads out again and, meeting the drone again, yields again.
  for (int i = 0; i < 300; ++i) w.step(0.02, drone);
  EXPECT_EQ(w.yieldCount(), 2);
}

void expectFieldError(const WalkerSpec& s, const std::string& field) {
  try {
    s.validate("walkers[3]");
    FAIL() << "expected a ConfigError naming " << field;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("walkers[3]." + field), std::string::npos) << e.what();
  }
}

TEST(WalkerSpec, ValidateNamesTheField) {
  WalkerSpec ok = line(0.8, 2.0);
  EXPECT_NO_THROW(ok.validate("walkers[3]"));
  WalkerSpec s = ok;
  s.waypoints_m = {};
  expectFieldError(s, "waypoints");
  s = ok;
  s.waypoints_m = {Vec3(0, 0, 0), Vec3(0, 0, 0)};
  expectFieldError(s, "waypoints[1]");
  s = ok;
  s.waypoints_m = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0)};
  s.mode = WalkerPathMode::kLoop;  // the closing leg wp2 -> wp0 has zero length
  expectFieldError(s, "waypoints[0]");
  s = ok;
  s.waypoints_m[1].y() = std::nan("");
  expectFieldError(s, "waypoints[1]");
  s = ok;
  s.speed_mps = 0.0;
  expectFieldError(s, "speed_mps");
  s = ok;
  s.turn_rate_radps = -1.0;
  expectFieldError(s, "turn_rate_radps");
  s = ok;
  s.size_m.z() = 0.0;
  expectFieldError(s, "size");
  s = ok;
  s.start_delay_s = -1.0;
  expectFieldError(s, "start_delay_s");
  s = ok;
  s.yield_radius_m = std::numeric_limits<double>::infinity();
  expectFieldError(s, "yield_radius_m");
  s = ok;
  s.speed_mps = 0.0;
  EXPECT_THROW(Walker{s}, ConfigError);
}

}  // namespace
}  // namespace dep
