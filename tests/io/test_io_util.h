#pragma once
// Shared helpers of test_io.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "dep/core/config_error.h"
#include "dep/core/paths.h"
#include "dep/io/scenario_loader.h"

namespace dep::test {

/// tests/data of the source tree.
inline std::filesystem::path dataDir() {
  return std::filesystem::path(DEP_SOURCE_DIR) / "tests" / "data";
}

/// The shared Gazebo worlds ($DEP_WORLDS_DIR or the build's default).
inline std::filesystem::path sharedWorlds() { return worldsDir(DEP_DEFAULT_WORLDS_DIR); }

inline bool haveSharedWorlds() { return std::filesystem::is_directory(sharedWorlds() / "models"); }

/// Load options as the CLI builds them.
inline ScenarioLoadOptions loadOptions(bool strict = false) {
  ScenarioLoadOptions o;
  o.worlds_dir = sharedWorlds();
  o.strict = strict;
  return o;
}

/// The message of the ConfigError `f` throws ("(no ConfigError)" if it throws none).
inline std::string configErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace dep::test

/// Skips the current test when the shared Gazebo worlds are absent.
#define DEP_REQUIRE_SHARED_WORLDS()                                                     \
  if (!::dep::test::haveSharedWorlds()) {                                               \
    GTEST_SKIP() << "shared Gazebo worlds not found at " << ::dep::test::sharedWorlds() \
                 << " (set DEP_WORLDS_DIR)";                                            \
  }
