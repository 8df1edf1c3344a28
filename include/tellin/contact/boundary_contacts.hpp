#pragma once
// Contacts between particles and one boundary (a wall or a body part): the
// particles within reach at the last rebuild, their per-contact history
// (keyed by particle id across rebuilds) and the last evaluated loads.
#include <tellin/contact/history.hpp>

#include <array>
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
