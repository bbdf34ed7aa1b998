// DynamicObstacleTracker and the threat check. Rooms with walkers are simulated and the tracker
// is fed the depth frames and the map exactly as the session does (update, mask to NaN,
// integrate); the simulator's truth (walker boxes and velocities) is used only as the oracle.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/obstacle_tracker.h"
#include "dep/sim/ray_scene.h"
#include "dep/sim/simulator.h"
#include "scripted_obstacles.h"

namespace dep {
namespace {

void addBox(TriangleMesh* m, const Aabb& b) {
  Isometry3 at = Isometry3::Identity();
  at.translate(b.center());
  m->append(makeBoxMesh(b.size()), at);
}

// A closed room [x0, x1] x [y0, y1] x [0, h] (floor, ceiling, four walls 0.2 m thick).
Scenario room(double x0, double x1, double y0, double y1, double h = 3.0) {
  Scenario s;
  s.name = "tracker-room";
  s.source = "builtin:tracker-room";
  s.bounds = Aabb(Vec3(x0, y0, 0.0), Vec3(x1, y1, h));
  TriangleMesh& m = s.world.static_mesh;
  addBox(&m, Aabb(Vec3(x0 - 0.2, y0 - 0.2, -0.2), Vec3(x1 + 0.2, y1 + 0.2, 0.0)));
  addBox(&m, Aabb(Vec3(x0 - 0.2, y0 - 0.2, h), Vec3(x1 + 0.2, y1 + 0.2, h + 0.2)));
  addBox(&m, Aabb(Vec3(x0 - 0.2, y0, 0.0), Vec3(x0, y1, h)));
  addBox(&m, Aabb(Vec3(x1, y0, 0.0), Vec3(x1 + 0.2, y1, h)));
  addBox(&m, Aabb(Vec3(x0, y0 - 0.2, 0.0), Vec3(x1, y0, h)));
  addBox(&m, Aabb(Vec3(x0, y1, 0.0), Vec3(x1, y1 + 0.2, h)));
  return s;
}

Pose poseAt(double x, double y, double z, double yaw = 0.0) {
  Pose p;
  p.position_m = Vec3(x, y, z);
  p.yaw_rad = yaw;
  return p;
}

WalkerSpec walker(const std::vector<Vec3>& waypoints, double delay_s = 0.0) {
  WalkerSpec w;
  w.name = "walker";
  w.waypoints_m = waypoints;
  w.start_delay_s = delay_s;
  return w;
}

// What one frame looked like, to the tracker and in truth.
struct FrameRecord {
  double t = 0.0;
  TrackerFrameStats stats;
  std::vector<TrackedObstacle> confirmed;  // confirmed tracks (obstacles() without the ghosts)
  std::vector<TrackedObstacle> ghosts;
  int ghosts_left = 0;  // DynamicObstacleTracker::ghostCount()
  std::vector<TrackedObstacle> all;
  // Per walker: truth box and velocity, whether the whole box is in view, its pixels.
  std::vector<Aabb> walker_box;
  std::vector<Vec3> walker_velocity;
  std::vector<bool> walker_in_view;
  std::vector<int> walker_pixels;
  std::vector<int> walker_pixels_masked;
  int static_pixels_masked = 0;  ///< masked returns farther than 0.1 m + 4 sigma from walkers
};

// True if the whole box (its 8 corners) is inside the camera's frustum.
bool boxInView(const CameraModel& camera, const Pose& pose, const Aabb& box) {
  for (int k = 0; k < 8; ++k) {
    const Vec3 c((k & 1) ? box.max.x() : box.min.x(), (k & 2) ? box.max.y() : box.min.y(),
                 (k & 4) ? box.max.z() : box.min.z());
    if (!camera.inFrustum(pose, c)) return false;
  }
  return true;
}

// Runs the session's per-frame loop (tracker update, mask to NaN, integrate) for `duration_s`.
// `command` is called before every physics tick to steer the vehicle.
std::vector<FrameRecord> run(const Scenario& s, double duration_s,
                             const ObstacleTrackerParams& params = {},
                             const std::function<void(Simulator&)>& command = {}) {
  Simulator sim(s, 7);
  OccupancyMapParams mp;
  mp.resolution_m = s.map_resolution_m;
  OccupancyMap map(mp, s.bounds);
  DynamicObstacleTracker tracker(params);
  const CameraModel& camera = sim.camera().model();
  std::vector<std::uint8_t> mask;
  std::vector<FrameRecord> out;
  while (sim.now_s() < duration_s - 1e-9) {
    if (command) command(sim);
    auto frame = sim.tick();
    if (!frame) continue;
    FrameRecord r;
    r.t = frame->stamp_s;
    r.stats = tracker.update(*frame, camera, map, mask);
    for (const TrackedObstacle& o : tracker.obstacles()) {
      if (!o.ghost) r.confirmed.push_back(o);
    }
    r.ghosts = tracker.ghosts();
    r.ghosts_left = tracker.ghostCount();
    r.all = tracker.allTracks();
    const std::size_t nw = sim.walkers().size();
    r.walker_pixels.assign(nw, 0);
    r.walker_pixels_masked.assign(nw, 0);
    for (const Walker& w : sim.walkers()) {
      r.walker_box.push_back(w.box());
      r.walker_velocity.push_back(w.velocity_mps());
      r.walker_in_view.push_back(boxInView(camera, frame->body_pose, w.box()));
    }
    const Isometry3 T = camera.cameraToWorld(frame->body_pose);
    // A masked return farther than this from every walker is static structure (noise allowed).
    const double static_distance = 0.1 + 4.0 * s.sensor.noise_stddev_m;
    for (int v = 0; nw > 0 && v < frame->height; ++v) {
      for (int u = 0; u < frame->width; ++u) {
        const float d = frame->at(u, v);
        if (!std::isfinite(d)) continue;
        const Vec3 p = T * (static_cast<double>(d) * camera.pixelRay(u, v));
        const bool masked = mask[static_cast<std::size_t>(v) * frame->width + u] != 0;
        bool near_walker = false;
        for (std::size_t i = 0; i < nw; ++i) {
          if (r.walker_box[i].inflated(0.02).contains(p) && p.z() > 0.02) {
            ++r.walker_pixels[i];
            if (masked) ++r.walker_pixels_masked[i];
          }
          near_walker = near_walker || r.walker_box[i].distance(p) <= static_distance;
        }
        if (masked && !near_walker) ++r.static_pixels_masked;
      }
    }
    for (std::size_t k = 0; k < mask.size(); ++k) {
      if (mask[k]) frame->depth_m[k] = std::numeric_limits<float>::quiet_NaN();
    }
    map.integrate(*frame, camera);
    out.push_back(std::move(r));
  }
  return out;
}

double xyDist(const Vec3& a, const Vec3& b) { return (a - b).head<2>().norm(); }

// The sensors the tracker must work with: the default camera, the paper's, a noisy one.
enum class Sensor { kDefault, kPaper, kNoisy };

CameraParams sensor(Sensor which) {
  CameraParams c;
  if (which == Sensor::kPaper) c = CameraParams::paper();
  if (which == Sensor::kNoisy) c.noise_stddev_m = 0.03;
  return c;
}

std::string sensorName(Sensor which) {
  switch (which) {
    case Sensor::kDefault:
      return "Default160x120at10Hz";
    case Sensor::kPaper:
      return "Paper640x480at30Hz";
    case Sensor::kNoisy:
      return "Noisy3cm";
  }
  return "";
}

class CrossingTest : public ::testing::TestWithParam<Sensor> {};

TEST_P(CrossingTest, TracksAWalkerCrossingTheView) {
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.sensor = sensor(GetParam());
  s.start = poseAt(1.0, 4.0, 1.0);
  // Enters the view at y ~ 1 (t ~ 1 s) and leaves it at y ~ 7 (t ~ 8.5 s).
  s.world.walkers.push_back(walker({Vec3(3.5, 0.0, 0.0), Vec3(3.5, 10.0, 0.0)}));
  const auto frames = run(s, 9.0);
  double in_view_since = -1.0;
  int checked = 0;
  double worst_pos = 0.0, worst_vel = 0.0, worst_cover = 1.0;
  for (const FrameRecord& r : frames) {
    if (!r.walker_in_view[0]) {
      in_view_since = -1.0;
      continue;
    }
    if (in_view_since < 0.0) in_view_since = r.t;
    if (r.t - in_view_since < 1.0) continue;
    ++checked;
    ASSERT_EQ(r.confirmed.size(), 1u) << "t = " << r.t;
    const TrackedObstacle& o = r.confirmed[0];
    EXPECT_DOUBLE_EQ(o.stamp_s, r.t);
    const double pos_err = xyDist(o.position_m, r.walker_box[0].center());
    const double vel_err = (o.velocity_mps - r.walker_velocity[0]).norm();
    const double cover =
        static_cast<double>(r.walker_pixels_masked[0]) / std::max(1, r.walker_pixels[0]);
    worst_pos = std::max(worst_pos, pos_err);
    worst_vel = std::max(worst_vel, vel_err);
    worst_cover = std::min(worst_cover, cover);
    EXPECT_LE(pos_err, 0.35) << "t = " << r.t;
    EXPECT_LE(vel_err, 0.25) << "t = " << r.t;
    EXPECT_GE(cover, 0.85) << "t = " << r.t;
    EXPECT_EQ(r.static_pixels_masked, 0) << "t = " << r.t;
  }
  EXPECT_GE(checked, 30);
  RecordProperty("worst_position_error_m", std::to_string(worst_pos));
  RecordProperty("worst_velocity_error_mps", std::to_string(worst_vel));
  RecordProperty("worst_mask_cover", std::to_string(worst_cover));
}

INSTANTIATE_TEST_SUITE_P(Sensors, CrossingTest,
                         ::testing::Values(Sensor::kDefault, Sensor::kPaper, Sensor::kNoisy),
                         [](const auto& param_info) { return sensorName(param_info.param); });

TEST_P(CrossingTest, TracksAWalkerComingStraightAtTheDrone) {
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.sensor = sensor(GetParam());
  s.start = poseAt(1.0, 4.0, 1.0);
  // From 6 m ahead (beyond the 4 m range) to 1.5 m in front of the drone, then back.
  s.world.walkers.push_back(walker({Vec3(7.0, 4.2, 0.0), Vec3(2.5, 4.2, 0.0)}));
  const auto frames = run(s, 9.0);
  double in_view_since = -1.0;
  int checked = 0;
  std::set<int> ids;
  for (const FrameRecord& r : frames) {
    for (const auto& o : r.confirmed) ids.insert(o.id);
    if (!r.walker_in_view[0] || r.walker_velocity[0].norm() == 0.0) {
      in_view_since = -1.0;
      continue;
    }
    if (in_view_since < 0.0) in_view_since = r.t;
    if (r.t - in_view_since < 1.0) continue;
    ++checked;
    ASSERT_EQ(r.confirmed.size(), 1u) << "t = " << r.t;
    const TrackedObstacle& o = r.confirmed[0];
    EXPECT_LE(xyDist(o.position_m, r.walker_box[0].center()), 0.35) << "t = " << r.t;
    EXPECT_LE((o.velocity_mps - r.walker_velocity[0]).norm(), 0.25) << "t = " << r.t;
    EXPECT_GE(r.walker_pixels_masked[0], 0.85 * r.walker_pixels[0]) << "t = " << r.t;
    EXPECT_EQ(r.static_pixels_masked, 0) << "t = " << r.t;
  }
  EXPECT_GE(checked, 10);
  EXPECT_EQ(ids.size(), 1u);
}

// A furnished room: tables on thin legs, pillars, a thin pole, crates, a shelf against a wall.
Scenario furnishedRoom() {
  Scenario s = room(0.0, 10.0, 0.0, 8.0);
  TriangleMesh& m = s.world.static_mesh;
  auto table = [&](double cx, double cy) {
    addBox(&m, Aabb(Vec3(cx - 0.6, cy - 0.4, 0.72), Vec3(cx + 0.6, cy + 0.4, 0.77)));
    for (const double dx : {-0.55, 0.55}) {
      for (const double dy : {-0.35, 0.35}) {
        addBox(&m, Aabb(Vec3(cx + dx - 0.025, cy + dy - 0.025, 0.0),
                        Vec3(cx + dx + 0.025, cy + dy + 0.025, 0.72)));
      }
    }
  };
  table(3.0, 2.0);
  table(7.0, 6.0);
  table(7.5, 2.5);
  addBox(&m, Aabb(Vec3(4.85, 3.85, 0.0), Vec3(5.15, 4.15, 3.0)));  // pillar
  addBox(&m, Aabb(Vec3(2.0, 5.98, 0.0), Vec3(2.04, 6.02, 3.0)));   // thin pole
  addBox(&m, Aabb(Vec3(1.0, 6.5, 0.0), Vec3(1.6, 7.1, 0.5)));      // crate
  addBox(&m, Aabb(Vec3(8.5, 4.0, 0.0), Vec3(9.0, 4.4, 1.2)));      // crate
  addBox(&m, Aabb(Vec3(0.0, 3.0, 0.0), Vec3(0.4, 5.0, 2.0)));      // shelf
  addBox(&m, Aabb(Vec3(0.0, 3.0, 0.9), Vec3(0.4, 5.0, 0.95)));
  addBox(&m, Aabb(Vec3(5.5, 0.0, 1.0), Vec3(6.5, 0.3, 1.3)));  // wall-mounted box
  s.start = poseAt(1.5, 1.5, 1.0);
  return s;
}

class StaticSceneTest : public ::testing::TestWithParam<Sensor> {};

TEST_P(StaticSceneTest, NoTracksWhileFlyingAndRotating) {
  Scenario s = furnishedRoom();
  s.sensor = sensor(GetParam());
  // A full turn, a tour of the room at several heights and headings, turns until the end. The
  // paper's camera costs ~8x more per frame: its run stops after the turn and two legs.
  const double duration_s = GetParam() == Sensor::kPaper ? 25.0 : 90.0;
  const std::vector<Pose> path = {poseAt(4.0, 1.2, 1.2, 0.5),  poseAt(6.0, 3.0, 0.8, 1.5),
                                  poseAt(8.5, 5.0, 1.5, 3.0),  poseAt(5.0, 6.5, 1.0, -2.5),
                                  poseAt(3.0, 4.0, 1.4, -1.0), poseAt(1.5, 1.5, 1.0, 0.0)};
  bool scanned = false;
  bool sent = false;
  const auto frames = run(s, duration_s, {}, [&](Simulator& sim) {
    Vehicle& v = sim.vehicle();
    if (!scanned) {
      v.commandYawScan(2.0 * std::numbers::pi);
      scanned = true;
    } else if (v.idle() && !sent) {
      v.setTrajectory(path);
      sent = true;
    } else if (v.idle() && sent) {
      v.commandYawScan(-2.0 * std::numbers::pi);
    }
  });
  int masked = 0;
  for (const FrameRecord& r : frames) {
    EXPECT_TRUE(r.confirmed.empty()) << "t = " << r.t;
    masked += r.stats.masked_pixels;
  }
  // Nothing that looked dynamic lasted long enough to hide much from the map.
  EXPECT_LE(masked, 100);
  EXPECT_GE(frames.size(), static_cast<std::size_t>(duration_s * s.sensor.rate_hz) - 1);
}

INSTANTIATE_TEST_SUITE_P(Sensors, StaticSceneTest,
                         ::testing::Values(Sensor::kDefault, Sensor::kPaper, Sensor::kNoisy),
                         [](const auto& param_info) { return sensorName(param_info.param); });

// What made closed-loop explorations of the static scenarios confirm tracks (cafe, maze, office):
// surfaces the map reads as free. A partition 0.2 m thick centred on a voxel face (both faces in
// the middle of voxels, which grazing views free), a counter whose side lies on a voxel face, a
// chair on 4 cm legs and a ceiling on the grid's top. The drone flies along the partition at
// grazing angles, turns and comes back past the counter and the chair.
Scenario partlyFilledRoom() {
  Scenario s = room(0.0, 10.0, 0.0, 8.0);
  TriangleMesh& m = s.world.static_mesh;
  addBox(&m, Aabb(Vec3(2.0, 3.9, 0.0), Vec3(8.0, 4.1, 3.0)));      // partition, faces mid-voxel
  addBox(&m, Aabb(Vec3(6.0, 5.6, 0.0), Vec3(6.6, 7.4, 1.05)));     // counter, faces on voxel faces
  addBox(&m, Aabb(Vec3(3.0, 5.5, 0.43), Vec3(3.44, 5.94, 0.47)));  // chair seat
  for (const double dx : {0.0, 0.4}) {
    for (const double dy : {0.0, 0.4}) {
      addBox(&m, Aabb(Vec3(3.0 + dx, 5.5 + dy, 0.0), Vec3(3.04 + dx, 5.54 + dy, 0.43)));
    }
  }
  addBox(&m, Aabb(Vec3(3.0, 5.5, 0.47), Vec3(3.04, 5.94, 0.92)));  // chair back
  s.start = poseAt(1.0, 4.45, 1.2);
  return s;
}

TEST_P(StaticSceneTest, NoTracksFlyingPastPartlyFilledVoxelsAtGrazingAngles) {
  Scenario s = partlyFilledRoom();
  s.sensor = sensor(GetParam());
  const double duration_s = GetParam() == Sensor::kPaper ? 25.0 : 60.0;
  // Along the partition 0.35 m from it, heading along it (grazing views), across to the counter
  // side, back past the chair and the counter, and along the partition's other side.
  const std::vector<Pose> path = {poseAt(8.8, 4.45, 1.2, 0.0), poseAt(9.0, 6.0, 1.0, 2.5),
                                  poseAt(5.5, 6.5, 1.4, 3.1),  poseAt(2.5, 6.8, 1.0, -1.8),
                                  poseAt(1.2, 3.55, 1.2, 0.0), poseAt(8.8, 3.55, 1.5, 0.3),
                                  poseAt(8.8, 1.0, 1.0, 2.8),  poseAt(1.5, 1.5, 1.2, 1.6)};
  bool sent = false;
  bool scanned = false;
  const auto frames = run(s, duration_s, {}, [&](Simulator& sim) {
    Vehicle& v = sim.vehicle();
    if (!sent) {
      v.setTrajectory(path);
      sent = true;
    } else if (v.idle() && !scanned) {
      v.commandYawScan(2.0 * std::numbers::pi);
      scanned = true;
    }
  });
  std::set<int> ids;
  for (const FrameRecord& r : frames) {
    for (const TrackedObstacle& o : r.confirmed) {
      if (ids.insert(o.id).second) {
        ADD_FAILURE() << "track " << o.id << " confirmed at t = " << r.t << " at ("
                      << o.position_m.transpose() << ")";
      }
    }
  }
  EXPECT_GE(frames.size(), static_cast<std::size_t>(duration_s * s.sensor.rate_hz) - 1);
}

// Frames from the first one in which the walker is wholly in view to the first one with a
// confirmed track within 0.5 m (xy) of it; -1 if it never was.
int framesToConfirm(const std::vector<FrameRecord>& frames) {
  int first_in_view = -1;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const FrameRecord& r = frames[k];
    if (first_in_view < 0 && r.walker_in_view[0]) first_in_view = static_cast<int>(k);
    if (first_in_view < 0) continue;
    for (const TrackedObstacle& o : r.confirmed) {
      if (xyDist(o.position_m, r.walker_box[0].center()) <= 0.5) {
        return static_cast<int>(k) - first_in_view;
      }
    }
  }
  return -1;
}

// A box of a person's size walking through known free space is still confirmed within a few frames
// of coming into view, by a hovering drone and by one flying past (the static-scene rules must not
// cost detection).
TEST_P(CrossingTest, ConfirmsAWalkerWithinAFewFramesOfComingIntoView) {
  for (const bool flying : {false, true}) {
    Scenario s = room(-1.0, 8.0, -3.0, 11.0);
    s.sensor = sensor(GetParam());
    s.start = poseAt(1.0, 4.0, 1.0);
    // Enters the view from the side after the space around it is known free.
    s.world.walkers.push_back(walker({Vec3(3.5, -0.5, 0.0), Vec3(3.5, 10.0, 0.0)}, 1.0));
    bool sent = false;
    const auto frames = run(s, 8.0, {}, [&](Simulator& sim) {
      if (flying && !sent) {
        sim.vehicle().setTrajectory({poseAt(1.0, 4.0, 1.0), poseAt(1.0, 7.0, 1.3, 0.3)});
        sent = true;
      }
    });
    const int frames_needed = framesToConfirm(frames);
    const int allowed = static_cast<int>(std::lround(0.6 * s.sensor.rate_hz));
    EXPECT_GE(frames_needed, 0) << (flying ? "flying" : "hovering");
    EXPECT_LE(frames_needed, allowed) << (flying ? "flying" : "hovering");
    RecordProperty(flying ? "frames_to_confirm_flying" : "frames_to_confirm_hovering",
                   std::to_string(frames_needed));
  }
}

// Finds the confirmed track nearest (xy) to `p`, or nullptr.
const TrackedObstacle* nearest(const std::vector<TrackedObstacle>& tracks, const Vec3& p) {
  const TrackedObstacle* best = nullptr;
  for (const TrackedObstacle& o : tracks) {
    if (!best || xyDist(o.position_m, p) < xyDist(best->position_m, p)) best = &o;
  }
  return best;
}

TEST(ObstacleTracker, AWalkerThatStandsAndWalksKeepsOneTrack) {
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.start = poseAt(1.0, 4.0, 1.0);
  // Stands in view for 3 s, walks 3.5 m, turns slowly at the end (stands ~10 s), walks back.
  WalkerSpec w = walker({Vec3(3.5, 2.5, 0.0), Vec3(3.5, 6.0, 0.0)}, 3.0);
  w.turn_rate_radps = 0.3;
  s.world.walkers.push_back(w);
  const auto frames = run(s, 27.0);
  int id = -1;
  double walking_since = -1.0, standing_since = -1.0;
  int checked_walking = 0, checked_standing = 0;
  for (const FrameRecord& r : frames) {
    ASSERT_TRUE(r.walker_in_view[0]) << "t = " << r.t;
    const bool walking = r.walker_velocity[0].norm() > 0.0;
    if (r.t < 3.0) {
      // Seen standing from the first frame, it is part of the map like any other object.
      EXPECT_TRUE(r.confirmed.empty()) << "t = " << r.t;
      continue;
    }
    if (walking) {
      standing_since = -1.0;
      if (walking_since < 0.0) walking_since = r.t;
    } else {
      walking_since = -1.0;
      if (standing_since < 0.0) standing_since = r.t;
    }
    if (id < 0) {
      // The first time it walks, it must be confirmed within 1.5 s.
      if (r.t < 4.5) continue;
      ASSERT_EQ(r.confirmed.size(), 1u) << "t = " << r.t;
      id = r.confirmed[0].id;
    }
    ASSERT_EQ(r.confirmed.size(), 1u) << "t = " << r.t;
    EXPECT_EQ(r.confirmed[0].id, id) << "t = " << r.t;
    const TrackedObstacle& o = r.confirmed[0];
    const double pos_err = xyDist(o.position_m, r.walker_box[0].center());
    const double vel_err = (o.velocity_mps - r.walker_velocity[0]).norm();
    EXPECT_LE(pos_err, 0.35) << "t = " << r.t;
    if ((walking && r.t - walking_since >= 1.0) || (!walking && r.t - standing_since >= 1.0)) {
      EXPECT_LE(vel_err, 0.25) << "t = " << r.t << (walking ? " walking" : " standing");
      ++(walking ? checked_walking : checked_standing);
    }
  }
  EXPECT_GE(checked_walking, 40);
  EXPECT_GE(checked_standing, 60);
}

TEST(ObstacleTracker, TwoWalkersCrossingEachOtherKeepTheirTracksAndCoastOut) {
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.start = poseAt(1.0, 4.0, 1.0);
  // Opposite directions at 1.5 m from each other in depth: the nearer one hides the other for a
  // moment at t ~ 7.5 s. Both leave the view at t ~ 10.5 s.
  s.world.walkers.push_back(walker({Vec3(2.8, -2.0, 0.0), Vec3(2.8, 10.0, 0.0)}));
  s.world.walkers.push_back(walker({Vec3(4.3, 10.0, 0.0), Vec3(4.3, -2.0, 0.0)}));
  const ObstacleTrackerParams params;
  const DynamicObstacleTracker predictor(params);  // for predictBox() with the same parameters
  const auto frames = run(s, 14.0, params);
  std::set<int> ids;
  std::vector<double> in_view_since(2, -1.0);
  int checked = 0, coasting = 0;
  for (const FrameRecord& r : frames) {
    for (const auto& o : r.confirmed) ids.insert(o.id);
    bool both = true;
    for (int i = 0; i < 2; ++i) {
      if (!r.walker_in_view[i]) {
        in_view_since[i] = -1.0;
      } else if (in_view_since[i] < 0.0) {
        in_view_since[i] = r.t;
      }
      both = both && in_view_since[i] >= 0.0 && r.t - in_view_since[i] >= 1.0;
    }
    const double separation = xyDist(r.walker_box[0].center(), r.walker_box[1].center());
    if (both && separation > 1.8) {
      // Apart (neither hides the other) and seen for a second: one track each, on its walker.
      ++checked;
      ASSERT_EQ(r.confirmed.size(), 2u) << "t = " << r.t;
      for (int i = 0; i < 2; ++i) {
        const TrackedObstacle* o = nearest(r.confirmed, r.walker_box[i].center());
        EXPECT_LE(xyDist(o->position_m, r.walker_box[i].center()), 0.35) << "t = " << r.t;
        EXPECT_LE((o->velocity_mps - r.walker_velocity[i]).norm(), 0.25) << "t = " << r.t;
      }
      EXPECT_GT(xyDist(r.confirmed[0].position_m, r.confirmed[1].position_m), 1.0);
    }
    // Tracks of walkers out of view are predicted on, and dropped after the coast timeout.
    for (const TrackedObstacle& o : r.confirmed) {
      EXPECT_LE(r.t - o.stamp_s, params.coast_timeout_s + 1e-9) << "t = " << r.t;
      if (r.t - o.stamp_s > 0.0 && r.t - o.stamp_s <= 1.0) {
        ++coasting;
        const Aabb box = predictor.predictBox(o, r.t);
        bool covers = false;
        for (const Aabb& w : r.walker_box) covers = covers || box.intersects(w);
        EXPECT_TRUE(covers) << "t = " << r.t << " track " << o.id;
      }
    }
  }
  EXPECT_GE(checked, 10);
  EXPECT_GE(coasting, 10);
  EXPECT_EQ(ids.size(), 2u);  // no track lost and re-created across the occlusion
  EXPECT_TRUE(frames.back().confirmed.empty());
}

// Scripted scenes: a fixed camera pose and boxes that follow `boxes_at(t)`, rendered with the
// simulator's ray scene, fed to the tracker and the map as the session does.
struct ScriptedFrame {
  double t;
  std::vector<TrackedObstacle> all;
  std::vector<TrackedObstacle> confirmed;  // without the ghosts
  std::vector<TrackedObstacle> ghosts;
};

std::vector<ScriptedFrame> runScripted(const Scenario& s, double duration_s,
                                       const std::function<std::vector<Aabb>(double)>& boxes_at,
                                       OccupancyMap* map_out = nullptr) {
  RayScene scene(s.world.static_mesh);
  const CameraModel camera(s.sensor);
  OccupancyMap local(OccupancyMapParams{}, s.bounds);
  OccupancyMap& map = map_out ? *map_out : local;
  DynamicObstacleTracker tracker;
  std::vector<std::uint8_t> mask;
  std::vector<ScriptedFrame> out;
  DepthImage frame;
  for (int k = 0; k / s.sensor.rate_hz < duration_s - 1e-9; ++k) {
    const double t = k / s.sensor.rate_hz;
    scene.setDynamicBoxes(boxes_at(t));
    scene.renderDepth(camera, s.start, &frame);
    frame.stamp_s = t;
    (void)tracker.update(frame, camera, map, mask);
    ScriptedFrame f{t, tracker.allTracks(), {}, tracker.ghosts()};
    for (const TrackedObstacle& o : tracker.obstacles()) {
      if (!o.ghost) f.confirmed.push_back(o);
    }
    out.push_back(std::move(f));
    for (std::size_t i = 0; i < mask.size(); ++i) {
      if (mask[i]) frame.depth_m[i] = std::numeric_limits<float>::quiet_NaN();
    }
    map.integrate(frame, camera);
  }
  return out;
}

// A person-sized box with its base centred at (x, y, 0).
Aabb personAt(double x, double y) {
  return Aabb(Vec3(x - 0.25, y - 0.25, 0.0), Vec3(x + 0.25, y + 0.25, 1.8));
}

TEST(ObstacleTracker, ATrackWhoseObstacleVanishesInViewIsDroppedAtOnce) {
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.start = poseAt(1.0, 4.0, 1.0);
  // Walks +y at 0.8 m/s from y = 2 at t = 2 s; vanishes at t = 5 s (e.g. a door closed behind it).
  const auto frames = runScripted(s, 8.0, [](double t) -> std::vector<Aabb> {
    if (t < 2.0 || t >= 5.0) return {};
    return {personAt(3.5, 2.0 + 0.8 * (t - 2.0))};
  });
  double dropped_at = -1.0;
  for (const ScriptedFrame& f : frames) {
    if (f.t > 4.0 && f.t < 5.0) {
      ASSERT_EQ(f.confirmed.size(), 1u) << "t = " << f.t;
      EXPECT_NEAR(f.confirmed[0].position_m.y(), 2.0 + 0.8 * (f.t - 2.0), 0.2);
    }
    if (f.t >= 5.0 && dropped_at < 0.0 && f.all.empty()) dropped_at = f.t;
  }
  // Seen through on 3 consecutive frames (default seen_through_frames), long before the 2 s
  // coast timeout.
  EXPECT_NEAR(dropped_at, 5.2, 1e-6);
}

TEST(ObstacleTracker, AGhostIsCutWhereTheCameraSeesItsLaneClear) {
  // Walks +y along x = 3.5 at 0.8 m/s from y = 2 at t = 2 s and leaves the view at y ~ 7.2
  // (t ~ 8.5 s), stopping at y = 10; its track coasts out and leaves a ghost, which grows both
  // ways along the lane. The camera sees the lane clear back towards y = 1, so the ghost keeps
  // only what lies out of view or range (or too near their edges for half a body either side).
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.start = poseAt(1.0, 4.0, 1.0);
  const CameraModel camera(s.sensor);
  const Vec3 eye = camera.cameraToWorld(s.start).translation();
  const auto frames = runScripted(s, 16.0, [](double t) -> std::vector<Aabb> {
    if (t < 2.0) return {};
    return {personAt(3.5, std::min(10.0, 2.0 + 0.8 * (t - 2.0)))};
  });
  int with_ghost = 0, probed = 0;
  for (const ScriptedFrame& f : frames) {
    if (f.t < 12.0) continue;
    EXPECT_TRUE(f.confirmed.empty()) << "t = " << f.t;
    for (const TrackedObstacle& o : f.ghosts) {
      ++with_ghost;
      const auto [a, b] = ghostSpanAt(o, f.t);
      EXPECT_NEAR(a.x(), 3.5, 0.2);  // on the person's lane
      EXPECT_NEAR(b.x(), 3.5, 0.2);
      const Vec3 side(-o.ghost->direction.y(), o.ghost->direction.x(), 0.0);
      for (double q = 0.0; q <= 1.0 + 1e-9; q += 0.02) {
        const Vec3 p = a + q * (b - a);
        bool well_in_view = true;
        for (const Vec3& d :
             {Vec3::Zero().eval(), (0.5 * o.ghost->direction).eval(),
              (-0.5 * o.ghost->direction).eval(), (0.5 * side).eval(), (-0.5 * side).eval()}) {
          // In the frustum, and near enough for the range (no return) to show it clear.
          well_in_view = well_in_view && camera.inFrustum(s.start, p + d) &&
                         (p + d - eye).norm() <= camera.range_m() - 0.5;
        }
        ++probed;
        EXPECT_FALSE(well_in_view)
            << "t = " << f.t << ": ghost " << o.id << " at y = " << p.y() << " is in plain view";
      }
    }
  }
  EXPECT_GT(with_ghost, 0) << "the dropped track left no ghost";
  EXPECT_GT(probed, 0);
}

// True if a coasting track or a ghost of `confirmed` or `ghosts` may overlap `box` at `t`.
bool covers(const DynamicObstacleTracker& predictor, const std::vector<TrackedObstacle>& confirmed,
            const std::vector<TrackedObstacle>& ghosts, const Aabb& box, double t) {
  for (const auto* list : {&confirmed, &ghosts}) {
    for (const TrackedObstacle& o : *list) {
      if (mayOverlap(predictor, o, box, t)) return true;
    }
  }
  return false;
}

// What a run of one walker to and fro along x = lane_x showed of its ghosts. Checks on every
// frame that the ghosts stay on the lane's line and, once the walker was tracked, that it is
// covered (by a coasting track or a ghost) whenever it is out of view.
struct GhostWalk {
  int ghost_frames = 0;
  int unseen = 0;  // frames out of view after the first confirmed track
  int unseen_covered = 0;
  double longest_lane_m = 0.0;
};

GhostWalk checkGhostWalk(const std::vector<FrameRecord>& frames,
                         const DynamicObstacleTracker& predictor, double lane_x) {
  GhostWalk g;
  bool confirmed_once = false;
  for (const FrameRecord& r : frames) {
    for (const TrackedObstacle& o : r.ghosts) {
      ++g.ghost_frames;
      g.longest_lane_m = std::max(g.longest_lane_m, o.ghost->max_m - o.ghost->min_m);
      EXPECT_LE(std::abs(ghostSpanAt(o, r.t).first.x() - lane_x), 0.3) << "t = " << r.t;
      EXPECT_LE(std::abs(ghostSpanAt(o, r.t).second.x() - lane_x), 0.3) << "t = " << r.t;
    }
    confirmed_once = confirmed_once || !r.confirmed.empty();
    if (!confirmed_once || r.walker_in_view[0]) continue;
    ++g.unseen;
    const bool covered = covers(predictor, r.confirmed, r.ghosts, r.walker_box[0], r.t);
    EXPECT_TRUE(covered) << "t = " << r.t << ": walker at y = " << r.walker_box[0].center().y()
                         << " not covered";
    g.unseen_covered += covered ? 1 : 0;
  }
  return g;
}

TEST(ObstacleTracker, SomeoneElseOnTheLaneDoesNotEndAGhost) {
  // A walks +y along x = 3.5 at 0.8 m/s from y = 2 at t = 2 s, leaves the view at y ~ 7.2
  // (t ~ 8.5 s) and stands at y = 10, out of view; its track coasts out and leaves a ghost. B,
  // tracked since t ~ 2 s, follows on the same lane at 0.45 m/s to y = 6.6 (t ~ 12.3 s), within
  // the tracker's gate of the ghost's piece beyond the view, and walks back. B was tracked while
  // A was, so B is not A found again: A must stay covered by its ghost.
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.start = poseAt(1.0, 4.0, 1.0);
  const auto a_at = [](double t) { return std::min(10.0, 2.0 + 0.8 * std::max(0.0, t - 2.0)); };
  const auto b_at = [](double t) {
    const double turn_s = 1.0 + (6.6 - 1.5) / 0.45;
    return t < turn_s ? 1.5 + 0.45 * std::max(0.0, t - 1.0) : 6.6 - 0.45 * (t - turn_s);
  };
  const auto frames = runScripted(s, 16.0, [&](double t) -> std::vector<Aabb> {
    std::vector<Aabb> boxes;
    if (t >= 2.0) boxes.push_back(personAt(3.5, a_at(t)));
    if (t >= 1.0) boxes.push_back(personAt(3.5, b_at(t)));
    return boxes;
  });
  const DynamicObstacleTracker predictor;
  int out_of_view = 0, near_b = 0;
  for (const ScriptedFrame& f : frames) {
    if (f.t < 11.0) continue;  // A's track has coasted out by then
    ++out_of_view;
    EXPECT_TRUE(covers(predictor, f.confirmed, f.ghosts, personAt(3.5, a_at(f.t)), f.t))
        << "t = " << f.t << ": A at y = " << a_at(f.t) << " not covered";
    near_b += b_at(f.t) > 6.2 ? 1 : 0;
  }
  EXPECT_GT(out_of_view, 40);
  EXPECT_GT(near_b, 10);
}

TEST(ObstacleTracker, AWalkerWhoLeftTheViewStaysCoveredByItsGhostUntilSeenAgain) {
  // Walks to and fro along x = 3 between y = -2 and 9 at 0.8 m/s; the camera at (1, 4) sees
  // y ~ 1.5-6.5 of the lane. The walker leaves the view at t ~ 10.6 s, turns at y = 9 and comes
  // back into view at t ~ 18 s: straight-line coasting (2 s) loses it, its ghost must not.
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.start = poseAt(1.0, 4.0, 1.0);
  WalkerSpec w = walker({Vec3(3.0, -2.0, 0.0), Vec3(3.0, 9.0, 0.0)});
  w.mode = WalkerPathMode::kBackAndForth;
  s.world.walkers.push_back(w);
  const ObstacleTrackerParams params;
  const DynamicObstacleTracker predictor(params);
  const auto frames = run(s, 24.0, params);
  const GhostWalk g = checkGhostWalk(frames, predictor, 3.0);
  EXPECT_GE(g.unseen_covered, 50);  // about 7 s out of view
  EXPECT_GE(g.ghost_frames, 30);
  EXPECT_GE(frames.back().ghosts_left, 1);
  // Seen again for a while: tracked, and the ghost is gone.
  EXPECT_EQ(frames.back().confirmed.size(), 1u);
  EXPECT_TRUE(frames.back().ghosts.empty());
}

TEST(ObstacleTracker, AWalkerOnARaisedWalkwayLeavesAGhostAlongTheWalkway) {
  // The auditorium's back walkway: a solid platform 1.65 m high under a 4 m ceiling, mapped at
  // 0.2 m. A walker goes to and fro along it (x = 3, y -2 to 9, 0.8 m/s) and leaves the view of
  // the camera at (0.5, 4, 2.6) at t ~ 10.6 s. The track's box starts at the map's bottom, so its
  // centre (z ~ 1.7) lies in the platform's top voxels. A lane laid at that height ended where
  // the track was lost and held a ghost that could not follow the walker.
  Scenario s = room(-1.0, 8.0, -3.0, 11.0, 4.0);
  s.map_resolution_m = 0.2;
  addBox(&s.world.static_mesh, Aabb(Vec3(2.0, -3.0, 0.0), Vec3(4.0, 11.0, 1.65)));
  s.start = poseAt(0.5, 4.0, 2.6);
  WalkerSpec w = walker({Vec3(3.0, -2.0, 1.65), Vec3(3.0, 9.0, 1.65)});
  w.mode = WalkerPathMode::kBackAndForth;
  s.world.walkers.push_back(w);
  const ObstacleTrackerParams params;
  const DynamicObstacleTracker predictor(params);
  const auto frames = run(s, 24.0, params);
  const GhostWalk g = checkGhostWalk(frames, predictor, 3.0);
  EXPECT_GE(g.ghost_frames, 30);
  EXPECT_GE(g.longest_lane_m, 6.0);  // the walkway runs 14 m; the lane ends 3 m past the walk seen
  EXPECT_GE(g.unseen, 50);
}

TEST(ObstacleTracker, AnObjectThatAppearsAndNeverMovesEntersTheMap) {
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.start = poseAt(1.0, 4.0, 1.0);
  const Aabb parcel(Vec3(3.1, 3.6, 0.0), Vec3(3.7, 4.4, 1.0));
  OccupancyMap map(OccupancyMapParams{}, s.bounds);
  // Free space first; at t = 2 s a crate appears there and stays.
  const auto frames = runScripted(
      s, 6.0,
      [&](double t) -> std::vector<Aabb> {
        return t < 2.0 ? std::vector<Aabb>{} : std::vector<Aabb>{parcel};
      },
      &map);
  bool tracked = false;
  for (const ScriptedFrame& f : frames) {
    EXPECT_TRUE(f.confirmed.empty()) << "t = " << f.t;
    tracked = tracked || !f.all.empty();
    if (f.t > 4.0) {
      EXPECT_TRUE(f.all.empty()) << "t = " << f.t;
    }
  }
  EXPECT_TRUE(tracked);  // it did look dynamic at first
  // Its visible face is in the map.
  EXPECT_EQ(map.state(Vec3(3.15, 4.0, 0.5)), VoxelState::kOccupied);
}

TEST(ObstacleTracker, TracksAWalkerWhileTheDroneFliesAndTurns) {
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.start = poseAt(0.5, 2.5, 1.0, 0.6);
  s.world.walkers.push_back(walker({Vec3(3.5, 8.0, 0.0), Vec3(3.5, -1.0, 0.0)}, 1.0));
  bool sent = false;
  const auto frames = run(s, 14.0, {}, [&](Simulator& sim) {
    if (!sent) {
      sim.vehicle().setTrajectory({poseAt(0.5, 4.5, 1.2, 0.0), poseAt(1.0, 5.5, 1.0, -0.6)});
      sent = true;
    }
  });
  double in_view_since = -1.0;
  int checked = 0;
  std::set<int> ids;
  for (const FrameRecord& r : frames) {
    for (const auto& o : r.confirmed) ids.insert(o.id);
    if (!r.walker_in_view[0] || r.walker_velocity[0].norm() == 0.0) {
      in_view_since = -1.0;
      continue;
    }
    if (in_view_since < 0.0) in_view_since = r.t;
    if (r.t - in_view_since < 1.0) continue;
    ++checked;
    ASSERT_EQ(r.confirmed.size(), 1u) << "t = " << r.t;
    const TrackedObstacle& o = r.confirmed[0];
    EXPECT_LE(xyDist(o.position_m, r.walker_box[0].center()), 0.35) << "t = " << r.t;
    EXPECT_LE((o.velocity_mps - r.walker_velocity[0]).norm(), 0.25) << "t = " << r.t;
    EXPECT_GE(r.walker_pixels_masked[0], 0.85 * r.walker_pixels[0]) << "t = " << r.t;
    EXPECT_EQ(r.static_pixels_masked, 0) << "t = " << r.t;
  }
  EXPECT_GE(checked, 15);
  EXPECT_EQ(ids.size(), 1u);
}

TEST(ObstacleTracker, IsDeterministic) {
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.start = poseAt(1.0, 4.0, 1.0);
  s.world.walkers.push_back(walker({Vec3(2.8, -2.0, 0.0), Vec3(2.8, 10.0, 0.0)}));
  s.world.walkers.push_back(walker({Vec3(4.3, 10.0, 0.0), Vec3(4.3, -2.0, 0.0)}));
  const auto a = run(s, 9.0);
  const auto b = run(s, 9.0);
  ASSERT_EQ(a.size(), b.size());
  int tracked = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].all.size(), b[k].all.size());
    tracked += static_cast<int>(a[k].all.size());
    for (std::size_t i = 0; i < a[k].all.size(); ++i) {
      EXPECT_EQ(a[k].all[i].id, b[k].all[i].id);
      EXPECT_EQ(a[k].all[i].position_m, b[k].all[i].position_m);
      EXPECT_EQ(a[k].all[i].velocity_mps, b[k].all[i].velocity_mps);
      EXPECT_EQ(a[k].all[i].half_extent_m, b[k].all[i].half_extent_m);
    }
  }
  EXPECT_GT(tracked, 0);
}

