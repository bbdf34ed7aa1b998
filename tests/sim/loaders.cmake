# test_sim_loaders: world, mesh and primitive loading.
dep_add_test(test_sim_loaders
  SOURCES test_loaders_primitives.cc test_loaders_mesh.cc test_loaders_gazebo.cc
  LIBS dep::sim dep::core)
