include(${CMAKE_CURRENT_SOURCE_DIR}/loaders.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/runtime.cmake)
