#pragma once
// The scene's energy tracker: what the energy budget (scene/energy.hpp)
// needs beyond the state, while config.track_energy.
//
// The powers of an evaluation are sampled with the velocities of the force's
// time. An integrator whose forces see a lagging velocity v - lag dt a
// (integrate::Integrator::force_velocity_lag: 1/2 for velocity Verlet) would
// make the budget first order in dt if its powers used that velocity, so the
// tracker keeps the previous evaluation's forces and torques
// (begin_evaluation) and completes the kick: v + lag dt f_prev / m
// (velocity, spin). A scheme without lag samples the velocities its forces
// see. The per-entry terms of the pair kernel (pair_terms: dissipated normal
// work, tangential work, stored tangential energy) are kept here too; the
// boundaries keep theirs with their contacts (boundary_contacts::energy).
#include <tellin/core/types.hpp>
#include <tellin/scene/energy.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace tellin {

template <class Int, bool Rotation>
class energy_tracker {
public:
    /// The steps by which the velocity the forces see lags (an integrator trait).
    static constexpr real lag = Int::force_velocity_lag;
    using pair_terms_type = std::array<real, 3>;
    using boundary_terms_type = std::array<real, 4>;

    /// Before an evaluation: the forces (and torques) of the last one, from
    /// which velocity() and spin() complete the lagging kick.
    template <class Store>
    void begin_evaluation(const Store& P) {
        if constexpr (lag != 0) {
            previous_force_ = P.f;
            if constexpr (Rotation) previous_torque_ = P.rot.t;
        }
    }

    /// The velocity of particle i at the force's time: `seen[i]` (what the
    /// contact laws see) for a scheme without lag, else v + lag dt f_prev / m.
    template <class Store>
    [[nodiscard]] vec3 velocity(const Store& P, const vec3* seen, std::size_t i, real dt) const {
        if constexpr (lag == 0)
            return seen[i];
        else
            return P.v[i] + (lag * dt * P.inv_mass[i]) * previous_force_[i];
    }
    /// The same for the spin (zero without rotation).
    template <class Store>
    [[nodiscard]] vec3 spin(const Store& P, const vec3* seen, std::size_t i, real dt) const {
        if constexpr (!Rotation)
            return vec3::Zero();
        else if constexpr (lag == 0)
            return seen[i];
        else
            return P.rot.w[i] + (lag * dt * P.rot.inv_inertia[i]) * previous_torque_[i];
    }

    /// The pair kernel's terms for m list entries, zeroed (before a pair pass).
    void reset_pair_terms(std::size_t m) { pair_terms_.assign(m, {0, 0, 0}); }
    /// Where the kernel writes entry k's terms.
    [[nodiscard]] pair_terms_type* pair_terms_at(std::size_t k) { return pair_terms_.data() + k; }
    /// sums[0..2] += the terms of every entry k for which counts(k) (a pair
    /// across processes counts on one of them), in list order.
    template <class Sums, class Counts>
    void add_pair_terms(Sums& sums, Counts&& counts) const {
        for (std::size_t k = 0; k < pair_terms_.size(); ++k) {
            if (!counts(k)) continue;
            const auto& e = pair_terms_[k];
            sums[0] += e[0];
            sums[1] += e[1];
            sums[2] += e[2];
        }
    }
    /// sums[0..3] += a boundary's contact terms, in order.
    template <class Sums>
    static void add_boundary_terms(Sums& sums, const std::vector<boundary_terms_type>& terms) {
        for (const auto& e : terms) {
            sums[0] += e[0];
            sums[1] += e[1];
            sums[2] += e[2];
            sums[3] += e[3];
        }
    }
    /// One evaluation's sums {dissipated normal, tangential work, stored
    /// tangential, prescribed work} into the budget.
    static void add_evaluation(energy_budget& budget, const std::array<real, 4>& sums) {
        budget.add_evaluation(sums[0], sums[1], sums[2], sums[3]);
    }

private:
    std::vector<vec3> previous_force_, previous_torque_;  // lagging schemes only
    std::vector<pair_terms_type> pair_terms_;
};

}  // namespace tellin
