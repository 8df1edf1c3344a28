# Verification studies (docs/verification/*.md give the command that
# regenerates each report). They use scenarios/probe/collision.hpp, the same
# collision set-up as tellin-probe and tests/verification.
foreach(study work_precision oblique)
  add_executable(verification_${study} ${study}.cpp)
  set_target_properties(verification_${study} PROPERTIES OUTPUT_NAME ${study})
  target_link_libraries(verification_${study} PRIVATE tellin::app tellin_project_flags)
  target_include_directories(verification_${study} PRIVATE ${PROJECT_SOURCE_DIR}/scenarios
                                                            ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
