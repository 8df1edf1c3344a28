# find_package(tellin COMPONENTS io) in a C++-only project (FindHDF5 alone
# would need the C language); CLI11 and toml++ not looked for.
cmake_minimum_required(VERSION 3.20)
project(tellin_io_consumer CXX)
find_package(tellin REQUIRED COMPONENTS io)
if(TARGET tellin::app OR TARGET CLI11::CLI11)
  message(FATAL_ERROR "COMPONENTS io looked for the front end")
endif()
add_executable(consumer_io ../consumer_io.cpp)
target_link_libraries(consumer_io PRIVATE tellin::io)
