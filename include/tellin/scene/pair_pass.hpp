#pragma once
// The scene's tiled pair pass, defined out of the class (scene/scene.hpp
// declares these members and keeps the constants and scratch types they
// use): pack the particles' rows, run the tiles of the neighbour list on the
// threads (balanced by each tile's measured cost), each tile's blocks of
// `pair_block` entries through contact/pair_kernel.hpp with their partners
// prefetched, the loads added per tile and, for the entries that cross
// tiles, after it (add_crossing_loads); a tile's particles integrated ahead
// where the step allows it (close_tile). scene/tiles.hpp says why tiles and
// how large.
#include <tellin/scene/scene.hpp>

namespace tellin {

template <class Model, class Int, class Field, class Container, class... Bodies>
inline double scene<Model, Int, Field, Container, Bodies...>::pair_pass(real dt) {
    const std::size_t m = list_.size();
    pack_kernel_particles();
    packed_.evaluation_started();
    const bool record = config.record_pair_forces;
    if (record) pair_force_.resize(m);
    // the tiled pass, or the pass in id order (scene/id_order_pass.hpp)
    auto pass = [&]<bool Track, bool Record>() {
        return by_id_ ? pair_pass_by_id<Track, Record>(dt) : pair_pass_blocks<Track, Record>(dt);
    };
    double in_walls = 0;
    if (config.track_energy) {
        energy_tracker_.reset_pair_terms(m);
        in_walls = record ? pass.template operator()<true, true>() : pass.template operator()<true, false>();
    } else {
        in_walls = record ? pass.template operator()<false, true>() : pass.template operator()<false, false>();
    }
    pair_forces_recorded_ = record;
    return in_walls;
}

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::pack_kernel_particles() {
    packed_.pack(particles, force_v_, force_w_, tile_loop());
}

template <class Model, class Int, class Field, class Container, class... Bodies>
template <bool Track, bool Record>
inline double scene<Model, Int, Field, Container, Bodies...>::pair_pass_blocks(real dt) {
    const std::size_t n = particles.local_count();
    const std::size_t tile = tile_size(n), tiles = (n + tile - 1) / tile;
    const int threads = pair_threads();
    if (scratch_.size() < std::size_t(threads)) scratch_.resize(std::size_t(threads));
    for (auto& sc : scratch_) sc.wall_seconds = sc.ahead_seconds = 0, sc.moved = false;
    // The threads' totals at the end of the pass: the integration ahead's
    // time and moved flag into the scene, the walls' time returned.
    auto totals = [&] {
        double w = 0, a = 0;
        bool moved = false;
        for (const auto& sc : scratch_) w += sc.wall_seconds, a += sc.ahead_seconds, moved |= sc.moved;
        ahead_seconds_ = a / threads;
        packed_.moved_while_ahead(moved);
        return w / threads;
    };
    if (tile_cost_.size() != tiles) {
        tile_cost_.assign(tiles, 1.0);
        tile_seconds_.assign(tiles, 0.0);
    }
    auto run_tiles = [&](std::size_t b, std::size_t e) {
        auto& scratch = scratch_[std::size_t(omp_get_thread_num())];
        for (std::size_t t = b; t < e; ++t) {
            const double t0 = omp_get_wtime();
            pair_tile<Track, Record>(t, scratch, dt);
            tile_seconds_[t] = omp_get_wtime() - t0;
        }
    };
    // by tile, as the tiles and the integration are: a particle's
    // crossing loads are added (and, integrating ahead, the particle
    // integrated) by the thread that summed the rest of its load
    // (written by another core, its cache lines would move twice)
    auto close_tiles = [&](std::size_t b, std::size_t e) {
        auto& scratch = scratch_[std::size_t(omp_get_thread_num())];
        for (std::size_t t = b; t < e; ++t) close_tile(t, scratch);
    };
    if (threads <= 1 || tiles <= 1) {
        // One thread does the tiles in order, so all entries into a tile
        // are done with it: close_tile finishes its particles right away.
        auto& scratch = scratch_[0];
        for (std::size_t t = 0; t < tiles; ++t) {
            pair_tile<Track, Record>(t, scratch, dt);
            close_tile(t, scratch);
        }
        return totals();
    }
    tile_queue_.reset(tiles, threads, tile_shares_);
    cross_queue_.reset(tiles, threads, tile_shares_);
#pragma omp parallel num_threads(threads)
    {
        parallel::for_chunks_in_region(tile_queue_, tiles, 1, run_tiles);
#pragma omp barrier
        parallel::for_chunks_in_region(cross_queue_, tiles, 1, close_tiles);
    }
    // Shares for the next passes, from the tiles' measured times. Which
    // thread does a tile does not change any result.
    for (std::size_t t = 0; t < tiles; ++t) tile_cost_[t] += tile_cost_smoothing * (tile_seconds_[t] - tile_cost_[t]);
    parallel::balance_shares(tile_cost_, threads, tile_shares_, tile_cut_);
    return totals();
}

template <class Model, class Int, class Field, class Container, class... Bodies>
template <bool Track, bool Record>
inline void scene<Model, Int, Field, Container, Bodies...>::pair_tile(std::size_t tile, tile_scratch& scratch,
                                                                      real dt) {
    auto& P = particles;
    const auto* fi = list_.first().data();
    const auto* se = list_.second().data();
    const auto* row = list_.row().data();
    const std::size_t size = tile_size(P.local_count());
    const auto [p0, p1] = tile_bounds(tile);
    const std::size_t sink = p1 - p0;
    scratch.acc.assign(size + 1, particle_load{});
    particle_load* __restrict acc = scratch.acc.data();
    const particle_load* __restrict on_i = scratch.on_i.data();
    const particle_load* __restrict on_j = scratch.on_j.data();
    const auto& rows = scratch.rows;
    auto load_at = [&rows](std::size_t c, std::size_t t) { return vec3(rows[c][t], rows[c + 1][t], rows[c + 2][t]); };
    const std::size_t k_end = std::size_t(row[p1]);
    auto [slot, slot_end] = crossing_.tile_slots(tile);
    for (std::size_t k0 = std::size_t(row[p0]); k0 < k_end; k0 += pair_block) {
        const bool touched = pair_block_at<Track>(fi, se, k0, k_end, dt, scratch);
        const std::size_t count = std::min(pair_block, k_end - k0);
        if constexpr (Record)
            for (std::size_t t = 0; t < count; ++t) pair_force_[k0 + t] = load_at(pair_layout::force, t);
        // the block's crossing entries keep their loads in their slots
        for (; slot < slot_end && crossing_.entry(slot) < k0 + count; ++slot) {
            const std::size_t t = crossing_.entry(slot) - k0;
            if constexpr (pair_torques)
                crossing_.put(slot, load_at(pair_layout::force, t), load_at(pair_layout::torque_j, t));
            else
                crossing_.put(slot, load_at(pair_layout::force, t), vec3());
        }
        if (!touched) continue;  // its loads are +0: nothing to add (pair_block_kernel)
        unstage_loads<load_width, pair_block>(rows, scratch.on_i.data(), scratch.on_j.data());
        for (std::size_t r = 0; r < accumulation_stride; ++r)
            for (std::size_t t = r; t < count; t += accumulation_stride) {
                const std::size_t k = k0 + t;
                const std::size_t j = std::size_t(se[k]);
                add_load(acc[std::size_t(fi[k]) - p0], on_i[t]);
                add_load(acc[j < p1 ? j - p0 : sink], on_j[t]);  // j > i >= p0 always
            }
    }
    for (std::size_t p = p0; p < p1; ++p) store_particle_load(p, acc[p - p0]);
    timed_tile_walls(p0, p1, dt, scratch);
}

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::store_particle_load(std::size_t p,
                                                                                const particle_load& acc) {
    auto& P = particles;
    load_sum<load_width> sum(acc);
    if constexpr (Field::active) {
        const vec3 g = P.mass[p] * field.acceleration();
        sum.add_force(g.x(), g.y(), g.z());
    }
    [[maybe_unused]] real* torque = nullptr;
    if constexpr (pair_torques) torque = P.rot.t[p].data();
    sum.store(P.f[p].data(), torque);
    if constexpr (!pair_torques && has_rotation) P.rot.t[p].setZero();  // frictional walls or bodies add theirs later
}

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::timed_tile_walls(std::size_t p0, std::size_t p1, real dt,
                                                                             tile_scratch& scratch) {
    if constexpr (has_walls)
        if (!walls.empty()) {
            const double w0 = omp_get_wtime();
            tile_walls(p0, p1, dt, scratch.walls);
            scratch.wall_seconds += omp_get_wtime() - w0;
        }
}

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::close_tile(std::size_t t, tile_scratch& scratch) {
    add_crossing_loads(t);
    if constexpr (rows_hold_state) {
        if (!packed_.integrating_ahead()) return;
        const double a0 = omp_get_wtime();
        const auto [p0, p1] = tile_bounds(t);
        scratch.moved |= kick_drift_.template over<true, true, true>(p0, p1);
        scratch.ahead_seconds += omp_get_wtime() - a0;
    }
}

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::add_crossing_loads(std::size_t t) {
    vec3* torque = nullptr;
    if constexpr (pair_torques) torque = particles.rot.t.data();
    crossing_.add_tile(t, particles.f.data(), torque);
}

template <class Model, class Int, class Field, class Container, class... Bodies>
template <bool Track>
inline bool scene<Model, Int, Field, Container, Bodies...>::pair_block_at(const index_t* fi, const index_t* se,
                                                                          std::size_t k0, std::size_t m, real dt,
                                                                          tile_scratch& sc) {
    pair_outputs dst{&sc.rows, nullptr, nullptr};  // per block: summed right away
    if constexpr (stores_history_v<pp_friction>) dst.history = pair_history_.values.data() + k0;
    if constexpr (Track) dst.energy = energy_tracker_.pair_terms_at(k0);
    staged& si = sc.stage_i;
    staged& sj = sc.stage_j;
    if (k0 + pair_block <= m) {
        stage_block(packed_.data(), fi + k0, si);
        stage_block(packed_.data(), se + k0, sj);
        if (k0 + 2 * pair_block <= m) prefetch_partners(se + k0 + pair_block);
        if constexpr (stores_history_v<pp_friction>)
            if (prefetches_history() && k0 + (history_ahead_blocks + 1) * pair_block <= m)
                prefetch_history(dst.history + history_ahead_blocks * pair_block);
        return pair_block_kernel<Track>(fi + k0, se + k0, si, sj, pair_block, dst, dt);
    }
    const std::size_t rest = m - k0;
    std::array<index_t, pair_block> ti{}, tj{};
    std::array<pair_history_type, pair_block> th;
    std::array<std::array<real, 3>, pair_block> te{};
    pair_outputs o{&sc.rows, th.data(), te.data()};  // the loads of padding lanes are zero
    for (std::size_t t = 0; t < rest; ++t) {
        ti[t] = fi[k0 + t];
        tj[t] = se[k0 + t];
        if constexpr (stores_history_v<pp_friction>) th[t] = dst.history[t];
    }
    stage_block(packed_.data(), ti.data(), si);
    stage_block(packed_.data(), tj.data(), sj);
    const bool touched = pair_block_kernel<Track>(ti.data(), tj.data(), si, sj, rest, o, dt);
    for (std::size_t t = 0; t < rest; ++t) {
        if constexpr (stores_history_v<pp_friction>) dst.history[t] = th[t];
        if constexpr (Track) dst.energy[t] = te[t];
    }
    return touched;
}

}  // namespace tellin
