// contact/time_step.hpp: the time-step check and the collision time's scaling.
#include <doctest/doctest.h>
#include <tellin/contact/time_step.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>

#include "support.hpp"

using namespace tellin;

TEST_CASE("time-step check accepts the paper's dt and refuses 2x its limit") {
    const plugins::hertz_viscoelastic law{};
    const real r_min = 0.44e-3, m_min = test::sphere_mass(r_min);
    // fastest wing tip of the study: omega L at T = 0.05 s
    const real omega_l = 2 * (80 - 20) * test::pi / 180 / 0.05 * 15e-3;
    CHECK(omega_l == doctest::Approx(0.628).epsilon(1e-3));
    const auto rep = assess_time_step(law, 1e-5, r_min, m_min, omega_l);
    MESSAGE("t_c = " << rep.collision_time << " s, t_R = " << rep.rayleigh_time << " s, dt/t_c = "
                     << 1e-5 / rep.collision_time << ", dt/t_R = " << 1e-5 / rep.rayleigh_time);
    CHECK(rep.safe());
    CHECK_NOTHROW(enforce(rep));
    CHECK(1e-5 / rep.rayleigh_time == doctest::Approx(0.127).epsilon(0.02));  // a 0.1 t_R rule would refuse it
    auto bad = rep;
    bad.dt = 2 * rep.limit();
    CHECK_THROWS_AS(enforce(bad), input_error);
    try {
        enforce(bad);
    } catch (const input_error& e) {
        const std::string msg = e.what();
        CHECK(msg.find("exceeds") != std::string::npos);
        CHECK(msg.find(fmt::format("{:.3e}", bad.dt)) != std::string::npos);
        CHECK(msg.find(fmt::format("{:.3e}", bad.limit())) != std::string::npos);
    }
    CHECK_NOTHROW(enforce(bad, true));  // explicit override
    auto zero = rep;
    zero.dt = 0;
    CHECK_THROWS_AS(enforce(zero), input_error);
}

TEST_CASE("collision time scales as E^-2/5 and v^-1/5") {
    const real r = 0.25e-3, m = test::sphere_mass(0.5e-3) / 2;
    const plugins::hertz_viscoelastic a{}, b({.youngs_modulus = 1e9});
    CHECK(b.collision_time(r, m, 0.1) / a.collision_time(r, m, 0.1) == doctest::Approx(std::pow(1e3, -0.4)));
    CHECK(a.collision_time(r, m, 3.2) / a.collision_time(r, m, 0.1) == doctest::Approx(std::pow(32.0, -0.2)));
}
