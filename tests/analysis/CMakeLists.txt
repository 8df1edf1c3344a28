# Analysis toolkit tests (include/tellin/analysis): one executable, every
# tests/analysis/test_*.cpp file (re-run cmake after adding one).
file(GLOB _analysis_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(_analysis_tests)
  tellin_test(test_analysis ${_analysis_tests})
  target_include_directories(test_analysis PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/scenarios)
endif()
