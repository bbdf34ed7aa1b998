# test_sim_loaders: world, mesh and primitive loading.
