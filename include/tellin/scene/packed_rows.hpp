#pragma once
// The packed rows: each particle's position, radius, velocity, mass (and,
// with pair torques, spin) as the contact kernels read them, `groups` quads
// per particle: {x, r}, {v, m}, {w, 0} (core/packed.hpp stages them per lane).
// The integration writes them while x, v and w are in registers, and within
// a run they stand for the store's copy (scene/packed_state.hpp).
//
// This is the one place that knows the layout: pack writes a particle's
// rows, position, velocity and spin read them back.
#include <tellin/core/packed.hpp>
#include <tellin/core/v3.hpp>

#include <cstddef>

namespace tellin {

template <bool Spin>
struct packed_rows {
    static constexpr bool has_spin = Spin;
    static constexpr std::size_t groups = Spin ? 3 : 2;  // quads per particle

    TELLIN_INLINE static void pack(quad* q, std::size_t i, const v3& x, const v3& v, [[maybe_unused]] const v3& w,
                                   real r, real m) {
        quad* p = q + i * groups;
        p[0] = {x.x_, x.y_, x.z_, r};
        p[1] = {v.x_, v.y_, v.z_, m};
        if constexpr (Spin) p[2] = {w.x_, w.y_, w.z_, 0};
    }
    TELLIN_INLINE static v3 position(const quad* q, std::size_t i) {
        const quad& p = q[i * groups];
        return {p.a, p.b, p.c};
    }
    TELLIN_INLINE static v3 velocity(const quad* q, std::size_t i) {
        const quad& p = q[i * groups + 1];
        return {p.a, p.b, p.c};
    }
    TELLIN_INLINE static v3 spin(const quad* q, std::size_t i) {
        static_assert(Spin, "the packed rows hold the spin only with pair torques");
        const quad& p = q[i * groups + 2];
        return {p.a, p.b, p.c};
    }
};

}  // namespace tellin
