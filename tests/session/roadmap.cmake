# test_roadmap_render: roadmap.png on maps built voxel by voxel (colours, nodes, edges, paths at
# the pixels the layout gives), and the built-in cafe flown along its tour.
dep_add_test(test_roadmap_render SOURCES test_roadmap_render.cc
  LIBS dep::session dep::io dep::planning dep::map)
