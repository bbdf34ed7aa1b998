#include "dep/planners/builtin_planners.h"

#include <memory>

#include "dep/planners/aep/aep_planner.h"
#include "dep/planners/dep/dep_planner.h"
#include "dep/planners/frontier/frontier_planner.h"
#include "dep/planners/oracle/oracle_planner.h"
#include "dep/planners/rhnbv/rhnbv_planner.h"

namespace dep {

void registerBuiltinPlanners(PlannerRegistry& registry) {
  registry.add("aep",
               "Autonomous Exploration Planner (Selin et al., RA-L 2019): RRT with best-yaw gain, "
               "GP-predicted cached gains, frontier stage to cached high-gain nodes",
               [](const ParamSet& params) -> std::unique_ptr<ExplorationPlanner> {
                 return std::make_unique<AepPlanner>(AepParams::fromParams(params));
               });
  registry.add("dep",
               "Dynamic Exploration Planner (Xu, Deng & Shimada, RA-L 2021): incremental PRM, "
               "weighted per-yaw gain, gain-rate selection, ESDF refinement, roadmap replanning",
               [](const ParamSet& params) -> std::unique_ptr<ExplorationPlanner> {
                 return std::make_unique<DepPlanner>(DepParams::fromParams(params));
               });
  registry.add("frontier",
               "Frontier exploration (Yamauchi, CIRA 1997) in 3D: nearest reachable frontier "
               "cluster by path length, look around, repeat",
               [](const ParamSet& params) -> std::unique_ptr<ExplorationPlanner> {
                 return std::make_unique<FrontierPlanner>(FrontierParams::fromParams(params));
               });
  registry.add("oracle",
               "Known-map reference bound (not a peer; reads the ground truth): greedy viewpoint "
               "cover of the observable set, nearest-neighbour + 2-opt/Or-opt tour, flown",
               [](const ParamSet& params) -> std::unique_ptr<ExplorationPlanner> {
                 return std::make_unique<OraclePlanner>(OracleParams::fromParams(params));
               });
  registry.add("rhnbv",
               "Receding Horizon Next-Best-View (Bircher et al., ICRA 2016): random tree, "
               "discounted unknown-volume gain, first edge of the best branch",
               [](const ParamSet& params) -> std::unique_ptr<ExplorationPlanner> {
                 return std::make_unique<RhNbvPlanner>(RhNbvParams::fromParams(params));
               });
}

}  // namespace dep
