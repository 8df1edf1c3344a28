#pragma once
// The particles of one instant as plain arrays: what the flow analyses
// (coarse-grained fields, mobilised particles, displacements) read. Taken
// from a live particle store or scene (in-situ) or read back from a snapshot
// written by tellin::io::write_snapshot (after the fact), so both paths run
// the same code.
//
// Snapshots store no masses: read_particle_frame (particle_frame_io.hpp)
// leaves `mass` empty and set_masses() fills it from a density (solid
// spheres). This header needs no HDF5 (tellin::core).
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/particles/store.hpp>

#include <cstddef>
#include <cstdint>
#include <numbers>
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

}  // namespace tellin::analysis
