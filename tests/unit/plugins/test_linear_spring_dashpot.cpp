// plugins/linear_spring_dashpot: the textbook law.
#include <doctest/doctest.h>
#include <tellin/contact/restitution.hpp>
#include <tellin/plugins/linear_spring_dashpot.hpp>

#include "support.hpp"

using namespace tellin;

TEST_CASE("linear_spring_dashpot: textbook restitution and collision time") {
    const plugins::linear_spring_dashpot law({.stiffness = 200, .restitution = 0.6});
    const real m = test::sphere_mass(0.5e-3);
    const auto imp = simulate_head_on(law, 0.5e-3, m, 0.1, 20000);
    CHECK(imp.restitution == doctest::Approx(0.6).epsilon(1e-5));
    CHECK(imp.duration == doctest::Approx(law.collision_time(0.5e-3, m, 0.1)).epsilon(1e-5));
}
