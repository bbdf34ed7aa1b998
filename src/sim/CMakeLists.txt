# Loaders (world files, meshes, primitives) and the runtime (ray casting, camera, vehicle, walkers,
# ground truth, simulator).
dep_add_component(sim SOURCES
  triangle_mesh.cc gazebo_loader.cc
  walker.cc ray_scene.cc depth_camera.cc vehicle.cc ground_truth.cc simulator.cc)
target_link_libraries(dep_sim PUBLIC dep_core dep_geometry PRIVATE embree assimp::assimp pugixml::pugixml Threads::Threads)
