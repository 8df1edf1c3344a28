#pragma once
// The scalar types of the contact arithmetic and their lane-wise operations.
//
// A contact law or friction law is written once, as a template over its
// scalar type S (plugins/hertz_viscoelastic, plugins/mindlin_coulomb), and
// runs with
//   S = real        one contact at a time: walls and bodies one by one,
//                   the energy budget, probes, tests;
//   S = real_batch  a register of contacts (xsimd::batch<real>, as wide as
//                   the target: 2 lanes for SSE2 / NEON64, 4 for AVX2,
//                   8 for AVX-512), inside the wall kernel;
//   S = twin<real_batch>  two registers of contacts, inside the pair kernel
//                   (pair_batch): each operation is issued for both, so the
//                   two contacts' long chains of dependent sqrt, divisions
//                   and selects run interleaved. One register's chain is
//                   longer than the CPU's out-of-order window can hide
//                   (docs/performance/simd.md: 16 % faster on AVX2).
// The operations that differ between the two (the comparison's result type,
// select, sqrt, max) are spelled here, so that a law's code is the same text
// for both. Every one of them is an IEEE operation lane by lane: sqrt and
// division are correctly rounded, max keeps std::max's choice of operand
// (signed zeros included), and CMakeLists.txt forbids contraction into fused
// multiply-adds, so a batch lane gives the same bits as the scalar path
// (tests/unit/contact/test_lanes.cpp checks every law and friction pair).
//
// Width is the target's (TELLIN_ARCH, CMakeLists.txt): no run-time dispatch.
// A build for a target xsimd has no batch for uses real_batch = real, and the
// kernels run their lanes one by one.
#include <tellin/core/types.hpp>

#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

// xsimd 8's AVX-512 kernels negate a batch as 0 - x, which gives +0 for
// x = +0 where IEEE negation (the scalar -x, and xsimd's own SSE2 and AVX
// kernels: a sign-bit flip) gives -0. Physics does not see the sign of a zero,
// but states would then differ in bits between an AVX-512 build and any other
// (measured: the bench state digest of the frictional 8k bed changed). These
// specialisations make it the sign-bit flip; they must come before any use of
// the negation of such a batch, so include tellin before using xsimd yourself
// (a use before gives a compile error, not a silent difference).
#if XSIMD_VERSION_MAJOR == 8 && XSIMD_WITH_AVX512F
// (GCC 12's AVX-512 headers start _mm512_set1_epi64 from an undefined
// register, which -Wuninitialized reports where it is inlined)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
namespace xsimd::kernel {
#define TELLIN_XSIMD_IEEE_NEG(arch)                                                                                  \
    template <>                                                                                                      \
    inline batch<double, arch> neg<arch, double>(batch<double, arch> const& self, requires_arch<avx512f>) noexcept { \
        return _mm512_castsi512_pd(                                                                                  \
            _mm512_xor_si512(_mm512_castpd_si512(self), _mm512_set1_epi64(static_cast<long long>(1ULL << 63))));     \
    }
TELLIN_XSIMD_IEEE_NEG(avx512f)
#if XSIMD_WITH_AVX512CD
TELLIN_XSIMD_IEEE_NEG(avx512cd)
#endif
#if XSIMD_WITH_AVX512DQ
TELLIN_XSIMD_IEEE_NEG(avx512dq)
#endif
#if XSIMD_WITH_AVX512BW
TELLIN_XSIMD_IEEE_NEG(avx512bw)
#endif
#undef TELLIN_XSIMD_IEEE_NEG
}  // namespace xsimd::kernel
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

// Around the functions that batches are inlined into (the kernels): GCC 12's
// AVX-512 sqrt starts from an undefined register (`__m512d __Y = __Y;`), which
// -Wuninitialized reports at every place it is inlined.
#if defined(__GNUC__) && !defined(__clang__)
#define TELLIN_SIMD_WARNINGS_OFF                                                         \
    _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wuninitialized\"") \
        _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
#define TELLIN_SIMD_WARNINGS_ON _Pragma("GCC diagnostic pop")
#else
#define TELLIN_SIMD_WARNINGS_OFF
#define TELLIN_SIMD_WARNINGS_ON
#endif

