# Examples: figure scripts live next to their data (examples/fig2a is Python
# only); examples/verification holds the verification studies.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/verification/CMakeLists.txt)
  add_subdirectory(verification)
endif()
