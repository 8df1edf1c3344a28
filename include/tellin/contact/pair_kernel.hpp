#pragma once
// The particle-particle kernel: one block of neighbour-list entries through
// the contact response (contact/response.hpp), a register of entries at a
// time.
//
// The particles' data come staged per lane (core/packed.hpp, stage_block);
// the kernel loads them as pairs of SIMD batches (core/simd.hpp: pair_batch,
// twice as wide as the target's register, so that two registers' dependency
// chains interleave) and runs the law and friction on basic_v3<pair_batch>,
// without data-dependent branches (selects instead). Lanes that do not touch,
// and padding lanes >= `valid`, are computed with a safe overlap of zero and
// masked out. Every operation is lane-wise IEEE arithmetic, so a lane's bits
// do not depend on the width or on which lane it is (tests/unit/contact/
// test_lanes.cpp). The function is not inlined, so that full blocks and the
// padded last block of a pass run the same instructions whatever the thread
// count.
//
// With the energy budget tracked (Track) the block runs one entry at a time
// (S = real): the budget samples the particles' velocities by index. The
// arithmetic is the same, and so are the forces.
//
// Loads are written per lane into rows: {fx fy fz} of the force on the first
// particle i and, with torques, {tix tiy tiz} and {tjx tjy tjz} (the torques
// on i and j); the force on j is minus the one on i.
#include <tellin/contact/response.hpp>
#include <tellin/core/packed.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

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

TELLIN_SIMD_WARNINGS_OFF

/// Entries [t, t + lanes_v<S>) of a block: the response of every lane,
/// its loads written to the output rows and its history updated. Returns
/// whether any of them touches.
template <bool Track, bool Torques, class S, class Law, class Friction, std::size_t Groups, std::size_t Lanes,
          class History, class EnergySampler>
