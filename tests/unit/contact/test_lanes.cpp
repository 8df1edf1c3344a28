// The contact arithmetic gives the same bits one contact at a time (S = real)
// and in every SIMD width the target has (core/simd.hpp): for every law and
// friction pair in plugins/, on random contacts (touching, apart, at rest
// with a fresh spring, sliding at the Coulomb cap), the force, the
// tangential force, the normal law's terms and the updated spring of each
// lane equal the scalar ones bit for bit, signed zeros included. Also the
// pair kernel's batched blocks against the same kernel run one entry at a
// time. This is what keeps run hashes and checkpoints portable between an
// SSE, an AVX2 and an AVX-512 build (CI builds this file for x86-64-v2, v3
// and v4 and runs those the CPU has: tests/CMakeLists.txt).
#include <doctest/doctest.h>

#include <tellin/contact/pair_kernel.hpp>
#include <tellin/contact/response.hpp>
#include <tellin/core/random.hpp>
#include <tellin/core/simd.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/linear_spring_dashpot.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

using namespace tellin;

TELLIN_SIMD_WARNINGS_OFF  // (GCC 12's AVX-512 sqrt, core/simd.hpp)

namespace {

template <class L, class F, class B>
struct lane_case {
    using law = L;
    using friction = F;
    using batch = B;
};

constexpr real dt = 1e-5;

bool same_bits(real a, real b) { return std::memcmp(&a, &b, sizeof(real)) == 0; }
bool same_bits(const v3& a, const v3& b) {
    return same_bits(a.x_, b.x_) && same_bits(a.y_, b.y_) && same_bits(a.z_, b.z_);
}

struct contact_input {
    v3 n, v_rel, spring;
    real xi, r_eff, m_eff;
};

v3 random_v3(rng& g, real scale) { return {g.uniform(-scale, scale), g.uniform(-scale, scale), g.uniform(-scale, scale)}; }

// Contacts of 1 mm spheres: overlaps up to 2 % of the radius, every eighth
// apart (xi = 0, as the kernels evaluate those lanes before masking them),
// every eighth at rest with a fresh spring (where signed zeros appear), fast
// sliding ones that the Coulomb cap clips.
std::vector<contact_input> random_contacts(std::size_t count) {
    rng g(21);
    std::vector<contact_input> out(count);
    for (std::size_t k = 0; k < count; ++k) {
        auto& c = out[k];
        const v3 d = random_v3(g, 1);
        c.n = d * (1 / d.norm());
        const real r = 0.5e-3 * g.uniform(0.9, 1.1);
        c.r_eff = r / 2;
        c.m_eff = 1050 * 4.0 / 3.0 * std::numbers::pi * r * r * r / 2;
        c.xi = k % 8 == 1 ? 0 : 0.02 * r * g.uniform();
        c.v_rel = random_v3(g, k % 3 ? 0.05 : 2.0);
        c.spring = random_v3(g, 2e-6);
        if (k % 8 == 2) c.v_rel = c.spring = v3{};
    }
    return out;
}

template <class Friction>
Friction make_friction() {
    if constexpr (std::is_same_v<Friction, plugins::mindlin_coulomb>)
        return plugins::mindlin_coulomb({.friction_coefficient = 0.4});
    else
        return Friction{};
}

template <class B>
B lanes_of(const std::vector<contact_input>& in, std::size_t k0, real contact_input::*field) {
    alignas(64) real v[lanes_v<B>];
    for (std::size_t l = 0; l < lanes_v<B>; ++l) v[l] = in[k0 + l].*field;
    return B::load_aligned(v);
}
template <class B>
basic_v3<B> lanes_of(const std::vector<contact_input>& in, std::size_t k0, v3 contact_input::*field) {
    alignas(64) real c[3][lanes_v<B>];
    for (std::size_t l = 0; l < lanes_v<B>; ++l) {
        const v3& u = in[k0 + l].*field;
        c[0][l] = u.x_, c[1][l] = u.y_, c[2][l] = u.z_;
    }
    return {B::load_aligned(c[0]), B::load_aligned(c[1]), B::load_aligned(c[2])};
}
template <class B>
real lane(const B& b, std::size_t l) {
    alignas(64) real v[lanes_v<B>];
    b.store_aligned(v);
    return v[l];
}
template <class B>
v3 lane(const basic_v3<B>& b, std::size_t l) {
    return {lane(b.x_, l), lane(b.y_, l), lane(b.z_, l)};
}

}  // namespace

