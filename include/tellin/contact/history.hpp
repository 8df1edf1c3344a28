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
#include <tellin/core/types.hpp>

#include <algorithm>
#include <utility>
#include <vector>

namespace tellin {

namespace detail {
template <class H>
bool is_fresh(const H& h) {
    if constexpr (std::is_same_v<H, vec3>) return h.isZero(0);
    else return h == H{};  // value-initialised
}
}  // namespace detail

template <class H>
class contact_history {
public:
    std::vector<H> values;
    // Eigen's default constructor leaves a vec3 uninitialised: zero explicitly.
    static H fresh() {
        if constexpr (std::is_same_v<H, vec3>) return vec3::Zero();
        else return H{};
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
        std::vector<saved> entries;     // grouped by a, in list order within a group
        std::vector<std::size_t> start;  // entries of id a: [start[a], start[a + 1])
        [[nodiscard]] bool empty() const { return entries.empty(); }
        [[nodiscard]] std::size_t size() const { return entries.size(); }
        [[nodiscard]] std::size_t bytes() const {
            return entries.capacity() * sizeof(saved) + start.capacity() * sizeof(std::size_t);
        }
        [[nodiscard]] const saved* find(particle_id a, particle_id b) const {
            if (a + 1 >= start.size()) return nullptr;
            for (std::size_t s = start[a]; s < start[a + 1]; ++s)
                if (entries[s].b == b) return &entries[s];
            return nullptr;
        }
    };

    /// Collect active entries by id before a rebuild. `pair_ids(k)` gives
    /// the ids (of first, of second) of entry k.
    template <class PairIds>
    [[nodiscard]] saved_set save(PairIds&& pair_ids) const {
        saved_set out;
        save_into(pair_ids, out);
        return out;
    }
    /// The same into `out`, whose buffers are reused: a rebuild allocates
    /// nothing once they have grown (fresh pages cost a fault each, 5 % of
    /// a 128k-particle run when every rebuild allocated them anew).
    template <class PairIds>
    void save_into(PairIds&& pair_ids, saved_set& out) const {
        out.entries.clear();
        out.start.clear();
        auto canonical = [&](std::size_t k) -> saved {
            auto [a, b] = pair_ids(k);
            if (a <= b) return {a, b, values[k]};
            return {b, a, H(-values[k])};
        };
        // two passes over the active entries (count per smaller id, then
        // place), so that no list of them is kept in between
        for (std::size_t k = 0; k < values.size(); ++k) {
            if (detail::is_fresh(values[k])) continue;
            auto [a, b] = pair_ids(k);
            const auto group = std::size_t(std::min(a, b));
            if (group + 2 > out.start.size()) out.start.resize(group + 2, 0);
            ++out.start[group + 1];
        }
        if (out.start.empty()) return;
        for (std::size_t a = 0; a + 1 < out.start.size(); ++a) out.start[a + 1] += out.start[a];
        if (out.start.back() > out.entries.capacity()) out.entries.reserve(out.start.back() + out.start.back() / 8);
        out.entries.resize(out.start.back());
        // start[a] is used as the fill position of group a, then shifted back
        for (std::size_t k = 0; k < values.size(); ++k) {
            if (detail::is_fresh(values[k])) continue;
            const saved e = canonical(k);
            out.entries[out.start[std::size_t(e.a)]++] = e;
        }
        for (std::size_t a = out.start.size() - 1; a > 0; --a) out.start[a] = out.start[a - 1];
        out.start[0] = 0;
    }
    /// Re-attach saved entries to a rebuilt list of m entries.
    template <class PairIds>
    void restore(const saved_set& old, std::size_t m, PairIds&& pair_ids) {
        resize(m);
        if (old.empty()) return;
        #pragma omp parallel for schedule(static) if (parallel_worth(m))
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
    [[nodiscard]] saved_set save(P&&) const { return {}; }
    template <class P>
    void save_into(P&&, saved_set&) const {}
    template <class P>
    void restore(const saved_set&, std::size_t, P&&) {}

private:
    [[no_unique_address]] empty e_;
};

}  // namespace tellin
