#pragma once
// A particle frame read back from a snapshot file (tellin::io). The frame
// itself, and everything that analyses it, needs no HDF5: particle_frame.hpp.
#include <tellin/analysis/particle_frame.hpp>
#include <tellin/core/error.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/snapshot.hpp>

#include <fmt/core.h>

#include <string>

namespace tellin::analysis {

/// Read the particles of a snapshot file (io::write_snapshot's layout).
inline particle_frame read_particle_frame(const std::string& h5_path) {
    const io::snapshot_layout l = io::read_snapshot_layout(h5_path);  // checks the format tag
    const io::hdf5_file h = io::hdf5_file::open(h5_path);
    particle_frame f;
    f.time = l.time;
    f.step = l.step;
    h.read("particles/position", f.position);
    h.read("particles/velocity", f.velocity);
    h.read("particles/radius", f.radius);
    h.read("particles/id", f.id);
    if (f.velocity.size() != f.size() || f.radius.size() != f.size() || f.id.size() != f.size())
        throw io_error(
            fmt::format("'{}': particle arrays of different lengths ({} positions, {} velocities, {} "
                        "radii, {} ids)",
                        h5_path, f.size(), f.velocity.size(), f.radius.size(), f.id.size()));
    return f;
}

}  // namespace tellin::analysis