TEST(ObstacleTracker, RejectsAFrameOfTheWrongSize) {
  DynamicObstacleTracker tracker;
  const CameraModel camera{CameraParams{}};
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3::Zero(), Vec3(4, 4, 3)));
  std::vector<std::uint8_t> mask;
  EXPECT_THROW((void)tracker.update(DepthImage(80, 60), camera, map, mask), std::invalid_argument);
  DepthImage empty(160, 120);
  const TrackerFrameStats st = tracker.update(empty, camera, map, mask);
  EXPECT_EQ(mask.size(), 160u * 120u);
  EXPECT_EQ(st.dynamic_points, 0);
  EXPECT_TRUE(tracker.obstacles().empty());
}

// ---------------------------------------------------------------------------------------------
// Prediction and the threat check.

TEST(ObstacleTracker, PredictBoxMovesAndGrowsUpToTheCap) {
  ObstacleTrackerParams p;
  p.uncertainty_growth_mps = 0.5;
  p.max_uncertainty_growth_m = 1.0;
  const DynamicObstacleTracker tracker(p);
  TrackedObstacle o;
  o.position_m = Vec3(1, 2, 0.9);
  o.velocity_mps = Vec3(0.8, -0.4, 0);
  o.half_extent_m = Vec3(0.25, 0.25, 0.9);
  o.stamp_s = 10.0;
  const Aabb now = tracker.predictBox(o, 10.0);
  EXPECT_TRUE(now.min.isApprox(Vec3(0.75, 1.75, 0.0)));
  EXPECT_TRUE(now.max.isApprox(Vec3(1.25, 2.25, 1.8)));
  // Earlier times give the box at the stamp.
  const Aabb before = tracker.predictBox(o, 9.0);
  EXPECT_EQ(before.min, now.min);
  EXPECT_EQ(before.max, now.max);
  const Aabb later = tracker.predictBox(o, 11.0);  // moved 0.8, -0.4; grown 0.5 in x and y
  EXPECT_TRUE(later.center().isApprox(Vec3(1.8, 1.6, 0.9)));
  EXPECT_TRUE(later.size().isApprox(Vec3(1.5, 1.5, 1.8)));
  const Aabb much_later = tracker.predictBox(o, 15.0);  // growth capped at 1 m
  EXPECT_TRUE(much_later.center().isApprox(Vec3(5.0, 0.0, 0.9)));
  EXPECT_TRUE(much_later.size().isApprox(Vec3(2.5, 2.5, 1.8)));
}

