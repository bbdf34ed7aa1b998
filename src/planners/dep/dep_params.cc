#include "dep/planners/dep/dep_params.h"

#include <cstdio>
#include <functional>
#include <vector>

#include "dep/core/config_error.h"

namespace dep {
namespace {

std::string text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

// Visits every field once with its key, so reading and writing cannot drift apart.
struct FieldVisitor {
  std::function<void(const std::string&, double&)> real;
  std::function<void(const std::string&, int&)> integer;
  std::function<void(const std::string&, bool&)> flag;
  std::function<void(const std::string&, Vec3&)> vec3;
  std::function<void(const std::string&, OptimizerAlgorithm&)> algorithm;
};

void visit(DepParams& p, const FieldVisitor& v) {
  v.real("d_min_m", p.d_min_m);
  v.real("d_max_m", p.d_max_m);
  v.integer("n_max", p.n_max);
  v.real("local_half_xy_m", p.local_half_xy_m);
  v.integer("max_invalid_draws", p.max_invalid_draws);
  v.flag("gap_fill", p.gap_fill);
  v.integer("gain.yaw_bins", p.gain.yaw_bins);
  v.real("gain.range_m", p.gain.range_m);
  v.real("gain.weight_normal", p.gain.weight_normal);
  v.real("gain.weight_frontier", p.gain.weight_frontier);
  v.real("gain.weight_surface", p.gain.weight_surface);
  v.real("update_radius_m", p.update_radius_m);
  v.real("zero_distance_m", p.zero_distance_m);
  v.real("zero_gain", p.zero_gain);
  v.real("lambda0", p.lambda0);
  v.real("lambda_replan", p.lambda_replan);
  v.real("min_goal_gain", p.min_goal_gain);
  v.real("tight_gain_factor", p.tight_gain_factor);
  v.integer("rescore_top", p.rescore_top);
  v.real("start_radius_m", p.start_radius_m);
  v.real("motion.corner_tolerance_m", p.motion.corner_tolerance_m);
  v.integer("termination_iterations", p.termination_iterations);
  v.real("low_yield_ratio", p.low_yield_ratio);
  v.real("low_yield_fraction", p.low_yield_fraction);
  v.real("low_yield_radius_m", p.low_yield_radius_m);
  v.real("complete_known_fraction", p.complete_known_fraction);
  v.real("slow_known_fraction", p.slow_known_fraction);
  v.flag("link_islands", p.link_islands);
  v.real("slow_growth", p.slow_growth);
  v.real("slow_window_s", p.slow_window_s);
  v.real("reveal_known_fraction", p.reveal_known_fraction);
  v.real("reveal_growth", p.reveal_growth);
  v.real("reveal_growth_max", p.reveal_growth_max);
  v.real("reveal_window_s", p.reveal_window_s);
  v.integer("census_close_voxels", p.census_close_voxels);
  v.integer("census_close_reach", p.census_close_reach);
  v.flag("census_close_feet", p.census_close_feet);
  v.flag("census_close_tops", p.census_close_tops);
  v.flag("census_hit_caps", p.census_hit_caps);
  v.flag("census_guard_columns", p.census_guard_columns);
  v.real("census_dark_fraction", p.census_dark_fraction);
  v.real("unseen_goal_factor", p.unseen_goal_factor);
  v.real("unseen_known_min", p.unseen_known_min);
  v.real("unseen_known_max", p.unseen_known_max);
  v.real("unseen_open_gap", p.unseen_open_gap);
  v.real("goal_vertical_extra_m", p.goal_vertical_extra_m);
  v.flag("refine", p.refine);
  v.real("optimizer.weight_time", p.optimizer.weight_time);
  v.real("optimizer.weight_distance", p.optimizer.weight_distance);
  v.vec3("optimizer.box_half_m", p.optimizer.box_half_m);
  v.integer("optimizer.max_evaluations", p.optimizer.max_evaluations);
  v.real("optimizer.min_segment_m", p.optimizer.min_segment_m);
  v.real("optimizer.distance_cap_m", p.optimizer.distance_cap_m);
  v.real("optimizer.min_step_m", p.optimizer.min_step_m);
  v.algorithm("optimizer.algorithm", p.optimizer.algorithm);
  v.real("threat.horizon_s", p.threat.horizon_s);
  v.real("threat.step_s", p.threat.step_s);
  v.real("threat.margin_m", p.threat.margin_m);
  v.real("threat.vertical_margin_m", p.threat.vertical_margin_m);
  v.real("evade_radius_m", p.evade_radius_m);
  v.real("explore_every_s", p.explore_every_s);
  v.integer("hold_cuts", p.hold_cuts);
  v.real("hold_window_s", p.hold_window_s);
  v.real("hold_s", p.hold_s);
  v.real("hold_radius_m", p.hold_radius_m);
  v.real("evade.safe_gap_m", p.evade.safe_gap_m);
  v.real("evade.vertical_gap_m", p.evade.vertical_gap_m);
  v.real("evade.speed_spread", p.evade.speed_spread);
  v.real("evade.top_speed_mps", p.evade.top_speed_mps);
  v.real("evade.look_range_m", p.evade.look_range_m);
  v.flag("people.enabled", p.people.enabled);
  v.real("people.height_m", p.people.height_m);
  v.real("people.clearance_m", p.people.clearance_m);
  v.real("people.layer_cost", p.people.layer_cost);
  v.real("people.trace_cost", p.people.trace_cost);
  v.real("people.trace_radius_m", p.people.trace_radius_m);
  v.real("people.trace_extend_m", p.people.trace_extend_m);
  v.flag("people.head_layer", p.people.head_layer);
}

}  // namespace

void PeopleParams::validate(const std::string& prefix) const {
  const std::string f = prefix.empty() ? "" : prefix + ".";
  requirePositive(height_m, f + "height_m");
  requireFinite(clearance_m, f + "clearance_m");
  if (clearance_m < 0.0) throw ConfigError(f + "clearance_m", "must be >= 0");
  requireFinite(layer_cost, f + "layer_cost");
  if (layer_cost < 1.0)
    throw ConfigError(f + "layer_cost", "must be >= 1 (a cost per metre), got " + text(layer_cost));
  requireFinite(trace_cost, f + "trace_cost");
  if (trace_cost < layer_cost)
    throw ConfigError(f + "trace_cost",
                      "must be >= layer_cost (" + text(layer_cost) + "), got " + text(trace_cost));
  requireFinite(trace_radius_m, f + "trace_radius_m");
  if (trace_radius_m < 0.0) throw ConfigError(f + "trace_radius_m", "must be >= 0");
  requireFinite(trace_extend_m, f + "trace_extend_m");
  if (trace_extend_m < 0.0) throw ConfigError(f + "trace_extend_m", "must be >= 0");
}

DepParams DepParams::paper() {
  DepParams p;
  p.lambda0 = 0.5;
  return p;
}

void DepParams::validate(const std::string& prefix) const {
  const std::string f = prefix.empty() ? "" : prefix + ".";
  requirePositive(d_min_m, f + "d_min_m");
  requirePositive(d_max_m, f + "d_max_m");
  if (d_max_m < d_min_m)
    throw ConfigError(f + "d_max_m",
                      "must be >= d_min_m (" + text(d_min_m) + "), got " + text(d_max_m));
  if (n_max < 1) throw ConfigError(f + "n_max", "must be >= 1, got " + std::to_string(n_max));
  requirePositive(local_half_xy_m, f + "local_half_xy_m");
  if (max_invalid_draws < 1)
    throw ConfigError(f + "max_invalid_draws",
                      "must be >= 1, got " + std::to_string(max_invalid_draws));
  gain.validate(f + "gain");
  requireFinite(update_radius_m, f + "update_radius_m");
  if (update_radius_m < 0.0) throw ConfigError(f + "update_radius_m", "must be >= 0");
  requireFinite(zero_distance_m, f + "zero_distance_m");
  if (zero_distance_m < 0.0 || zero_distance_m > update_radius_m)
    throw ConfigError(f + "zero_distance_m",
                      "must be in [0, update_radius_m], got " + text(zero_distance_m));
  requireFinite(zero_gain, f + "zero_gain");
  if (zero_gain < 0.0) throw ConfigError(f + "zero_gain", "must be >= 0");
  for (const auto& [name, value] :
       {std::pair{"lambda0", lambda0}, {"lambda_replan", lambda_replan}}) {
    requireFinite(value, f + name);
    if (!(value > 0.0 && value < 1.0))
      throw ConfigError(f + name, "must be in (0, 1) (paper Eq. 2), got " + text(value));
  }
  requireFinite(min_goal_gain, f + "min_goal_gain");
  if (min_goal_gain <= 0.0) throw ConfigError(f + "min_goal_gain", "must be > 0");
  requireFinite(tight_gain_factor, f + "tight_gain_factor");
  if (tight_gain_factor != 0.0 && tight_gain_factor < 1.0)
    throw ConfigError(f + "tight_gain_factor",
                      "must be 0 (off) or >= 1, got " + text(tight_gain_factor));
  if (rescore_top < 0) throw ConfigError(f + "rescore_top", "must be >= 0");
  if (hold_cuts < 0) throw ConfigError(f + "hold_cuts", "must be >= 0 (0 = off)");
  requirePositive(hold_window_s, f + "hold_window_s");
  requirePositive(hold_s, f + "hold_s");
  requirePositive(hold_radius_m, f + "hold_radius_m");
  requirePositive(start_radius_m, f + "start_radius_m");
  motion.validate(f + "motion");
  if (termination_iterations < 1)
    throw ConfigError(f + "termination_iterations",
                      "must be >= 1, got " + std::to_string(termination_iterations));
  for (const auto& [name, value] : {std::pair{"low_yield_ratio", low_yield_ratio},
                                    {"low_yield_fraction", low_yield_fraction},
                                    {"low_yield_radius_m", low_yield_radius_m},
                                    {"goal_vertical_extra_m", goal_vertical_extra_m},
                                    {"explore_every_s", explore_every_s}}) {
    requireFinite(value, f + name);
    if (value < 0.0) throw ConfigError(f + name, "must be >= 0, got " + text(value));
  }
  requireFinite(complete_known_fraction, f + "complete_known_fraction");
  if (!(complete_known_fraction >= 0.0 && complete_known_fraction <= 1.0))
    throw ConfigError(f + "complete_known_fraction",
                      "must be in [0, 1], got " + text(complete_known_fraction));
  requireInRange(slow_known_fraction, 0.0, 1.0, f + "slow_known_fraction");
  requireInRange(slow_growth, 0.0, 1.0, f + "slow_growth");
  requirePositive(slow_window_s, f + "slow_window_s");
  requireInRange(reveal_known_fraction, 0.0, 1.0, f + "reveal_known_fraction");
  requireInRange(reveal_growth, 0.0, 1.0, f + "reveal_growth");
  requireInRange(reveal_growth_max, reveal_growth, 1.0, f + "reveal_growth_max");
  requirePositive(reveal_window_s, f + "reveal_window_s");
  requireFinite(census_dark_fraction, f + "census_dark_fraction");
  if (!(census_dark_fraction >= 0.0 && census_dark_fraction <= 1.0))
    throw ConfigError(f + "census_dark_fraction",
                      "must be in [0, 1], got " + text(census_dark_fraction));
  requirePositive(unseen_goal_factor, f + "unseen_goal_factor");
  requireInRange(unseen_goal_factor, 0.0, 1.0, f + "unseen_goal_factor");
  requireInRange(unseen_known_min, 0.0, 1.0, f + "unseen_known_min");
  requireInRange(unseen_known_max, 0.0, 1.0, f + "unseen_known_max");
  requireInRange(unseen_open_gap, 0.0, 1.0, f + "unseen_open_gap");
  if (census_close_voxels < 0 || census_close_voxels > 10)
    throw ConfigError(f + "census_close_voxels",
                      "must be in [0, 10], got " + std::to_string(census_close_voxels));
  if (census_close_reach < 0 || census_close_reach > 10)
    throw ConfigError(f + "census_close_reach",
                      "must be in [0, 10], got " + std::to_string(census_close_reach));
  optimizer.validate(f + "optimizer");
  threat.validate(f + "threat");
  requirePositive(evade_radius_m, f + "evade_radius_m");
  evade.validate(f + "evade");
  people.validate(f + "people");
}

void EvadeParams::validate(const std::string& prefix) const {
  requireInRange(safe_gap_m, 0.0, 10.0, prefix + ".safe_gap_m");
  // > 0: it scales the vertical depth (DepPlanner::escapeScore).
  requirePositive(vertical_gap_m, prefix + ".vertical_gap_m");
  requireInRange(vertical_gap_m, 0.0, 10.0, prefix + ".vertical_gap_m");
  requireInRange(speed_spread, 0.0, 1.0, prefix + ".speed_spread");
  requireInRange(top_speed_mps, 0.0, 10.0, prefix + ".top_speed_mps");
  requireInRange(look_range_m, 0.0, 100.0, prefix + ".look_range_m");
}

DepParams DepParams::fromParams(const ParamSet& params) {
  DepParams p;
  FieldVisitor v;
  v.real = [&](const std::string& k, double& x) { params.get(k, &x); };
  v.integer = [&](const std::string& k, int& x) { params.get(k, &x); };
  v.flag = [&](const std::string& k, bool& x) { params.get(k, &x); };
  v.vec3 = [&](const std::string& k, Vec3& x) {
    if (!params.has(k)) return;
    std::vector<double> list;
    params.get(k, &list);
    if (list.size() != 3)
      throw ConfigError("dep." + k, "expected a list of 3 numbers [x, y, z], got " +
                                        std::to_string(list.size()) + " values");
    x = Vec3(list[0], list[1], list[2]);
  };
  v.algorithm = [&](const std::string& k, OptimizerAlgorithm& x) {
    if (!params.has(k)) return;
    std::string name;
    params.get(k, &name);
    const auto a = optimizerAlgorithmFromString(name);
    if (!a)
      throw ConfigError(
          "dep." + k,
          "expected pattern_search, direct_l, bobyqa, subplex or cobyla, got '" + name + "'");
    x = *a;
  };
  visit(p, v);
  params.requireAllUsed("dep");
  p.validate("dep");
  return p;
}

ParamSet DepParams::toParams() const {
  ParamSet out;
  DepParams copy = *this;
  FieldVisitor v;
  v.real = [&](const std::string& k, double& x) { out.set(k, text(x)); };
  v.integer = [&](const std::string& k, int& x) { out.set(k, std::to_string(x)); };
  v.flag = [&](const std::string& k, bool& x) { out.set(k, x ? "true" : "false"); };
  v.vec3 = [&](const std::string& k, Vec3& x) {
    std::string list = "[";
    list += text(x.x());
    list += ", ";
    list += text(x.y());
    list += ", ";
    list += text(x.z());
    list += "]";
    out.set(k, list);
  };
  v.algorithm = [&](const std::string& k, OptimizerAlgorithm& x) {
    out.set(k, std::string(toString(x)));
  };
  visit(copy, v);
  return out;
}

}  // namespace dep
