#pragma once
// The particle-wall kernel: a block of one plane's candidate particles
// through the contact response (contact/response.hpp), a SIMD register of
// them at a time, as the pair kernel does for list entries
// (contact/pair_kernel.hpp): branch-free, non-touching and padding lanes
// computed with an overlap of zero and masked.
//
// The scene stages the candidates' packed rows and histories into
// wall_lanes, runs the kernel, and adds the loads to the particles (each
// particle appears once per wall, so in any order). Rows without spin (a
// scene whose pairs have no torques) leave a frictional wall's spins to
// lanes.spin, which the scene fills then.
//
// With the energy budget tracked (Track) the block runs one lane at a time
// (S = real), as the pair kernel does: the budget samples the particles'
// velocities by index, and each lane's terms {dissipated normal, tangential
// work, stored tangential, work of the wall's motion} go to lanes.energy.
// The arithmetic of the loads is the same, and so are their bits.
#include <tellin/boundary/plane.hpp>
#include <tellin/contact/concepts.hpp>
#include <tellin/contact/response.hpp>
#include <tellin/core/packed.hpp>

#include <array>
#include <cstddef>
#include <type_traits>

namespace tellin {

/// A block of wall candidates staged per lane, with their histories in
/// and their loads out.
template <std::size_t Groups, std::size_t Lanes>
struct wall_lanes {
    staged_block<Groups, Lanes> particle;
    alignas(64) real history[3][Lanes];
    alignas(64) real load[6][Lanes];  // force, then torque
    alignas(64) real spin[3][Lanes];  // the spins, when the staged rows have none and the wall has friction
    alignas(64) index_t index[Lanes];
    std::array<real, 4> energy[Lanes];  // Track only
};

/// The energy sampler of a kernel that does not track the budget.
struct no_energy_sampler {};

TELLIN_SIMD_WARNINGS_OFF

/// The contacts of lanes [0, valid) with `wall` (the rest is padding), a
/// register of lanes at a time. Friction's history, when it stores one, is
/// the 3-vector spring in lanes.history, read and written in place.
/// `energy` samples the velocities and spins of the energy budget
/// (velocity(i), spin(i), Eigen vectors), read only when Track.
template <bool Track = false, class Law, class Friction, std::size_t Groups, std::size_t Lanes,
          class EnergySampler = no_energy_sampler>
[[gnu::noinline]] void wall_block_kernel(const Law& law, const Friction& friction, const boundary::plane& wall,
                                         std::size_t valid, wall_lanes<Groups, Lanes>& lanes, real dt,
                                         [[maybe_unused]] const EnergySampler& energy = {}) {
    using S = std::conditional_t<Track, real, real_batch>;
    using V = basic_v3<S>;
    static_assert(Lanes % lanes_v<real_batch> == 0, "a block is whole registers");
    constexpr bool spins = Friction::has_friction;
    constexpr bool rows_have_spin = Groups >= 3;  // scene/packed_rows.hpp
    using state = kernel_state_t<typename Friction::history_type, S>;
    const auto& s = lanes.particle;
    const v3 n1 = to_v3(wall.normal), v_b1 = to_v3(wall.velocity), p1 = to_v3(wall.point);
    const V n = broadcast<S>(n1), v_b = broadcast<S>(v_b1), p = broadcast<S>(p1);
    const auto law_k = law;
    const auto friction_k = friction;
    auto& h_rows = lanes.history;
    auto& load = lanes.load;
    for (std::size_t t = 0; t < Lanes; t += lanes_v<S>) {
        auto row = [&s, t](std::size_t c) { return simd::load_lanes<S>(&s.row[c][t]); };
        const V x{row(srow::x), row(srow::y), row(srow::z)};
        const S r = row(srow::r), m = row(srow::m);
        const S dist = (x - p).dot(n);  // plane::distance
        const mask_t<S> touch = (simd::lane_index<S>(t) < S(real(valid))) & (dist < r);
        const S xi = simd::select(touch, r - dist, S(0));
        [[maybe_unused]] const S a = dist;  // arm from the centre to the contact point on the surface
        V v_rel = V{row(srow::vx), row(srow::vy), row(srow::vz)} - v_b;
        if constexpr (spins) {
            V w;
            if constexpr (rows_have_spin)
                w = V{row(srow::wx), row(srow::wy), row(srow::wz)};
            else
                w = load_rows_v3<S>(lanes.spin[0], lanes.spin[1], lanes.spin[2], t);
            v_rel = surface_velocity(v_rel, a, w, n);
        }
        const basic_contact_frame<V> frame{n, xi, r, m};
        [[maybe_unused]] state h{};
        if constexpr (stores_history_v<Friction>) h = load_rows_v3<S>(h_rows[0], h_rows[1], h_rows[2], t);
        basic_normal_force<S> fn;
        V ft{};
        const V force = contact_response(law_k, friction_k, frame, v_rel, dt, h, fn, ft);
        if constexpr (Track) {
            static_assert(std::is_same_v<S, real>, "the energy budget samples one lane at a time");
            const std::size_t i = std::size_t(lanes.index[t]);
            v3 v_e = to_v3(energy.velocity(i)) - v_b1;
            if constexpr (spins) v_e = surface_velocity(v_e, a, to_v3(energy.spin(i)), n1);
            const auto c = contact_energy_terms<Friction>(touch, fn, ft, v_e, n1, h, dt);
            lanes.energy[t] = {c[0], c[1], c[2], touch ? force.dot(v_b1) * dt : real(0)};
        }
        if constexpr (stores_history_v<Friction>)
            store_rows_v3(h_rows[0], h_rows[1], h_rows[2], t, select(touch, h, V{}));
        if constexpr (spins) store_rows_v3(load[3], load[4], load[5], t, masked(touch, contact_torque(a, n, ft)));
        store_rows_v3(load[0], load[1], load[2], t, masked(touch, force));
    }
}

TELLIN_SIMD_WARNINGS_ON

}  // namespace tellin