using test::ScriptedObstacles;
using test::walkerTrack;

const Vec3 kRobotHalf(0.2, 0.2, 0.15);

TEST(Threat, FirstOverlapOfHeadOnMotionIsFoundAtTheNextSample) {
  // Obstacle at x = 5 walking -x at 1 m/s; robot from x = 0 flying +x at 0.5 m/s, same y and z.
  // Gap closes when 4.75 - t = 0.5 t + 0.2 + 0.3 (margin): t = 4.25 / 1.5 = 2.8333 s.
  const ScriptedObstacles pred({walkerTrack(7, Vec3(5, 0, 1), Vec3(-1, 0, 0))});
  const auto robot = [](double t) { return Vec3(0.5 * t, 0, 1); };
  ThreatParams p;  // horizon 4 s, step 0.1 s, margin 0.3 m
  const Threat th = findThreat(pred, robot, 0.0, kRobotHalf, p);
  ASSERT_TRUE(th.threatened);
  EXPECT_NEAR(th.time_s, 2.9, 1e-9);
  EXPECT_EQ(th.obstacle_id, 7);
  EXPECT_TRUE(th.robot_position_m.isApprox(Vec3(1.45, 0, 1)));
  // Finer steps approach the analytic time from above.
  p.step_s = 0.001;
  const Threat fine = findThreat(pred, robot, 0.0, kRobotHalf, p);
  ASSERT_TRUE(fine.threatened);
  EXPECT_GE(fine.time_s, 4.25 / 1.5 - 1e-9);
  EXPECT_LE(fine.time_s, 4.25 / 1.5 + 0.001 + 1e-9);
  // A horizon that ends before the conflict sees none; one that ends exactly at a sample
  // includes it (both ends are checked).
  p.step_s = 0.1;
  p.horizon_s = 2.8;
  EXPECT_FALSE(findThreat(pred, robot, 0.0, kRobotHalf, p).threatened);
  p.horizon_s = 2.85;  // not a multiple of the step: the end itself is sampled
  const Threat end = findThreat(pred, robot, 0.0, kRobotHalf, p);
  ASSERT_TRUE(end.threatened);
  EXPECT_NEAR(end.time_s, 2.85, 1e-9);
  // No margin: 4.75 - t = 0.5 t + 0.2 -> t = 3.0333, sampled at 3.1.
  p.horizon_s = 4.0;
  p.margin_m = 0.0;
  EXPECT_NEAR(findThreat(pred, robot, 0.0, kRobotHalf, p).time_s, 3.1, 1e-9);
}

