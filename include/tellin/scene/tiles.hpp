#pragma once
// The tiles of the pair pass and the loads that cross between them.
#include <tellin/core/types.hpp>
#include <tellin/core/v3.hpp>
#include <tellin/neighbor/verlet_list.hpp>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace tellin {

// The pair pass works on tiles: fixed ranges of pair_pass_tile_size(n)
// particles (the list keeps a tile's entries contiguous: by first
// particle, the pairs that touched at the build first,
// neighbor/verlet_list.hpp). A thread runs the kernel over a tile's
// entries a block at a time and adds each block's loads at once into per-tile
// accumulators in its cache: first particle always, second particle
// when it is in the same tile. An entry whose second particle lies in a
// later tile (5-7 % in the dense beds of 32k-512k, 12 % at 8k) leaves
// its load in a slot of its own, and those particles add them in list
// order (crossing_loads::add_to) once all earlier tiles are done: after the
// tiles on several threads, right after their own tile on one
// (close_tile). Every particle's sum thus has one fixed order,
// set by the list and the tile size, not by the threads: results are
// bit-identical for any thread count. Tiles go to threads through
// parallel::chunk_queue (own share first, then stealing).
//
// No load of an entry inside a tile goes through memory, unless the step
// records pair forces for output (Record): per-pair buffers for all loads
// plus a gather pass would move 72 bytes per entry through memory three
// times.
//
// A particle's accumulator is one row {f, 0, t, 0} (core/packed.hpp:
// load_row): an entry adds one row to each of its particles, where
// three-vectors took four read-modify-writes of 24 bytes. Within a block
// the entries are added in the order t = 0, 8, 16, ..., 1, 9, ...: the
// entries of one particle are consecutive in the list (in each of the
// tile's two parts), and added one after the other each waited for the
// previous add to its accumulator
// to reach memory; the two together gain what neither gains alone
// (a stride of 16 is as good as 8, 4 is worse).
// Larger tiles leave fewer entries crossing into a later tile, and a
// tile's accumulators need not fit in the cache: the entries reach
// them in Morton order, so only a window is in use at a time. But two
// threads need enough tiles to balance their shares. So a bed is cut into
// at least min_tiles tiles (when they hold at least min_tile_particles)
// and tiles of at most max_tile_particles. (The pairings behind these
// numbers: docs/performance/README.md.)
inline constexpr std::size_t max_tile_particles = 16384;
inline constexpr std::size_t min_tiles = 16;
inline constexpr std::size_t min_tile_particles = 2048;
// The tiles split the owned particles into equal ranges, in a multiple
// of 4 tiles: with a short last tile, the thread that has it waited for
// the other at 32k particles (5 % of a step), and 3 tiles for 2 threads
// made the tiny preset 24 % slower. It depends on the particle count
// alone, so results do not depend on the threads.
inline std::size_t pair_pass_tile_size(std::size_t n) {
    auto tiles_of = [n](std::size_t size) { return (n + size - 1) / size; };
    const std::size_t tiles =
        std::max<std::size_t>({1, tiles_of(max_tile_particles), std::min(min_tiles, tiles_of(min_tile_particles))});
    const std::size_t even = (tiles + 3) / 4 * 4;
    return std::max<std::size_t>(1, (n + even - 1) / even);
}