namespace tellin {

#if defined(XSIMD_NO_SUPPORTED_ARCHITECTURE)
using real_batch = real;
#else
using real_batch = xsimd::batch<real>;
#endif

/// Lane count and comparison result of a scalar type of the contact arithmetic.
template <class S>
struct lane_traits {
    static constexpr bool is_lane_scalar = false;
};
template <>
struct lane_traits<real> {
    static constexpr bool is_lane_scalar = true;
    static constexpr std::size_t lanes = 1;
    using mask = bool;
};
#if !defined(XSIMD_NO_SUPPORTED_ARCHITECTURE)
template <class A>
struct lane_traits<xsimd::batch<real, A>> {
    static constexpr bool is_lane_scalar = true;
    static constexpr std::size_t lanes = xsimd::batch<real, A>::size;
    using mask = typename xsimd::batch<real, A>::batch_bool_type;
};
#endif

/// real, or a batch of reals.
template <class S>
concept lane_scalar = lane_traits<S>::is_lane_scalar;

template <lane_scalar S>
inline constexpr std::size_t lanes_v = lane_traits<S>::lanes;
template <lane_scalar S>
using mask_t = typename lane_traits<S>::mask;

namespace simd {

TELLIN_INLINE real select(bool c, real a, real b) { return c ? a : b; }
TELLIN_INLINE real sqrt(real a) { return std::sqrt(a); }
TELLIN_INLINE real max(real a, real b) { return std::max(a, b); }

#if !defined(XSIMD_NO_SUPPORTED_ARCHITECTURE)
template <class A>
TELLIN_INLINE xsimd::batch<real, A> select(const xsimd::batch_bool<real, A>& c, const xsimd::batch<real, A>& a,
                                           const xsimd::batch<real, A>& b) {
    return xsimd::select(c, a, b);
}
template <class A>
TELLIN_INLINE xsimd::batch<real, A> sqrt(const xsimd::batch<real, A>& a) {
    return xsimd::sqrt(a);
}
/// std::max's rule lane by lane, (a < b) ? b : a: the instruction's own
/// max returns its second operand on ties, so max(-0, +0) would differ.
template <class A>
TELLIN_INLINE xsimd::batch<real, A> max(const xsimd::batch<real, A>& a, const xsimd::batch<real, A>& b) {
    return xsimd::select(a < b, b, a);
}
#endif

/// lanes_v<S> consecutive reals from p (unaligned), and back.
template <lane_scalar S>
TELLIN_INLINE S load_lanes(const real* p) {
    if constexpr (std::is_same_v<S, real>)
        return *p;
    else
        return S::load_unaligned(p);
}
template <lane_scalar S>
TELLIN_INLINE void store_lanes(real* p, const S& v) {
    if constexpr (std::is_same_v<S, real>)
        *p = v;
    else
        v.store_unaligned(p);
}

/// The lane numbers first, first + 1, ... as reals.
template <lane_scalar S>
TELLIN_INLINE S lane_index(std::size_t first) {
    if constexpr (std::is_same_v<S, real>) {
        return real(first);
    } else {
        alignas(64) static constexpr real iota[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
        static_assert(lanes_v<S> <= 16);
        return S(real(first)) + S::load_aligned(iota);
    }
}

}  // namespace simd

/// Two batches as one scalar type of the contact arithmetic: lane l of the
/// pair is lane l of `a` for l < lanes of B, else lane l - lanes of `b`.
/// Every operation is B's, on each half: the same bits as B lane by lane.
template <class B>
struct twin_mask {
    typename lane_traits<B>::mask a, b;
    TELLIN_INLINE friend twin_mask operator&(const twin_mask& x, const twin_mask& y) { return {x.a & y.a, x.b & y.b}; }
    TELLIN_INLINE friend twin_mask operator|(const twin_mask& x, const twin_mask& y) { return {x.a | y.a, x.b | y.b}; }
    TELLIN_INLINE friend twin_mask operator!(const twin_mask& x) { return {!x.a, !x.b}; }
};

template <class B>
struct twin {
    B a, b;
    static constexpr std::size_t half = lane_traits<B>::lanes;
    twin() = default;
    TELLIN_INLINE twin(real x) : a(x), b(x) {}  // NOLINT(google-explicit-constructor): as B's, a real broadcasts
    TELLIN_INLINE twin(const B& x, const B& y) : a(x), b(y) {}
    TELLIN_INLINE static twin load_aligned(const real* p) { return {B::load_aligned(p), B::load_aligned(p + half)}; }
    TELLIN_INLINE static twin load_unaligned(const real* p) {
        return {B::load_unaligned(p), B::load_unaligned(p + half)};
    }
    TELLIN_INLINE void store_aligned(real* p) const { a.store_aligned(p), b.store_aligned(p + half); }
    TELLIN_INLINE void store_unaligned(real* p) const { a.store_unaligned(p), b.store_unaligned(p + half); }
    TELLIN_INLINE twin& operator+=(const twin& y) { return *this = *this + y; }
    TELLIN_INLINE twin& operator-=(const twin& y) { return *this = *this - y; }
    TELLIN_INLINE twin& operator*=(const twin& y) { return *this = *this * y; }
    TELLIN_INLINE twin& operator/=(const twin& y) { return *this = *this / y; }
    TELLIN_INLINE friend twin operator-(const twin& x) { return {-x.a, -x.b}; }
    TELLIN_INLINE friend twin operator+(const twin& x, const twin& y) { return {x.a + y.a, x.b + y.b}; }
    TELLIN_INLINE friend twin operator-(const twin& x, const twin& y) { return {x.a - y.a, x.b - y.b}; }
    TELLIN_INLINE friend twin operator*(const twin& x, const twin& y) { return {x.a * y.a, x.b * y.b}; }
    TELLIN_INLINE friend twin operator/(const twin& x, const twin& y) { return {x.a / y.a, x.b / y.b}; }
    TELLIN_INLINE friend twin_mask<B> operator<(const twin& x, const twin& y) { return {x.a < y.a, x.b < y.b}; }
    TELLIN_INLINE friend twin_mask<B> operator<=(const twin& x, const twin& y) { return {x.a <= y.a, x.b <= y.b}; }
    TELLIN_INLINE friend twin_mask<B> operator>(const twin& x, const twin& y) { return {x.a > y.a, x.b > y.b}; }
    TELLIN_INLINE friend twin_mask<B> operator>=(const twin& x, const twin& y) { return {x.a >= y.a, x.b >= y.b}; }
};

template <class B>
struct lane_traits<twin<B>> {
    static constexpr bool is_lane_scalar = true;
    static constexpr std::size_t lanes = 2 * lane_traits<B>::lanes;
    using mask = twin_mask<B>;
};

/// The pair kernel's scalar type: two registers (twin), or one entry at a
/// time where the target has no batch.
#if defined(XSIMD_NO_SUPPORTED_ARCHITECTURE)
using pair_batch = real;
#else
using pair_batch = twin<real_batch>;
#endif

namespace simd {
template <class B>
TELLIN_INLINE twin<B> select(const twin_mask<B>& c, const twin<B>& x, const twin<B>& y) {
    return {simd::select(c.a, x.a, y.a), simd::select(c.b, x.b, y.b)};
}
template <class B>
TELLIN_INLINE twin<B> sqrt(const twin<B>& x) {
    return {simd::sqrt(x.a), simd::sqrt(x.b)};
}
template <class B>
TELLIN_INLINE twin<B> max(const twin<B>& x, const twin<B>& y) {
    return {simd::max(x.a, y.a), simd::max(x.b, y.b)};
}
/// Whether any lane of a comparison is true.
TELLIN_INLINE bool any(bool c) { return c; }
#if !defined(XSIMD_NO_SUPPORTED_ARCHITECTURE)
template <class A>
TELLIN_INLINE bool any(const xsimd::batch_bool<real, A>& c) {
    return xsimd::any(c);
}
#endif
template <class B>
TELLIN_INLINE bool any(const twin_mask<B>& c) {
    return simd::any(c.a | c.b);
}
}  // namespace simd

}  // namespace tellin