TEST(Threat, EarliestOfSeveralObstaclesAndTimesRelativeToTheStamps) {
  // Obstacle 3 is already in the robot's path (conflict at now); obstacle 1 only later. The
  // prediction uses each obstacle's own stamp: obstacle 2 was seen 1 s ago at x = 4, walking -x.
  const ScriptedObstacles pred({walkerTrack(1, Vec3(3, 3, 1), Vec3(0, -1, 0), 10.0),
                                walkerTrack(2, Vec3(4, -3, 1), Vec3(0, 0, 0), 9.0)});
  const auto robot = [](double) -> Vec3 { return Vec3(3, 0, 1); };  // hovering
  ThreatParams p;
  const Threat th = findThreat(pred, robot, 10.0, kRobotHalf, p);
  // Obstacle 1 reaches the robot when 3 - 0.25 - dt <= 0.2 + 0.3 -> dt = 2.25 -> sample 2.3.
  ASSERT_TRUE(th.threatened);
  EXPECT_EQ(th.obstacle_id, 1);
  EXPECT_NEAR(th.time_s, 12.3, 1e-9);
  const ScriptedObstacles none;
  EXPECT_FALSE(findThreat(none, robot, 10.0, kRobotHalf, p).threatened);
  const ScriptedObstacles here({walkerTrack(5, Vec3(3.5, 0.2, 1), Vec3(0, 0, 0), 10.0),
                                walkerTrack(4, Vec3(3, 0.1, 1), Vec3(0, 0, 0), 10.0)});
  const Threat at_once = findThreat(here, robot, 10.0, kRobotHalf, p);
  EXPECT_NEAR(at_once.time_s, 10.0, 1e-12);
  EXPECT_EQ(at_once.obstacle_id, 5);  // ties go to the predictor's order
}

