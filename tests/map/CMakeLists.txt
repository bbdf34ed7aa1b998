# test_map
