dep_add_test(test_bench SOURCES test_bench.cc LIBS dep::bench dep::planners nlohmann_json::nlohmann_json)