TEST(Threat, SegmentsAreCheckedAtTheirOwnTimesWithinTheHorizon) {
  // Obstacle standing at (2, 0); robot box + margin reaches it when |x - 2| <= 0.75.
  const ScriptedObstacles pred({walkerTrack(1, Vec3(2, 0, 1), Vec3(0, 0, 0))});
  ThreatParams p;
  const Vec3 a(0, 0, 1), b(4, 0, 1);
  EXPECT_TRUE(segmentThreatened(pred, a, b, 0.0, 2.0, 0.0, kRobotHalf, p));
  // Beside it: clear.
  EXPECT_FALSE(
      segmentThreatened(pred, Vec3(0, 1.0, 1), Vec3(4, 1.0, 1), 0.0, 2.0, 0.0, kRobotHalf, p));
  // A walker crossing the segment's line: at x = 2 at time 1 s (y from -2 at 0.8 m/s would be
  // at y = 0 at 2.5 s). The robot passes x = 2 at 1 s, when the walker is at y = -1.2: clear.
  const ScriptedObstacles crossing({walkerTrack(1, Vec3(2, -2, 1), Vec3(0, 0.8, 0))});
  EXPECT_FALSE(segmentThreatened(crossing, a, b, 0.0, 2.0, 0.0, kRobotHalf, p));
  // Flown later (t 1.5..3.5 s, at x = 2 at 2.5 s) it meets the walker.
  EXPECT_TRUE(segmentThreatened(crossing, a, b, 1.5, 3.5, 0.0, kRobotHalf, p));
  // ... unless that part is beyond the horizon: 2.5 s +- the overlap window lies past 2 s.
  p.horizon_s = 2.0;
  EXPECT_FALSE(segmentThreatened(crossing, a, b, 1.5, 3.5, 0.0, kRobotHalf, p));
  // A zero-duration segment is checked at t_a at both ends.
  p.horizon_s = 4.0;
  EXPECT_TRUE(
      segmentThreatened(pred, Vec3(5, 0, 1), Vec3(2.5, 0, 1), 1.0, 1.0, 0.0, kRobotHalf, p));
  EXPECT_FALSE(segmentThreatened(pred, Vec3(5, 0, 1), Vec3(5, 0, 1), 1.0, 1.0, 0.0, kRobotHalf, p));
}

