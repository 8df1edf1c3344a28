#include <doctest/doctest.h>
#include <tellin/contact/restitution.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/linear_spring_dashpot.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

#include "support.hpp"

using namespace tellin;

TEST_CASE_TEMPLATE("every contact law: zero at zero overlap, repulsive while approaching", Law,
                   plugins::hertz_viscoelastic, plugins::linear_spring_dashpot) {
    const Law law{};
    const real r = 0.25e-3, m = test::sphere_mass(0.5e-3) / 2;
    CHECK(law.normal(0, 0, r, m).total == 0);
    for (real xi : {1e-7, 1e-6, 1e-5})
        for (real rate : {0.0, 1e-3, 0.1}) {
            const auto f = law.normal(xi, rate, r, m);
            CHECK(f.total > 0);
            CHECK(f.total == doctest::Approx(f.elastic + f.dissipative));
            CHECK(f.tangential_stiffness > 0);
        }
    // elastic energy is the integral of the elastic force (Simpson's rule)
    const real xi = 2e-5;
    const int n = 200;
    real integral = 0;
    for (int k = 0; k <= n; ++k) {
        const real w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
        integral += w * law.normal(xi * k / n, 0, r, m).elastic;
    }
    integral *= xi / n / 3;
    CHECK(law.elastic_energy(xi, r, m) == doctest::Approx(integral).epsilon(1e-5));
}

TEST_CASE("hertz_viscoelastic: eqs. (2.1)-(2.2) and the attractive clamp") {
    const plugins::hertz_viscoelastic law{};
    const real es = 1e6 / (1 - 0.34 * 0.34), r = 0.25e-3, xi = 1e-5, rate = 2e-3;
    const auto f = law.normal(xi, rate, r, 0);
    CHECK(f.elastic == doctest::Approx(2.0 / 3.0 * es * std::sqrt(r) * std::pow(xi, 1.5)));
    CHECK(f.dissipative == doctest::Approx(es * std::sqrt(r) * 1.63e-5 * std::sqrt(xi) * rate));
    CHECK(f.tangential_stiffness == doctest::Approx(4.0 / 3.0 * es * std::sqrt(r * xi)));
    // separating fast at small overlap: the sum would be attractive -> clamped at zero
    const auto g = law.normal(1e-9, -1.0, r, 0);
    CHECK(g.elastic + g.dissipative < 0);
    CHECK(g.total == 0);
    CHECK_THROWS_AS(plugins::hertz_viscoelastic({.youngs_modulus = -1}), input_error);
    CHECK_THROWS_AS(plugins::hertz_viscoelastic({.poisson_ratio = 0.7}), input_error);
}

TEST_CASE("linear_spring_dashpot: textbook restitution and collision time") {
    const plugins::linear_spring_dashpot law({.stiffness = 200, .restitution = 0.6});
    const real m = test::sphere_mass(0.5e-3);
    const auto imp = simulate_head_on(law, 0.5e-3, m, 0.1, 20000);
    CHECK(imp.restitution == doctest::Approx(0.6).epsilon(1e-5));
    CHECK(imp.duration == doctest::Approx(law.collision_time(0.5e-3, m, 0.1)).epsilon(1e-5));
}

TEST_CASE("restitution helper: A_gamma <-> e round trip, and table 1's value") {
    const real r = 0.5e-3, m = test::sphere_mass(r);
    const plugins::hertz_viscoelastic law{};
    const real e_pp = simulate_head_on(law, r / 2, m / 2, 4e-3).restitution;
    const real e_pw = simulate_head_on(law, r, m, 4e-3).restitution;
    MESSAGE("table 1 A_gamma = 1.63e-5 s at 4 mm/s: e(sphere-sphere) = " << e_pp << ", e(sphere-wall) = " << e_pw);
    CHECK(e_pp == doctest::Approx(0.849).epsilon(2e-3));  // not 0.7: see contact/restitution.hpp
    CHECK(e_pw == doctest::Approx(0.867).epsilon(2e-3));
    const real a = dissipation_for_restitution(e_pp, 4e-3, r / 2, m / 2);
    CHECK(a == doctest::Approx(1.63e-5).epsilon(1e-4));
    const real a07 = dissipation_for_restitution(0.7, 4e-3, r / 2, m / 2);
    MESSAGE("A_gamma for e = 0.7 at 4 mm/s (sphere-sphere, d = 1 mm): " << a07 << " s");
    CHECK(a07 > 1.63e-5);
}

TEST_CASE("mindlin_coulomb: elastic below the cap, exactly mu F_n when sliding, spring truncated") {
    const plugins::mindlin_coulomb fr({.friction_coefficient = 0.4});
    normal_force fn;
    fn.total = 1e-3;
    fn.tangential_stiffness = 50;  // N/m
    fn.damping = 0;
    const contact_frame c{vec3::UnitZ(), 1e-6, 0.25e-3, 1e-7};
    vec3 delta = vec3::Zero();
    const real dt = 1e-5, v = 1e-3;  // 1e-8 m per step
    // stick: F = -k delta as long as k |delta| < mu F_n = 4e-4 N -> |delta| < 8e-6 m
    for (int k = 0; k < 500; ++k) {
        const vec3 f = fr.tangential(fn, c, vec3(v, 0, 0), dt, delta);
        CHECK(f.x() == doctest::Approx(-50 * delta.x()));
    }
    CHECK(delta.x() == doctest::Approx(5e-6));
    // slide: the force saturates at mu F_n and the spring stays at the cap
    vec3 f;
    for (int k = 0; k < 1000; ++k) f = fr.tangential(fn, c, vec3(v, 0, 0), dt, delta);
    CHECK(f.norm() == doctest::Approx(4e-4).epsilon(1e-12));
    CHECK(f.x() < 0);
    CHECK(delta.x() == doctest::Approx(8e-6));
    // reversal: unloading is elastic from the truncated spring
    f = fr.tangential(fn, c, vec3(-v, 0, 0), dt, delta);
    CHECK(f.x() == doctest::Approx(-50 * (8e-6 - 1e-8)));
    // the stored displacement is rotated into a new tangent plane, length kept
    delta = vec3(1e-6, 0, 0);
    const contact_frame tilted{vec3(1, 0, 1).normalized(), 1e-6, 0.25e-3, 1e-7};
    fr.tangential(fn, tilted, vec3::Zero(), dt, delta);
    CHECK(std::abs(delta.dot(tilted.n)) < 1e-20);
    CHECK(delta.norm() == doctest::Approx(1e-6));
    // frictionless: nothing stored, nothing computed
    static_assert(std::is_empty_v<friction::frictionless::history_type>);
    empty e;
    CHECK(friction::frictionless{}.tangential(fn, c, vec3(1, 0, 0), dt, e) == vec3::Zero());
}
