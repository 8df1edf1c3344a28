add_executable(tellin-swimmer scallop/swimmer.cpp)
target_link_libraries(tellin-swimmer PRIVATE tellin::app tellin_project_flags)
target_include_directories(tellin-swimmer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(TELLIN_MPI)
  target_link_libraries(tellin-swimmer PRIVATE tellin::mpi)  # mpirun -np K tellin-swimmer: the bed split in slabs
endif()
add_subdirectory(probe)
add_executable(tellin-bench bench/bench.cpp)
target_link_libraries(tellin-bench PRIVATE tellin::app tellin_project_flags)
if(TELLIN_MPI)
  target_link_libraries(tellin-bench PRIVATE tellin::mpi)  # mpirun -np K tellin-bench: the bed split in slabs
endif()
