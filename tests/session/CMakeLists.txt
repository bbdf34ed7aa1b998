# test_world_render: dep::Image (drawing, colour maps, font, PNG files read back through libpng)
# and renderWorldTopDown on analytic scenes.
dep_add_test(test_world_render SOURCES test_image.cc test_world_render.cc
  LIBS dep::session dep::io dep::sim PNG::PNG)
# test_builtin_scenario_data: the primitive-only scenarios/*.yaml have the paper's sizes, free
# starts, walkers that stay in free space, and every room reachable.
dep_add_test(test_builtin_scenario_data SOURCES test_builtin_scenario_data.cc
  LIBS dep::io dep::sim)
foreach(part explore roadmap params)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake OPTIONAL)
endforeach()
