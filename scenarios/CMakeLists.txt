add_executable(tellin-swimmer scallop/swimmer.cpp)
target_link_libraries(tellin-swimmer PRIVATE tellin::app tellin_project_flags)
target_include_directories(tellin-swimmer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
