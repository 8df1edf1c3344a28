# Examples: one folder per paper figure (examples/figNN_<name>: its cases and
# plot in figure.py, a C++ driver where it needs the analysis headers, run by
# scripts/figures.sh); examples/verification holds the verification studies,
# examples/analysis the in-situ analysis of a swimmer run, examples/column_collapse
# the user's guide's worked example (a scene of one's own).
add_subdirectory(verification)
add_subdirectory(analysis)
add_subdirectory(column_collapse)  # the user's guide's own scene (docs/guide)
# Figure drivers that need the analysis headers (scripts/figures.sh runs them).
foreach(fig fig03_flow fig06_dynamics)
  add_subdirectory(${fig})
endforeach()
