#pragma once
/// @file Reads scenario files (docs/scenario-format.md) into a dep::Scenario.

#include <filesystem>
#include <string>

#include "dep/core/log.h"
#include "dep/sim/scenario.h"

namespace dep {

/// How to load a scenario. The io library hard-codes no paths: the caller says where the Gazebo
/// worlds are (the CLI and the tests pass dep::worldsDir(DEP_DEFAULT_WORLDS_DIR)).
struct ScenarioLoadOptions {
  /// Value of ${DEP_WORLDS_DIR}. If empty, $DEP_WORLDS_DIR from the environment is used; if that
  /// is unset too, a scenario that uses ${DEP_WORLDS_DIR} fails with a ConfigError.
  std::filesystem::path worlds_dir;
  /// Missing mesh files (and missing Gazebo models) are errors instead of warnings.
  bool strict = false;
  /// Receives every warning (also stored in Scenario::world.warnings). Default: dropped.
  LogSink log;
};

/// Loads a scenario file. Relative paths inside it resolve against its folder. Throws ConfigError
/// "<file>:<line>: <field.path>: <what was expected>" for any invalid, unknown or missing field,
/// a NaN/inf number, a start outside the bounds or inside geometry, an empty world, or a world or
/// mesh that cannot be read. Scenario::source is the path as given.
[[nodiscard]] Scenario loadScenarioFile(const std::filesystem::path& file,
                                        const ScenarioLoadOptions& options);

/// Loads scenario YAML from memory. `source_name` names it in messages (and becomes
/// Scenario::source); relative paths and ${SCENARIO_DIR} resolve against `base_dir`; an empty
/// `base_dir` (built-in scenarios) makes relative paths and ${SCENARIO_DIR} errors.
[[nodiscard]] Scenario loadScenarioText(const std::string& yaml, const std::string& source_name,
                                        const std::filesystem::path& base_dir,
                                        const ScenarioLoadOptions& options);

/// Loads a built-in scenario by name (e.g. "cafe"; Scenario::source = "builtin:cafe") or, if
/// `name_or_path` is not a built-in name (or contains a '/' or ends in .yaml/.yml), the file at
/// that path. Throws ConfigError listing the built-in names when neither exists.
[[nodiscard]] Scenario loadScenario(const std::string& name_or_path,
                                    const ScenarioLoadOptions& options);

}  // namespace dep
