# The Python tools under tools/: each test builds its own fixture runs in a temporary folder.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME tools_compare_runs
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_runs.py
                   ${PROJECT_SOURCE_DIR}/tools/compare_runs.py)
  add_test(NAME tools_check_explore_targets
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_check_explore_targets.py
                   ${PROJECT_SOURCE_DIR}/tools/check_explore_targets.py)
  add_test(NAME tools_contact_causes
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_contact_causes.py
                   ${PROJECT_SOURCE_DIR}/tools/contact_causes.py)
  add_test(NAME tools_replay_stop_rule
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_replay_stop_rule.py
                   ${PROJECT_SOURCE_DIR}/tools/replay_stop_rule.py)
else()
  message(STATUS "python3 not found: the tools tests are not built")
endif()
