# Examples: one folder per paper figure (examples/figNN_<name>: its cases and
# plot in figure.py, a C++ driver where it needs the analysis headers, run by
# scripts/figures.sh); examples/verification holds the verification studies,
# examples/analysis the in-situ analysis of a swimmer run.
add_subdirectory(verification)
add_subdirectory(analysis)
# Figure drivers that need the analysis headers (scripts/figures.sh runs them).
foreach(fig fig03_flow fig06_dynamics)
  add_subdirectory(${fig})
endforeach()
