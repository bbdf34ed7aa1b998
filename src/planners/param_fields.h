#pragma once
// Reading and writing a planner's Params struct through one field list, so the two cannot drift
// apart (internal to the planners library).

#include <cstdio>
#include <functional>
#include <string>

#include "dep/planning/param_set.h"

namespace dep::detail {

/// Visits every field once with its dotted key (without the planner prefix).
struct ParamFields {
  std::function<void(const std::string&, double&)> real;
  std::function<void(const std::string&, int&)> integer;
  std::function<void(const std::string&, bool&)> flag;
};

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
