# The user's guide's worked example (docs/guide/README.md): a column collapse.
add_executable(column_collapse column_collapse.cpp)
target_link_libraries(column_collapse PRIVATE tellin::app tellin_project_flags)
if(TELLIN_BUILD_TESTS)
  add_test(NAME column_collapse_small COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check.sh $<TARGET_FILE:column_collapse>)
  set_tests_properties(column_collapse_small PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
endif()
