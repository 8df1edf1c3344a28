# Examples: figure scripts live next to their data (examples/fig2a is Python
# only); examples/verification holds the verification studies, examples/analysis
# the in-situ analysis of a swimmer run.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/verification/CMakeLists.txt)
  add_subdirectory(verification)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/swimmer_analysis.cpp)
  add_subdirectory(analysis)
endif()
