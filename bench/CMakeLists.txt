# Google Benchmark micro-benchmarks; each owner keeps its targets in its own file.
foreach(part map planning sim session)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
endforeach()
