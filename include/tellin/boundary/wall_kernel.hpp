#pragma once
// The particle-wall kernel: a block of one plane's candidate particles
// through the contact response (contact/response.hpp), lane by lane, as the
// pair kernel does for list entries (contact/pair_kernel.hpp): branch-free,
// non-touching and padding lanes computed with an overlap of zero and
// masked, the plain v3 so that it vectorises.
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

/// The contacts of lanes [0, valid) with `wall` (the rest is padding).
/// Friction's history, when it stores one, is the 3-vector spring in
/// lanes.history, read and written in place.
template <class Law, class Friction, std::size_t Groups, std::size_t Lanes>
[[gnu::noinline]] void wall_block_kernel(const Law& law, const Friction& friction, const boundary::plane& wall,
                                         std::size_t valid, wall_lanes<Groups, Lanes>& lanes, real dt) {
    constexpr bool spins = Friction::has_friction;
    using state = kernel_state_t<typename Friction::history_type>;
    const auto& s = lanes.particle;
    const v3 n = to_v3(wall.normal), v_b = to_v3(wall.velocity), p = to_v3(wall.point);
    const real nx = n.x_, ny = n.y_, nz = n.z_;
    const auto law_k = law;
    const auto friction_k = friction;
    auto& h_rows = lanes.history;
    auto& load = lanes.load;
#pragma omp simd
    for (std::size_t t = 0; t < Lanes; ++t) {
        const v3 x{s.row[srow::x][t], s.row[srow::y][t], s.row[srow::z][t]};
        const real r = s.row[srow::r][t], m = s.row[srow::m][t];
        const real dist = (x - p).dot(n);  // plane::distance
        const bool touch = (t < valid) & (dist < r);
        const real xi = touch ? r - dist : real(0);
        [[maybe_unused]] const real a = dist;  // arm from the centre to the contact point on the surface
        v3 v_rel = v3{s.row[srow::vx][t], s.row[srow::vy][t], s.row[srow::vz][t]} - v_b;
        if constexpr (spins)
            v_rel = surface_velocity(v_rel, a, v3{s.row[srow::wx][t], s.row[srow::wy][t], s.row[srow::wz][t]}, n);
        const basic_contact_frame<v3> frame{v3{nx, ny, nz}, xi, r, m};  // in place: a v3 copied in stops the vectoriser
        [[maybe_unused]] state h{};
        if constexpr (stores_history_v<Friction>) h = {h_rows[0][t], h_rows[1][t], h_rows[2][t]};
        normal_force fn;
        v3 ft{};
        const v3 force = contact_response(law_k, friction_k, frame, v_rel, dt, h, fn, ft);
        if constexpr (stores_history_v<Friction>) {
            const v3 hk = tellin::select(touch, h, v3{});
            h_rows[0][t] = hk.x_;
            h_rows[1][t] = hk.y_;
            h_rows[2][t] = hk.z_;
        }
        if constexpr (spins) {
            const v3 tq = masked(touch, contact_torque(a, n, ft));
            load[3][t] = tq.x_;
            load[4][t] = tq.y_;
            load[5][t] = tq.z_;
        }
        const v3 f = masked(touch, force);
        load[0][t] = f.x_;
        load[1][t] = f.y_;
        load[2][t] = f.z_;
    }
}

}  // namespace tellin
