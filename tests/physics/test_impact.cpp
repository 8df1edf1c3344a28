// Head-on impacts against independent answers: the analytic Hertz solution
// (elastic) and an ODE integration written here with a different method
// (5th-order Runge-Kutta-Fehlberg weights) for the viscoelastic law.
#include <doctest/doctest.h>
#include <tellin/contact/restitution.hpp>
#include <tellin/scene/scene.hpp>

#include "support.hpp"

using namespace tellin;

namespace {
using frictionless_scene = scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::no_field>;

std::size_t index_of(const auto& s, particle_id id) {
    for (std::size_t i = 0; i < s.particles.size(); ++i)
        if (s.particles.id[i] == id) return i;
    throw std::runtime_error("id not found");
}

// Textbook Hertz (Johnson 1985): F = (4/3) E_eff sqrt(R) xi^{3/2}, E_eff = E / (2 (1 - nu^2))
// for two bodies of the same material; xi_max = (15 m v^2 / (16 E_eff sqrt R))^{2/5},
// t_c = 2.94 xi_max / v (the constant is 2 sqrt(pi) Gamma(2/5) / (5 Gamma(9/10)) = 2.9432).
struct hertz_analytic {
    real xi_max, duration;
};
hertz_analytic hertz(real e, real nu, real r_eff, real m_eff, real v) {
    const real e_eff = e / (2 * (1 - nu * nu));
    const real xi = std::pow(15 * m_eff * v * v / (16 * e_eff * std::sqrt(r_eff)), 0.4);
    return {xi, 2.9432 * xi / v};
}

// Independent viscoelastic impact: RKF 5th-order solution with fine fixed steps.
real reference_restitution(real v, real r_eff, real m_eff, real a_gamma) {
    const real es = 1e6 / (1 - 0.34 * 0.34), sr = std::sqrt(r_eff);
    auto acc = [&](real x, real u) {
        if (x <= 0) return 0.0;
        const real f = 2.0 / 3.0 * es * sr * x * std::sqrt(x) + es * sr * a_gamma * std::sqrt(x) * u;
        return -std::max(f, 0.0) / m_eff;
    };
    const real t_c = hertz(1e6, 0.34, r_eff, m_eff, v).duration;
    const real h = t_c / 100000;
    real x = 0, u = v;
    for (int n = 0; n < 10000000; ++n) {
        // Fehlberg stages on the system (x' = u, u' = acc)
        const real k1x = u, k1u = acc(x, u);
        const real k2x = u + h * k1u / 4, k2u = acc(x + h * k1x / 4, u + h * k1u / 4);
        const real k3x = u + h * (3 * k1u + 9 * k2u) / 32,
                   k3u = acc(x + h * (3 * k1x + 9 * k2x) / 32, u + h * (3 * k1u + 9 * k2u) / 32);
        const real c4 = 1932.0 / 2197, d4 = -7200.0 / 2197, e4 = 7296.0 / 2197;
        const real k4x = u + h * (c4 * k1u + d4 * k2u + e4 * k3u),
                   k4u = acc(x + h * (c4 * k1x + d4 * k2x + e4 * k3x), u + h * (c4 * k1u + d4 * k2u + e4 * k3u));
        const real a5 = 439.0 / 216, b5 = -8, c5 = 3680.0 / 513, d5 = -845.0 / 4104;
        const real k5x = u + h * (a5 * k1u + b5 * k2u + c5 * k3u + d5 * k4u),
                   k5u = acc(x + h * (a5 * k1x + b5 * k2x + c5 * k3x + d5 * k4x), u + h * (a5 * k1u + b5 * k2u + c5 * k3u + d5 * k4u));
        const real a6 = -8.0 / 27, b6 = 2, c6 = -3544.0 / 2565, d6 = 1859.0 / 4104, e6 = -11.0 / 40;
        const real k6x = u + h * (a6 * k1u + b6 * k2u + c6 * k3u + d6 * k4u + e6 * k5u),
                   k6u = acc(x + h * (a6 * k1x + b6 * k2x + c6 * k3x + d6 * k4x + e6 * k5x),
                             u + h * (a6 * k1u + b6 * k2u + c6 * k3u + d6 * k4u + e6 * k5u));
        const real w1 = 16.0 / 135, w3 = 6656.0 / 12825, w4 = 28561.0 / 56430, w5 = -9.0 / 50, w6 = 2.0 / 55;
        const real xn = x + h * (w1 * k1x + w3 * k3x + w4 * k4x + w5 * k5x + w6 * k6x);
        const real un = u + h * (w1 * k1u + w3 * k3u + w4 * k4u + w5 * k5u + w6 * k6u);
        if (xn <= 0 && n > 0) return -(u + (un - u) * x / (x - xn)) / v;
        x = xn;
        u = un;
    }
    throw std::runtime_error("reference impact did not end");
}

template <class Scene>
test::impact_record sphere_sphere(Scene& s, real r1, real r2, real v, real steps_per_collision) {
    s.config.domain = test::big_domain();
    s.particles.add(vec3(-r1 - 1e-6, 0, 0), vec3(v / 2, 0, 0), r1, test::rho);
    s.particles.add(vec3(r2 + 1e-6, 0, 0), vec3(-v / 2, 0, 0), r2, test::rho);
    const real m1 = test::sphere_mass(r1), m2 = test::sphere_mass(r2);
    const real t_c = s.law.collision_time(r1 * r2 / (r1 + r2), m1 * m2 / (m1 + m2), v);
    s.config.dt = t_c / steps_per_collision;
    auto overlap = [&] {
        const auto a = index_of(s, 0), b = index_of(s, 1);
        return r1 + r2 - (s.particles.x[a] - s.particles.x[b]).norm();
    };
    auto speed = [&] { return s.particles.v[index_of(s, 1)].x() - s.particles.v[index_of(s, 0)].x(); };
    return test::track_impact(s, v, overlap, speed, std::uint64_t(20 * steps_per_collision));
}

template <class Scene>
test::impact_record sphere_wall(Scene& s, real r, real v, real steps_per_collision) {
    s.config.domain = test::big_domain();
    s.walls = {boundary::plane(vec3::Zero(), vec3::UnitZ(), "floor")};
    s.particles.add(vec3(0, 0, r + 1e-6), vec3(0, 0, -v), r, test::rho);
    s.config.dt = s.law.collision_time(r, test::sphere_mass(r), v) / steps_per_collision;
    auto overlap = [&] { return r - s.particles.x[0].z(); };
    auto speed = [&] { return s.particles.v[0].z(); };
    return test::track_impact(s, v, overlap, speed, std::uint64_t(20 * steps_per_collision));
}
}  // namespace