TEST(Threat, OverHeadsTheVerticalMarginApplies) {
  // A walker 1.8 m tall (box z 0.1..1.9, centre z 1) walks under the robot's line. Sideways the
  // margin is 0.3 m, above only vertical_margin_m (0.1): a robot box whose bottom is 0.15 m over
  // the head passes, one 0.05 m over it does not; with both margins at 0.3 neither passes.
  const ScriptedObstacles pred({walkerTrack(1, Vec3(2, 0, 1), Vec3(0, 0.5, 0))});
  ThreatParams p;
  const double high = 1.9 + 0.15 + kRobotHalf.z();
  const double low = 1.9 + 0.05 + kRobotHalf.z();
  EXPECT_FALSE(
      segmentThreatened(pred, Vec3(0, 0, high), Vec3(4, 0, high), 0.0, 2.0, 0.0, kRobotHalf, p));
  EXPECT_TRUE(
      segmentThreatened(pred, Vec3(0, 0, low), Vec3(4, 0, low), 0.0, 2.0, 0.0, kRobotHalf, p));
  const auto hover_high = [&](double) { return Vec3(2, 0, high); };
  EXPECT_FALSE(findThreat(pred, hover_high, 0.0, kRobotHalf, p).threatened);
  // Sideways the full margin still holds: 0.25 + 0.2 + 0.3 = 0.75 m from a standing walker.
  const ScriptedObstacles standing({walkerTrack(2, Vec3(2, 0, 1), Vec3(0, 0, 0))});
  const auto at = [](double y) { return [y](double) { return Vec3(2, y, 1.0); }; };
  EXPECT_TRUE(findThreat(standing, at(0.7), 0.0, kRobotHalf, p).threatened);
  EXPECT_FALSE(findThreat(standing, at(0.8), 0.0, kRobotHalf, p).threatened);
  p.vertical_margin_m = 0.3;
  EXPECT_TRUE(findThreat(pred, hover_high, 0.0, kRobotHalf, p).threatened);
  p.vertical_margin_m = -0.1;
  EXPECT_THROW(p.validate(), ConfigError);
}

