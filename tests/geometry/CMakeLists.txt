# test_geometry: DDA (brute-force oracle) and camera model.
dep_add_test(test_geometry SOURCES test_dda.cc test_camera_model.cc LIBS dep::geometry)
