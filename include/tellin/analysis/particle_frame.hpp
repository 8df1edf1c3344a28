#pragma once
// The particles of one instant as plain arrays: what the flow analyses
// (coarse-grained fields, mobilised particles, displacements) read. Taken
// from a live particle store or scene (in-situ) or read back from a snapshot
// written by tellin::io::write_snapshot (after the fact), so both paths run
// the same code.
//
// Snapshots store no masses: read_particle_frame leaves `mass` empty and
// set_masses() fills it from a density (solid spheres).
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/particles/store.hpp>

#include <fmt/core.h>

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

namespace tellin::analysis {

struct particle_frame {
    double time = 0;
    std::uint64_t step = 0;
    std::vector<vec3> position;  // m
    std::vector<vec3> velocity;  // m/s, lab frame
    std::vector<real> radius;    // m
    std::vector<particle_id> id;
    std::vector<real> mass;  // kg; empty if unknown (snapshots)

    [[nodiscard]] std::size_t size() const { return position.size(); }
};

/// Owned particles of a store (ghosts belong to another rank).
template <bool Rotation>
particle_frame frame_of(const particle_store<Rotation>& P, double time = 0, std::uint64_t step = 0) {
    const auto n = std::ptrdiff_t(P.local_count());
    particle_frame f;
    f.time = time;
    f.step = step;
    f.position.assign(P.x.begin(), P.x.begin() + n);
    f.velocity.assign(P.v.begin(), P.v.begin() + n);
    f.radius.assign(P.radius.begin(), P.radius.begin() + n);
    f.id.assign(P.id.begin(), P.id.begin() + n);
    f.mass.assign(P.mass.begin(), P.mass.begin() + n);
    return f;
}

/// The particles of a scene (anything with `particles`, `time`, `step_count`).
template <class Scene>
particle_frame frame_of_scene(const Scene& s) {
    return frame_of(s.particles, double(s.time), std::uint64_t(s.step_count));
}

/// Masses of solid spheres of density rho (kg/m^3).
inline void set_masses(particle_frame& f, real rho) {
    f.mass.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i)
        f.mass[i] = rho * 4.0 / 3.0 * std::numbers::pi * f.radius[i] * f.radius[i] * f.radius[i];
}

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
        throw io_error(fmt::format("'{}': particle arrays of different lengths ({} positions, {} velocities, {} "
                                   "radii, {} ids)",
                                   h5_path, f.size(), f.velocity.size(), f.radius.size(), f.id.size()));
    return f;
}

}  // namespace tellin::analysis
