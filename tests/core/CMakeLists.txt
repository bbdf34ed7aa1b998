dep_add_test(test_core SOURCES test_rng.cc test_aabb.cc test_types.cc LIBS dep::core)
