# Install tellin into a scratch prefix, then build C++-only consumers with
# find_package(tellin COMPONENTS core | io | <all>) and with add_subdirectory,
# and run each.
file(REMOVE_RECURSE ${WORK})
set(no_frontend -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON -DCMAKE_DISABLE_FIND_PACKAGE_tomlplusplus=ON)
foreach(step
    "-S;${SOURCE};-B;${WORK}/tellin;-DTELLIN_BUILD_TESTS=OFF;-DTELLIN_BUILD_SCENARIOS=OFF;-DTELLIN_BUILD_EXAMPLES=OFF;-DTELLIN_INSTALL=ON;-DCMAKE_INSTALL_PREFIX=${WORK}/prefix"
    "--install;${WORK}/tellin"
    "-S;${SOURCE}/tests/package/find_core;-B;${WORK}/find_core;-DCMAKE_PREFIX_PATH=${WORK}/prefix;-DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON;${no_frontend}"
    "-S;${SOURCE}/tests/package/find_io;-B;${WORK}/find_io;-DCMAKE_PREFIX_PATH=${WORK}/prefix;${no_frontend}"
    "-S;${SOURCE}/tests/package/find_app;-B;${WORK}/find_app;-DCMAKE_PREFIX_PATH=${WORK}/prefix"
    "-S;${SOURCE}/tests/package/subdir;-B;${WORK}/subdir;-DTELLIN_SOURCE=${SOURCE}"
    "--build;${WORK}/find_core;-j2"
    "--build;${WORK}/find_io;-j2"
    "--build;${WORK}/find_app;-j2"
    "--build;${WORK}/subdir;-j2")
  execute_process(COMMAND ${CMAKE_COMMAND} ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step '${step}' failed (${rc}):\n${out}\n${err}")
  endif()
endforeach()
foreach(run
    "find_core/consumer_core;steps=10"
    "find_io/consumer_io;steps=10 particles=1"
    "find_app/consumer_app;steps=7 mu=0.25"
    "find_app/consumer_tellin;steps=10"
    "subdir/consumer_core;steps=10"
    "subdir/consumer_io;steps=10 particles=1"
    "subdir/consumer_app;steps=7 mu=0.25")
  list(GET run 0 exe)
  list(GET run 1 expected)
  set(args)
  if(exe MATCHES "consumer_io$")
    set(args ${WORK}/${exe}.h5)
  elseif(exe MATCHES "consumer_app$")
    set(args --contact.mu 0.25 --steps 7)
  endif()
  execute_process(COMMAND ${WORK}/${exe} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "${expected}")
    message(FATAL_ERROR "${exe} ${args}: expected '${expected}', got (${rc}): ${out}${err}")
  endif()
endforeach()
# A value out of range is refused by the consumer's front end too.
execute_process(COMMAND ${WORK}/find_app/consumer_app --contact.mu 20 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "consumer_app accepted contact.mu = 20 (range [0, 10]): ${out}")
endif()