// Every batch type this target has: xsimd's architectures that the compiler
// flags enable (an x86-64-v4 build: SSE2, AVX2 and AVX-512 widths).
#if XSIMD_WITH_SSE2
#define TELLIN_SSE2_BATCH(L, F) , lane_case<L, F, xsimd::batch<real, xsimd::sse2>>
#else
#define TELLIN_SSE2_BATCH(L, F)
#endif
#if XSIMD_WITH_AVX2
#define TELLIN_AVX2_BATCH(L, F) , lane_case<L, F, xsimd::batch<real, xsimd::avx2>>
#else
#define TELLIN_AVX2_BATCH(L, F)
#endif
#if XSIMD_WITH_AVX512F
#define TELLIN_AVX512_BATCH(L, F) , lane_case<L, F, xsimd::batch<real, xsimd::avx512f>>
#else
#define TELLIN_AVX512_BATCH(L, F)
#endif
#if XSIMD_WITH_NEON64
#define TELLIN_NEON64_BATCH(L, F) , lane_case<L, F, xsimd::batch<real, xsimd::neon64>>
#else
#define TELLIN_NEON64_BATCH(L, F)
#endif
// and the pair kernel's two registers as one (twin)
#if defined(XSIMD_NO_SUPPORTED_ARCHITECTURE)
#define TELLIN_TWIN_BATCH(L, F)
#else
#define TELLIN_TWIN_BATCH(L, F) , lane_case<L, F, twin<real_batch>>
#endif
#define TELLIN_BATCHES(L, F)                                                                                 \
    lane_case<L, F, real_batch> TELLIN_SSE2_BATCH(L, F) TELLIN_AVX2_BATCH(L, F) TELLIN_AVX512_BATCH(L, F) \
        TELLIN_NEON64_BATCH(L, F) TELLIN_TWIN_BATCH(L, F)
#define TELLIN_LANE_CASES                                                                                      \
    TELLIN_BATCHES(plugins::hertz_viscoelastic, friction::frictionless),                                       \
        TELLIN_BATCHES(plugins::hertz_viscoelastic, plugins::mindlin_coulomb),                                 \
        TELLIN_BATCHES(plugins::linear_spring_dashpot, friction::frictionless),                                \
        TELLIN_BATCHES(plugins::linear_spring_dashpot, plugins::mindlin_coulomb)

