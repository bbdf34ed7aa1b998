# test_trajectory_optimizer: DEP's ESDF-based refinement on analytic scenes (open-space zigzag,
# wall hugging, tight corridor) and seeded random halls, every constraint checked explicitly.
dep_add_test(test_trajectory_optimizer SOURCES test_trajectory_optimizer.cc
  LIBS dep::planning dep::map)
