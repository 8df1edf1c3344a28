// One contact response for every path (contact/response.hpp): the pair
// kernel (contact/pair_kernel.hpp) and the wall kernel
// (boundary/wall_kernel.hpp) give, lane by lane, exactly the force, torques
// and history of contact_response on the same inputs; the Eigen
// instantiation that the scalar boundary path uses agrees with the kernels'
// v3 one to round-off; and every law and friction pair keeps the shared
// invariants: no force without overlap (the kernels' masks), repulsive while
// approaching, and |F_t| <= mu F_n. Typed over the laws and friction policies in plugins/.
#include <doctest/doctest.h>

#include <tellin/boundary/wall_kernel.hpp>
#include <tellin/contact/pair_kernel.hpp>
#include <tellin/contact/response.hpp>
#include <tellin/core/random.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/linear_spring_dashpot.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

#include <array>
#include <cmath>
#include <numbers>

using namespace tellin;

namespace {

template <class L, class F>
struct model {
    using law = L;
    using friction = F;
};

constexpr std::size_t lanes = 64;
constexpr real dt = 1e-5;
constexpr real rho = 1050;

real mass_of(real r) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }
v3 random_v3(rng& g, real scale) { return {g.uniform(-scale, scale), g.uniform(-scale, scale), g.uniform(-scale, scale)}; }
v3 unit(const v3& a) { return a * (1 / a.norm()); }

// A random contact: two spheres whose surfaces overlap by up to 2 % of the
// smaller radius, or (one in five) are apart by up to that much.
struct pair_case {
    v3 xi, xj, vi, vj, wi, wj, spring;
    real ri, rj;
};
pair_case random_pair(rng& g) {
    pair_case c;
    c.ri = 0.5e-3 * g.uniform(0.9, 1.1);
    c.rj = 0.5e-3 * g.uniform(0.9, 1.1);
    const v3 n = unit(random_v3(g, 1));
    const real gap = std::min(c.ri, c.rj) * 0.02 * (g.uniform() < 0.2 ? g.uniform(0.01, 1) : -g.uniform(0.001, 1));
    c.xj = random_v3(g, 1e-2);
    c.xi = c.xj + n * (c.ri + c.rj + gap);
    c.vi = random_v3(g, 0.05);
    c.vj = random_v3(g, 0.05);
    c.wi = random_v3(g, 50);
    c.wj = random_v3(g, 50);
    c.spring = random_v3(g, 2e-6);  // an accumulated tangential displacement (m)
    return c;
}

template <class Friction>
using history_t = typename Friction::history_type;

// The pair kernel's expected output for one lane: the geometry as the kernel
// derives it from the positions, then contact_response.
template <class M>
struct pair_expect {
    v3 force, tangential;
    normal_force normal;
    v3 torque_i, torque_j;
    kernel_state_t<history_t<typename M::friction>> history;
    bool touch;
};
template <class M>
pair_expect<M> expected_pair(const typename M::law& law, const typename M::friction& fr, const pair_case& c,
                             kernel_state_t<history_t<typename M::friction>> h) {
    constexpr bool torques = M::friction::has_friction;
    const v3 d = c.xi - c.xj;
    const real rsum = c.ri + c.rj;
    const bool touch = d.squaredNorm() < rsum * rsum;
    const real dist = touch ? std::sqrt(d.squaredNorm()) : rsum;
    const real xi = rsum - dist;
    const real mi = mass_of(c.ri), mj = mass_of(c.rj);
    const basic_contact_frame<v3> frame{d * (1 / dist), xi, c.ri * c.rj / rsum, mi * mj / (mi + mj)};
    const real ai = c.ri - real(0.5) * xi, aj = c.rj - real(0.5) * xi;
    v3 v_rel = c.vi - c.vj;
    if constexpr (torques) v_rel = surface_velocity(v_rel, ai, c.wi, aj, c.wj, frame.n);
    pair_expect<M> e{};
    e.touch = touch;
    e.force = contact_response(law, fr, frame, v_rel, dt, h, e.normal, e.tangential);
    if constexpr (torques) {
        e.torque_i = contact_torque(ai, frame.n, e.tangential);
        e.torque_j = contact_torque(aj, frame.n, e.tangential);
    }
    e.history = h;
    return e;
}

bool same(const v3& a, const v3& b) { return a.x_ == b.x_ && a.y_ == b.y_ && a.z_ == b.z_; }
v3 row_v3(const real (*rows)[lanes], std::size_t c, std::size_t t) { return {rows[c][t], rows[c + 1][t], rows[c + 2][t]}; }

struct no_energy {
    [[nodiscard]] vec3 velocity(std::size_t) const { return vec3::Zero(); }
    [[nodiscard]] vec3 spin(std::size_t) const { return vec3::Zero(); }
};

template <class Friction>
Friction make_friction() {
    if constexpr (std::is_same_v<Friction, plugins::mindlin_coulomb>) return plugins::mindlin_coulomb({.friction_coefficient = 0.4});
    else return Friction{};
}

}  // namespace

