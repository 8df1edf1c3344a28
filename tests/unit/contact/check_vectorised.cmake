# cmake -DREPORT=<GCC -fopt-info-vec-optimized file> -P check_vectorised.cmake
# Fails unless both pair-kernel instantiations and the wall kernel vectorised.
file(READ ${REPORT} report)
string(REGEX MATCHALL "pair_kernel\\.hpp:[0-9]+:[0-9]+: optimized: loop vectorized" pairs "${report}")
string(REGEX MATCHALL "wall_kernel\\.hpp:[0-9]+:[0-9]+: optimized: loop vectorized" walls "${report}")
list(LENGTH pairs n_pairs)
list(LENGTH walls n_walls)
message(STATUS "vectorised: pair kernel ${n_pairs} of 2 instantiations, wall kernel ${n_walls} of 1")
if(n_pairs LESS 2 OR n_walls LESS 1)
  message(FATAL_ERROR "a contact kernel did not vectorise (report: ${REPORT}); see docs/performance/README.md, session 13")
endif()
