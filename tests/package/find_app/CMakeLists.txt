# find_package(tellin) with no components: all three, in a C++-only project;
# tellin::tellin (core + io) as the README documents it.
cmake_minimum_required(VERSION 3.20)
project(tellin_app_consumer CXX)
find_package(tellin REQUIRED)
add_executable(consumer_app ../consumer_app.cpp)
target_link_libraries(consumer_app PRIVATE tellin::app)
add_executable(consumer_tellin ../consumer_core.cpp)
target_link_libraries(consumer_tellin PRIVATE tellin::tellin)
