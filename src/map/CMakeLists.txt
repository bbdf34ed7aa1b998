# Occupancy map, voxel classes, ESDF, OctoMap export.
dep_add_component(map SOURCES occupancy_map.cc esdf.cc octomap_export.cc reachable_census.cc)
target_link_libraries(dep_map PUBLIC dep_core dep_geometry PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(dep_map SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