/// The list entries whose second particle lies in a later tile than the
/// first ("crossing" entries), and their loads. The tile that computes such
/// an entry leaves its load in a slot (put); the slots are numbered in list
/// order, tile t's from tile_slots(t).first. For each owned particle p the
/// crossing entries where it is second, in list order (the transpose is
/// ordered), are positions [row[p], row[p + 1]) of the stored loads, and
/// slot s's load goes to position dest[s]: add_to(p) then reads them in
/// order. (Kept in slot order, that pass read them scattered; 5 % of a 32k
/// step on 2 threads.)
template <bool Torques>
class crossing_loads {
public:
    /// For the list over n owned particles in tiles of `tile` particles.
    void build(const neighbor::verlet_list& list, std::size_t n, std::size_t tile) {
        row_.assign(n + 1, 0);
        dest_.clear();
        particles_.clear();
        const std::size_t tiles = (n + tile - 1) / tile;
        tile_particles_.assign(tiles + 1, 0);
        if (list.row().size() < n + 1) return;  // no list yet (a checkpoint before the first step)
        const auto* fi = list.first().data();
        const auto* se = list.second().data();
        const auto* row = list.row().data();
        const auto* trow = list.transpose_row().data();
        const auto* tent = list.transpose_entries().data();
        // An entry crosses when its second particle lies beyond its first's
        // tile (second > first always): compared with the tile's bounds, not
        // by dividing indices by the tile size (a 64-bit division per entry
        // and pass would be most of this function's time).
        assign_with_headroom(slot_of_entry_, list.size(), 0);
        tile_start_.assign(tiles + 1, 0);
        entry_.clear();
        for (std::size_t t = 0; t < tiles; ++t) {
            tile_start_[t] = index_t(entry_.size());
            const std::size_t p_end = std::min(n, (t + 1) * tile);
            const std::size_t k1 = std::size_t(row[p_end]);
            for (std::size_t k = std::size_t(row[t * tile]); k < k1; ++k)
                if (std::size_t(se[k]) >= p_end) {
                    slot_of_entry_[k] = index_t(entry_.size());
                    entry_.push_back(index_t(k));
                }
        }
        const auto slot = index_t(entry_.size());
        tile_start_[tiles] = slot;
        assign_with_headroom(force_, std::size_t(slot), vec3::Zero());
        if constexpr (Torques) assign_with_headroom(torque_, std::size_t(slot), vec3::Zero());
        // as second particle p: the entry crosses when its first lies before p's tile
        auto tile_begin = [tile](std::size_t p) { return p - p % tile; };
        for (std::size_t p = 0; p < n; ++p) {
            const std::size_t p_begin = tile_begin(p);
            index_t c = 0;
            for (index_t s = trow[p]; s < trow[p + 1]; ++s) c += std::size_t(fi[std::size_t(tent[s])]) < p_begin;
            row_[p + 1] = row_[p] + c;
            if (c > 0) particles_.push_back(index_t(p));
        }
        tile_particles_[tiles] = index_t(particles_.size());
        for (std::size_t t = 0; t < tiles; ++t)
            tile_particles_[t] =
                index_t(std::lower_bound(particles_.begin(), particles_.end(), index_t(t * tile)) - particles_.begin());
        dest_.resize(std::size_t(slot));
        for (std::size_t c = 0; c < particles_.size(); ++c) {
            const auto p = std::size_t(particles_[c]);
            const std::size_t p_begin = tile_begin(p);
            index_t o = row_[p];
            for (index_t s = trow[p]; s < trow[p + 1]; ++s)
                if (const auto k = std::size_t(tent[s]); std::size_t(fi[k]) < p_begin)
                    dest_[std::size_t(slot_of_entry_[k])] = o++;
        }
    }

    /// Number of crossing entries.
    [[nodiscard]] std::size_t size() const { return dest_.size(); }
    /// The slots [first, second) of tile t's crossing entries, in list order.
    [[nodiscard]] std::pair<std::size_t, std::size_t> tile_slots(std::size_t t) const {
        return {std::size_t(tile_start_[t]), std::size_t(tile_start_[t + 1])};
    }
    /// The list entry of a slot.
    [[nodiscard]] std::size_t entry(std::size_t slot) const { return std::size_t(entry_[slot]); }
    /// Keep a slot's load (the force and, with torques, the torque on its second particle).
    TELLIN_INLINE void put(std::size_t slot, const vec3& force_on_first,
                           [[maybe_unused]] const vec3& torque_on_second) {
        const std::size_t d = std::size_t(dest_[slot]);
        force_[d] = force_on_first;
        if constexpr (Torques) torque_[d] = torque_on_second;
    }
    /// Add the loads of the crossing entries into particle p (their second
    /// particle), in list order: the force on p is minus the force on the first.
    void add_to(std::size_t p, vec3* f, [[maybe_unused]] vec3* torque) const {
        const std::size_t s0 = std::size_t(row_[p]), s1 = std::size_t(row_[p + 1]);
        v3 fp = load_v3(f, p);
        for (std::size_t s = s0; s < s1; ++s) fp -= load_v3(force_.data(), s);
        store_v3(f, p, fp);
        if constexpr (Torques) {
            v3 t = load_v3(torque, p);
            for (std::size_t s = s0; s < s1; ++s) t += load_v3(torque_.data(), s);
            store_v3(torque, p, t);
        }
    }
    /// Add the crossing loads of the particles of tile t (f and torque as add_to).
    void add_tile(std::size_t t, vec3* f, vec3* torque) const {
        const std::size_t c0 = std::size_t(tile_particles_[t]), c1 = std::size_t(tile_particles_[t + 1]);
        for (std::size_t c = c0; c < c1; ++c) add_to(std::size_t(particles_[c]), f, torque);
    }
    [[nodiscard]] std::size_t bytes() const {
        return (force_.size() + torque_.size()) * sizeof(vec3) +
               (slot_of_entry_.size() + tile_start_.size() + entry_.size() + row_.size() + dest_.size() +
                particles_.size()) *
                   sizeof(index_t) +
               tile_particles_.capacity() * sizeof(index_t);
    }

private:
    std::vector<index_t> row_, dest_, particles_, slot_of_entry_, tile_start_, entry_, tile_particles_;
    std::vector<vec3> force_, torque_;  // loads of the crossing entries, in row_ order
};

}  // namespace tellin