TELLIN_INLINE bool pair_lanes(const Law& law, const Friction& friction, [[maybe_unused]] const index_t* __restrict fi,
                              [[maybe_unused]] const index_t* __restrict se, const staged_block<Groups, Lanes>& si,
                              const staged_block<Groups, Lanes>& sj, std::size_t valid,
                              pair_block_outputs<Torques, Lanes, History> out, real dt,
                              [[maybe_unused]] const EnergySampler& energy, std::size_t t) {
    using layout = pair_block_layout<Torques, Lanes>;
    using V = basic_v3<S>;
    using state = kernel_state_t<History, S>;
    using staged = staged_block<Groups, Lanes>;
    auto row = [t](const staged& b, std::size_t c) { return simd::load_lanes<S>(&b.row[c][t]); };
    auto vec = [&row](const staged& b, std::size_t c) { return V{row(b, c), row(b, c + 1), row(b, c + 2)}; };
    auto& rows = *out.rows;
    auto put = [&rows, t](std::size_t c, const V& u) { store_rows_v3(rows[c], rows[c + 1], rows[c + 2], t, u); };
    const V d = vec(si, srow::x) - vec(sj, srow::x);
    const S ri = row(si, srow::r), rj = row(sj, srow::r);
    const S rsum = ri + rj;
    const S dist2 = d.squaredNorm();
    const mask_t<S> touch = (simd::lane_index<S>(t) < S(real(valid))) & (dist2 < rsum * rsum);
    const bool any_touch = simd::any(touch);
    // A register of entries that all lie apart writes what the arithmetic
    // below would (+0 loads, a fresh history) without doing it. The list
    // keeps each tile's entries that touched at its build before those that
    // did not (neighbor::verlet_list::build), so most registers of the
    // second part are skipped: a third of the entries of a dense bed.
    if constexpr (!Track)
        if (!any_touch) {
            // the same stores as at the end, of zeros
            if constexpr (Friction::has_friction) {
                store_v3_lanes<S>(out.history, t, state{});
                put(layout::torque_i, V::Zero());
                put(layout::torque_j, V::Zero());
            }
            put(layout::force, V::Zero());
            return false;
        }
    const S dist = simd::select(touch, simd::sqrt(dist2), rsum);  // padding lanes have i = j, dist2 = 0
    const S xi = rsum - dist;                                     // 0 where not touching
    const S r_eff = ri * rj / rsum;                               // its own division: off the sqrt chain
    const S mi = row(si, srow::m), mj = row(sj, srow::m);
    const S m_eff = mi * mj / (mi + mj);
    const basic_contact_frame<V> frame{d * (S(1) / dist), xi, r_eff, m_eff};
    const V& n = frame.n;
    // arms from the centres to the contact point
    [[maybe_unused]] const S ai = ri - real(0.5) * xi;
    [[maybe_unused]] const S aj = rj - real(0.5) * xi;
    V v_rel = vec(si, srow::vx) - vec(sj, srow::vx);
    if constexpr (Torques) v_rel = surface_velocity(v_rel, ai, vec(si, srow::wx), aj, vec(sj, srow::wx), n);
    [[maybe_unused]] state h{};
    if constexpr (Friction::has_friction) h = load_v3_lanes<S>(out.history, t);
    basic_normal_force<S> fn;
    V ft{};
    const V force = contact_response(law, friction, frame, v_rel, dt, h, fn, ft);
    if constexpr (Track) {
        static_assert(std::is_same_v<S, real>, "the energy budget samples one entry at a time");
        const std::size_t i = std::size_t(fi[t]), j = std::size_t(se[t]);
        v3 v_e = to_v3(energy.velocity(i) - energy.velocity(j));
        if constexpr (Torques) v_e = surface_velocity(v_e, ai, to_v3(energy.spin(i)), aj, to_v3(energy.spin(j)), n);
        out.energy[t] = contact_energy_terms<Friction>(touch, fn, ft, v_e, n, h, dt);
    }
    // Each output is stored as soon as it is computed: computing all of
    // them first (one store helper for both paths) kept them live at once,
    // and the AVX2 build spilled (2-3 % slower, paired).
    if constexpr (Friction::has_friction) {
        store_v3_lanes<S>(out.history, t, select(touch, h, state{}));
        put(layout::torque_i, masked(touch, contact_torque(ai, n, ft)));
        put(layout::torque_j, masked(touch, contact_torque(aj, n, ft)));
    }
    put(layout::force, masked(touch, force));
    return any_touch;
}

/// One block of `Lanes` list entries (i = fi[t], j = se[t]); lanes >= valid
/// are padding. Returns whether any entry touches: a block that returns
/// false wrote +0 loads only, which the caller need not add (a decision of
/// the block's entries, so it is the same for every width and thread
/// count). `energy` samples the velocities and spins of the energy budget
/// (velocity(i), spin(i), Eigen vectors), read only when Track.
template <bool Track, bool Torques, class Law, class Friction, std::size_t Groups, std::size_t Lanes, class History,
          class EnergySampler>
[[gnu::noinline]] bool pair_block_kernel(const Law& law, const Friction& friction, const index_t* __restrict fi,
                                         const index_t* __restrict se, const staged_block<Groups, Lanes>& __restrict si,
                                         const staged_block<Groups, Lanes>& __restrict sj, std::size_t valid,
                                         pair_block_outputs<Torques, Lanes, History> out, real dt,
                                         const EnergySampler& energy) {
    using S = std::conditional_t<Track, real, pair_batch>;
    static_assert(Lanes % lanes_v<pair_batch> == 0, "a block is whole registers");
    // local copies: the stores below cannot change them, so the laws'
    // constants (E* = E / (1 - nu^2), a division) leave the loop
    const auto law_k = law;
    const auto friction_k = friction;
    bool touched = false;
    for (std::size_t t = 0; t < Lanes; t += lanes_v<S>)
        touched |= pair_lanes<Track, Torques, S>(law_k, friction_k, fi, se, si, sj, valid, out, dt, energy, t);
    return touched;
}

TELLIN_SIMD_WARNINGS_ON

}  // namespace tellin
