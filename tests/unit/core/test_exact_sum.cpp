// exact_sum (core/exact_sum.hpp) against exact totals computed independently
// (binary128 where every partial sum is exact, integer sums), and the same
// bits for the same terms in any order and any split into parts.
#include <tellin/core/exact_sum.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <vector>

using tellin::exact_sum;

namespace {
double sum_of(const std::vector<double>& t) {
    exact_sum s;
    for (double x : t) s += x;
    return s.value();
}
__extension__ typedef __float128 binary128;  // GCC's; its sums here are exact
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
}  // namespace

TEST_CASE("exact_sum: the same bits for any order and any split into parts") {
    std::mt19937_64 g(7);
    std::uniform_real_distribution<double> mag(-60, 60);
    std::vector<double> t(20000);
    for (auto& x : t) x = ((g() & 1) ? 1.0 : -1.0) * std::pow(10.0, mag(g) / 3) * (1 + 1e-3 * double(g() % 1000));
    const double ref = sum_of(t);
    CHECK(std::isfinite(ref));
    std::vector<double> r(t.rbegin(), t.rend());
    CHECK(same_bits(sum_of(r), ref));
    for (int k = 0; k < 3; ++k) {
        std::shuffle(t.begin(), t.end(), g);
        CHECK(same_bits(sum_of(t), ref));
        // three parts, as three processes would hold them, added as sums and digit by digit
        exact_sum a, b, c;
        for (std::size_t i = 0; i < t.size(); ++i) (i % 3 == 0 ? a : i % 3 == 1 ? b : c) += t[i];
        exact_sum whole = a;
        whole += b;
        whole += c;
        CHECK(same_bits(whole.value(), ref));
        exact_sum::digits_type d{};
        for (exact_sum* p : {&a, &b, &c})
            for (std::size_t i = 0; i < d.size(); ++i) d[i] += p->digits()[i];
        exact_sum by_digits;
        by_digits.assign_digits(d, false);
        CHECK(same_bits(by_digits.value(), ref));
    }
    // the plain sum in these orders does differ: the test can tell
    double f = 0, s = 0;
    for (double x : t) f += x;
    for (double x : r) s += x;
    CHECK_MESSAGE(!same_bits(f, s), "plain sums in two orders agreed; the terms do not exercise rounding");
}

TEST_CASE("exact_sum: within one ulp of the exact total (binary128 sums that are exact)") {
    // terms between 2^-12 and 2^13 with no bits below 2^-35: every partial
    // sum of 10^4 of them spans at most 62 bits, so __float128 adds them exactly
    std::mt19937_64 g(11);
    std::uniform_real_distribution<double> mag(-12, 12);
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<double> t(10000);
        binary128 exact = 0;
        for (auto& x : t) {
            x = ((g() & 1) ? 1.0 : -1.0) * std::exp2(mag(g)) * (1 + std::ldexp(double(g() >> 11), -53));
            x = std::ldexp(std::round(std::ldexp(x, 35)), -35);  // no bits below 2^-35
            exact += x;
        }
        const double nearest = double(exact), got = sum_of(t);
        CHECK(std::abs(got - nearest) <= std::nextafter(std::abs(nearest), INFINITY) - std::abs(nearest));
    }
}

TEST_CASE("exact_sum: cancellation, subnormals, the double range and non-finite terms") {
    CHECK(sum_of({1e20, 1.0, -1e20}) == 1.0);
    CHECK(sum_of({1e300, 1e-300, -1e300}) == 1e-300);
    const double tiny = std::numeric_limits<double>::denorm_min();
    CHECK(sum_of({tiny, tiny, tiny, tiny, tiny}) == 5 * tiny);
    CHECK(sum_of({tiny, -tiny}) == 0.0);
    const double big = std::numeric_limits<double>::max();
    CHECK(sum_of({big, big, -big}) == big);  // an intermediate beyond the double range
    CHECK(sum_of({-3.5, 1.25}) == -2.25);
    CHECK(sum_of({}) == 0.0);
    CHECK(std::isnan(sum_of({1.0, INFINITY})));
    CHECK(std::isnan(sum_of({NAN})));
    exact_sum s;
    s -= 2.5;
    s += 1.0;
    CHECK(s.value() == -1.5);
    // integers: the sum of 10^5 values of +-2^40 is exact in int64
    std::mt19937_64 g(3);
    std::int64_t whole = 0;
    exact_sum e;
    for (int i = 0; i < 100000; ++i) {
        const auto v = std::int64_t(g() % (std::uint64_t(1) << 41)) - (std::int64_t(1) << 40);
        whole += v;
        e += std::ldexp(double(v), -30);
    }
    CHECK(e.value() == std::ldexp(double(whole), -30));
}
