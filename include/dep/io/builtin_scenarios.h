#pragma once
/// @file The scenario files of scenarios/, embedded into the library at build time.

#include <optional>
#include <string>
#include <vector>

namespace dep {

/// One built-in scenario.
struct BuiltinScenarioInfo {
  std::string name;         ///< file stem of scenarios/<name>.yaml; the name loadScenario() takes
  std::string description;  ///< its `description` field ("" if it has none)
  /// "builtin": only primitives, loads anywhere. "gazebo": uses ${DEP_WORLDS_DIR} (the shared
  /// Gazebo worlds must be present).
  std::string group;
};

/// Every embedded scenario, "builtin" group first, each group sorted by name. Cheap enough to
/// call per command (parses only the descriptions).
[[nodiscard]] std::vector<BuiltinScenarioInfo> builtinScenarios();

/// The YAML text of built-in scenario `name`, or nothing if there is none.
[[nodiscard]] std::optional<std::string> builtinScenarioText(const std::string& name);

}  // namespace dep
