// A user's program built against an installed DEP: builds a map, integrates a frame of a
// primitive scene ray-cast with the simulator, and prints the version.
#include <cstdio>

#include "dep/core/version.h"
#include "dep/geometry/camera_model.h"
#include "dep/map/occupancy_map.h"
#include "dep/sim/ray_scene.h"
#include "dep/sim/triangle_mesh.h"

int main() {
  dep::TriangleMesh wall;
  wall.append(dep::makeBoxMesh(dep::Vec3(0.2, 6.0, 3.0)),
              dep::makeIsometry(dep::Vec3(2.5, 0.0, 1.5), dep::Vec3::Zero()));
  dep::RayScene scene(wall);
  dep::CameraModel camera{dep::CameraParams{}};
  dep::DepthImage frame(camera.width(), camera.height());
  frame.body_pose.position_m = dep::Vec3(0.0, 0.0, 1.5);
  scene.renderDepth(camera, frame.body_pose, &frame);
  dep::OccupancyMap map(dep::OccupancyMapParams{},
                        dep::Aabb(dep::Vec3(-5, -5, 0), dep::Vec3(5, 5, 3)));
  const dep::MapUpdate update = map.integrate(frame, camera);
  std::printf("dep %s: %lld voxels known, %lld occupied\n", dep::kVersion,
              static_cast<long long>(map.knownCount()),
              static_cast<long long>(map.occupiedCount()));
  return update.newly_known > 0 && map.occupiedCount() > 0 ? 0 : 1;
}