TEST_CASE_TEMPLATE("contact_response: every SIMD width gives the scalar bits, lane by lane", C, TELLIN_LANE_CASES) {
    using B = typename C::batch;
    using F = typename C::friction;
    using H = typename F::history_type;
    constexpr std::size_t w = lanes_v<B>;
    const typename C::law law{};
    const F fr = make_friction<F>();
    const auto in = random_contacts(4096);
    std::size_t mismatches = 0, slipping = 0, signed_zeros = 0;
    for (std::size_t k0 = 0; k0 + w <= in.size(); k0 += w) {
        const basic_contact_frame<basic_v3<B>> frame{lanes_of<B>(in, k0, &contact_input::n),
                                                     lanes_of<B>(in, k0, &contact_input::xi),
                                                     lanes_of<B>(in, k0, &contact_input::r_eff),
                                                     lanes_of<B>(in, k0, &contact_input::m_eff)};
        kernel_state_t<H, B> hb{};
        if constexpr (stores_history_v<F>) hb = lanes_of<B>(in, k0, &contact_input::spring);
        basic_normal_force<B> fnb;
        basic_v3<B> ftb{};
        const basic_v3<B> fb =
            contact_response(law, fr, frame, lanes_of<B>(in, k0, &contact_input::v_rel), dt, hb, fnb, ftb);
        for (std::size_t l = 0; l < w; ++l) {
            const auto& c = in[k0 + l];
            kernel_state_t<H> h{};
            if constexpr (stores_history_v<F>) h = c.spring;
            normal_force fn;
            v3 ft{};
            const v3 f = contact_response(law, fr, basic_contact_frame<v3>{c.n, c.xi, c.r_eff, c.m_eff}, c.v_rel, dt,
                                          h, fn, ft);
            bool ok = same_bits(lane(fb, l), f) && same_bits(lane(fnb.total, l), fn.total) &&
                      same_bits(lane(fnb.elastic, l), fn.elastic) && same_bits(lane(fnb.damping, l), fn.damping) &&
                      same_bits(lane(fnb.tangential_stiffness, l), fn.tangential_stiffness);
            if constexpr (F::has_friction) {
                ok = ok && same_bits(lane(ftb, l), ft) && same_bits(lane(hb, l), h);
                slipping += ft.norm() > 0 && std::abs(ft.norm() - 0.4 * fn.total) <= 1e-12 * fn.total;
                signed_zeros += std::signbit(ft.x_) && ft.x_ == 0;
            }
            mismatches += !ok;
        }
    }
    CHECK(mismatches == 0);
    if constexpr (F::has_friction) {
        CHECK(slipping > 100);     // the cap's branch is exercised
        CHECK(signed_zeros > 10);  // and so are -0 results (contacts at rest)
    }
}

TEST_CASE("the kernels' batch is as wide as the target: 8 lanes with AVX-512, 4 with AVX, 2 with SSE2 or NEON64") {
    // A build whose kernels fell back to one lane would give the same
    // results twice to eight times slower, which no other test would notice.
#if defined(__AVX512F__)
    CHECK(lanes_v<real_batch> == 8);
#elif defined(__AVX__)
    CHECK(lanes_v<real_batch> == 4);
#elif defined(__SSE2__) || defined(__aarch64__)
    CHECK(lanes_v<real_batch> == 2);
#else
    CHECK(lanes_v<real_batch> >= 1);
#endif
}

TEST_CASE_TEMPLATE("negating a batch flips the sign bit, as the scalar -x (-0 from +0)", C, TELLIN_BATCHES(int, int)) {
    using B = typename C::batch;
    const B z = -B(real(0));
    for (std::size_t l = 0; l < lanes_v<B>; ++l) CHECK(std::signbit(lane(z, l)));
    CHECK(!std::signbit(lane(-B(real(-0.0)), 0)));
    CHECK(lane(simd::max(B(real(-0.0)), B(real(0))), 0) == 0);
    CHECK(std::signbit(lane(simd::max(B(real(-0.0)), B(real(0))), 0)) == std::signbit(std::max(-0.0, 0.0)));
}

