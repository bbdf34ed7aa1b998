#include "dep/planning/exploration_planner.h"

namespace dep {

double Trajectory::length_m() const {
  double l = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    l += (waypoints[i].position_m - waypoints[i - 1].position_m).norm();
  }
  return l;
}

const char* toString(PlanningStatus status) {
  switch (status) {
    case PlanningStatus::kTrajectory:
      return "trajectory";
    case PlanningStatus::kComplete:
      return "complete";
    case PlanningStatus::kNoSafePath:
      return "no_safe_path";
    case PlanningStatus::kNoProgress:
      return "no_progress";
    case PlanningStatus::kTimeout:
      return "timeout";
    case PlanningStatus::kInvalidStart:
      return "invalid_start";
  }
  return "unknown";
}

TerminationCondition TerminationCondition::cpuBudget(double cpu_budget_s) {
  const double deadline = threadCpuTime_s() + cpu_budget_s;
  return TerminationCondition([deadline] { return threadCpuTime_s() >= deadline; });
}

}  // namespace dep
