#pragma once
// Contacts between particles and one boundary (a wall or a body part): the
// particles within reach at the last rebuild, their per-contact history
// (keyed by particle id across rebuilds) and the last evaluated loads.
#include <tellin/contact/history.hpp>
#include <tellin/core/types.hpp>

#include <array>
#include <utility>
#include <vector>

namespace tellin {

template <class History>
struct boundary_contacts {
    std::vector<index_t> particle;  // candidates (unique within one boundary)
    contact_history<History> history;
    std::vector<vec3> force;                  // on the particle (N), per candidate
    std::vector<vec3> moment;                 // on the boundary about its origin (N m), bodies only
    std::vector<std::int8_t> face;            // face of the contact, bodies only
    std::vector<std::array<real, 4>> energy;  // energy-budget terms of the last step (when tracked)

    [[nodiscard]] std::size_t size() const { return particle.size(); }
    /// The keys of the contacts' histories (contact_history::save_into,
    /// restore): a contact with a boundary is keyed by its particle's id.
    [[nodiscard]] auto history_keys(const std::vector<particle_id>& id) const {
        return [&id, this](std::size_t k) {
            const particle_id p = id[particle[k]];
            return std::pair{p, p};
        };
    }
    /// The candidates: the particles i of [0, n) for which near(i), in
    /// index order (flags: the scene's reused workspace).
    template <class Near>
    void select(std::size_t n, Near&& near, std::vector<char>& flags, const parallel_policy& parallel) {
        flags.assign(n, 0);
#pragma omp parallel for schedule(static) if (parallel.worth(n))
        for (std::size_t i = 0; i < n; ++i) flags[i] = near(i);
        particle.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (flags[i]) particle.push_back(index_t(i));
    }
    void resize_loads(std::size_t m, bool with_faces) {
        force.assign(m, vec3::Zero());
        if (with_faces) {
            moment.assign(m, vec3::Zero());
            face.assign(m, -1);
        }
    }
    [[nodiscard]] std::size_t bytes() const {
        return particle.size() * sizeof(index_t) + history.bytes() + force.size() * sizeof(vec3) +
               moment.size() * sizeof(vec3) + face.size();
    }
};

}  // namespace tellin
