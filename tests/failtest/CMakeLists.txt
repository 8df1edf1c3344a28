# Must-not-compile tests (Eigen's failtest habit): each case is built twice,
# without and with TELLIN_FAILTEST_ERROR. The first build must succeed, so
# that a typo cannot pass as a refusal; the second must fail with the
# static_assert's own sentence. The builds are targets outside `all`, run by
# ctest through `cmake --build`.
function(tellin_failtest name message)
  foreach(mode ok ko)
    set(target failtest_${name}_${mode})
    add_executable(${target} EXCLUDE_FROM_ALL ${name}.cpp)
    target_link_libraries(${target} PRIVATE tellin::core)
    if(mode STREQUAL "ko")
      target_compile_definitions(${target} PRIVATE TELLIN_FAILTEST_ERROR)
    endif()
    add_test(NAME ${target} COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${target} --config $<CONFIG>)
    if(mode STREQUAL "ko")
      # The compiler's diagnostic quotes the message; ctest then ignores the exit code.
      set_tests_properties(${target} PROPERTIES PASS_REGULAR_EXPRESSION "static assertion failed: ${message}")
    endif()
    set_tests_properties(${target} PROPERTIES LABELS failtest)
  endforeach()
endfunction()

tellin_failtest(contact_law "tellin::contact_model: the first argument is not a ContactLaw")
tellin_failtest(legacy_law "tellin::contact_model: the contact law's normal\\(\\) takes real arguments only")
tellin_failtest(legacy_friction "tellin::contact_model: a friction law's tangential\\(\\) works for real vectors only")
tellin_failtest(friction_history "tellin::contact_model: a friction law has no history_type")
tellin_failtest(scene_model "tellin::scene: the first argument must be a tellin::contact_model")
tellin_failtest(integrator "tellin::scene: the second argument is not an Integrator")
tellin_failtest(integrator_traits "tellin::scene: the second argument is not an Integrator")
tellin_failtest(body_list "tellin::scene: every body type must be a tellin::body::compound_body")
tellin_failtest(container "tellin::scene: the fourth argument is the container")
tellin_failtest(shape "tellin::body::part: the shape is not a Shape")
