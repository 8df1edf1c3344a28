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

#include <tellin/core/simd.hpp>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include <cstddef>
#include <type_traits>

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
// register (`__m512d __Y = __Y;`), which -Wmaybe-uninitialized and
// -Wuninitialized report where they are inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

#if defined(__AVX__) && !defined(__AVX512F__)
/// A 4 x 4 transposition of doubles in 256-bit registers: c[k][l] = r[l][k]
/// (two rounds, unpack within the 128-bit halves, then swap halves).
TELLIN_INLINE void transpose4(const __m256d (&r)[4], __m256d (&c)[4]) {
    const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]);  // r0[0] r1[0] r0[2] r1[2]
    const __m256d t1 = _mm256_unpackhi_pd(r[0], r[1]);  // r0[1] r1[1] r0[3] r1[3]
    const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]);
    const __m256d t3 = _mm256_unpackhi_pd(r[2], r[3]);
    c[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
    c[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
    c[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
    c[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}
#endif

// Targets whose SIMD batch is two doubles (SSE2 to SSE4.2, NEON64): the
// packing's transpositions through xsimd's zip_lo / zip_hi. AVX and AVX-512
// have their own (xsimd 8 has no cross-register permutation wider than a zip).
#if !defined(__AVX__) && !defined(XSIMD_NO_SUPPORTED_ARCHITECTURE) && (defined(__SSE2__) || defined(__aarch64__))
#define TELLIN_PACKED_TWO_LANES 1
#else
#define TELLIN_PACKED_TWO_LANES 0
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
    const __m512i pick_ac_lo = _mm512_set_epi64(13, 9, 12, 8, 5, 1, 4, 0);    // a0..a7 / b0..b7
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
#elif defined(__AVX__)
    // per 4 lanes and group: the four quads, one 256-bit register each,
    // transposed into the four components
    for (std::size_t t0 = 0; t0 < Lanes; t0 += 4) {
        const quad* p[4];
        for (std::size_t l = 0; l < 4; ++l) p[l] = packed + std::size_t(idx[t0 + l]) * Groups;
        for (std::size_t g = 0; g < Groups; ++g) {
            const __m256d r[4] = {_mm256_load_pd(&p[0][g].a), _mm256_load_pd(&p[1][g].a), _mm256_load_pd(&p[2][g].a),
                                  _mm256_load_pd(&p[3][g].a)};
            __m256d c[4];
            transpose4(r, c);
            for (std::size_t k = 0; k < 4; ++k) _mm256_store_pd(&out.row[4 * g + k][t0], c[k]);
        }
    }
#elif TELLIN_PACKED_TWO_LANES
    // per 2 lanes and group: each quad as two 2-lane registers {a b}, {c d},
    // interleaved into the four components
    using B = real_batch;
    for (std::size_t t0 = 0; t0 < Lanes; t0 += 2) {
        const quad* p0 = packed + std::size_t(idx[t0]) * Groups;
        const quad* p1 = packed + std::size_t(idx[t0 + 1]) * Groups;
        for (std::size_t g = 0; g < Groups; ++g) {
            const B ab0 = B::load_aligned(&p0[g].a), cd0 = B::load_aligned(&p0[g].c);
            const B ab1 = B::load_aligned(&p1[g].a), cd1 = B::load_aligned(&p1[g].c);
            xsimd::zip_lo(ab0, ab1).store_aligned(&out.row[4 * g + 0][t0]);
            xsimd::zip_hi(ab0, ab1).store_aligned(&out.row[4 * g + 1][t0]);
            xsimd::zip_lo(cd0, cd1).store_aligned(&out.row[4 * g + 2][t0]);
            xsimd::zip_hi(cd0, cd1).store_aligned(&out.row[4 * g + 3][t0]);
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

/// The loads of one block of entries as the tile accumulation adds them:
/// per entry, one row of Width doubles for its first particle,
/// {fx fy fz 0 [tx ty tz 0]}, and one for its second, {-fx -fy -fz 0 [tx ty tz 0]}
/// (the torques on i and on j differ). Width 8 (with torques) is one
/// 512-bit register, width 4 one 256-bit register.
template <std::size_t Width>
struct alignas(8 * Width) load_row {
    static_assert(Width == 4 || Width == 8);
    real v[Width];
};

/// The kernel's per-lane output rows, rows[c][t] for component c of
/// {fx fy fz [tix tiy tiz tjx tjy tjz]}, turned into load rows per entry:
/// on_i[t] = {f, 0, t_i, 0}, on_j[t] = {-f, 0, t_j, 0} (Width 8), or
/// {f, 0} and {-f, 0} (Width 4). Lanes must be a multiple of 8.
template <std::size_t Width, std::size_t Lanes>
TELLIN_INLINE void unstage_loads(const real (&rows)[Width == 8 ? 9 : 3][Lanes], load_row<Width>* __restrict on_i,
                                 load_row<Width>* __restrict on_j) {
    static_assert(Lanes % 8 == 0);
#if defined(__AVX512F__)
    // an 8 x 8 transposition: rows r0..r7 (one component, 8 lanes each) to
    // columns (one lane, 8 components each), in three rounds of shuffles
    auto transpose8 = [](const __m512d(&r)[8], load_row<Width>* out) {
        __m512d t[8], u[8];
        for (int a = 0; a < 8; a += 2) {
            t[a] = _mm512_unpacklo_pd(r[a], r[a + 1]);      // r_a[0] r_a+1[0] r_a[2] r_a+1[2] ...
            t[a + 1] = _mm512_unpackhi_pd(r[a], r[a + 1]);  // r_a[1] r_a+1[1] r_a[3] r_a+1[3] ...
        }
        for (int a = 0; a < 8; a += 4)
            for (int b = 0; b < 2; ++b) {
                u[a + b] = _mm512_shuffle_f64x2(t[a + b], t[a + b + 2], 0x88);      // 128-bit lanes 0, 2 of each
                u[a + b + 2] = _mm512_shuffle_f64x2(t[a + b], t[a + b + 2], 0xdd);  // lanes 1, 3
            }
        for (int c = 0; c < 4; ++c) {
            const __m512d lo = _mm512_shuffle_f64x2(u[c], u[c + 4], 0x88),
                          hi = _mm512_shuffle_f64x2(u[c], u[c + 4], 0xdd);
            if constexpr (Width == 8) {
                _mm512_store_pd(out[c].v, lo);
                _mm512_store_pd(out[c + 4].v, hi);
            } else {
                _mm256_store_pd(out[c].v, _mm512_castpd512_pd256(lo));
                _mm256_store_pd(out[c + 4].v, _mm512_castpd512_pd256(hi));
            }
        }
    };
    const __m512d zero = _mm512_setzero_pd();
    for (std::size_t t0 = 0; t0 < Lanes; t0 += 8) {
        auto ld = [&](std::size_t c) { return _mm512_load_pd(&rows[c][t0]); };
        const __m512d fx = ld(0), fy = ld(1), fz = ld(2);
        const __m512d sign = _mm512_set1_pd(-0.0);  // -f exactly (a - f = a + (-f) in IEEE arithmetic)
        const __m512d nfx = _mm512_xor_pd(fx, sign), nfy = _mm512_xor_pd(fy, sign), nfz = _mm512_xor_pd(fz, sign);
        if constexpr (Width == 8) {
            transpose8({fx, fy, fz, zero, ld(3), ld(4), ld(5), zero}, on_i + t0);
            transpose8({nfx, nfy, nfz, zero, ld(6), ld(7), ld(8), zero}, on_j + t0);
        } else {
            transpose8({fx, fy, fz, zero, zero, zero, zero, zero}, on_i + t0);
            transpose8({nfx, nfy, nfz, zero, zero, zero, zero, zero}, on_j + t0);
        }
    }
#elif defined(__AVX__)
    // 4 lanes at a time: four component rows (one 256-bit register each) to
    // four lanes' halves of load rows, one 4 x 4 transposition
    auto put = [](const __m256d(&r)[4], load_row<Width>* out, std::size_t half) {
        __m256d c[4];
        transpose4(r, c);
        for (std::size_t l = 0; l < 4; ++l) _mm256_store_pd(out[l].v + 4 * half, c[l]);
    };
    const __m256d zero = _mm256_setzero_pd();
    const __m256d sign = _mm256_set1_pd(-0.0);  // -f exactly (a - f = a + (-f) in IEEE arithmetic)
    for (std::size_t t0 = 0; t0 < Lanes; t0 += 4) {
        auto ld = [&](std::size_t c) { return _mm256_load_pd(&rows[c][t0]); };
        const __m256d fx = ld(0), fy = ld(1), fz = ld(2);
        put({fx, fy, fz, zero}, on_i + t0, 0);
        put({_mm256_xor_pd(fx, sign), _mm256_xor_pd(fy, sign), _mm256_xor_pd(fz, sign), zero}, on_j + t0, 0);
        if constexpr (Width == 8) {
            put({ld(3), ld(4), ld(5), zero}, on_i + t0, 1);
            put({ld(6), ld(7), ld(8), zero}, on_j + t0, 1);
        }
    }
#elif TELLIN_PACKED_TWO_LANES
    // 2 lanes at a time: rows {x0 x1}, {y0 y1} interleave into {x0 y0}, {x1 y1}
    using B = real_batch;
    const B sign(real(-0.0));  // -f exactly, as a sign flip
    auto put = [](const B& x, const B& y, const B& z, load_row<Width>* out, std::size_t at) {
        xsimd::zip_lo(x, y).store_aligned(out[0].v + at);
        xsimd::zip_lo(z, B(real(0))).store_aligned(out[0].v + at + 2);
        xsimd::zip_hi(x, y).store_aligned(out[1].v + at);
        xsimd::zip_hi(z, B(real(0))).store_aligned(out[1].v + at + 2);
    };
    for (std::size_t t0 = 0; t0 < Lanes; t0 += 2) {
        auto ld = [&](std::size_t c) { return B::load_aligned(&rows[c][t0]); };
        const B fx = ld(0), fy = ld(1), fz = ld(2);
        put(fx, fy, fz, on_i + t0, 0);
        put(xsimd::bitwise_xor(fx, sign), xsimd::bitwise_xor(fy, sign), xsimd::bitwise_xor(fz, sign), on_j + t0, 0);
        if constexpr (Width == 8) {
            put(ld(3), ld(4), ld(5), on_i + t0, 4);
            put(ld(6), ld(7), ld(8), on_j + t0, 4);
        }
    }
#else
    for (std::size_t t = 0; t < Lanes; ++t) {
        on_i[t] = {};
        on_j[t] = {};
        for (std::size_t c = 0; c < 3; ++c) {
            on_i[t].v[c] = rows[c][t];
            on_j[t].v[c] = -rows[c][t];
            if constexpr (Width == 8) {
                on_i[t].v[4 + c] = rows[3 + c][t];
                on_j[t].v[4 + c] = rows[6 + c][t];
            }
        }
    }
#endif
}

/// a += b, one register wide.
template <std::size_t Width>
TELLIN_INLINE void add_load(load_row<Width>& a, const load_row<Width>& b) {
#if defined(__AVX512F__)
    // two 256-bit halves even at width 8: a 512-bit load of a row stored
    // shortly before (a neighbour shared by consecutive particles) waits for
    // the store to retire instead of forwarding from it
    _mm256_store_pd(a.v, _mm256_add_pd(_mm256_load_pd(a.v), _mm256_load_pd(b.v)));
    if constexpr (Width == 8) _mm256_store_pd(a.v + 4, _mm256_add_pd(_mm256_load_pd(a.v + 4), _mm256_load_pd(b.v + 4)));
#else
    for (std::size_t c = 0; c < Width; ++c) a.v[c] += b.v[c];
#endif
}

/// One particle's summed load row in a register, with the force part
/// completed (gravity) and both parts written out as three-vectors.
template <std::size_t Width>
struct load_sum {
#if defined(__AVX512F__)
    // (std::conditional_t would drop the vector types' attributes)
    struct wide {
        __m512d r;
    };
    struct narrow {
        __m256d r;
    };
    decltype(std::conditional_t<Width == 8, wide, narrow>::r) r;
    TELLIN_INLINE explicit load_sum(const load_row<Width>& a) {
        if constexpr (Width == 8)
            r = _mm512_load_pd(a.v);
        else
            r = _mm256_load_pd(a.v);
    }
    /// Adds {x, y, z} to the force part.
    TELLIN_INLINE void add_force(real x, real y, real z) {
        const __m256d f = _mm256_set_pd(0, z, y, x);
        if constexpr (Width == 8)
            r = _mm512_add_pd(r, _mm512_zextpd256_pd512(f));
        else
            r = _mm256_add_pd(r, f);
    }
    /// force[0..2] = the first three components; torque[0..2] = components 4..6 (Width 8).
    /// Plain 128- and 64-bit stores: a masked store would not forward to a later load.
    TELLIN_INLINE void store(real* force, [[maybe_unused]] real* torque) const {
        auto put3 = [](real* d, __m256d v) {
            _mm_storeu_pd(d, _mm256_castpd256_pd128(v));
            _mm_store_sd(d + 2, _mm256_extractf128_pd(v, 1));
        };
        if constexpr (Width == 8) {
            put3(force, _mm512_castpd512_pd256(r));
            put3(torque, _mm512_extractf64x4_pd(r, 1));
        } else {
            put3(force, r);
        }
    }
#else
    load_row<Width> r;
    TELLIN_INLINE explicit load_sum(const load_row<Width>& a) : r(a) {}
    TELLIN_INLINE void add_force(real x, real y, real z) {
        r.v[0] += x;
        r.v[1] += y;
        r.v[2] += z;
    }
    TELLIN_INLINE void store(real* force, [[maybe_unused]] real* torque) const {
        for (std::size_t c = 0; c < 3; ++c) {
            force[c] = r.v[c];
            if constexpr (Width == 8) torque[c] = r.v[4 + c];
        }
    }
#endif
};

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace tellin
