#pragma once
// The pair pass in id order (settings::sum_order::ids), defined out of the
// class (scene/scene.hpp declares these members).
//
// The tiled pass (scene/pair_pass.hpp) adds a particle's pair loads in the
// list's order, which the store's order sets (the Morton sort at each
// rebuild), and computes each pair with the lower store index first. Both
// change when the same particles are stored in another order: the sum of
// three or more loads is not associative, and a pair computed the other way
// round need not give the negated bits (the surface velocity adds the two
// spins' terms in the other order). So a run whose particles are split
// among processes, each with its own store, could not give the bits of one
// process.
//
// In id order both depend on the particles' ids alone:
//   - every entry is computed with the particle of the smaller id first
//     (id_first_, id_second_), and its history is kept in that orientation;
//   - the kernel writes each entry's two load rows to memory (entry_loads_:
//     the first particles' rows, then the second particles'), over blocks
//     of entries on all threads;
//   - each owned particle then adds its rows in its partners' id order
//     (id_sum_row_, id_sum_slot_, built at each rebuild), then the field's
//     force, then its wall contacts wall by wall, as the tiled pass does.
// A particle's force is thus the same for any store order, thread count,
// skin and rebuild history (tests/unit/scene/test_sum_order.cpp). The cost
// is two passes where the tiled one has one, and 128 (frictional) or 64
// bytes per entry through memory (docs/performance/sum_order.md). The two
// orders give different bits for the same run (their difference is in the
// same page).
#include <tellin/scene/scene.hpp>

#include <algorithm>
#include <utility>
#include <vector>

namespace tellin {

template <class Model, class Int, class Field, class Container, class... Bodies>
inline void scene<Model, Int, Field, Container, Bodies...>::orient_pairs() {
    by_id_ = in_id_order();
    if (!by_id_) {
        id_first_.clear(), id_second_.clear(), id_sum_row_.clear(), id_sum_slot_.clear();
        id_row_.clear(), id_entry_.clear();
        return;
    }
    const auto& id = particles.id;
    const auto& fi = list_.first();
    const auto& se = list_.second();
    const std::size_t m = list_.size(), n = particles.local_count();
    const std::size_t pad = padded_entries();  // entry_loads_: [0, pad) first, then second
    id_first_.resize(m);
    id_second_.resize(m);
#pragma omp parallel for schedule(static) if (config.parallel.worth(m))
    for (std::size_t k = 0; k < m; ++k) {
        const bool keep = id[std::size_t(fi[k])] < id[std::size_t(se[k])];
        id_first_[k] = keep ? fi[k] : se[k];
        id_second_[k] = keep ? se[k] : fi[k];
    }
    // each owned particle's entries: those it is first of in the list (by
    // particle: a list restored from a tiled run keeps its touching-first
    // order, neighbor/verlet_list.hpp), and (the transpose) those it is second of
    counting_sort(
        m, particles.size(), [&](std::size_t k) { return fi[k]; }, id_row_, id_entry_, id_sort_, config.parallel);
    const auto& row = id_row_;
    const auto& trow = list_.transpose_row();
    const auto& tent = list_.transpose_entries();
    id_sum_row_.assign(n + 1, 0);
    for (std::size_t p = 0; p < n; ++p)
        id_sum_row_[p + 1] = id_sum_row_[p] + (row[p + 1] - row[p]) + (trow[p + 1] - trow[p]);
    id_sum_slot_.resize(std::size_t(id_sum_row_[n]));
#pragma omp parallel if (config.parallel.worth(n))
    {
        std::vector<std::pair<particle_id, index_t>> mine;  // (partner's id, slot)
#pragma omp for schedule(static)
        for (std::size_t p = 0; p < n; ++p) {
            mine.clear();
            auto add = [&](std::size_t k, std::size_t partner) {
                const bool first = std::size_t(id_first_[k]) == p;
                mine.emplace_back(id[partner], index_t(first ? k : pad + k));
            };
            for (auto e = std::size_t(row[p]); e < std::size_t(row[p + 1]); ++e) {
                const auto k = std::size_t(id_entry_[e]);
                add(k, std::size_t(se[k]));
            }
            for (auto t = std::size_t(trow[p]); t < std::size_t(trow[p + 1]); ++t) {
                const auto k = std::size_t(tent[t]);
                add(k, std::size_t(fi[k]));
            }
            std::sort(mine.begin(), mine.end());  // ids are unique: by partner id alone
            for (std::size_t s = 0; s < mine.size(); ++s)
                id_sum_slot_[std::size_t(id_sum_row_[p]) + s] = mine[s].second;
        }
    }
}

template <class Model, class Int, class Field, class Container, class... Bodies>
template <bool Track, bool Record>
inline double scene<Model, Int, Field, Container, Bodies...>::pair_pass_by_id(real dt) {
    auto& P = particles;
    const std::size_t m = list_.size(), pad = padded_entries();
    entry_loads_.resize(2 * pad);
    const int threads = pair_threads();
    if (scratch_.size() < std::size_t(threads)) scratch_.resize(std::size_t(threads));
    for (auto& sc : scratch_) sc.wall_seconds = 0;
    const auto* fi = list_.first().data();
    const index_t* a = id_first_.data();
    const index_t* b = id_second_.data();
    particle_load* on_first = entry_loads_.data();
    particle_load* on_second = entry_loads_.data() + pad;
    const auto blocks = std::ptrdiff_t(pad / pair_block);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::ptrdiff_t blk = 0; blk < blocks; ++blk) {
        auto& sc = scratch_[std::size_t(omp_get_thread_num())];
        const std::size_t k0 = std::size_t(blk) * pair_block;
        pair_block_at<Track>(a, b, k0, m, dt, sc);
        if constexpr (Record) {
            // in the list's orientation, as for_each_pair_contact reads them
            const std::size_t count = std::min(pair_block, m - k0);
            for (std::size_t t = 0; t < count; ++t) {
                const vec3 f(sc.rows[pair_layout::force][t], sc.rows[pair_layout::force + 1][t],
                             sc.rows[pair_layout::force + 2][t]);
                pair_force_[k0 + t] = a[k0 + t] == fi[k0 + t] ? f : vec3(-f);
            }
        }
        unstage_loads<load_width, pair_block>(sc.rows, on_first + k0, on_second + k0);
    }
    const std::size_t n = P.local_count(), tiles = (n + tile_size(n) - 1) / tile_size(n);
    const index_t* row = id_sum_row_.data();
    const index_t* slot = id_sum_slot_.data();
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::ptrdiff_t t = 0; t < std::ptrdiff_t(tiles); ++t) {
        auto& sc = scratch_[std::size_t(omp_get_thread_num())];
        const auto [p0, p1] = tile_bounds(std::size_t(t));
        for (std::size_t p = p0; p < p1; ++p) {
            particle_load acc{};
            for (auto s = std::size_t(row[p]); s < std::size_t(row[p + 1]); ++s)
                add_load(acc, entry_loads_[std::size_t(slot[s])]);
            store_particle_load(p, acc);
        }
        timed_tile_walls(p0, p1, dt, sc);
    }
    ahead_seconds_ = 0;
    packed_.moved_while_ahead(false);
    double w = 0;
    for (const auto& sc : scratch_) w += sc.wall_seconds;
    return w / threads;
}

}  // namespace tellin
