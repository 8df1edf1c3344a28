# Examples: one folder per paper figure (examples/figNN_<name>: its cases and
# plot in figure.py, a C++ driver where it needs the analysis headers, run by
# scripts/figures.sh); examples/verification holds the verification studies,
# examples/analysis the in-situ analysis of a swimmer run.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/verification/CMakeLists.txt)
  add_subdirectory(verification)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/swimmer_analysis.cpp)
  add_subdirectory(analysis)
endif()
# Figure drivers that need the analysis headers (scripts/figures.sh runs them).
foreach(fig fig03_flow fig06_dynamics)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${fig}/CMakeLists.txt)
    add_subdirectory(${fig})
  endif()
endforeach()