TEST(Threat, AGhostThreatensAlongItsLaneOnly) {
  // A ghost on the diagonal lane through the origin, growing at 1 m/s from a point at t = 0 and
  // ending 5 m out either way.
  TrackedObstacle g = walkerTrack(1, Vec3(0, 0, 0.9), Vec3::Zero());
  g.half_extent_m = Vec3(0.4, 0.4, 0.9);
  GhostLane lane;
  lane.direction = Vec3(1, 1, 0).normalized();
  lane.min_m = -5.0;
  lane.max_m = 5.0;
  lane.spread_mps = 1.0;
  g.ghost = lane;
  const ScriptedObstacles obstacles({g});
  const Vec3 half(0.2, 0.2, 0.15);
  const auto box = [&](double x, double y) {
    return Aabb(Vec3(x, y, 1.0) - half, Vec3(x, y, 1.0) + half);
  };
  // At t = 2 s the interval runs 2 m either way: (1.4, 1.4) is on it, (1.4, -1.4) is inside
  // its bounding box but 2 m from the lane.
  EXPECT_TRUE(mayOverlap(obstacles, g, box(1.4, 1.4), 2.0));
  EXPECT_TRUE(obstacles.predictBox(g, 2.0).intersects(box(1.4, -1.4)));
  EXPECT_FALSE(mayOverlap(obstacles, g, box(1.4, -1.4), 2.0));
  EXPECT_FALSE(mayOverlap(obstacles, g, box(1.4, 1.4), 0.0));  // not grown yet
  // The lane ends at 5 m: the end (3.54, 3.54) plus the box reaches (4, 4) but not (4.5, 4.5).
  EXPECT_TRUE(mayOverlap(obstacles, g, box(4.0, 4.0), 10.0));
  EXPECT_FALSE(mayOverlap(obstacles, g, box(4.5, 4.5), 10.0));
  // Above the body: clear.
  const Aabb high(Vec3(1.2, 1.2, 2.3), Vec3(1.6, 1.6, 2.6));
  EXPECT_FALSE(mayOverlap(obstacles, g, high, 2.0));
  // A robot hovering at (1, 1): its box with the margins (0.5 m half sideways) grown by the
  // ghost's (0.4 m) is [0.1, 1.9] in x and y, which the growing end enters at s = 0.1414 m,
  // t = 0.1414 s: the first sample after that is at 0.2 s.
  ThreatParams tp;
  const Threat t = findThreat(
      obstacles, [](double) { return Vec3(1, 1, 1.0); }, 0.0, half, tp);
  ASSERT_TRUE(t.threatened);
  EXPECT_NEAR(t.time_s, 0.2, 1e-9);
  EXPECT_EQ(t.obstacle_id, 1);
}

TEST(Threat, SegmentSamplingAgreesWithDenseSampling) {
  // Oracle: the segment sampled every millisecond within the horizon, against obstacles moving in
  // random directions. The check at step 0.02 s must find every conflict that persists with the
  // boxes shrunk by the relative motion of one step, and none that vanishes with them grown.
  Rng rng(3);
  int positives = 0, negatives = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<TrackedObstacle> obs;
    for (int i = 0; i < 3; ++i) {
      obs.push_back(walkerTrack(i, Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), 1),
                                Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 0)));
    }
    const ScriptedObstacles pred(obs);
    const Vec3 a(rng.uniform(-3, 3), rng.uniform(-3, 3), 1),
        b(rng.uniform(-3, 3), rng.uniform(-3, 3), 1);
    const double t_a = rng.uniform(0, 2), t_b = t_a + rng.uniform(0.5, 4);
    ThreatParams p;
    p.step_s = 0.02;
    const bool got = segmentThreatened(pred, a, b, t_a, t_b, 0.0, kRobotHalf, p);
    auto dense = [&](double extra) {
      for (double t = t_a; t <= std::min(t_b, p.horizon_s); t += 0.001) {
        const Vec3 r = a + (b - a) * ((t - t_a) / (t_b - t_a));
        const Vec3 h = kRobotHalf.array() + p.margin_m + extra;
        for (const auto& o : obs) {
          if (pred.predictBox(o, t).intersects(Aabb(r - h, r + h))) return true;
        }
      }
      return false;
    };
    const double slack = 0.02 * (1.5 + (b - a).norm() / (t_b - t_a));
    if (dense(-slack)) {
      EXPECT_TRUE(got) << "trial " << trial;
      ++positives;
    } else if (!dense(slack)) {
      EXPECT_FALSE(got) << "trial " << trial;
      ++negatives;
    }
  }
  // Both answers occur often enough for the comparison to mean something.
  EXPECT_GE(positives, 30);
  EXPECT_GE(negatives, 30);
}

// ---------------------------------------------------------------------------------------------
// Parameters.

template <class Params>
void expectFieldError(Params p, const std::function<void(Params&)>& change,
                      const std::string& field, const std::string& prefix) {
  change(p);
  try {
    p.validate(prefix);
    ADD_FAILURE() << field << ": expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(prefix + "." + field), std::string::npos) << e.what();
  }
}

