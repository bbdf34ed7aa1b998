# The Python tools under tools/: each test builds its own fixture runs in a temporary folder.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME tools_compare_runs
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_runs.py
                   ${PROJECT_SOURCE_DIR}/tools/compare_runs.py)
else()
  message(STATUS "python3 not found: tools_compare_runs is not built")
endif()
