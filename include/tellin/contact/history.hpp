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
    void resize(std::size_t m) { values.assign(m, fresh()); }
    H& operator[](std::size_t k) { return values[k]; }
    [[nodiscard]] std::size_t bytes() const { return values.size() * sizeof(H); }

    struct saved {
        particle_id a, b;
        H h;
    };

    /// Collect active entries by id before a rebuild. `pair_ids(k)` gives
    /// the ids (of first, of second) of entry k.
    template <class PairIds>
    [[nodiscard]] std::vector<saved> save(PairIds&& pair_ids) const {
        std::vector<saved> out;
        for (std::size_t k = 0; k < values.size(); ++k) {
            if (detail::is_fresh(values[k])) continue;
            auto [a, b] = pair_ids(k);
            if (a <= b) out.push_back({a, b, values[k]});
            else out.push_back({b, a, H(-values[k])});
        }
        std::sort(out.begin(), out.end(), [](const saved& l, const saved& r) {
            return l.a != r.a ? l.a < r.a : l.b < r.b;
        });
        return out;
    }

    /// Re-attach saved entries to a rebuilt list of m entries.
    template <class PairIds>
    void restore(const std::vector<saved>& old, std::size_t m, PairIds&& pair_ids) {
        resize(m);
        if (old.empty()) return;
        #pragma omp parallel for schedule(static) if (parallel_worth(m))
        for (std::size_t k = 0; k < m; ++k) {
            auto [a, b] = pair_ids(k);
            const bool flip = a > b;
            if (flip) std::swap(a, b);
            auto it = std::lower_bound(old.begin(), old.end(), std::pair{a, b},
                                       [](const saved& s, const std::pair<particle_id, particle_id>& key) {
                                           return s.a != key.first ? s.a < key.first : s.b < key.second;
                                       });
            if (it != old.end() && it->a == a && it->b == b) values[k] = flip ? H(-it->h) : it->h;
        }
    }
};

/// No history: no storage, no work.
template <>
class contact_history<empty> {
public:
    struct saved {};
    empty& operator[](std::size_t) { return e_; }
    void resize(std::size_t) {}
    [[nodiscard]] std::size_t bytes() const { return 0; }
    template <class P>
    [[nodiscard]] std::vector<saved> save(P&&) const { return {}; }
    template <class P>
    void restore(const std::vector<saved>&, std::size_t, P&&) {}

private:
    [[no_unique_address]] empty e_;
};

}  // namespace tellin