TEST(ObstacleTrackerParams, DefaultsAreValidAndEveryFieldIsChecked) {
  EXPECT_NO_THROW(ObstacleTrackerParams{}.validate());
  EXPECT_NO_THROW(ThreatParams{}.validate());
  using P = ObstacleTrackerParams;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::string, std::function<void(P&)>>> bad = {
      {"sample_width_px", [](P& p) { p.sample_width_px = 0; }},
      {"free_observations", [](P& p) { p.free_observations = 0; }},
      {"clearance_voxels", [](P& p) { p.clearance_voxels = -1; }},
      {"unknown_clearance_m", [](P& p) { p.unknown_clearance_m = -0.01; }},
      {"free_behind_m", [](P& p) { p.free_behind_m = -0.1; }},
      {"floor_clearance_m", [](P& p) { p.floor_clearance_m = -0.1; }},
      {"static_probability", [](P& p) { p.static_probability = 0.4; }},
      {"static_probability", [](P& p) { p.static_probability = 1.0; }},
      {"cluster_gap_m", [](P& p) { p.cluster_gap_m = 0.0; }},
      {"min_cluster_points", [](P& p) { p.min_cluster_points = 0; }},
      {"gate_m", [=](P& p) { p.gate_m = nan; }},
      {"gate_margin_m", [](P& p) { p.gate_margin_m = -1.0; }},
      {"min_footprint_m", [](P& p) { p.min_footprint_m = -0.5; }},
      {"max_footprint_m", [](P& p) { p.max_footprint_m = 0.4; }},
      {"top_margin_m", [](P& p) { p.top_margin_m = -0.1; }},
      {"extent_smoothing", [](P& p) { p.extent_smoothing = 0.0; }},
      {"mask_margin_m", [](P& p) { p.mask_margin_m = 5.0; }},
      {"measurement_stddev_m", [](P& p) { p.measurement_stddev_m = 0.0; }},
      {"process_accel_mps2", [](P& p) { p.process_accel_mps2 = -1.0; }},
      {"initial_speed_stddev_mps", [](P& p) { p.initial_speed_stddev_mps = 0.0; }},
      {"max_speed_mps", [=](P& p) { p.max_speed_mps = std::numeric_limits<double>::infinity(); }},
      {"confirm_observations", [](P& p) { p.confirm_observations = 0; }},
      {"confirm_travel_m", [](P& p) { p.confirm_travel_m = -0.3; }},
      {"min_top_m", [](P& p) { p.min_top_m = -1.0; }},
      {"min_height_span_m", [=](P& p) { p.min_height_span_m = nan; }},
      {"tentative_integrate_period_s", [](P& p) { p.tentative_integrate_period_s = -1.0; }},
      {"tentative_timeout_s", [=](P& p) { p.tentative_timeout_s = nan; }},
      {"coast_timeout_s", [](P& p) { p.coast_timeout_s = -2.0; }},
      {"seen_through_frames", [](P& p) { p.seen_through_frames = 0; }},
      {"merge_distance_m", [](P& p) { p.merge_distance_m = -0.1; }},
      {"uncertainty_growth_mps", [](P& p) { p.uncertainty_growth_mps = -0.5; }},
      {"max_uncertainty_growth_m", [](P& p) { p.max_uncertainty_growth_m = -1.0; }},
  };
  for (const auto& [field, change] : bad) expectFieldError<P>(P{}, change, field, "tracker");
  // The constructor validates too.
  P p;
  p.gate_m = -1.0;
  EXPECT_THROW(DynamicObstacleTracker{p}, ConfigError);

  using T = ThreatParams;
  expectFieldError<T>(
      T{}, [](T& t) { t.horizon_s = 0.0; }, "horizon_s", "threat");
  expectFieldError<T>(
      T{}, [](T& t) { t.step_s = -0.1; }, "step_s", "threat");
  expectFieldError<T>(
      T{}, [](T& t) { t.step_s = 5.0; }, "step_s", "threat");  // > horizon
  expectFieldError<T>(
      T{}, [](T& t) { t.step_s = 1e-6; }, "step_s", "threat");  // too many
  expectFieldError<T>(
      T{}, [](T& t) { t.margin_m = -0.1; }, "margin_m", "dep.threat");
}

class EmergingTest : public ::testing::TestWithParam<Sensor> {};

TEST_P(EmergingTest, TracksAWalkerComingOutFromBehindAPartition) {
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.sensor = sensor(GetParam());
  s.start = poseAt(1.0, 4.0, 1.0);
  // A partition hides the walker's start (its shadow is unknown to the map).
  addBox(&s.world.static_mesh, Aabb(Vec3(2.5, 1.0, 0.0), Vec3(2.6, 3.0, 2.2)));
  s.world.walkers.push_back(walker({Vec3(3.3, 2.0, 0.0), Vec3(3.3, 8.0, 0.0)}, 2.0));
  const auto frames = run(s, 9.0);
  int checked = 0;
  double visible_since = -1.0;
  std::set<int> ids;
  for (const FrameRecord& r : frames) {
    for (const auto& o : r.confirmed) ids.insert(o.id);
    // Fully out from behind the partition (y > 3.25) and in view.
    const bool visible = r.walker_in_view[0] && r.walker_box[0].min.y() > 3.0;
    if (!visible) {
      visible_since = -1.0;
      continue;
    }
    if (visible_since < 0.0) visible_since = r.t;
    if (r.t - visible_since < 1.0) continue;
    ++checked;
    ASSERT_EQ(r.confirmed.size(), 1u) << "t = " << r.t;
    EXPECT_LE(xyDist(r.confirmed[0].position_m, r.walker_box[0].center()), 0.35) << "t = " << r.t;
    EXPECT_LE((r.confirmed[0].velocity_mps - r.walker_velocity[0]).norm(), 0.25) << "t = " << r.t;
  }
  EXPECT_GE(checked, 10);
  EXPECT_EQ(ids.size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Sensors, EmergingTest,
                         ::testing::Values(Sensor::kDefault, Sensor::kPaper, Sensor::kNoisy),
                         [](const auto& param_info) { return sensorName(param_info.param); });

TEST_P(EmergingTest, ThreeWalkersHidingEachOtherKeepTheirTracks) {
  // Three walkers at 1.3, 2.3 and 3.3 m ahead, walking the same way from the first frame; the
  // nearest passes in front of the others (as seen from the drone) and hides them for a while.
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.sensor = sensor(GetParam());
  s.start = poseAt(1.0, 4.0, 1.0);
  const double xs[] = {2.3, 3.3, 4.3};
  for (int i = 0; i < 3; ++i) {
    s.world.walkers.push_back(
        walker({Vec3(xs[i], 1.5 + 0.8 * i, 0), Vec3(xs[i], 7.0 - 0.6 * i, 0)}));
  }
  const auto frames = run(s, 6.0);
  double worst = 0.0;
  // A walker counts as well seen with this many pixels (300 at 160x120).
  const double well_seen = 300.0 * (s.sensor.width_px / 160.0) * (s.sensor.height_px / 120.0);
  std::set<int> ids;
  int checked = 0;
  for (const FrameRecord& r : frames) {
    ASSERT_LE(r.confirmed.size(), 3u) << "t = " << r.t;
    for (const auto& o : r.confirmed) ids.insert(o.id);
    if (r.t < 2.5) continue;
    for (int i = 0; i < 3; ++i) {
      if (r.walker_pixels[i] < well_seen) continue;
      ++checked;
      const TrackedObstacle* o = nearest(r.confirmed, r.walker_box[i].center());
      ASSERT_NE(o, nullptr) << "t = " << r.t;
      worst = std::max(worst, xyDist(o->position_m, r.walker_box[i].center()));
      // Looser than elsewhere: a walker coming out from behind another is first seen in part,
      // and the part biases the centre (see docs/dynamic-obstacles.md, known weaknesses).
      EXPECT_LE(xyDist(o->position_m, r.walker_box[i].center()), 0.7)
          << "t = " << r.t << " walker " << i << " at " << r.walker_box[i].center().transpose()
          << " v " << r.walker_velocity[i].transpose() << " track " << o->id << " at "
          << o->position_m.transpose() << " v " << o->velocity_mps.transpose() << " seen "
          << o->stamp_s << " px " << r.walker_pixels[i];
    }
  }
  EXPECT_GE(checked, 50);
  EXPECT_LE(ids.size(), 3u);
  RecordProperty("worst_position_error_m", std::to_string(worst));
}

TEST_P(EmergingTest, TracksAWalkerWalkingInViewFromTheFirstFrame) {
  // The map knows nothing at first, so the walker enters it as an obstacle; its motion is seen
  // by comparing frames 0.4 s apart, and from then on it is masked and tracked.
  Scenario s = room(-1.0, 8.0, -3.0, 11.0);
  s.sensor = sensor(GetParam());
  s.start = poseAt(1.0, 4.0, 1.0);
  s.world.walkers.push_back(walker({Vec3(3.3, 2.5, 0.0), Vec3(3.3, 8.0, 0.0)}));
  const auto frames = run(s, 6.0);
  int checked = 0;
  std::set<int> ids;
  for (const FrameRecord& r : frames) {
    for (const auto& o : r.confirmed) ids.insert(o.id);
    if (r.t < 2.0 || !r.walker_in_view[0]) continue;
    ++checked;
    ASSERT_EQ(r.confirmed.size(), 1u) << "t = " << r.t;
    EXPECT_LE(xyDist(r.confirmed[0].position_m, r.walker_box[0].center()), 0.35) << "t = " << r.t;
    EXPECT_LE((r.confirmed[0].velocity_mps - r.walker_velocity[0]).norm(), 0.25) << "t = " << r.t;
    EXPECT_GE(r.walker_pixels_masked[0], 0.85 * r.walker_pixels[0]) << "t = " << r.t;
    EXPECT_EQ(r.static_pixels_masked, 0) << "t = " << r.t;
  }
  EXPECT_GE(checked, 20);
  EXPECT_EQ(ids.size(), 1u);
}

}  // namespace
}  // namespace dep
