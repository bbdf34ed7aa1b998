# dep_add_component(NAME SOURCES ... ) creates the library dep_NAME (exported as dep::NAME) with the
# project's warning flags, include root and optional sanitizers.
function(dep_apply_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wconversion -Wno-sign-conversion $<$<BOOL:${DEP_WERROR}>:-Werror>)
  if(DEP_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

function(dep_add_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_library(dep_${name} ${ARG_SOURCES})
  add_library(dep::${name} ALIAS dep_${name})
  set_target_properties(dep_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME dep_${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(dep_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(dep_${name} PUBLIC cxx_std_20)
  dep_apply_flags(dep_${name})
  install(TARGETS dep_${name} EXPORT depTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# dep_add_test(NAME SOURCES ... LIBS ... [LABELS ...]) builds one GoogleTest executable and registers
# its tests with CTest.
function(dep_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEP_DEFAULT_WORLDS_DIR="${DEP_DEFAULT_WORLDS_DIR}")
  dep_apply_flags(${name})
  if(NOT ARG_LABELS)
    set(ARG_LABELS fast)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()
