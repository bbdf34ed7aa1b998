#pragma once
// Reading and writing a planner's Params struct through one field list, so the two cannot drift
// apart (internal to the planners library).

#include <cstdio>
#include <functional>
#include <string>

#include "dep/core/config_error.h"
#include "dep/geometry/trajectory_time.h"
#include "dep/planning/obstacle_predictor.h"
#include "dep/planning/param_set.h"

namespace dep::detail {

/// Visits every field once with its dotted key (without the planner prefix).
struct ParamFields {
  std::function<void(const std::string&, double&)> real;
  std::function<void(const std::string&, int&)> integer;
  std::function<void(const std::string&, bool&)> flag;
};

/// The "motion.*" and "threat.*" fields every baseline has.
inline void visitMotionAndThreat(const ParamFields& f, MotionModelParams& motion,
                                 ThreatParams& threat) {
  f.real("motion.corner_tolerance_m", motion.corner_tolerance_m);
  f.real("threat.horizon_s", threat.horizon_s);
  f.real("threat.step_s", threat.step_s);
  f.real("threat.margin_m", threat.margin_m);
  f.real("threat.vertical_margin_m", threat.vertical_margin_m);
}

/// Throws ConfigError naming `field` unless lo <= v <= hi.
inline void requireIntInRange(int v, int lo, int hi, const std::string& field) {
  if (v < lo || v > hi) {
    throw ConfigError(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                 "], got " + std::to_string(v));
  }
}

/// Reads `params` over the defaults of P through `visit`, rejects unknown keys (naming them with
/// `prefix`) and validates.
template <typename P, typename Visit>
P readParams(const ParamSet& params, const std::string& prefix, Visit visit) {
  P p;
  ParamFields f;
  f.real = [&](const std::string& k, double& x) { params.get(k, &x); };
  f.integer = [&](const std::string& k, int& x) { params.get(k, &x); };
  f.flag = [&](const std::string& k, bool& x) { params.get(k, &x); };
  visit(p, f);
  params.requireAllUsed(prefix);
  p.validate(prefix);
  return p;
}

/// Every field of `p` as text.
template <typename P, typename Visit>
ParamSet writeParams(const P& p, Visit visit) {
  ParamSet out;
  P copy = p;
  ParamFields f;
  f.real = [&](const std::string& k, double& x) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.10g", x);
    out.set(k, buf);
  };
  f.integer = [&](const std::string& k, int& x) { out.set(k, std::to_string(x)); };
  f.flag = [&](const std::string& k, bool& x) { out.set(k, x ? "true" : "false"); };
  visit(copy, f);
  return out;
}

}  // namespace dep::detail
