# test_map: occupancy map, integration (OctoMap oracle), voxel classes, ESDF (brute-force oracle),
# OctoMap export.
dep_add_test(test_map
  SOURCES test_occupancy_map.cc test_octomap_oracle.cc test_esdf.cc test_octomap_export.cc
    test_reachable_census.cc
  LIBS dep::map ${OCTOMAP_LIBRARIES})
target_include_directories(test_map SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
