#pragma once
// The particle-wall kernel: a block of one plane's candidate particles
// through the contact response (contact/response.hpp), a SIMD register of
// them at a time, as the pair kernel does for list entries
// (contact/pair_kernel.hpp): branch-free, non-touching and padding lanes
// computed with an overlap of zero and masked.
//
// The scene stages the candidates' packed rows and histories into
// wall_lanes, runs the kernel, and adds the loads to the particles (each
// particle appears once per wall, so in any order).
#include <tellin/boundary/plane.hpp>
#include <tellin/contact/concepts.hpp>
#include <tellin/contact/response.hpp>
#include <tellin/core/packed.hpp>

#include <cstddef>

namespace tellin {

/// A block of wall candidates staged per lane, with their histories in
/// and their loads out.
template <std::size_t Groups, std::size_t Lanes>
struct wall_lanes {
    staged_block<Groups, Lanes> particle;
    alignas(64) real history[3][Lanes];
    alignas(64) real load[6][Lanes];  // force, then torque
    alignas(64) index_t index[Lanes];
};

TELLIN_SIMD_WARNINGS_OFF

/// The contacts of lanes [0, valid) with `wall` (the rest is padding), a
/// register of lanes at a time. Friction's history, when it stores one, is
/// the 3-vector spring in lanes.history, read and written in place.
template <class Law, class Friction, std::size_t Groups, std::size_t Lanes>
[[gnu::noinline]] void wall_block_kernel(const Law& law, const Friction& friction, const boundary::plane& wall,
                                         std::size_t valid, wall_lanes<Groups, Lanes>& lanes, real dt) {
    using S = real_batch;
    using V = basic_v3<S>;
    static_assert(Lanes % lanes_v<S> == 0, "a block is whole registers");
    constexpr bool spins = Friction::has_friction;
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
        if constexpr (spins) v_rel = surface_velocity(v_rel, a, V{row(srow::wx), row(srow::wy), row(srow::wz)}, n);
        const basic_contact_frame<V> frame{n, xi, r, m};
        [[maybe_unused]] state h{};
        if constexpr (stores_history_v<Friction>) h = load_rows_v3<S>(h_rows[0], h_rows[1], h_rows[2], t);
        basic_normal_force<S> fn;
        V ft{};
        const V force = contact_response(law_k, friction_k, frame, v_rel, dt, h, fn, ft);
        if constexpr (stores_history_v<Friction>)
            store_rows_v3(h_rows[0], h_rows[1], h_rows[2], t, select(touch, h, V{}));
        if constexpr (spins) store_rows_v3(load[3], load[4], load[5], t, masked(touch, contact_torque(a, n, ft)));
        store_rows_v3(load[0], load[1], load[2], t, masked(touch, force));
    }
}

TELLIN_SIMD_WARNINGS_ON

}  // namespace tellin
