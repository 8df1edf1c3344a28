cmake_minimum_required(VERSION 3.20)
project(tellin VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Header-only, policy-composed DEM for granular media")

# Detect whether tellin is the top-level project (fmt's pattern): only then do
# tests, scenarios and examples default on.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(TELLIN_TOP_LEVEL ON)
else()
  set(TELLIN_TOP_LEVEL OFF)
endif()
option(TELLIN_BUILD_TESTS "Build the doctest suite" ${TELLIN_TOP_LEVEL})
option(TELLIN_BUILD_SCENARIOS "Build the scenario executables" ${TELLIN_TOP_LEVEL})
option(TELLIN_BUILD_EXAMPLES "Build the figure examples" ${TELLIN_TOP_LEVEL})
option(TELLIN_INSTALL "Generate the install target" ${TELLIN_TOP_LEVEL})
# The instruction set of the project's own executables and tests (-march):
# native (the default), x86-64-v2 (SSE4.2), x86-64-v3 (AVX2), x86-64-v4
# (AVX-512), any other -march value the compiler takes, or none (the
# compiler's default target). tellin is header-only: a project that uses it
# compiles for its own target.
set(TELLIN_ARCH native CACHE STRING "-march of the project's executables: native, x86-64-v2, x86-64-v3, x86-64-v4, none")
set_property(CACHE TELLIN_ARCH PROPERTY STRINGS native x86-64-v2 x86-64-v3 x86-64-v4 none)
if(DEFINED TELLIN_NATIVE)  # the switch TELLIN_ARCH replaced
  if(NOT TELLIN_NATIVE)
    set(TELLIN_ARCH none CACHE STRING "" FORCE)
  endif()
  message(WARNING "TELLIN_NATIVE is replaced by TELLIN_ARCH; TELLIN_NATIVE=${TELLIN_NATIVE} read as TELLIN_ARCH=${TELLIN_ARCH}")
  unset(TELLIN_NATIVE CACHE)
endif()
if(NOT TELLIN_ARCH STREQUAL "none")
  include(CheckCXXCompilerFlag)
  string(MAKE_C_IDENTIFIER "${TELLIN_ARCH}" _arch_id)
  check_cxx_compiler_flag("-march=${TELLIN_ARCH}" TELLIN_MARCH_OK_${_arch_id})
  if(NOT TELLIN_MARCH_OK_${_arch_id})
    message(FATAL_ERROR "TELLIN_ARCH=${TELLIN_ARCH}: the compiler does not accept -march=${TELLIN_ARCH} "
                        "(use native, x86-64-v2, x86-64-v3, x86-64-v4 or none)")
  endif()
  set(TELLIN_MARCH_FLAG -march=${TELLIN_ARCH})
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)            # Hana is header-only
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
include(cmake/tellinHDF5.cmake)        # FindHDF5, or a direct search in C++-only projects
tellin_find_hdf5(REQUIRED)
find_package(CLI11 REQUIRED)          # scenario front end (tellin::app)
find_package(tomlplusplus REQUIRED)
# xxHash (libxxhash-dev), used header-only for checkpoint checksums.
find_path(TELLIN_XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
# xsimd (libxsimd-dev), header-only: the SIMD batches of the contact kernels
# (core/simd.hpp). Found by its header: Debian's xsimdConfig.cmake links a
# target `xtl` that its package does not bring.
find_path(TELLIN_XSIMD_INCLUDE_DIR xsimd/xsimd.hpp REQUIRED)

# Three components, each asking only for what its headers include:
#   tellin::core  the engine (scene, laws, bodies, walls, analysis maths): Eigen, Boost.Hana, fmt, OpenMP, xsimd
#   tellin::io    snapshots, series, checkpoints, digests: core + HDF5 (C API) + xxHash
#   tellin::app   the scenario front end (options, progress, locks): io + CLI11 + toml++
# tellin::tellin is core + io, as the README has always documented it.
add_library(tellin_core INTERFACE)
add_library(tellin::core ALIAS tellin_core)
set_target_properties(tellin_core PROPERTIES EXPORT_NAME core)
target_compile_features(tellin_core INTERFACE cxx_std_20)
set(_tellin_plugins hertz_viscoelastic linear_spring_dashpot mindlin_coulomb)
target_include_directories(tellin_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
foreach(p IN LISTS _tellin_plugins)
  target_include_directories(tellin_core INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/plugins/${p}/include>)
endforeach()
target_link_libraries(tellin_core INTERFACE Eigen3::Eigen Boost::headers fmt::fmt OpenMP::OpenMP_CXX)
if(NOT TELLIN_XSIMD_INCLUDE_DIR STREQUAL "/usr/include")
  target_include_directories(tellin_core SYSTEM INTERFACE $<BUILD_INTERFACE:${TELLIN_XSIMD_INCLUDE_DIR}>)
endif()
# sqrt must not set errno: std::sqrt is then one instruction in the scalar
# contact paths too. Changes no floating-point result.
# No contraction of a*b+c into fused multiply-adds: GCC contracts by default
# (-ffp-contract=fast), differently in differently inlined copies of the same
# formula and differently for each SIMD width, so step() and run(n), or an
# AVX2 and an AVX-512 build, would round differently. Off, results depend
# only on the source; measured 4 % faster at 32k besides (shorter latency
# chains in the pair kernel).
target_compile_options(tellin_core INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-math-errno -ffp-contract=off>)

add_library(tellin_io INTERFACE)
add_library(tellin::io ALIAS tellin_io)
set_target_properties(tellin_io PROPERTIES EXPORT_NAME io)
target_link_libraries(tellin_io INTERFACE tellin_core hdf5::hdf5)
if(NOT TELLIN_XXHASH_INCLUDE_DIR STREQUAL "/usr/include")
  target_include_directories(tellin_io SYSTEM INTERFACE $<BUILD_INTERFACE:${TELLIN_XXHASH_INCLUDE_DIR}>)
endif()

add_library(tellin INTERFACE)
add_library(tellin::tellin ALIAS tellin)
target_link_libraries(tellin INTERFACE tellin_core tellin_io)

# The shared command-line/config front end of scenario executables.
add_library(tellin_app INTERFACE)
add_library(tellin::app ALIAS tellin_app)
set_target_properties(tellin_app PROPERTIES EXPORT_NAME app)
target_link_libraries(tellin_app INTERFACE tellin_io CLI11::CLI11 tomlplusplus::tomlplusplus)

# tellin::mpi: one scene split across processes (include/tellin/mpi/, Open MPI:
# Debian's libopenmpi-dev). Optional; on when MPI is found. The rest of tellin
# never includes it, so a build without it is the same build.
find_package(MPI COMPONENTS CXX QUIET)
option(TELLIN_MPI "Build tellin::mpi and the MPI runs of the scenarios (needs MPI)" ${MPI_CXX_FOUND})
if(TELLIN_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "TELLIN_MPI is ON but no MPI was found (Debian: apt-get install libopenmpi-dev openmpi-bin)")
  endif()
  add_library(tellin_mpi INTERFACE)
  add_library(tellin::mpi ALIAS tellin_mpi)
  set_target_properties(tellin_mpi PROPERTIES EXPORT_NAME mpi)
  target_link_libraries(tellin_mpi INTERFACE tellin_core MPI::MPI_CXX)
  target_compile_definitions(tellin_mpi INTERFACE TELLIN_HAVE_MPI=1)
  message(STATUS "tellin: MPI (${MPI_CXX_LIBRARY_VERSION_STRING}) for tellin::mpi")
endif()

# Project-local flags for our own executables (never forced on users).
# They also see tellin/build_commit.h, regenerated at every build, so that a
# run directory records the commit that computed it (core/build_info.hpp).
add_custom_target(tellin_build_commit ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/tellin/build_commit.h -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/tellin/build_commit.h
  COMMENT "tellin commit for run records")
add_library(tellin_project_flags INTERFACE)
target_include_directories(tellin_project_flags INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(tellin_project_flags tellin_build_commit)
target_compile_options(tellin_project_flags INTERFACE -Wall -Wextra -Wpedantic
  ${TELLIN_MARCH_FLAG} $<$<CONFIG:Release>:-O3>)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES AND TELLIN_TOP_LEVEL)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(TELLIN_INSTALL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  foreach(p IN LISTS _tellin_plugins)
    install(DIRECTORY plugins/${p}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endforeach()
  # One export set per component, so that the package config loads (and
  # finds dependencies for) only the components a consumer asks for.
  install(TARGETS tellin_core EXPORT tellinCoreTargets)
  install(TARGETS tellin_io tellin EXPORT tellinIoTargets)
  install(TARGETS tellin_app EXPORT tellinAppTargets)
  foreach(set Core Io App)
    install(EXPORT tellin${set}Targets NAMESPACE tellin::
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tellin)
  endforeach()
  install(FILES cmake/tellinHDF5.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tellin)
  # The build tree works as a package too (CMAKE_PREFIX_PATH=<build>).
  foreach(set Core Io App)
    export(EXPORT tellin${set}Targets NAMESPACE tellin:: FILE ${CMAKE_CURRENT_BINARY_DIR}/tellin${set}Targets.cmake)
  endforeach()
  configure_file(cmake/tellinHDF5.cmake ${CMAKE_CURRENT_BINARY_DIR}/tellinHDF5.cmake COPYONLY)
  configure_package_config_file(cmake/tellinConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/tellinConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tellin)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tellinConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tellinConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/tellinConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tellin)
endif()

if(TELLIN_BUILD_TESTS)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # for the tidy_check test (and editors)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TELLIN_BUILD_SCENARIOS)
  add_subdirectory(scenarios)
endif()
if(TELLIN_BUILD_EXAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
