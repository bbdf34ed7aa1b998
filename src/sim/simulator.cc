#include "dep/sim/simulator.h"

#include <algorithm>
#include <cmath>

#include "dep/core/config_error.h"

namespace dep {
namespace {

const SimulatorParams& validated(const SimulatorParams& p) {
  p.validate();
  return p;
}

std::vector<Aabb> walkerBoxes(const std::vector<Walker>& walkers) {
  std::vector<Aabb> boxes;
  boxes.reserve(walkers.size());
  for (const Walker& w : walkers) boxes.push_back(w.box());
  return boxes;
}

}  // namespace

void SimulatorParams::validate(const std::string& prefix) const {
  requirePositive(physics_dt_s, prefix + ".physics_dt_s");
  requirePositive(clearance_search_m, prefix + ".clearance_search_m");
}

std::vector<Walker> Simulator::makeWalkers(const std::vector<WalkerSpec>& specs) {
  std::vector<Walker> walkers;
  walkers.reserve(specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    specs[i].validate("walkers[" + std::to_string(i) + "]");
    walkers.emplace_back(specs[i]);
  }
  return walkers;
}

Simulator::Simulator(const Scenario& scenario, std::uint64_t seed, const SimulatorParams& params)
    : scenario_(scenario),
      params_(validated(params)),
      scene_(std::make_unique<RayScene>(scenario_.world.static_mesh)),
      truth_(std::make_unique<GroundTruth>(*scene_, scenario_.robot, scenario_.bounds,
                                           scenario_.map_resolution_m)),
      vehicle_(scenario_.robot, scenario_.start),
      camera_(scenario_.sensor, Rng(seed).fork(kCameraNoiseStream)),
      walkers_(makeWalkers(scenario_.world.walkers)),
      in_walker_contact_(walkers_.size(), false) {
  next_frame_s_ = 1.0 / scenario_.sensor.rate_hz;
  scene_->setDynamicBoxes(walkerBoxes(walkers_));
}

Simulator::~Simulator() = default;

void Simulator::updateSafety() {
  const Vec3 p = vehicle_.pose().position_m;
  const double now = clock_.now_s();
  const bool static_contact = truth_->collidesStatic(p);
  if (static_contact && !in_static_contact_) {
    ++safety_.static_collisions;
    safety_.collision_events.push_back({now, false, p, -1});
  }
  in_static_contact_ = static_contact;
  const Aabb body = truth_->robotBox(p);
  for (std::size_t i = 0; i < walkers_.size(); ++i) {
    const bool contact = body.intersects(walkers_[i].box());
    if (contact && !in_walker_contact_[i]) {
      ++safety_.dynamic_collisions;
      safety_.collision_events.push_back({now, true, p, static_cast<int>(i)});
    }
    in_walker_contact_[i] = contact;
  }
  safety_.min_static_clearance_m = std::min(safety_.min_static_clearance_m,
                                            truth_->staticClearance(p, params_.clearance_search_m));
  safety_.min_walker_clearance_m =
      std::min(safety_.min_walker_clearance_m, truth_->walkerClearance(p, walkers_));
}

DepthImage Simulator::captureNow() {
  scene_->setDynamicBoxes(walkerBoxes(walkers_));
  ++frame_count_;
  return camera_.capture(*scene_, vehicle_.pose(), clock_.now_s());
}

std::optional<DepthImage> Simulator::tick() {
  const double dt = params_.physics_dt_s;
  vehicle_.step(dt);
  const Vec3 p = vehicle_.pose().position_m;
  for (Walker& w : walkers_) w.step(dt, p);
  clock_.advance(dt);
  updateSafety();
  // Tolerance for the accumulated rounding of the clock (dt summed many times).
  const double now = clock_.now_s();
  constexpr double kTimeTol_s = 1e-9;
  if (now + kTimeTol_s < next_frame_s_) return std::nullopt;
  const double rate = scenario_.sensor.rate_hz;
  frame_index_ =
      std::max(frame_index_ + 1, static_cast<std::int64_t>(std::floor((now + kTimeTol_s) * rate)));
  next_frame_s_ = static_cast<double>(frame_index_ + 1) / rate;
  return captureNow();
}

}  // namespace dep
