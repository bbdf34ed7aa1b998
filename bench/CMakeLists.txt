# Google Benchmark micro-benchmarks; each owner keeps its targets in its own file.
foreach(part map planning sim session)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
endforeach()
# Parts still being written may not have their file yet.
foreach(part tracker optimizer explore planners)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake OPTIONAL)
endforeach()
