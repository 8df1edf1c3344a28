// body/compound.hpp: part motion and a free body's momentum.
#include <doctest/doctest.h>
#include <tellin/body/compound.hpp>
#include <tellin/scene/scene.hpp>

#include "support.hpp"

using namespace tellin;
using namespace tellin::body;

TEST_CASE("hinge motion: contact-point velocity is s_dot e_y + omega x r") {
    using wing = part<plate, hinge_motion>;
    compound_body<wing> b;
    auto& w = std::get<0>(b.parts);
    w.motion.pivot = vec3(5e-3, 0, 0);
    w.motion.offset = vec3(0, 7.5e-3, 0);
    w.motion.angle = [](real t) { return 0.1 * t; };
    w.motion.rate = [](real) { return 0.1; };
    b.s_dot = 0.02;
    b.s = 1e-3;
    b.update_pose(2.0);
    const vec3 tip = w.origin + w.rotation * vec3(0, 7.5e-3, 0);
    const vec3 expected = vec3(0, 0.02, 0) + vec3(0, 0, 0.1).cross(tip - vec3(5e-3, 1e-3, 0));
    CHECK((w.velocity_at(tip) - expected).norm() < 1e-15);
    CHECK((w.pivot - vec3(5e-3, 1e-3, 0)).norm() < 1e-15);
    CHECK(w.rotation.isApprox(Eigen::AngleAxisd(0.2, vec3::UnitZ()).toRotationMatrix()));
}

TEST_CASE("a free body hit by a sphere: momentum along the free axis is conserved") {
    using plate_part = body::part<body::plate, body::fixed_motion>;
    using block = body::compound_body<plate_part>;
    scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::no_field, boundary::none, block> s;
    s.config.domain = test::big_domain();
    auto& b = std::get<0>(s.bodies);
    b.mass = 2e-6;
    b.free = true;
    std::get<0>(b.parts).shape = body::plate(vec3(2e-3, 0.5e-3, 2e-3));
    const real r = 0.5e-3, v = 0.05;
    s.particles.add(vec3(0, -0.5e-3 - r - 1e-6, 0), vec3(0, v, 0), r, test::rho);
    s.config.dt = 2e-7;
    const real p0 = s.particles.mass[0] * v;
    s.run(5000);
    const real p1 = s.particles.mass[0] * s.particles.v[0].y() + b.mass * b.s_dot;
    MESSAGE("sphere v = " << s.particles.v[0].y() << ", body V = " << b.s_dot << ", dP/P0 = " << p1 / p0 - 1);
    CHECK(b.s_dot > 0);
    CHECK(s.particles.v[0].y() < v);
    CHECK(p1 == doctest::Approx(p0).epsilon(1e-12));
    CHECK(std::get<0>(b.parts).total().force.norm() == 0);  // contact is over
}
