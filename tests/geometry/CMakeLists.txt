# test_geometry
