#pragma once
// The scene's particle rows: the contact kernels' packed copy of every
// particle's x, r, v, m (and w with pair torques; layout in
// scene/packed_rows.hpp), with the state that says which copy is current
// (scene/packed_state.hpp: the transitions the step calls).
//
// The one rule of authority: outside step() and run() the store
// (particles/store.hpp) is current. Within a run the rows may be ahead of
// it (store_lags()), and then they alone are the particles' x, v and w:
// the step reads positions and velocities for contacts through position(),
// velocity() and spin(), and whatever reads the store in a step (a rebuild,
// a part's re-selection, the closing kick, an observer that gathers the
// whole system) calls sync() first, the one call that brings the store
// back. The scene syncs at the end of every step() and run().
#include <tellin/core/packed.hpp>
#include <tellin/core/types.hpp>
#include <tellin/core/v3.hpp>
#include <tellin/scene/packed_rows.hpp>
#include <tellin/scene/packed_state.hpp>

#include <cstddef>
#include <vector>

namespace tellin {

template <bool Spin>
class particle_rows : public packed_state {
public:
    using layout = packed_rows<Spin>;
    static constexpr std::size_t groups = layout::groups;  // quads per particle

    [[nodiscard]] quad* data() { return rows_.data(); }
    [[nodiscard]] const quad* data() const { return rows_.data(); }
    /// Room for n particles' rows (their values are written by pack or the kick-drift).
    void resize(std::size_t n) { rows_.resize(n * groups); }
    /// Whether the rows are sized for n particles.
    [[nodiscard]] bool sized_for(std::size_t n) const { return rows_.size() == n * groups; }
    [[nodiscard]] std::size_t bytes() const { return rows_.size() * sizeof(quad); }

    [[nodiscard]] TELLIN_INLINE vec3 position(std::size_t i) const { return to_vec3(layout::position(data(), i)); }
    [[nodiscard]] TELLIN_INLINE vec3 velocity(std::size_t i) const { return to_vec3(layout::velocity(data(), i)); }
    [[nodiscard]] TELLIN_INLINE vec3 spin(std::size_t i) const { return to_vec3(layout::spin(data(), i)); }

    /// The rows of particles [0, P.size()) from the store's x, r, m and the
    /// velocities the contact laws see (`v`, and `w` with spin), unless they
    /// hold this evaluation's values already (rows_current()).
    /// for_tiles(n, body(b, e)) runs the loop (the scene's thread shares).
    template <class Store, class ForTiles>
    void pack(const Store& P, const vec3* v, [[maybe_unused]] const vec3* w, ForTiles&& for_tiles) {
        if (rows_current() && sized_for(P.size())) return;
        const std::size_t n = P.size();
        resize(n);
        quad* q = data();
        for_tiles(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                v3 wi{};
                if constexpr (Spin) wi = to_v3(w[i]);
                layout::pack(q, i, to_v3(P.x[i]), to_v3(v[i]), wi, P.radius[i], P.mass[i]);
            }
        });
    }

    /// The store's x, v (and w with spin) of the owned particles from the
    /// rows, if it lags behind them; otherwise nothing.
    template <class Store, class ForTiles>
    void sync(Store& P, ForTiles&& for_tiles) {
        if (!store_lags()) return;
        store_synced();
        const quad* q = data();
        for_tiles(P.local_count(), [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                store_v3(P.x.data(), i, layout::position(q, i));
                store_v3(P.v.data(), i, layout::velocity(q, i));
                if constexpr (Spin) store_v3(P.rot.w.data(), i, layout::spin(q, i));
            }
        });
    }

private:
    std::vector<quad> rows_;
};

}  // namespace tellin
