#pragma once
/// @file Explicit registration of the planners that ship with DEP (no static registrars).

#include "dep/planning/planner_registry.h"

namespace dep {

/// Adds every built-in planner ("dep", and the baselines as they exist) to `registry`.
void registerBuiltinPlanners(PlannerRegistry& registry);

}  // namespace dep
