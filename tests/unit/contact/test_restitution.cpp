// contact/restitution.hpp: the damping prefactor and the restitution coefficient.
#include <doctest/doctest.h>
#include <tellin/contact/restitution.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>

#include "support.hpp"

using namespace tellin;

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
