#pragma once
/// @file The ground-truth world: static geometry and walkers. Only the simulator (and the Oracle,
/// which declares it) may read it.

#include <string>
#include <vector>

#include "dep/sim/triangle_mesh.h"
#include "dep/sim/walker.h"

namespace dep {

/// Static triangles in the world frame plus the walkers' specs.
struct World {
  TriangleMesh static_mesh;
  std::vector<WalkerSpec> walkers;
  std::vector<std::string>
      warnings;  ///< non-fatal load problems (e.g. a missing mesh), each naming the file
};

}  // namespace dep