TEST_CASE("elastic Hertz impact, sphere-sphere: duration, max overlap, restitution") {
    for (auto [r1, r2, v] : {std::tuple{0.5e-3, 0.5e-3, 0.1}, std::tuple{0.44e-3, 0.56e-3, 0.01}, std::tuple{0.5e-3, 0.5e-3, 1.0}}) {
        frictionless_scene s;
        s.law = plugins::hertz_viscoelastic({.dissipation = 0});
        const auto rec = sphere_sphere(s, r1, r2, v, 1000);
        const real m1 = test::sphere_mass(r1), m2 = test::sphere_mass(r2);
        const auto ref = hertz(1e6, 0.34, r1 * r2 / (r1 + r2), m1 * m2 / (m1 + m2), v);
        MESSAGE("v = " << v << ": duration err " << rec.duration / ref.duration - 1 << ", overlap err "
                       << rec.max_overlap / ref.xi_max - 1 << ", 1 - e = " << 1 - rec.restitution);
        CHECK(rec.duration == doctest::Approx(ref.duration).epsilon(5e-3));
        CHECK(rec.max_overlap == doctest::Approx(ref.xi_max).epsilon(5e-3));
        CHECK(rec.restitution == doctest::Approx(1.0).epsilon(1e-4));
    }
}

TEST_CASE("elastic Hertz impact, sphere-wall") {
    frictionless_scene s;
    s.law = plugins::hertz_viscoelastic({.dissipation = 0});
    const real r = 0.5e-3, v = 0.1;
    const auto rec = sphere_wall(s, r, v, 1000);
    const auto ref = hertz(1e6, 0.34, r, test::sphere_mass(r), v);
    MESSAGE("wall: duration err " << rec.duration / ref.duration - 1 << ", overlap err " << rec.max_overlap / ref.xi_max - 1
                                  << ", 1 - e = " << 1 - rec.restitution);
    CHECK(rec.duration == doctest::Approx(ref.duration).epsilon(5e-3));
    CHECK(rec.max_overlap == doctest::Approx(ref.xi_max).epsilon(5e-3));
    CHECK(rec.restitution == doctest::Approx(1.0).epsilon(1e-4));
}

TEST_CASE("viscoelastic restitution at 0.4, 4 and 40 mm/s (paper parameters) against an independent integration") {
    const real r = 0.5e-3, m = test::sphere_mass(r);
    for (real v : {0.4e-3, 4e-3, 40e-3}) {
        frictionless_scene pp, pw;
        const auto e_pp = sphere_sphere(pp, r, r, v, 2000).restitution;
        const auto e_pw = sphere_wall(pw, r, v, 2000).restitution;
        const real ref_pp = reference_restitution(v, r / 2, m / 2, 1.63e-5);
        const real ref_pw = reference_restitution(v, r, m, 1.63e-5);
        MESSAGE("v = " << v * 1e3 << " mm/s: e_pp = " << e_pp << " (ref " << ref_pp << "), e_pw = " << e_pw << " (ref "
                       << ref_pw << ")");
        CHECK(e_pp == doctest::Approx(ref_pp).epsilon(1e-3));
        CHECK(e_pw == doctest::Approx(ref_pw).epsilon(1e-3));
        // the library's own helper (RK4) agrees too
        CHECK(simulate_head_on(pp.law, r / 2, m / 2, v).restitution == doctest::Approx(ref_pp).epsilon(1e-5));
    }
}
