#pragma once
/// @file Builds planners by name from a ParamSet; explicit registration, no static registrars.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dep/planning/exploration_planner.h"
#include "dep/planning/param_set.h"

namespace dep {

/// Name -> factory. A factory reads its parameters from the ParamSet it is given (the keys under
/// the planner's name) and throws ConfigError for bad or unknown ones.
class PlannerRegistry {
 public:
  using Factory = std::function<std::unique_ptr<ExplorationPlanner>(const ParamSet& params)>;

  /// Registers `factory` under `name`; throws std::logic_error for a duplicate name.
  void add(const std::string& name, const std::string& description, Factory factory);
  /// Builds planner `name`; throws ConfigError listing the known names for an unknown one.
  [[nodiscard]] std::unique_ptr<ExplorationPlanner> create(const std::string& name,
                                                           const ParamSet& params) const;
  [[nodiscard]] bool has(const std::string& name) const;
  /// (name, description) pairs in name order.
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> list() const;

 private:
  struct Entry {
    std::string description;
    Factory factory;
  };
  std::map<std::string, Entry> entries_;
};

}  // namespace dep
