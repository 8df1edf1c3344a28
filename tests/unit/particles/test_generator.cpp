// particles/generator.hpp: the polydisperse size distribution.
#include <doctest/doctest.h>
#include <tellin/particles/generator.hpp>

using namespace tellin;

TEST_CASE("polydisperse_spheres: reproducible, within bounds, uniform") {
    polydisperse_spheres a({.seed = 7}), b({.seed = 7}), c({.seed = 8});
    double sum = 0, sum2 = 0, lo = 1, hi = 0;
    const int n = 20000;
    bool same = true, differs = false;
    for (int i = 0; i < n; ++i) {
        const double r = a.radius();
        same = same && r == b.radius();
        differs = differs || r != c.radius();
        sum += r;
        sum2 += r * r;
        lo = std::min(lo, r);
        hi = std::max(hi, r);
    }
    CHECK(same);
    CHECK(differs);
    CHECK(lo >= 0.44e-3);
    CHECK(hi <= 0.56e-3);
    CHECK(lo < 0.4401e-3);
    CHECK(hi > 0.5599e-3);
    const double mean = sum / n, var = sum2 / n - mean * mean;
    CHECK(mean == doctest::Approx(0.5e-3).epsilon(2e-3));
    // uniform on a width of 0.12 mm (radius): variance w^2 / 12
    CHECK(var == doctest::Approx(0.12e-3 * 0.12e-3 / 12).epsilon(0.03));
    CHECK_THROWS_AS(polydisperse_spheres({.half_width = 2e-3}), input_error);
}
