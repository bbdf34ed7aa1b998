# `dep bench` / `dep report`: the sweep's episode list, presets, shards, manifests, results.jsonl
# and report.md. Running episodes (child processes) is the command line's job.
dep_add_component(bench SOURCES bench.cc report.cc)
target_link_libraries(dep_bench PUBLIC dep_core dep_planning dep_session PRIVATE nlohmann_json::nlohmann_json)
