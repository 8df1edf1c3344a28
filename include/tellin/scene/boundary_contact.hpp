#pragma once
// One contact of a particle with a boundary surface (a wall or a body part),
// evaluated one at a time through the one contact response
// (contact/response.hpp): the form the body parts' contacts use, and the
// walls' while the energy budget is tracked.
//
// The particle side is whatever the force evaluation sees (a ContactSide):
//   side.radius(i), side.mass(i)
//   side.velocity(i), side.spin(i)                 what the contact laws see
//   side.energy_velocity(i), side.energy_spin(i)   the energy budget's (scene::energy_velocity)
//   side.add_force(i, f), side.add_torque(i, t)    the particle's load
// and Side::rotation says whether particles spin.
#include <tellin/contact/response.hpp>
#include <tellin/core/types.hpp>

#include <array>
#include <cstddef>

namespace tellin {

// n from the surface to the particle centre, dist the centre's distance,
// v_b the boundary velocity at the contact point, v_prescribed the share of
// it whose work the budget counts as done from outside. Adds the load to
// particle i and returns the force on the particle; with e, its energy
// terms {dissipated normal, tangential work, stored tangential, prescribed
// work} (scene/energy.hpp).
template <class Law, class Friction, class Side, class H>
vec3 boundary_contact(const Law& law, const Friction& fr, Side& side, std::size_t i, const vec3& n, real dist,
                      const vec3& v_b, real dt, H& hist, const vec3& v_prescribed, std::array<real, 4>* e) {
    const real radius = side.radius(i);
    const real xi = radius - dist;
    [[maybe_unused]] const real a = dist;  // arm from the centre to the contact point on the surface
    vec3 v_rel = side.velocity(i) - v_b;
    if constexpr (Side::rotation) v_rel = surface_velocity(v_rel, a, side.spin(i), n);
    normal_force fn;
    vec3 ft = vec3::Zero();
    const vec3 force = contact_response(law, fr, contact_frame{n, xi, radius, side.mass(i)}, v_rel, dt, hist, fn, ft);
    if (e) {
        vec3 v_e = side.energy_velocity(i) - v_b;
        if constexpr (Side::rotation) v_e = surface_velocity(v_e, a, side.energy_spin(i), n);
        const auto c = contact_energy_terms<Friction>(true, fn, ft, v_e, n, hist, dt);
        *e = {c[0], c[1], c[2], force.dot(v_prescribed) * dt};
    }
    if constexpr (Friction::has_friction) side.add_torque(i, contact_torque(a, n, ft));
    side.add_force(i, force);
    return force;
}

}  // namespace tellin
