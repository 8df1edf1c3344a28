#pragma once
// Per-contact history (e.g. the Mindlin tangential displacement), stored in
// the order of a contact list and carried across list rebuilds by particle
// ids, so spatial re-sorting, removal and (later) MPI migration keep it.
//
// Keys: a particle pair is keyed by (min id, max id) and its history is kept
// in that canonical orientation (negated when the list holds the pair the
// other way round); a particle-boundary contact is keyed by the particle id.
// A history equal to its value-initialised state means "no contact": it is
// dropped at the next rebuild, and the scene resets it as soon as a contact
// opens. With an empty history type nothing is stored and nothing is done.
#include <tellin/core/counting_sort.hpp>
#include <tellin/core/types.hpp>

#include <omp.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace tellin {

namespace detail {
template <class H>
bool is_fresh(const H& h) {
    if constexpr (std::is_same_v<H, vec3>)
        return h.isZero(0);
    else
        return h == H{};  // value-initialised
}
}  // namespace detail

/// The workspace of contact_history::save_into (the sort by id), kept by a
/// caller that saves at every rebuild so that it allocates nothing.
struct history_sort_workspace {
    std::vector<index_t> start, order;
    counting_sort_workspace counts;
    [[nodiscard]] std::size_t bytes() const {
        return (start.capacity() + order.capacity() + counts.counts.capacity()) * sizeof(index_t);
    }
};

template <class H>
class contact_history {
public:
    std::vector<H> values;
    // Eigen's default constructor leaves a vec3 uninitialised: zero explicitly.
    static H fresh() {
        if constexpr (std::is_same_v<H, vec3>)
            return vec3::Zero();
        else
            return H{};
    }
    void resize(std::size_t m) { assign_with_headroom(values, m, fresh()); }
    H& operator[](std::size_t k) { return values[k]; }
    [[nodiscard]] std::size_t bytes() const { return values.size() * sizeof(H); }

    struct saved {
        particle_id a, b;
        H h;
    };
    /// The active entries of a list by particle ids, grouped by the smaller
    /// id (a counting sort: no comparison sort, linear in the entries), so
    /// that restore finds an entry by scanning the few of its first id.
    struct saved_set {
        std::vector<saved> entries;  // grouped by a, in list order within a group
        std::vector<index_t> start;  // entries of id a: [start[a], start[a + 1])
        [[nodiscard]] bool empty() const { return entries.empty(); }
        [[nodiscard]] std::size_t size() const { return entries.size(); }
        [[nodiscard]] std::size_t bytes() const {
            return entries.capacity() * sizeof(saved) + start.capacity() * sizeof(index_t);
        }
        /// Adds `extra` (entries with a <= b, as save_into makes them) and
        /// regroups by a. A pair present twice (a contact that two processes
        /// both computed, mpi/grid_domain.hpp) is kept once: both copies
        /// hold the same bits.
        void merge(const std::vector<saved>& extra) {
            if (extra.empty()) return;
            entries.insert(entries.end(), extra.begin(), extra.end());
            auto before = [](const saved& x, const saved& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; };
            std::stable_sort(entries.begin(), entries.end(), before);
            entries.erase(std::unique(entries.begin(), entries.end(),
                                      [](const saved& x, const saved& y) { return x.a == y.a && x.b == y.b; }),
                          entries.end());
            start.assign(std::size_t(entries.back().a) + 2, 0);
            for (const auto& e : entries) ++start[std::size_t(e.a) + 1];
            for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
        }
        [[nodiscard]] const saved* find(particle_id a, particle_id b) const {
            if (a + 1 >= start.size()) return nullptr;
            for (auto s = std::size_t(start[a]); s < std::size_t(start[a + 1]); ++s)
                if (entries[s].b == b) return &entries[s];
            return nullptr;
        }
    };

