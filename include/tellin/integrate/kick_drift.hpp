#pragma once
// The opening kick-drift of a step over the particles' arrays: with Fuse
// the previous step's closing kick first (one pass for both within a run),
// with Pack the packed rows written while x, v and w are in registers
// (scene/packed_rows.hpp), with FromPacked x, v and w read from and written
// to those rows alone (the store lags; scene/packed_state.hpp). The
// integrator policy (integrate/concepts.hpp) supplies the arithmetic.
#include <tellin/core/packed.hpp>
#include <tellin/core/v3.hpp>

#include <cstddef>
#include <cstdint>

namespace tellin::integrate {

// The opening kick-drift of particle i (with the previous step's
// closing kick first when Fuse), as one pass over the particles or, in
// a pair pass that integrates ahead, tile by tile: the pointers are
// hoisted here because through the vectors the compiler must assume
// each store may move their data and reloads them every particle (it
// made this pass 16 % of a 32k-particle step). Returns whether i moved
// more than skin/2 since the list was built (or is not finite).
template <class Int, bool Rotation, class Rows>
struct kick_drift {
    // particles ahead whose packed rows are claimed for writing; 8 gained less, 64 the same
    static constexpr std::size_t claim_ahead = 32;

    real* __restrict x;
    real* __restrict v;
    const real* __restrict f;
    const real* __restrict inv_m;
    const real* __restrict x0;
    const real* __restrict r;
    const real* __restrict m;
    real* __restrict w;
    const real* __restrict tq;
    const real* __restrict inv_i;
    quad* packed;
    real dt, lim2;

    TELLIN_INLINE static v3 load(const real* a, std::size_t i) { return v3{a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }
    TELLIN_INLINE static void store(real* a, std::size_t i, const v3& u) {
        a[3 * i] = u.x_;
        a[3 * i + 1] = u.y_;
        a[3 * i + 2] = u.z_;
    }
    template <bool Fuse, bool Pack, bool FromPacked>
    TELLIN_INLINE bool operator()(std::size_t i) const {
        const v3 a = load(f, i) * inv_m[i];
        v3 vi, xi;
        if constexpr (FromPacked) {
            xi = Rows::position(packed, i);
            vi = Rows::velocity(packed, i);
        } else {
            vi = load(v, i);
            xi = load(x, i);
        }
        if constexpr (Fuse) Int::end(vi, a, dt);
        Int::begin(xi, vi, a, dt);
        if constexpr (!FromPacked) {
            store(v, i, vi);
            store(x, i, xi);
        }
        const bool moved = !((xi - load(x0, i)).squaredNorm() <= lim2);  // NaN counts as moved
        [[maybe_unused]] v3 wi{};
        if constexpr (Rotation) {
            const v3 alpha = load(tq, i) * inv_i[i];
            if constexpr (FromPacked)
                wi = Rows::spin(packed, i);
            else
                wi = load(w, i);
            if constexpr (Fuse) Int::end_spin(wi, alpha, dt);
            Int::begin_spin(wi, alpha, dt);
            if constexpr (!FromPacked) store(w, i, wi);
        }
        if constexpr (Pack) {
            // Claim the packed row ahead of its store: the pair pass of
            // the thread with the neighbouring particles has read it,
            // and a store to a line that another core holds waits for
            // that copy's invalidation (+3-5 % on 2 threads).
            // (an address, not a pointer into the array: near the end it lies past it)
            const auto ahead =
                reinterpret_cast<std::uintptr_t>(packed) + (i + claim_ahead) * Rows::groups * sizeof(quad);
            __builtin_prefetch(reinterpret_cast<const void*>(ahead), 1, 3);
            __builtin_prefetch(reinterpret_cast<const void*>(ahead + 64), 1, 3);
            Rows::pack(packed, i, xi, vi, wi, r[i], m[i]);
        }
        return moved;
    }
    // Particles [b, e); whether any of them moved.
    template <bool Fuse, bool Pack, bool FromPacked>
    TELLIN_INLINE bool over(std::size_t b, std::size_t e) const {
        const kick_drift k = *this;  // a local copy: the stores cannot change its pointers
        bool mv = false;
        for (std::size_t i = b; i < e; ++i) mv |= k.template operator()<Fuse, Pack, FromPacked>(i);
        return mv;
    }
};

}  // namespace tellin::integrate
