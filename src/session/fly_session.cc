#include "dep/session/fly_session.h"

#include <cmath>
#include <numbers>

#include "dep/core/config_error.h"
#include "dep/session/coverage.h"

namespace dep {

void FlyOptions::validate() const {
  if (path.empty()) throw ConfigError("path", "expected at least one waypoint");
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string f = "path[" + std::to_string(i) + "]";
    for (int a = 0; a < 3; ++a) requireFinite(path[i].position_m[a], f + ".position");
    requireFinite(path[i].yaw_rad, f + ".yaw");
  }
  requirePositive(max_time_s, "max_time_s");
  requirePositive(sample_period_s, "sample_period_s");
  sim.validate("sim");
  map.validate("map");
  esdf.validate("esdf");
}

FlyResult runFly(const Scenario& scenario, const FlyOptions& options) {
  options.validate();
  FlyResult result;
  RunRecord& rec = result.record;
  rec.scenario = scenario.name;
  rec.mode = "fly";
  rec.seed = options.seed;

  Simulator sim(scenario, options.seed, options.sim);
  OccupancyMapParams map_params = options.map;
  map_params.resolution_m = scenario.map_resolution_m;
  result.map = std::make_unique<OccupancyMap>(map_params, scenario.bounds);
  result.esdf = std::make_unique<Esdf>(*result.map, options.esdf);
  OccupancyMap& map = *result.map;
  Esdf& esdf = *result.esdf;

  CoverageTracker coverage(sim.groundTruth().observableSet(scenario.start.position_m));
  rec.observable_voxels = coverage.size();
  rec.observable_area_m2 = observableArea_m2(coverage.observable());
  rec.t_min_s = lowerBoundTime_s(rec.observable_area_m2, sim.camera().model().range_m(),
                                 scenario.robot.max_speed_mps);

  Vehicle& vehicle = sim.vehicle();
  bool path_sent = false;
  if (options.start_scan) {
    vehicle.commandYawScan(2.0 * std::numbers::pi);
  } else {
    vehicle.setTrajectory(options.path);
    path_sent = true;
  }

  MapUpdate update;
  double next_sample_s = 0.0;
  double next_progress_s = 0.0;
  rec.status = "time_limit";
  while (sim.now_s() < options.max_time_s) {
    if (auto frame = sim.tick()) {
      map.integrate(*frame, sim.camera().model(), update);
      esdf.update(map, update);
      coverage.update(map, update);
      rec.coverage.push_back({sim.now_s(), coverage.coverage(), map.knownVolume_m3()});
      ++rec.frames;
    }
    const double t = sim.now_s();
    if (t + 1e-9 >= next_sample_s) {
      rec.trajectory.push_back({t, vehicle.pose(), vehicle.velocity_mps()});
      next_sample_s += options.sample_period_s;
    }
    if (options.progress && t + 1e-9 >= next_progress_s) {
      options.progress({t, coverage.coverage(), vehicle.currentWaypoint(), options.path.size(),
                        sim.safety().static_collisions, sim.safety().dynamic_collisions});
      next_progress_s += 1.0;
    }
    if (vehicle.idle()) {
      if (!path_sent) {
        vehicle.setTrajectory(options.path);
        path_sent = true;
      } else {
        rec.status = "complete";
        break;
      }
    }
  }
  rec.duration_s = sim.now_s();
  rec.trajectory.push_back({sim.now_s(), vehicle.pose(), vehicle.velocity_mps()});
  rec.path_length_m = vehicle.distanceTravelled_m();
  rec.safety = sim.safety();
  return result;
}

}  // namespace dep
