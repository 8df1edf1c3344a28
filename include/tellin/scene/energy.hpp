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
// prescribed motion. scene::accumulate_energy (scene/integration.hpp) sums
// them, serially in a fixed order, or in id order exactly and over all
// processes (core/exact_sum.hpp), and hands the sums to add_evaluation.
#include <tellin/core/types.hpp>

namespace tellin {

struct energy_budget {
    real dissipated_normal = 0;      // sum of (F_n - F_el) xi_dot dt: viscous term and clamp
    real dissipated_tangential = 0;  // -F_t . v_t dt not stored in the tangential springs (damping, slip)
    real tangential_stored = 0;      // sum of k_t |delta|^2 / 2 over open contacts
    real prescribed_work = 0;        // sum of F . v_prescribed dt done by moving walls and prescribed parts
    real tangential_work = 0;        // sum of -F_t . v_t dt (kept to split the tangential terms)

    /// One evaluation's sums over its contacts: dissipated normal work,
    /// tangential work, tangential stored energy, prescribed work.
    void add_evaluation(real normal, real tangential_work_done, real stored, real prescribed) {
        dissipated_normal += normal;
        tangential_work += tangential_work_done;
        dissipated_tangential += tangential_work_done - (stored - tangential_stored);
        tangential_stored = stored;
        prescribed_work += prescribed;
    }
};

}  // namespace tellin
