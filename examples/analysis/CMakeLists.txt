# In-situ analysis of a scallop run (docs/analysis/README.md gives the command).
add_executable(swimmer_analysis swimmer_analysis.cpp)
target_link_libraries(swimmer_analysis PRIVATE tellin::app tellin_project_flags)
target_include_directories(swimmer_analysis PRIVATE ${PROJECT_SOURCE_DIR}/scenarios)
