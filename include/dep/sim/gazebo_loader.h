#pragma once
/// @file Loads Gazebo-classic worlds (.world/.sdf) and meshes the way Gazebo classic did.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/types.h"
#include "dep/sim/world.h"

namespace dep {

/// Options for loading a Gazebo world.
struct GazeboLoadOptions {
  /// Folders searched in order for model://NAME (first folder holding NAME/ wins). Folders that
  /// do not exist are skipped.
  std::vector<std::filesystem::path> model_paths;
  bool strict = false;  ///< missing meshes and models are errors (ConfigError) instead of warnings
  /// Names (or name prefixes ending in '*') of models treated as people: their geometry is dropped
  /// and replaced by a walker proxy. Models with an obstaclePathPlugin are always people.
  std::vector<std::string> person_models = {"person*", "actor*"};
  /// Names (or prefixes ending in '*') of top-level models skipped entirely: the UAV itself, which
  /// the drone_gazebo worlds carry inline as model 'drone' at the start pose (its mesh would
  /// otherwise enclose the start).
  std::vector<std::string> excluded_models = {"drone"};
};

/// A person model found in the world: name, pose, and the motion its plugin describes (if any).
struct GazeboPerson {
  std::string name;
  Vec3 position_m = Vec3::Zero();  ///< world position of the model origin (base of the body)
  bool has_path = false;  ///< true if the world itself gives waypoints (obstaclePathPlugin)
  /// Filled from the plugin when has_path. Otherwise name, size and a single waypoint at
  /// position_m (the person stands there). size_m is parsed from a name ending in _X_Y_Z
  /// (uav_simulator's convention, e.g. person1_0.5_0.5_1.8), else the 0.5x0.5x1.8 m default.
  WalkerSpec walker;
};

/// Where one (possibly nested) model's own visual triangles ended up in GazeboWorld::static_mesh.
struct GazeboModelInfo {
  std::string name;  ///< scoped name: "outer::inner" for nested models
  std::size_t first_triangle = 0;
  std::size_t triangle_count = 0;
  Aabb bounds;                   ///< world-frame box of those triangles (empty if none)
  bool pose_from_state = false;  ///< the <state> of the world gave this model's pose
};

/// Result of loading a world file.
struct GazeboWorld {
  TriangleMesh static_mesh;  ///< visual geometry of every non-person, non-excluded model
  std::vector<GazeboPerson> people;
  std::vector<GazeboModelInfo> models;  ///< in load order; triangle ranges are contiguous
  std::vector<std::string> warnings;    ///< each names the world file and the problem

  /// Bounds of the static triangles of every model whose name is not in `model_names` (e.g.
  /// {"ground_plane"}: the 100x100 m Gazebo ground plane dwarfs every world's real extent).
  [[nodiscard]] Aabb boundsExcluding(const std::vector<std::string>& model_names) const;
};

/// Loads `world_file` (SDF 1.4-1.7, Gazebo classic conventions: <include> of model:// URIs, nested
/// models, <state> pose overrides, visual geometry, COLLADA up-axis ignored, <unit meter> applied,
/// line/point primitives dropped). Throws ConfigError naming the file (and element) when the
/// world cannot be read; a missing mesh is a warning unless options.strict.
///
/// Details: T_world_visual = model (state pose wins over <pose>) * link * visual * scale; an
/// <include>'s <pose>/<name> replace the included model's; model://NAME resolves through
/// options.model_paths, the model's model.config picking the highest <sdf version> <= 1.7;
/// collision geometry is ignored; people (see GazeboLoadOptions::person_models, models with an
/// obstaclePathPlugin, and <actor> elements) lose their geometry and become GazeboPerson entries.
[[nodiscard]] GazeboWorld loadGazeboWorld(const std::filesystem::path& world_file,
                                          const GazeboLoadOptions& options);

/// Loads a mesh file (.dae/.stl/.obj/...) through assimp with Gazebo's conventions, in the mesh's
/// own frame and units (metres): COLLADA <up_axis> ignored, <unit meter> applied, line and point
/// primitives dropped, polygons triangulated, node transforms baked into the vertices. Throws
/// ConfigError naming the file if it does not exist or cannot be parsed.
[[nodiscard]] TriangleMesh loadMeshFile(const std::filesystem::path& file);

}  // namespace dep
