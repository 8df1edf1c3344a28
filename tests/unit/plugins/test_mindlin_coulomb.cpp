// plugins/mindlin_coulomb: eqs. (2.4)-(2.6), and the frictionless policy beside it.
#include <doctest/doctest.h>
#include <tellin/friction/frictionless.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

using namespace tellin;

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