TEST_CASE_TEMPLATE("the pair kernel: batched blocks give the bits of the same block one entry at a time", C,
                   TELLIN_BATCHES(plugins::hertz_viscoelastic, plugins::mindlin_coulomb)) {
    // the kernel runs pair_batch (two registers); the energy-tracking path runs S = real
    if constexpr (std::is_same_v<typename C::batch, real_batch>) {
        constexpr std::size_t lanes = 64;
        constexpr bool torques = true;
        using F = plugins::mindlin_coulomb;
        const plugins::hertz_viscoelastic law{};
        const F fr = make_friction<F>();
        rng g(5);
        staged_block<3, lanes> si{}, sj{};
        std::array<index_t, lanes> fi{}, se{};
        std::array<vec3, lanes> hist_a{}, hist_b{};
        for (std::size_t t = 0; t < lanes; ++t) {
            const real ri = 0.5e-3 * g.uniform(0.9, 1.1), rj = 0.5e-3 * g.uniform(0.9, 1.1);
            const v3 d = random_v3(g, 1);
            const v3 xj = random_v3(g, 1e-2);
            const v3 xi = xj + d * ((ri + rj) * g.uniform(0.985, 1.01) / d.norm());
            const real a[11] = {xi.x_, xi.y_, xi.z_, ri, 0, 0, 0, 1e-6, 0, 0, 0};
            const real b[11] = {xj.x_, xj.y_, xj.z_, rj, 0, 0, 0, 1e-6, 0, 0, 0};
            for (std::size_t c = 0; c < 11; ++c) {
                si.row[c][t] = a[c] + (c >= 4 && c != 7 && t % 4 ? g.uniform(-0.05, 0.05) : 0);  // some at rest
                sj.row[c][t] = b[c];
            }
            fi[t] = index_t(t), se[t] = index_t(t + lanes);
            hist_a[t] = hist_b[t] = t % 3 ? to_vec3(random_v3(g, 2e-6)) : vec3::Zero();
        }
        struct zero_energy {
            [[nodiscard]] vec3 velocity(std::size_t) const { return vec3::Zero(); }
            [[nodiscard]] vec3 spin(std::size_t) const { return vec3::Zero(); }
        };
        alignas(64) typename pair_block_layout<torques, lanes>::load_rows rows_a{}, rows_b{};
        std::array<std::array<real, 3>, lanes> energy{};
        const std::size_t valid = lanes - 3;
        pair_block_kernel<false, torques>(law, fr, fi.data(), se.data(), si, sj, valid,
                                          pair_block_outputs<torques, lanes, vec3>{&rows_a, hist_a.data(), nullptr},
                                          dt, zero_energy{});
        pair_block_kernel<true, torques>(law, fr, fi.data(), se.data(), si, sj, valid,
                                         pair_block_outputs<torques, lanes, vec3>{&rows_b, hist_b.data(), energy.data()},
                                         dt, zero_energy{});
        CHECK(std::memcmp(rows_a, rows_b, sizeof(rows_a)) == 0);
        CHECK(std::memcmp(hist_a.data(), hist_b.data(), sizeof(hist_a)) == 0);

        // Registers of entries that all lie apart are skipped: the same bits
        // as computing them, +0 loads and fresh (+0) histories, wherever
        // they sit, in a block with touching entries or in a block alone.
        for (const std::size_t first_apart : {std::size_t(0), std::size_t(19), std::size_t(32), std::size_t(40)}) {
            staged_block<3, lanes> sa = si;
            for (std::size_t t = first_apart; t < lanes; ++t)  // 1.3 times as far apart: not touching
                for (std::size_t c = srow::x; c <= srow::z; ++c)
                    sa.row[c][t] = sj.row[c][t] + real(1.3) * (si.row[c][t] - sj.row[c][t]);
            std::array<vec3, lanes> ha{}, hb{};
            for (std::size_t t = 0; t < lanes; ++t) ha[t] = hb[t] = to_vec3(random_v3(g, 2e-6));  // stale springs too
            alignas(64) typename pair_block_layout<torques, lanes>::load_rows ra{}, rb{};
            for (auto& r : ra) std::fill(std::begin(r), std::end(r), real(7));  // every lane is written
            const bool touched = pair_block_kernel<false, torques>(
                law, fr, fi.data(), se.data(), sa, sj, valid,
                pair_block_outputs<torques, lanes, vec3>{&ra, ha.data(), nullptr}, dt, zero_energy{});
            const bool touched_one_by_one = pair_block_kernel<true, torques>(
                law, fr, fi.data(), se.data(), sa, sj, valid,
                pair_block_outputs<torques, lanes, vec3>{&rb, hb.data(), energy.data()}, dt, zero_energy{});
            CHECK(touched == (first_apart > 0));
            CHECK(touched_one_by_one == touched);
            CHECK(std::memcmp(ra, rb, sizeof(ra)) == 0);
            CHECK(std::memcmp(ha.data(), hb.data(), sizeof(ha)) == 0);
            for (std::size_t t = first_apart; t < lanes; ++t) {
                for (const auto& r : ra) CHECK((r[t] == 0 && !std::signbit(r[t])));
                for (int c = 0; c < 3; ++c) CHECK((ha[t][c] == 0 && !std::signbit(ha[t][c])));
            }
        }
    }
}

TELLIN_SIMD_WARNINGS_ON
