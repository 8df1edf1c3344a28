#pragma once
// Whether an MPI launcher (mpirun, or srun with PMI) started this program,
// and among how many processes: a program built with MPI initialises it only
// then, and one built without it refuses to run as one of several copies
// (each would do the whole work alone, into the same files).
#include <cstdio>
#include <cstdlib>
#include <initializer_list>

namespace tellin::app {

/// The process count the launcher started; 0 without a launcher.
[[nodiscard]] inline int launched_processes() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
        if (const char* n = std::getenv(v)) return std::atoi(n);
    return 0;
}

/// For a build without MPI: true if this is the only process; otherwise
/// false, after saying why on stderr.
[[nodiscard]] inline bool alone_or_say(const char* program) {
    const int n = launched_processes();
    if (n <= 1) return true;
    std::fprintf(stderr,
                 "%s: error: started as one of %d MPI processes, but built without MPI "
                 "(-DTELLIN_MPI=ON needs libopenmpi-dev)\n",
                 program, n);
    return false;
}

}  // namespace tellin::app
