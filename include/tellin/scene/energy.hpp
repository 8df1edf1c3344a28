#pragma once
// The energy budget of a scene (J), accumulated each step when
// config.track_energy:
//   kinetic (particles and free bodies) + potential + normal elastic +
//   tangential elastic + dissipated (normal, tangential) - work of the
//   prescribed boundary motions = constant,
// to round-off plus the integrator's error (powers use the velocities of the
// force evaluation; see scene::energy_velocity).
//
// Each contact of an evaluation leaves its terms (contact/pair_kernel.hpp,
// scene::boundary_contact): the dissipated normal work, the tangential work,
// the stored tangential energy, and for boundary contacts the work of the
// prescribed motion. add_evaluation sums them serially in a fixed order.
#include <tellin/core/types.hpp>

#include <array>
#include <vector>

namespace tellin {

struct energy_budget {
    real dissipated_normal = 0;      // sum of (F_n - F_el) xi_dot dt: viscous term and clamp
    real dissipated_tangential = 0;  // -F_t . v_t dt not stored in the tangential springs (damping, slip)
    real tangential_stored = 0;      // sum of k_t |delta|^2 / 2 over open contacts
    real prescribed_work = 0;        // sum of F . v_prescribed dt done by moving walls and prescribed parts
    real tangential_work = 0;        // sum of -F_t . v_t dt (kept to split the tangential terms)

    /// One evaluation's per-contact terms: the pairs' {normal, tangential
    /// work, stored}, then each boundary's {normal, tangential work, stored,
    /// prescribed work}, visited by for_each_boundary(f) as f(terms).
    template <class ForEachBoundary>
    void add_evaluation(const std::vector<std::array<real, 3>>& pairs, ForEachBoundary&& for_each_boundary) {
        real dn = 0, wt = 0, et = 0, wb = 0;
        for (const auto& e : pairs) {
            dn += e[0];
            wt += e[1];
            et += e[2];
        }
        for_each_boundary([&](const std::vector<std::array<real, 4>>& terms) {
            for (const auto& e : terms) {
                dn += e[0];
                wt += e[1];
                et += e[2];
                wb += e[3];
            }
        });
        dissipated_normal += dn;
        tangential_work += wt;
        dissipated_tangential += wt - (et - tangential_stored);
        tangential_stored = et;
        prescribed_work += wb;
    }
};

}  // namespace tellin
