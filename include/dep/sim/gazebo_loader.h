#pragma once
/// @file Loads Gazebo-classic worlds (.world/.sdf) and meshes the way Gazebo classic did.

#include <filesystem>
#include <string>
#include <vector>

#include "dep/core/types.h"
#include "dep/sim/world.h"

namespace dep {

/// Options for loading a Gazebo world.
struct GazeboLoadOptions {
  std::vector<std::filesystem::path> model_paths;  ///< searched in order for model://NAME
  bool strict = false;  ///< missing meshes are errors (ConfigError) instead of warnings
  /// Names (or name prefixes ending in '*') of models treated as people: their geometry is dropped
  /// and replaced by a walker proxy. Models with an obstaclePathPlugin are always people.
  std::vector<std::string> person_models = {"person*", "actor*"};
};

/// A person model found in the world: name, pose, and the motion its plugin describes (if any).
struct GazeboPerson {
  std::string name;
  Vec3 position_m = Vec3::Zero();
  bool has_path = false;  ///< true if the world itself gives waypoints (obstaclePathPlugin)
  WalkerSpec walker;      ///< filled from the plugin when has_path; name and position otherwise
};

/// Result of loading a world file.
struct GazeboWorld {
  TriangleMesh static_mesh;  ///< visual geometry of every non-person model
  std::vector<GazeboPerson> people;
  std::vector<std::string> warnings;  ///< each names the world file and the problem
};

/// Loads `world_file` (SDF 1.4-1.7, Gazebo classic conventions: <include> of model:// URIs, nested
/// models, <state> pose overrides, visual geometry, COLLADA up-axis ignored, <unit meter> applied,
/// line/point primitives dropped). Throws ConfigError naming the file (and element) when the
/// world cannot be read; a missing mesh is a warning unless options.strict.
[[nodiscard]] GazeboWorld loadGazeboWorld(const std::filesystem::path& world_file,
                                          const GazeboLoadOptions& options);

/// Loads a mesh file (.dae/.stl/.obj/...) through assimp with Gazebo's conventions, in the mesh's
/// own frame and units (metres). Throws ConfigError naming the file if it cannot be read.
[[nodiscard]] TriangleMesh loadMeshFile(const std::filesystem::path& file);

}  // namespace dep