#define TELLIN_MODELS                                                                                           \
    model<plugins::hertz_viscoelastic, friction::frictionless>, model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>, \
        model<plugins::linear_spring_dashpot, friction::frictionless>,                                          \
        model<plugins::linear_spring_dashpot, plugins::mindlin_coulomb>

TEST_CASE_TEMPLATE("the pair kernel gives contact_response's loads and histories, lane by lane", M, TELLIN_MODELS) {
    using F = typename M::friction;
    constexpr bool torques = F::has_friction;
    constexpr std::size_t groups = torques ? 3 : 2;
    using H = history_t<F>;
    const typename M::law law{};
    const F fr = make_friction<F>();
    rng g(7);
    std::size_t touching = 0, slipping = 0;
    for (int block = 0; block < 20; ++block) {
        std::array<pair_case, lanes> cases;
        staged_block<groups, lanes> si{}, sj{};
        std::array<index_t, lanes> fi{}, se{};
        std::array<H, lanes> hist{};
        auto stage = [](staged_block<groups, lanes>& s, std::size_t t, const v3& x, const v3& v, const v3& w, real r) {
            const real row[11] = {x.x_, x.y_, x.z_, r, v.x_, v.y_, v.z_, mass_of(r), w.x_, w.y_, w.z_};
            for (std::size_t c = 0; c < 4 * groups && c < 11; ++c) s.row[c][t] = row[c];
        };
        for (std::size_t t = 0; t < lanes; ++t) {
            cases[t] = random_pair(g);
            fi[t] = index_t(2 * t);
            se[t] = index_t(2 * t + 1);
            stage(si, t, cases[t].xi, cases[t].vi, cases[t].wi, cases[t].ri);
            stage(sj, t, cases[t].xj, cases[t].vj, cases[t].wj, cases[t].rj);
            if constexpr (stores_history_v<F>) hist[t] = to_vec3(cases[t].spring);
        }
        const std::size_t valid = block % 2 ? lanes : lanes - 5;  // padding lanes in every other block
        alignas(64) typename pair_block_layout<torques, lanes>::load_rows rows{};
        const std::array<H, lanes> before = hist;
        tellin::pair_block_kernel<false, torques>(law, fr, fi.data(), se.data(), si, sj, valid,
                                                  pair_block_outputs<torques, lanes, H>{&rows, hist.data(), nullptr}, dt, no_energy{});
        for (std::size_t t = 0; t < lanes; ++t) {
            kernel_state_t<H> h{};
            if constexpr (stores_history_v<F>) h = to_v3(before[t]);
            const auto e = expected_pair<M>(law, fr, cases[t], h);
            const bool live = e.touch && t < valid;
            touching += live;
            CHECK(same(row_v3(rows, 0, t), live ? e.force : v3{}));
            if constexpr (torques) {
                CHECK(same(row_v3(rows, 3, t), live ? e.torque_i : v3{}));
                CHECK(same(row_v3(rows, 6, t), live ? e.torque_j : v3{}));
                CHECK(same(to_v3(hist[t]), live ? e.history : v3{}));
                slipping += live && std::abs(e.tangential.norm() - 0.4 * e.normal.total) <= 1e-12 * e.normal.total;
            }
        }
    }
    CHECK(touching > 600);  // of 1280, about 4 in 5 minus padding
    if constexpr (torques) CHECK(slipping > 50);  // the Coulomb cap is exercised
}

