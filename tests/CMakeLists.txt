find_package(doctest REQUIRED)

# One doctest main shared by all test executables (compile time is a budget).
add_library(tellin_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(tellin_doctest_main PUBLIC doctest::doctest)

function(tellin_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:tellin_doctest_main>)
  target_link_libraries(${name} PRIVATE tellin::app tellin_project_flags doctest::doctest)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
endfunction()

# Unit tests mirror include/ (and plugins/): tests/unit/<folder>/test_<header>.cpp,
# one executable per folder, named test_<folder> (re-run cmake after adding a file).
file(GLOB _unit_folders LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/unit ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(folder IN LISTS _unit_folders)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${folder}/test_*.cpp)
  if(_sources)
    tellin_test(test_${folder} ${_sources})
  endif()
endforeach()
# the analysis tests run on the scallop scenes' geometry
target_include_directories(test_analysis PRIVATE ${PROJECT_SOURCE_DIR}/scenarios)
tellin_test(test_impact physics/test_impact.cpp)
tellin_test(test_dynamics physics/test_dynamics.cpp physics/test_stability.cpp)
# The lanes test (bit-identical contact arithmetic for every SIMD width) built
# for each x86-64 level, whatever TELLIN_ARCH is, so that SSE, AVX2 and AVX-512
# kernels are compiled on every machine; each runs where the CPU has its
# instructions and is reported as skipped elsewhere (run_if_cpu.sh).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  foreach(level v2 v3 v4)
    add_executable(test_lanes_x86-64-${level} unit/contact/test_lanes.cpp doctest_main.cpp)
    target_link_libraries(test_lanes_x86-64-${level} PRIVATE tellin::core doctest::doctest)
    target_compile_options(test_lanes_x86-64-${level} PRIVATE -march=x86-64-${level} -O2 -Wall -Wextra)
    add_test(NAME test_lanes_x86-64-${level}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/unit/contact/run_if_cpu.sh ${level} $<TARGET_FILE:test_lanes_x86-64-${level}>)
    set_tests_properties(test_lanes_x86-64-${level} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endif()

# Every public header compiles on its own (Hana's habit), linked to the one
# component it belongs to: a core header that reached HDF5, or an io header
# that reached CLI11, fails here. A header's component is the highest that it
# or any tellin header it includes needs (HDF5/xxHash: io; CLI11/toml++: app).
file(GLOB_RECURSE _headers RELATIVE ${PROJECT_SOURCE_DIR}
     ${PROJECT_SOURCE_DIR}/include/tellin/*.hpp ${PROJECT_SOURCE_DIR}/plugins/*/include/tellin/*.hpp)
set(_levels core io app mpi)
foreach(h IN LISTS _headers)
  string(REGEX REPLACE "^(include|plugins/[^/]+/include)/" "" inc ${h})
  string(MAKE_C_IDENTIFIER ${inc} id)
  file(STRINGS ${PROJECT_SOURCE_DIR}/${h} _includes REGEX "^#include <")
  set(_level_${id} 0)
  set(_uses_${id})
  foreach(line IN LISTS _includes)
    if(line MATCHES "<mpi\\.h>")
      set(_level_${id} 3)  # tellin::mpi, which nothing else includes
    elseif(line MATCHES "<(CLI/|toml\\+\\+/)" AND _level_${id} LESS 2)
      set(_level_${id} 2)
    elseif(line MATCHES "<(hdf5|H5[A-Za-z]*|xxhash)\\.h>" AND _level_${id} LESS 1)
      set(_level_${id} 1)
    elseif(line MATCHES "<(tellin/[^>]+)>")
      string(MAKE_C_IDENTIFIER ${CMAKE_MATCH_1} used)
      list(APPEND _uses_${id} ${used})
    endif()
  endforeach()
  list(APPEND _ids ${id})
  set(_inc_${id} ${inc})
endforeach()
set(_changed TRUE)
while(_changed)  # propagate through tellin's own includes until nothing changes
  set(_changed FALSE)
  foreach(id IN LISTS _ids)
    foreach(used IN LISTS _uses_${id})
      if(DEFINED _level_${used} AND _level_${used} GREATER _level_${id})
        set(_level_${id} ${_level_${used}})
        set(_changed TRUE)
      endif()
    endforeach()
  endforeach()
endwhile()
set(_top_level 2)
if(TELLIN_MPI)
  set(_top_level 3)
endif()
foreach(level RANGE ${_top_level})
  list(GET _levels ${level} component)
  set(_alone_sources)
  foreach(id IN LISTS _ids)
    if(_level_${id} EQUAL level)
      set(src ${CMAKE_CURRENT_BINARY_DIR}/alone/${id}.cpp)
      file(WRITE ${src}.in "#include <${_inc_${id}}>\n#include <${_inc_${id}}>\n")
      configure_file(${src}.in ${src} COPYONLY)
      list(APPEND _alone_sources ${src})
    endif()
  endforeach()
  add_library(tellin_header_alone_${component} OBJECT ${_alone_sources})
  target_link_libraries(tellin_header_alone_${component} PRIVATE tellin::${component})
  list(LENGTH _alone_sources n)
  message(STATUS "tellin: ${n} headers alone against tellin::${component}")
endforeach()

# include/ and plugins/ keep the repository's .clang-format (clang-format 14,
# Debian 12's; other versions format differently, so they skip the check).
find_program(TELLIN_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(TELLIN_CLANG_FORMAT)
  execute_process(COMMAND ${TELLIN_CLANG_FORMAT} --version OUTPUT_VARIABLE _cf_version)
  if(_cf_version MATCHES "version 14\\.")
    list(TRANSFORM _headers PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE _formatted)
    add_test(NAME format_check COMMAND ${TELLIN_CLANG_FORMAT} --dry-run --Werror ${_formatted})
  else()
    message(STATUS "tellin: ${TELLIN_CLANG_FORMAT} is not version 14; format_check skipped")
  endif()
endif()

# Static checks (.clang-tidy) on every header of include/ and plugins/ at
# once: one translation unit includes them all (not built by `all`; its
# compile command comes from compile_commands.json). clang-tidy 14 only.
find_program(TELLIN_CLANG_TIDY NAMES clang-tidy-14 clang-tidy)
if(TELLIN_CLANG_TIDY AND CMAKE_EXPORT_COMPILE_COMMANDS)
  execute_process(COMMAND ${TELLIN_CLANG_TIDY} --version OUTPUT_VARIABLE _ct_version)
  if(_ct_version MATCHES "version 14\\.")
    set(_all ${CMAKE_CURRENT_BINARY_DIR}/alone/all_headers.cpp)
    set(_all_text "")
    foreach(id IN LISTS _ids)
      if(_level_${id} LESS 3 OR TELLIN_MPI)
        string(APPEND _all_text "#include <${_inc_${id}}>\n")
      endif()
    endforeach()
    file(WRITE ${_all}.in "${_all_text}")
    configure_file(${_all}.in ${_all} COPYONLY)
    add_library(tellin_all_headers OBJECT EXCLUDE_FROM_ALL ${_all})
    target_link_libraries(tellin_all_headers PRIVATE tellin::app tellin_project_flags)
    if(TELLIN_MPI)
      target_link_libraries(tellin_all_headers PRIVATE tellin::mpi)
    endif()
    add_test(NAME tidy_check COMMAND ${TELLIN_CLANG_TIDY} -p ${PROJECT_BINARY_DIR} --quiet ${_all})
    set_tests_properties(tidy_check PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endif()

# The installed package works from a consumer project, via find_package and
# via add_subdirectory (fmt's habit).
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run.cmake)

tellin_test(test_scallop scenarios/test_scallop.cpp)
target_include_directories(test_scallop PRIVATE ${PROJECT_SOURCE_DIR}/scenarios)

add_subdirectory(verification)  # defines more tests with tellin_test()
add_subdirectory(failtest)  # must-not-compile cases, each with its static_assert's message
if(TELLIN_BUILD_SCENARIOS)  # the target is defined later, in scenarios/
  add_test(NAME swimmer_bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/bad_input.sh $<TARGET_FILE:tellin-swimmer>)
  # The stroke's time step on a bed prepared at run.dt (tests/scenarios/stroke_dt.sh).
  add_test(NAME swimmer_stroke_dt COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/stroke_dt.sh $<TARGET_FILE:tellin-swimmer>)
endif()
if(TELLIN_BUILD_SCENARIOS)
  # Fault injection on run directories (issue 18; docs/verification/faults.md).
  add_test(NAME swimmer_faults COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/faults.sh $<TARGET_FILE:tellin-swimmer>
                                       ${PROJECT_SOURCE_DIR}/scenarios/scallop/sweep.py)
  # What a hostile user tries beyond it (tests/scenarios/faults_misuse.sh; docs/verification/faults.md).
  add_test(NAME swimmer_misuse COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/faults_misuse.sh $<TARGET_FILE:tellin-swimmer>
                                       $<TARGET_FILE:tellin-bench> ${PROJECT_SOURCE_DIR}/scenarios/scallop/sweep.py)
endif()
# The paper's readings in the figure code on synthetic inputs (tests/figures/test_readings.py): no simulation.
add_test(NAME figure_readings COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/figures/test_readings.py)
if(TELLIN_BUILD_SCENARIOS AND TELLIN_BUILD_EXAMPLES)
  # The figure pipeline at the ci preset, with checks that bite.
  add_test(NAME figures_ci COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/figures/figures_ci.sh ${PROJECT_SOURCE_DIR}
                                   ${PROJECT_BINARY_DIR} $<TARGET_FILE:tellin-swimmer>)
endif()
if(TELLIN_BUILD_SCENARIOS)
  add_test(NAME bench_bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/bench_bad_input.sh $<TARGET_FILE:tellin-bench>)
endif()

# One bed on 1, 2, 3 and 4 MPI ranks and in 2x2x1, 2x2x2 and 3x2x1 grids, the same state and energy budget (tests/mpi/bench_ranks.sh).
if(TELLIN_MPI)
  add_test(NAME mpi_bench_ranks
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/bench_ranks.sh $<TARGET_FILE:tellin-bench> ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi_bench_ranks PROPERTIES LABELS mpi TIMEOUT 600)
  # The ci swimmer on 1-4 ranks, its probes and snapshots, a restart across rank counts (tests/mpi/swimmer_ranks.sh).
  add_test(NAME mpi_swimmer_ranks
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/swimmer_ranks.sh $<TARGET_FILE:tellin-swimmer> ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi_swimmer_ranks PROPERTIES LABELS mpi TIMEOUT 600)
endif()

# The study as a SLURM job array on a real one-node cluster (root only; skipped elsewhere).
add_test(NAME slurm_job_array
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/job_array.sh $<TARGET_FILE:tellin-swimmer> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_job_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)
