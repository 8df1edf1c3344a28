# find_package(tellin COMPONENTS core) in a C++-only project: the engine
# alone, and the package config must not have looked for HDF5, CLI11 or toml++.
cmake_minimum_required(VERSION 3.20)
project(tellin_core_consumer CXX)
find_package(tellin QUIET COMPONENTS core nonsense)
if(tellin_FOUND)
  message(FATAL_ERROR "an unknown component was accepted")
endif()
find_package(tellin REQUIRED COMPONENTS core)
if(TARGET tellin::io OR TARGET tellin::app OR TARGET hdf5::hdf5 OR TARGET CLI11::CLI11
   OR DEFINED CACHE{TELLIN_HDF5_LIBRARY} OR DEFINED CACHE{HDF5_C_INCLUDE_DIR})
  message(FATAL_ERROR "COMPONENTS core looked for more than the engine needs")
endif()
add_executable(consumer_core ../consumer_core.cpp)
target_link_libraries(consumer_core PRIVATE tellin::core)
