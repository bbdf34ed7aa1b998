# test_sim_runtime: ray casting, camera, vehicle, walkers, ground truth, simulator.
dep_add_test(test_sim_runtime
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_runtime_ray_scene.cc
    ${CMAKE_CURRENT_LIST_DIR}/test_runtime_camera.cc
    ${CMAKE_CURRENT_LIST_DIR}/test_runtime_vehicle.cc
    ${CMAKE_CURRENT_LIST_DIR}/test_runtime_walker.cc
    ${CMAKE_CURRENT_LIST_DIR}/test_runtime_ground_truth.cc
    ${CMAKE_CURRENT_LIST_DIR}/test_runtime_simulator.cc
    ${CMAKE_CURRENT_LIST_DIR}/test_runtime_worlds.cc
  LIBS dep::sim)
