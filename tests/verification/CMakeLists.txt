# Verification tests (docs/verification/). Each runs in about a second.
# tellin_test() comes from tests/CMakeLists.txt; the probe's collision
# set-up lives in scenarios/probe, the oblique-impact theory in
# examples/verification.

tellin_test(test_oblique test_oblique.cpp)
target_include_directories(test_oblique PRIVATE ${PROJECT_SOURCE_DIR}/scenarios
                                                ${PROJECT_SOURCE_DIR}/examples/verification)

# test_probe runs the tellin-probe executable (JSON output, exit codes), so
# it needs the scenarios.
if(TELLIN_BUILD_SCENARIOS)
  tellin_test(test_probe test_probe.cpp)
  target_include_directories(test_probe PRIVATE ${PROJECT_SOURCE_DIR}/scenarios)
  target_compile_definitions(test_probe PRIVATE TELLIN_PROBE_EXE="$<TARGET_FILE:tellin-probe>")
  add_dependencies(test_probe tellin-probe)
endif()
