// contact/concepts.hpp: what every ContactLaw promises (no force at zero overlap, repulsive while approaching).
#include <doctest/doctest.h>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/linear_spring_dashpot.hpp>

#include "support.hpp"

using namespace tellin;

TEST_CASE_TEMPLATE("every contact law: zero at zero overlap, repulsive while approaching", Law,
                   plugins::hertz_viscoelastic, plugins::linear_spring_dashpot) {
    const Law law{};
    const real r = 0.25e-3, m = test::sphere_mass(0.5e-3) / 2;
    CHECK(law.normal(real(0), 0, r, m).total == 0);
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