TEST_CASE_TEMPLATE("the wall kernel gives contact_response's loads and histories, lane by lane", M, TELLIN_MODELS) {
    using F = typename M::friction;
    constexpr bool torques = F::has_friction;
    constexpr std::size_t groups = torques ? 3 : 2;
    const typename M::law law{};
    const F fr = make_friction<F>();
    rng g(9);
    std::size_t touching = 0;
    for (int block = 0; block < 20; ++block) {
        const boundary::plane wall(to_vec3(random_v3(g, 1e-2)), to_vec3(random_v3(g, 1)), "w", to_vec3(random_v3(g, 0.02)));
        wall_lanes<groups, 32> L{};
        std::array<pair_case, 32> cases;
        for (std::size_t t = 0; t < 32; ++t) {
            cases[t] = random_pair(g);
            // the centre at r + the pair case's gap from the plane (overlapping or apart)
            const real gap = (cases[t].xi - cases[t].xj).norm() - cases[t].ri - cases[t].rj;
            const v3 x = to_v3(wall.point) + random_v3(g, 3e-3);
            const v3 on_plane = x - to_v3(wall.normal) * (x - to_v3(wall.point)).dot(to_v3(wall.normal));
            const v3 c = on_plane + to_v3(wall.normal) * (cases[t].ri + gap);
            const real row[11] = {c.x_, c.y_, c.z_, cases[t].ri, cases[t].vi.x_, cases[t].vi.y_, cases[t].vi.z_,
                                  mass_of(cases[t].ri), cases[t].wi.x_, cases[t].wi.y_, cases[t].wi.z_};
            for (std::size_t k = 0; k < 4 * groups && k < 11; ++k) L.particle.row[k][t] = row[k];
            for (std::size_t k = 0; k < 3; ++k) L.history[k][t] = (&cases[t].spring.x_)[k];
        }
        const wall_lanes<groups, 32> staged = L;
        const std::size_t valid = block % 2 ? 32 : 29;
        wall_block_kernel(law, fr, wall, valid, L, dt);
        for (std::size_t t = 0; t < 32; ++t) {
            const auto& s = staged.particle;
            const v3 x{s.row[srow::x][t], s.row[srow::y][t], s.row[srow::z][t]};
            const real r = s.row[srow::r][t], m = s.row[srow::m][t];
            const v3 n = to_v3(wall.normal);
            const real dist = (x - to_v3(wall.point)).dot(n);
            const bool live = t < valid && dist < r;
            touching += live;
            const real xi = live ? r - dist : 0;
            v3 v_rel = v3{s.row[srow::vx][t], s.row[srow::vy][t], s.row[srow::vz][t]} - to_v3(wall.velocity);
            if constexpr (torques) v_rel = surface_velocity(v_rel, dist, v3{s.row[srow::wx][t], s.row[srow::wy][t], s.row[srow::wz][t]}, n);
            kernel_state_t<history_t<F>> h{};
            if constexpr (stores_history_v<F>) h = {staged.history[0][t], staged.history[1][t], staged.history[2][t]};
            normal_force fn;
            v3 ft{};
            const v3 force = contact_response(law, fr, basic_contact_frame<v3>{n, xi, r, m}, v_rel, dt, h, fn, ft);
            CHECK(same(v3{L.load[0][t], L.load[1][t], L.load[2][t]}, live ? force : v3{}));
            if constexpr (torques) {
                CHECK(same(v3{L.load[3][t], L.load[4][t], L.load[5][t]}, live ? contact_torque(dist, n, ft) : v3{}));
                CHECK(same(v3{L.history[0][t], L.history[1][t], L.history[2][t]}, live ? h : v3{}));
            }
        }
    }
    CHECK(touching > 300);
}

TEST_CASE_TEMPLATE("contact_response: Eigen (scalar paths) and v3 (kernels) agree; shared invariants", M, TELLIN_MODELS) {
    using F = typename M::friction;
    using H = history_t<F>;
    const typename M::law law{};
    const F fr = make_friction<F>();
    rng g(13);
    real worst = 0;
    std::size_t approaching = 0, tensile = 0;
    for (int k = 0; k < 2000; ++k) {
        const pair_case c = random_pair(g);
        const v3 n = unit(c.xi - c.xj);
        const real xi = std::max<real>(0, c.ri + c.rj - (c.xi - c.xj).norm());
        const real r_eff = c.ri * c.rj / (c.ri + c.rj), m_eff = mass_of(c.ri) / 2;
        const v3 v_rel = surface_velocity(c.vi - c.vj, c.ri, c.wi, c.rj, c.wj, n);
        kernel_state_t<H> hk{};
        H he{};
        if constexpr (stores_history_v<F>) {
            hk = c.spring;
            he = to_vec3(c.spring);
        }
        normal_force fn_a, fn_b;
        v3 ft_a{};
        vec3 ft_b = vec3::Zero();
        const v3 f_a = contact_response(law, fr, basic_contact_frame<v3>{n, xi, r_eff, m_eff}, v_rel, dt, hk, fn_a, ft_a);
        const vec3 f_b = contact_response(law, fr, contact_frame{to_vec3(n), xi, r_eff, m_eff}, to_vec3(v_rel), dt, he, fn_b, ft_b);
        const real scale = std::max<real>(1e-30, f_b.norm());
        worst = std::max(worst, (to_vec3(f_a) - f_b).norm() / scale);
        if constexpr (stores_history_v<F>) CHECK((to_vec3(hk) - he).norm() <= 1e-13 * std::max<real>(1e-30, he.norm()));
        // (no overlap, no force: the kernels mask such lanes, checked above;
        // a law need not give zero there, linear_spring_dashpot's dashpot does not)
        // approaching (xi_dot > 0): the normal force pushes i away from j
        if (xi > 0 && v_rel.dot(n) < 0) {
            ++approaching;
            CHECK(f_b.dot(to_vec3(n)) > 0);
        }
        // Coulomb: |F_t| <= mu F_n (to round-off), and none under tension (an
        // unclamped law's separating dashpot; this check found F_t turned around there)
        if constexpr (F::has_friction) {
            CHECK(ft_b.norm() <= 0.4 * std::max<real>(fn_b.total, 0) * (1 + 1e-12));
            tensile += fn_b.total < 0;
        }
        else CHECK(ft_b.norm() == 0);
    }
    CHECK(worst <= 1e-14);
    CHECK(approaching > 500);
    if constexpr (F::has_friction && std::is_same_v<typename M::law, plugins::linear_spring_dashpot>) CHECK(tensile > 50);
}
