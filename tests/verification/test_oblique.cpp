// Oblique elastic impacts of a sphere on a wall with Mindlin-Coulomb
// friction (eqs. 2.3-2.5), in a real scene, against theory
// (examples/verification/oblique_theory.hpp; docs/verification/oblique.md).
//
// Gross sliding (Maw, Barber & Fawcett 1976): v_t'/v_t = 1 - (1 + e_n) mu / tan(theta)
// and omega' = (5/2) (v_t - v_t') / R. It holds while the contact point
// keeps sliding, tan(theta) >= (7/2) mu (1 + e_n): theta >= 70.3 deg at mu = 0.4
// (not 60 deg: at 60 deg the sphere sticks before the end), 35 deg at mu = 0.1.
// Below that, the scene is compared with a separate RK4 integration of the
// engine's own law (oblique::contact_ode).
#include <doctest/doctest.h>

#include <tellin/integrate/velocity_verlet.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

#include "oblique_theory.hpp"
#include "probe/collision.hpp"

using namespace tellin;

namespace {
using wall_scene = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>,
                         integrate::velocity_verlet, field::no_field>;

struct measured {
    real vt_ratio, spin_norm, en;
};

// d = 1 mm, paper table 1 except A_gamma = 0; 0.01 m/s keeps the overlap at
// 0.35 % of R, so the engine's lever arm R - xi differs little from R.
measured impact(real angle, real mu, real steps = 400, real speed = 0.01) {
    wall_scene s;
    s.law = plugins::hertz_viscoelastic({.dissipation = 0});
    s.friction_pw = plugins::mindlin_coulomb({.friction_coefficient = mu});
    probe::collision_setup c;
    c.speed = speed;
    c.angle_deg = angle;
    c.dt = probe::collision_time(s.law, c) / steps;
    s.config.allow_unsafe_dt = true;  // resolved by `steps`, below the bed rule's 0.1 m/s floor
    const auto r = probe::simulate(s, c);
    return {r.vt_out / r.vt_in, r.spin_out * c.radius1 / r.vt_in, r.restitution_normal};
}
}  // namespace

TEST_CASE("oblique impact, gross sliding: tangential rebound and spin within 1 % of Maw-Barber-Fawcett") {
    for (auto [mu, angles] : {std::pair{0.4, std::vector<real>{71, 75, 80, 85, 89}},
                              std::pair{0.1, std::vector<real>{40, 50, 60, 70, 80, 89}}}) {
        for (real a : angles) {
            REQUIRE(oblique::slides_throughout(a, mu));
            const auto m = impact(a, mu);
            const auto g = oblique::gross_sliding(a, mu, m.en);
            MESSAGE("mu = " << mu << ", theta = " << a << " deg: v_t'/v_t = " << m.vt_ratio << " (theory " << g.vt_ratio
                            << "), omega' R / v_t = " << m.spin_norm << " (theory " << g.spin_norm << ")");
            CHECK(m.en == doctest::Approx(1.0).epsilon(1e-5));
            CHECK(m.vt_ratio == doctest::Approx(g.vt_ratio).epsilon(1e-3));
            CHECK(m.spin_norm == doctest::Approx(g.spin_norm).epsilon(1e-2));
        }
    }
}

TEST_CASE("oblique impact, stick-slip range: the scene follows a separate integration of the engine's law") {
    // mu = 0.4: sticks first below 11.3 deg (2 tan(theta) < mu), sticks at the
    // end below 69 deg; t_c/400 leaves about 0.6 % in the spin at 1 deg
    // (first order in dt at the stick-slip switches).
    for (real a : {1.0, 10.0, 30.0, 50.0, 65.0}) {
        const auto m = impact(a, 0.4);
        const auto o = oblique::contact_ode(0.01, a, 0.4);
        MESSAGE("theta = " << a << " deg: v_t'/v_t = " << m.vt_ratio << " (ODE " << o.vt_ratio << "), omega' R / v_t = "
                           << m.spin_norm << " (ODE " << o.spin_norm << ")");
        CHECK(m.vt_ratio == doctest::Approx(o.vt_ratio).epsilon(2e-3));
        CHECK(m.spin_norm == doctest::Approx(o.spin_norm).epsilon(1e-2));
    }
}
