#include "dep/planning/planner_registry.h"

#include <stdexcept>

#include "dep/core/config_error.h"

namespace dep {

void PlannerRegistry::add(const std::string& name, const std::string& description,
                          Factory factory) {
  if (entries_.count(name) != 0) throw std::logic_error("planner registered twice: " + name);
  entries_[name] = {description, std::move(factory)};
}

std::unique_ptr<ExplorationPlanner> PlannerRegistry::create(const std::string& name,
                                                            const ParamSet& params) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [n, e] : entries_) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("planner", "unknown planner \"" + name + "\" (known: " + known + ")");
  }
  return it->second.factory(params);
}

bool PlannerRegistry::has(const std::string& name) const { return entries_.count(name) != 0; }

std::vector<std::pair<std::string, std::string>> PlannerRegistry::list() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [n, e] : entries_) out.emplace_back(n, e.description);
  return out;
}

}  // namespace dep
