#pragma once
// The particle data the pair kernel reads, packed per particle, and its
// transposition into per-lane arrays for one block of list entries.
//
// The pair kernel reads, for both particles of each entry, position,
// radius, velocity, mass and (with friction) angular velocity: 22 doubles
// from five arrays. Loaded lane by lane from the particle store's arrays
// (this CPU's gathers are slower than scalar loads) that is ~300 scalar
// loads and inserts per 8 entries, most of the kernel's instructions, and
// five cache lines per particle. Packed as groups of four doubles
//   {x, y, z, r}, {vx, vy, vz, m}, {wx, wy, wz, 0}
// a particle is 64 or 96 contiguous bytes, and 8 lanes of one group are
// 8 256-bit loads and a 4x8 transposition in registers (stage_block).
#include <tellin/core/types.hpp>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <cstddef>

namespace tellin {

struct alignas(32) quad {
    real a = 0, b = 0, c = 0, d = 0;
};

/// Components of the staged block: group g's four doubles are rows 4g..4g+3.
struct srow {
    static constexpr std::size_t x = 0, y = 1, z = 2, r = 3, vx = 4, vy = 5, vz = 6, m = 7, wx = 8, wy = 9, wz = 10;
};

/// Per-lane arrays of `Groups` groups for a block of `Lanes` entries.
template <std::size_t Groups, std::size_t Lanes>
struct staged_block {
    alignas(64) real row[4 * Groups][Lanes];
};

// GCC 12's AVX-512 headers start some intrinsics from an undefined
// register (`__m512d __Y = __Y;`), which -Wmaybe-uninitialized reports
// where they are inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

/// out.row[4g + c][t] = packed[idx[t] * Groups + g] component c, for t < Lanes.
/// Lanes must be a multiple of 8.
template <std::size_t Groups, std::size_t Lanes>
TELLIN_INLINE void stage_block(const quad* __restrict packed, const index_t* __restrict idx,
                               staged_block<Groups, Lanes>& out) {
    static_assert(Lanes % 8 == 0);
#if defined(__AVX512F__)
    // per 8 lanes and group: rows r0..r7 = lane t's {a b c d}; pairs of rows
    // into zmm, unpack within 128-bit lanes, then one two-source permute per
    // component (see the layout comments)
    const __m512i pick_ac_lo = _mm512_set_epi64(13, 9, 12, 8, 5, 1, 4, 0);   // a0..a7 / b0..b7
    const __m512i pick_ac_hi = _mm512_set_epi64(15, 11, 14, 10, 7, 3, 6, 2);  // c0..c7 / d0..d7
    for (std::size_t t0 = 0; t0 < Lanes; t0 += 8) {
        const quad* p[8];
        for (std::size_t l = 0; l < 8; ++l) p[l] = packed + std::size_t(idx[t0 + l]) * Groups;
        for (std::size_t g = 0; g < Groups; ++g) {
            auto row = [&](std::size_t l) { return _mm256_load_pd(&p[l][g].a); };
            // z01 = [a0 b0 | c0 d0 | a1 b1 | c1 d1] (128-bit lanes)
            const __m512d z01 = _mm512_insertf64x4(_mm512_zextpd256_pd512(row(0)), row(1), 1);
            const __m512d z23 = _mm512_insertf64x4(_mm512_zextpd256_pd512(row(2)), row(3), 1);
            const __m512d z45 = _mm512_insertf64x4(_mm512_zextpd256_pd512(row(4)), row(5), 1);
            const __m512d z67 = _mm512_insertf64x4(_mm512_zextpd256_pd512(row(6)), row(7), 1);
            // lo0 = [a0 a2 c0 c2 a1 a3 c1 c3], hi0 = [b0 b2 d0 d2 b1 b3 d1 d3]
            const __m512d lo0 = _mm512_unpacklo_pd(z01, z23), hi0 = _mm512_unpackhi_pd(z01, z23);
            const __m512d lo1 = _mm512_unpacklo_pd(z45, z67), hi1 = _mm512_unpackhi_pd(z45, z67);
            _mm512_store_pd(&out.row[4 * g + 0][t0], _mm512_permutex2var_pd(lo0, pick_ac_lo, lo1));
            _mm512_store_pd(&out.row[4 * g + 1][t0], _mm512_permutex2var_pd(hi0, pick_ac_lo, hi1));
            _mm512_store_pd(&out.row[4 * g + 2][t0], _mm512_permutex2var_pd(lo0, pick_ac_hi, lo1));
            _mm512_store_pd(&out.row[4 * g + 3][t0], _mm512_permutex2var_pd(hi0, pick_ac_hi, hi1));
        }
    }
#else
    for (std::size_t t = 0; t < Lanes; ++t) {
        const quad* p = packed + std::size_t(idx[t]) * Groups;
        for (std::size_t g = 0; g < Groups; ++g) {
            out.row[4 * g + 0][t] = p[g].a;
            out.row[4 * g + 1][t] = p[g].b;
            out.row[4 * g + 2][t] = p[g].c;
            out.row[4 * g + 3][t] = p[g].d;
        }
    }
#endif
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace tellin
