#pragma once
// The contact network of one instant as plain arrays, taken from a live
// scene (in-situ) or read back from a snapshot file written by
// tellin::io::write_snapshot (after the fact). Every contact analysis
// (force statistics, strong contacts, coordination per zone) works on this,
// so in-situ and post-processed numbers come from the same code. The reader
// of snapshot files is contact_snapshot_io.hpp (tellin::io); this header
// needs no HDF5.
//
// Particle-particle contacts keep their contact point and the magnitude of
// the total contact force |F_n + F_t| (the paper's |F|, section 3.2).
// Boundary contacts (container walls and swimmer parts) keep only the
// particle and the boundary index: they count towards a particle's
// coordination number but are not "inter-particle contact forces".
//
// The scene's visitors run serially in list order, so the arrays (and every
// sum over them) do not depend on the OpenMP thread count.
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <cstddef>
#include <vector>

namespace tellin::analysis {

struct contact_snapshot {
    double time = 0;
    std::vector<vec3> position;  // particle centres (index = particle index)
    // particle-particle contacts
    std::vector<std::size_t> first, second;  // particle indices
    std::vector<vec3> point;                 // contact point
    std::vector<double> force;               // |F| = |F_n + F_t| (N)
    // particle-boundary contacts: walls 0..W-1, then body parts in order
    std::vector<std::size_t> boundary_particle;
    std::vector<std::size_t> boundary;

    [[nodiscard]] std::size_t particle_count() const { return position.size(); }
    [[nodiscard]] std::size_t pair_count() const { return force.size(); }

    void add_pair(std::size_t i, std::size_t j, const vec3& p, double f) {
        first.push_back(i);
        second.push_back(j);
        point.push_back(p);
        force.push_back(f);
    }
};

/// The contact network of a live scene now (owned particles only), with the
/// forces of its last step, which must have recorded them
/// (config.record_pair_forces).
template <class Scene>
contact_snapshot take_contacts(const Scene& s) {
    contact_snapshot c;
    c.time = s.time;
    const std::size_t n = s.particles.local_count();
    c.position.assign(s.particles.x.begin(), s.particles.x.begin() + std::ptrdiff_t(n));
    s.for_each_pair_contact([&](std::size_t i, std::size_t j, const vec3& p, const vec3& fn, const vec3& ft) {
        c.add_pair(i, j, p, (fn + ft).norm());
    });
    s.for_each_boundary_contact([&](std::size_t i, std::size_t b, const vec3&) {
        c.boundary_particle.push_back(i);
        c.boundary.push_back(b);
    });
    return c;
}

/// Contacts per particle. Every contact counts once for each particle it
/// touches: particle-particle contacts for both, boundary contacts (walls,
/// swimmer) for the particle when with_boundaries (the zones' Z, section 3.2).
inline std::vector<int> contacts_per_particle(const contact_snapshot& c, bool with_boundaries = true) {
    std::vector<int> z(c.particle_count(), 0);
    for (std::size_t k = 0; k < c.pair_count(); ++k) {
        ++z[c.first[k]];
        ++z[c.second[k]];
    }
    if (with_boundaries)
        for (auto i : c.boundary_particle) ++z[i];
    return z;
}

}  // namespace tellin::analysis