    /// Collect active entries by id before a rebuild. `pair_ids(k)` gives
    /// the ids (of first, of second) of entry k.
    template <class PairIds>
    [[nodiscard]] saved_set save(PairIds&& pair_ids) const {
        saved_set out;
        history_sort_workspace ws;
        save_into(pair_ids, out, ws);
        return out;
    }
    /// The same into `out`, whose buffers are reused: a rebuild allocates
    /// nothing once they have grown (fresh pages cost a fault each, 5 % of
    /// a 128k-particle run when every rebuild allocated them anew).
    ///
    /// On all threads: the entries are counting-sorted by group (the smaller
    /// id; inactive entries go to one group past the largest id and are
    /// dropped), which is stable, so a group keeps list order whatever the
    /// thread count (serial, it would be a seventh of a rebuild at 128k
    /// particles, with the other thread waiting).
    /// `ws` is the sort's workspace, which one caller can share between all
    /// its saves. `id_bound`, when not 0, bounds every id from above (it
    /// saves a pass).
    template <class PairIds>
    void save_into(PairIds&& pair_ids, saved_set& out, history_sort_workspace& ws, std::size_t id_bound = 0,
                   const parallel_policy& parallel = {}) const {
        out.entries.clear();
        out.start.clear();
        const std::size_t m = values.size();
        auto group_of = [&](std::size_t k) {
            auto [a, b] = pair_ids(k);
            return std::size_t(std::min(a, b));
        };
        if (id_bound == 0) {
#pragma omp parallel for schedule(static) if (parallel.worth(m)) reduction(max : id_bound)
            for (std::size_t k = 0; k < m; ++k)
                if (!detail::is_fresh(values[k])) id_bound = std::max(id_bound, group_of(k) + 1);
            if (id_bound == 0) return;  // no active entry
        }
        const std::size_t inactive = id_bound;
        counting_sort(
            m, inactive + 1, [&](std::size_t k) { return detail::is_fresh(values[k]) ? inactive : group_of(k); },
            ws.start, ws.order, ws.counts, parallel);
        const auto active = std::size_t(ws.start[inactive]);
        if (active > out.entries.capacity()) out.entries.reserve(active + active / 8);
        out.entries.resize(active);
        out.start.assign(ws.start.begin(), ws.start.begin() + std::ptrdiff_t(inactive) + 1);
#pragma omp parallel for schedule(static) if (parallel.worth(active))
        for (std::size_t s = 0; s < active; ++s) {
            const auto k = std::size_t(ws.order[s]);
            auto [a, b] = pair_ids(k);
            out.entries[s] = a <= b ? saved{a, b, values[k]} : saved{b, a, H(-values[k])};
        }
    }
    /// Re-attach saved entries to a rebuilt list of m entries.
    template <class PairIds>
    void restore(const saved_set& old, std::size_t m, PairIds&& pair_ids, const parallel_policy& parallel = {}) {
        resize(m);
        if (old.empty()) return;
#pragma omp parallel for schedule(static) if (parallel.worth(m))
        for (std::size_t k = 0; k < m; ++k) {
            auto [a, b] = pair_ids(k);
            const bool flip = a > b;
            if (flip) std::swap(a, b);
            if (const saved* s = old.find(a, b)) values[k] = flip ? H(-s->h) : s->h;
        }
    }
};

/// No history: no storage, no work.
template <>
class contact_history<empty> {
public:
    struct saved_set {
        [[nodiscard]] bool empty() const { return true; }
        [[nodiscard]] std::size_t size() const { return 0; }
        [[nodiscard]] std::size_t bytes() const { return 0; }
    };
    empty& operator[](std::size_t) { return e_; }
    void resize(std::size_t) {}
    [[nodiscard]] std::size_t bytes() const { return 0; }
    template <class P>
    [[nodiscard]] saved_set save(P&&) const {
        return {};
    }
    template <class P>
    void save_into(P&&, saved_set&, history_sort_workspace&, std::size_t = 0, const parallel_policy& = {}) const {}
    template <class P>
    void restore(const saved_set&, std::size_t, P&&, const parallel_policy& = {}) {}

private:
    [[no_unique_address]] empty e_;
};

}  // namespace tellin
