#pragma once
// The particle-particle kernel: one block of neighbour-list entries through
// the contact response (contact/response.hpp), lane by lane.
//
// Written without data-dependent branches (selects instead) and with the
// plain v3 vector, so that the loop vectorises: the particles' data come
// staged per lane (core/packed.hpp, stage_block), the law and friction are
// inlined. Lanes that do not touch, and padding lanes >= `valid`, are
// computed with a safe overlap of zero and masked out. The function is not
// inlined, so that full blocks and the padded last block of a pass run the
// same instructions whatever the thread count (bit-identical results).
//
// Loads are written per lane into rows: {fx fy fz} of the force on the first
// particle i and, with torques, {tix tiy tiz} and {tjx tjy tjz} (the torques
// on i and j); the force on j is minus the one on i.
#include <tellin/contact/response.hpp>
#include <tellin/core/packed.hpp>

#include <array>
#include <cmath>
#include <cstddef>

namespace tellin {

/// Rows of a block's loads: the force on i, then (Torques) the torques on
/// i and j, each row one component over the block's lanes.
template <bool Torques, std::size_t Lanes>
struct pair_block_layout {
    static constexpr std::size_t rows = Torques ? 9 : 3;
    static constexpr std::size_t force = 0, torque_i = 3, torque_j = 6;
    using load_rows = real[rows][Lanes];
};

/// Where a block's results go. `history`: the entries' friction histories,
/// read and written in place (policies that store one); `energy`: per entry,
/// the dissipated normal work, the tangential work and the stored tangential
/// energy of this evaluation (Track only).
template <bool Torques, std::size_t Lanes, class History>
struct pair_block_outputs {
    typename pair_block_layout<Torques, Lanes>::load_rows* rows;
    History* history;
    std::array<real, 3>* energy;
};

/// One block of `Lanes` list entries (i = fi[t], j = se[t]); lanes >= valid
/// are padding. `energy` samples the velocities and spins of the energy
/// budget (velocity(i), spin(i), Eigen vectors), read only when Track.
template <bool Track, bool Torques, class Law, class Friction, std::size_t Groups, std::size_t Lanes, class History,
          class EnergySampler>
[[gnu::noinline]] void pair_block_kernel(const Law& law, const Friction& friction, const index_t* __restrict fi,
                                         const index_t* __restrict se, const staged_block<Groups, Lanes>& __restrict si,
                                         const staged_block<Groups, Lanes>& __restrict sj, std::size_t valid,
                                         pair_block_outputs<Torques, Lanes, History> out, real dt,
                                         [[maybe_unused]] const EnergySampler& energy) {
    using layout = pair_block_layout<Torques, Lanes>;
    using state = kernel_state_t<History>;
    using staged = staged_block<Groups, Lanes>;
    auto pos = [](const staged& s, std::size_t t) {
        return v3{s.row[srow::x][t], s.row[srow::y][t], s.row[srow::z][t]};
    };
    auto vel = [](const staged& s, std::size_t t) {
        return v3{s.row[srow::vx][t], s.row[srow::vy][t], s.row[srow::vz][t]};
    };
    [[maybe_unused]] auto spin = [](const staged& s, std::size_t t) {
        if constexpr (Torques)
            return v3{s.row[srow::wx][t], s.row[srow::wy][t], s.row[srow::wz][t]};
        else
            return v3{};
    };
    auto& rows = *out.rows;
    auto put = [&rows](std::size_t c, std::size_t t, const v3& u) {
        rows[c][t] = u.x_;
        rows[c + 1][t] = u.y_;
        rows[c + 2][t] = u.z_;
    };
    // local copies: the stores below cannot change them, so the laws'
    // constants (E* = E / (1 - nu^2), a division) leave the loop
    const auto law_k = law;
    const auto friction_k = friction;
#pragma omp simd
    for (std::size_t t = 0; t < Lanes; ++t) {
        [[maybe_unused]] const std::size_t i = std::size_t(fi[t]), j = std::size_t(se[t]);
        const v3 d = pos(si, t) - pos(sj, t);
        const real ri = si.row[srow::r][t], rj = sj.row[srow::r][t];
        const real rsum = ri + rj;
        const real dist2 = d.squaredNorm();
        const bool touch = (t < valid) & (dist2 < rsum * rsum);
        const real dist = touch ? std::sqrt(dist2) : rsum;  // padding lanes have i = j, dist2 = 0
        const real xi = rsum - dist;                        // 0 where not touching
        const real r_eff = ri * rj / rsum;                  // its own division: off the sqrt chain
        const real mi = si.row[srow::m][t], mj = sj.row[srow::m][t];
        const real m_eff = mi * mj / (mi + mj);
        // built in place: copying a v3 into it stops the vectoriser
        const basic_contact_frame<v3> frame{d * (1 / dist), xi, r_eff, m_eff};
        const v3& n = frame.n;
        // arms from the centres to the contact point
        [[maybe_unused]] const real ai = ri - real(0.5) * xi;
        [[maybe_unused]] const real aj = rj - real(0.5) * xi;
        v3 v_rel = vel(si, t) - vel(sj, t);
        if constexpr (Torques) v_rel = surface_velocity(v_rel, ai, spin(si, t), aj, spin(sj, t), n);
        [[maybe_unused]] state h{};
        if constexpr (Friction::has_friction) h = load_v3(out.history, t);
        normal_force fn;
        v3 ft{};
        const v3 force = contact_response(law_k, friction_k, frame, v_rel, dt, h, fn, ft);
        if constexpr (Track) {
            v3 v_e = to_v3(energy.velocity(i) - energy.velocity(j));
            if constexpr (Torques) v_e = surface_velocity(v_e, ai, to_v3(energy.spin(i)), aj, to_v3(energy.spin(j)), n);
            out.energy[t][0] = touch ? (fn.total - fn.elastic) * (-v_e.dot(n)) * dt : real(0);
            if constexpr (Friction::has_friction) {
                out.energy[t][1] = touch ? -ft.dot(v_e) * dt : real(0);
                out.energy[t][2] = touch ? tangential_spring_energy(fn.tangential_stiffness, h) : real(0);
            }
        }
        if constexpr (Friction::has_friction) {
            store_v3(out.history, t, tellin::select(touch, h, state{}));
            put(layout::torque_i, t, masked(touch, contact_torque(ai, n, ft)));
            put(layout::torque_j, t, masked(touch, contact_torque(aj, n, ft)));
        }
        put(layout::force, t, masked(touch, force));
    }
}

}  // namespace tellin
