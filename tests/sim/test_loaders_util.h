#pragma once
// Shared helpers of the loader tests (test_sim_loaders).

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "dep/core/aabb.h"
#include "dep/core/config_error.h"
#include "dep/core/paths.h"

namespace dep::test {

/// tests/data of the source tree.
inline std::filesystem::path dataDir() {
  return std::filesystem::path(DEP_SOURCE_DIR) / "tests" / "data";
}

/// The shared Gazebo worlds ($DEP_WORLDS_DIR or the build's default).
inline std::filesystem::path sharedWorlds() { return worldsDir(DEP_DEFAULT_WORLDS_DIR); }

/// The message of the ConfigError `f` throws ("(no ConfigError)" if it throws none).
inline std::string configErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

inline void expectBox(const Aabb& box, const Vec3& lo, const Vec3& hi, double tol) {
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(box.min[a], lo[a], tol) << "min axis " << a;
    EXPECT_NEAR(box.max[a], hi[a], tol) << "max axis " << a;
  }
}

}  // namespace dep::test

/// Skips the current test when the shared Gazebo worlds are absent.
#define DEP_REQUIRE_SHARED_WORLDS()                                                     \
  if (!std::filesystem::is_directory(::dep::test::sharedWorlds() / "models")) {         \
    GTEST_SKIP() << "shared Gazebo worlds not found at " << ::dep::test::sharedWorlds() \
                 << " (set DEP_WORLDS_DIR)";                                            \
  }
