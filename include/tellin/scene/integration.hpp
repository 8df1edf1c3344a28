#pragma once
// The scene's integration around the force evaluation, defined out of the
// class (scene/scene.hpp declares these members): the first half of the step
// over the packed rows or the store (integrate_begin), the store brought
// back from the rows (sync_store), the closing half (integrate_end), the
// velocities the contact laws see (prepare_force_velocities) and the energy
// budget's sums (accumulate_energy). The kick-drift arithmetic itself is in
// integrate/kick_drift.hpp.
#include <tellin/scene/scene.hpp>

namespace tellin {

template <class Model, class Int, class Field, class Container, class... Bodies>
inline bool scene<Model, Int, Field, Container, Bodies...>::integrate_begin(real dt, bool fuse_previous_end) {
    auto& P = particles;
    const std::size_t n = P.local_count();
    if (!packed_.integrated_ahead() && list_.reference_positions().size() != P.size()) return true;
    // the pair kernel's packed copy, written here while x, v and w are in
    // registers, when the contact laws see exactly these values
    const bool pack = !integrate::predicts_velocity_v<Int> && P.ghost_count() == 0;
    if (pack) packed_.resize(n);
    // Steps after the first of a run read and write x, v and w in the
    // packed rows alone (scene/packed_state.hpp).
    const bool from_packed = packed_.holds_state() && pack;
    std::atomic<bool> moved{false};
    const kick_drift kd = make_kick_drift(dt);
    auto pass = [&]<bool Fuse, bool Pack, bool FromPacked>(std::size_t b, std::size_t e) {
        if (kd.template over<Fuse, Pack, FromPacked>(b, e)) moved.store(true, std::memory_order_relaxed);
    };
    if (packed_.integrated_ahead()) {
        // the previous pair pass did this step's particles (can_integrate_in_pair_pass)
        moved.store(packed_.take_integrated_ahead());
    } else {
        for_tiles(n, [&](std::size_t b, std::size_t e) {
            if constexpr (rows_hold_state) {
                if (from_packed)
                    return pass.template operator()<true, true, true>(b,
                                                                      e);  // only fused steps follow a packed one
            }
            if (fuse_previous_end) {
                if (pack)
                    pass.template operator()<true, true, false>(b, e);
                else
                    pass.template operator()<true, false, false>(b, e);
            } else {
                if (pack)
                    pass.template operator()<false, true, false>(b, e);
                else
                    pass.template operator()<false, false, false>(b, e);
            }
        });
    }
    body_set_type::template kick_drift<Int>(bodies, dt, fuse_previous_end);
    packed_.kick_drift_done(pack, from_packed, packed_can_hold_state());
    return moved.load();
}

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::sync_store() {
    packed_.sync(particles, tile_loop());
}

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::integrate_end(real dt) {
    auto& P = particles;
    const std::size_t n = P.local_count();
    for_tiles(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const vec3 a = P.f[i] * P.inv_mass[i];
            Int::end(P.v[i], a, dt);
            if constexpr (has_rotation) {
                const vec3 alpha = P.rot.t[i] * P.rot.inv_inertia[i];
                Int::end_spin(P.rot.w[i], alpha, dt);
            }
        }
    });
    body_set_type::template closing_kick<Int>(bodies, dt);
}

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::prepare_force_velocities(real dt) {
    const auto& P = particles;
    force_v_ = P.v.data();
    if constexpr (has_rotation) force_w_ = P.rot.w.data();
    if constexpr (integrate::predicts_velocity_v<Int>) {
        const std::size_t n = P.size();
        predicted_v_.resize(n);
        if constexpr (has_rotation) predicted_w_.resize(n);
#pragma omp parallel for schedule(static) if (config.parallel.worth(n))
        for (std::size_t i = 0; i < n; ++i) {
            predicted_v_[i] = P.v[i] + (real(0.5) * dt * P.inv_mass[i]) * P.f[i];
            if constexpr (has_rotation)
                predicted_w_[i] = P.rot.w[i] + (real(0.5) * dt * P.rot.inv_inertia[i]) * P.rot.t[i];
        }
        force_v_ = predicted_v_.data();
        if constexpr (has_rotation) force_w_ = predicted_w_.data();
    }
}

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::accumulate_energy() {
    // {dissipated normal, tangential work, tangential stored, prescribed work}:
    // the pairs' first three, in list order, then each boundary's four
    using tracker = energy_tracker<Int, has_rotation>;
    auto add_terms = [&](auto& sums) {
        energy_tracker_.add_pair_terms(sums, [&](std::size_t k) { return counts_pair(k); });
        if constexpr (has_walls)
            for (const auto& bc : wall_set_.contacts()) tracker::add_boundary_terms(sums, bc.energy);
        for_each_part([&](auto&, auto& bc, auto&) { tracker::add_boundary_terms(sums, bc.energy); });
    };
    tracker::add_evaluation(energy, summed<4>(add_terms));
}

}  // namespace tellin
