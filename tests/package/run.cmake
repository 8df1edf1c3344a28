# Install tellin into a scratch prefix, then build a consumer with
# find_package(tellin) and another with add_subdirectory(tellin).
file(REMOVE_RECURSE ${WORK})
foreach(step
    "-S;${SOURCE};-B;${WORK}/tellin;-DTELLIN_BUILD_TESTS=OFF;-DTELLIN_BUILD_SCENARIOS=OFF;-DTELLIN_BUILD_EXAMPLES=OFF;-DTELLIN_INSTALL=ON;-DCMAKE_INSTALL_PREFIX=${WORK}/prefix"
    "--install;${WORK}/tellin"
    "-S;${SOURCE}/tests/package/find;-B;${WORK}/find;-DCMAKE_PREFIX_PATH=${WORK}/prefix"
    "--build;${WORK}/find"
    "-S;${SOURCE}/tests/package/subdir;-B;${WORK}/subdir;-DTELLIN_SOURCE=${SOURCE}"
    "--build;${WORK}/subdir")
  execute_process(COMMAND ${CMAKE_COMMAND} ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step '${step}' failed (${rc}):\n${out}\n${err}")
  endif()
endforeach()
foreach(exe find/consumer subdir/consumer)
  execute_process(COMMAND ${WORK}/${exe} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "steps=10")
    message(FATAL_ERROR "${exe} failed (${rc}): ${out}")
  endif()
endforeach()
