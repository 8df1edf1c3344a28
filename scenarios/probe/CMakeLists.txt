# tellin-probe: one collision with any law / friction / integrator (probe.cpp).
# probe/collision.hpp is shared with examples/verification and tests/verification.
add_executable(tellin-probe probe.cpp)
target_link_libraries(tellin-probe PRIVATE tellin::app tellin_project_flags)
target_include_directories(tellin-probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
