// plugins/hertz_viscoelastic: eqs. (2.1)-(2.2).
#include <doctest/doctest.h>
#include <tellin/plugins/hertz_viscoelastic.hpp>

using namespace tellin;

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
