// Swimmer kinematics and the fits on synthetic data with known answers:
// retardation of a piecewise-linear velocity (exact to round-off) and of a
// curved one (sub-step accuracy, second order), per-cycle displacement and
// spread, T_c/T against the paper's numbers, and the two fits with noise.
#include <doctest/doctest.h>
#include <tellin/analysis/fits.hpp>
#include <tellin/analysis/kinematics.hpp>
#include <tellin/core/random.hpp>

#include <array>
#include <cmath>
#include <numbers>

using namespace tellin;
using namespace tellin::analysis;

namespace {

/// A periodic (T = 1) piecewise-linear velocity and its exact integral.
/// Linear on [-0.2, 0.2] through -Vc at t = 0 and 0 at t = tau_c (the end of
/// closing, then retardation), and on [0.3, 0.7] through Vo at 0.5 and 0 at
/// 0.5 + tau_o (the end of opening); joined linearly in between.
struct synthetic_swimmer {
    double vc = 1.0, tau_c = 0.08, vo = 1.2, tau_o = 0.03;
    [[nodiscard]] double v(double t) const {
        const double u = t - std::floor(t + 0.2);  // in [-0.2, 0.8)
        auto closing_line = [&](double s) { return -vc * (1 - s / tau_c); };
        auto opening_line = [&](double s) { return vo * (1 - (s - 0.5) / tau_o); };
        if (u <= 0.2) return closing_line(u);
        if (u < 0.3) return closing_line(0.2) + (opening_line(0.3) - closing_line(0.2)) * (u - 0.2) / 0.1;
        if (u <= 0.7) return opening_line(u);
        return opening_line(0.7) + (closing_line(-0.2) - opening_line(0.7)) * (u - 0.7) / 0.1;
    }
    /// y(t) = integral of v from 0, exact: trapezoids between the kinks.
    [[nodiscard]] double y(double t) const {
        double s = 0, a = 0;
        const std::array<double, 4> kinks{0.2, 0.3, 0.7, 0.8};
        for (int cyc = 0; a < t; ++cyc)
            for (double k : kinks) {
                const double b = std::min(t, cyc + k);
                if (b > a) s += (v(a) + v(b)) / 2 * (b - a);  // v is linear on [a, b]
                a = std::max(a, b);
                if (a >= t) break;
            }
        return s;
    }
};

}  // namespace

TEST_CASE("test_retardation_exact: piecewise-linear velocity, off-grid samples, round-off accuracy") {
    const synthetic_swimmer sw;
    std::vector<double> t, y, v;
    const double h = 1.0 / 73;  // no sample on a reversal or a crossing
    for (double tt = 0.00123; tt < 2.3; tt += h) {
        t.push_back(tt);
        y.push_back(sw.y(tt));
        v.push_back(sw.v(tt));
    }
    const trajectory tr{t, y, v};
    const auto r = retardations(tr, 1.0);
    REQUIRE(r.size() == 2);
    for (const auto& c : r) {
        CHECK(c.after_opening.found);
        CHECK(c.after_opening.dt == doctest::Approx(0.03).epsilon(1e-12));             // tau_o
        CHECK(c.after_opening.dy == doctest::Approx(1.2 * 0.03 / 2).epsilon(1e-10));   // Vo tau_o / 2
        CHECK(c.after_closing.dt == doctest::Approx(0.08).epsilon(1e-12));             // tau_c
        CHECK(c.after_closing.dy == doctest::Approx(-1.0 * 0.08 / 2).epsilon(1e-10));  // -Vc tau_c / 2
    }
    MESSAGE("exact case: dt_R^o = " << r[0].after_opening.dt << ", dy_R^o = " << r[0].after_opening.dy
                                    << ", dt_R^c = " << r[0].after_closing.dt << ", dy_R^c = " << r[0].after_closing.dy
                                    << " (sample step " << h << ")");
    // a velocity already of the new sign at the reversal: no retardation
    const auto none = retardation_after(tr, 0.5, +1);
    CHECK(none.found);
    CHECK(none.dt == 0);
    // per-cycle displacement: the exact integral over each cycle (Hermite is exact inside the linear stretches)
    const auto dy = cycle_displacements(tr, 1.0, 0.015);
    REQUIRE(dy.size() == 2);
    CHECK(dy[0] == doctest::Approx((sw.y(1.0) - sw.y(0.0)) / 0.015).epsilon(1e-10));
    CHECK(dy[1] == doctest::Approx(dy[0]).epsilon(1e-10));
}

TEST_CASE("test_retardation_substep: curved velocity, crossing error second order in the sample step") {
    // v = s (1 + 5 s), s = t* - t: positive before t*, negative just after; y is cubic (Hermite exact)
    const double ts = 0.537, t_rev = 0.5;
    auto v = [&](double t) { const double s = ts - t; return s * (1 + 5 * s); };
    auto y = [&](double t) { const double s = ts - t; return -(s * s / 2 + 5 * s * s * s / 3); };
    const double s0 = ts - t_rev, dy_exact = s0 * s0 / 2 + 5 * s0 * s0 * s0 / 3;
    double err_prev = 0;
    for (double h : {0.01, 0.001}) {
        std::vector<double> t, yy, vv;
        for (double tt = 0.4 + h / 3; tt < 0.7; tt += h) {
            t.push_back(tt);
            yy.push_back(y(tt));
            vv.push_back(v(tt));
        }
        const auto r = retardation_after(trajectory{t, yy, vv}, t_rev, -1);
        const double err = std::abs(r.dt - s0);
        MESSAGE("h = " << h << ": dt_R error " << err << " (" << err / h << " of a step), dy_R error " << std::abs(r.dy - dy_exact));
        CHECK(r.found);
        CHECK(err < 0.05 * h);  // sub-step: a sample-based crossing is off by up to h
        CHECK(std::abs(r.dy - dy_exact) < 1e-3 * dy_exact);
        if (err_prev > 0) CHECK(err_prev / err > 50);  // second order: 100x for 10x smaller h
        err_prev = err;
    }
}

TEST_CASE("test_cycle_displacement: mean and spread of per-cycle dy/L") {
    // y = c t + e t^2 (T = 1): cycle k moves c + e (2k - 1) -> c + e, c + 3e, c + 5e; mean c + 3e, spread 2e
    const double c = 2e-3, e = 1e-4, L = 15e-3;
    std::vector<double> t, y, v;
    for (double tt = 0; tt <= 3.0 + 1e-12; tt += 0.01) {
        t.push_back(tt);
        y.push_back(c * tt + e * tt * tt);
        v.push_back(c + 2 * e * tt);
    }
    const auto dy = cycle_displacements(trajectory{t, y, v}, 1.0, L);
    REQUIRE(dy.size() == 3);
    CHECK(dy[0] * L == doctest::Approx(c + e).epsilon(1e-10));
    CHECK(dy[2] * L == doctest::Approx(c + 5 * e).epsilon(1e-10));
    const auto m = summarise(dy);
    CHECK(m.mean * L == doctest::Approx(c + 3 * e).epsilon(1e-10));
    CHECK(m.spread * L == doctest::Approx(2 * e).epsilon(1e-8));
    CHECK(m.n == 3);
}

TEST_CASE("test_coasting_time: T_c/T with the paper's P_s L = 2.91 N/m") {
    // FIGURES.md: base case (0.60 g, T = 2 s) T_c/T = 5.16e-5; dynamic case (2.38 g, 0.05 s) 0.33
    const double base = coasting_ratio(0.60e-3, 2.0), dynamic = coasting_ratio(2.38e-3, 0.05);
    MESSAGE("T_c/T base = " << base << ", dynamic = " << dynamic << ", T_c base = " << coasting_time(0.60e-3, 2.0) << " s");
    CHECK(base == doctest::Approx(5.16e-5).epsilon(2e-3));
    CHECK(dynamic == doctest::Approx(0.33).epsilon(1e-2));
    CHECK(coasting_time(0.60e-3, 2.0) == doctest::Approx(0.60e-3 / (2.91 * 2.0)));
    // P_s L = rho phi0 g H0 L: phi0 = 0.58, H0 = 32.5 mm, L = 15 mm gives the paper's 2.91 N/m
    CHECK(hydrostatic_ps_l(1050, 0.58, 32.5e-3, 15e-3) == doctest::Approx(2.91).epsilon(2e-3));
    // the bed's own phi0 = 0.60 instead: 3 % larger P_s, 3 % smaller T_c/T
    CHECK(coasting_ratio(0.60e-3, 2.0, hydrostatic_ps_l(1050, 0.60, 32.5e-3, 15e-3)) < base);
}

namespace {
double normal(rng& g) {  // Box-Muller on the specified generator: the same numbers everywhere
    const double u1 = 1 - g.uniform(), u2 = g.uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
}
}  // namespace

TEST_CASE("test_fit_origin: dy/L = alpha dN_c, exact and noisy (coverage of the standard error)") {
    const double alpha = 8.63e-6;
    std::vector<double> x, y;
    for (int i = 1; i <= 12; ++i) {
        x.push_back(500.0 * i);
        y.push_back(alpha * 500.0 * i);
    }
    auto f = fit_through_origin(x, y);
    CHECK(f.alpha == doctest::Approx(alpha).epsilon(1e-13));
    CHECK(f.alpha_se < 1e-18);
    // noise sigma = 0.005 on dy/L: 400 data sets, |alpha_hat - alpha| < se in ~68 % of them
    rng g(42);
    const double sigma = 0.005;
    int inside = 0, inside2 = 0;
    double se_mean = 0;
    double sxx = 0;
    for (double v : x) sxx += v * v;
    const int trials = 400;
    for (int k = 0; k < trials; ++k) {
        for (std::size_t i = 0; i < x.size(); ++i) y[i] = alpha * x[i] + sigma * normal(g);
        f = fit_through_origin(x, y);
        inside += std::abs(f.alpha - alpha) < f.alpha_se;
        inside2 += std::abs(f.alpha - alpha) < 2 * f.alpha_se;
        se_mean += f.alpha_se / trials;
    }
    MESSAGE("origin fit: " << inside << "/" << trials << " within 1 se, " << inside2 << " within 2 se; mean se "
                           << se_mean << " vs sigma/sqrt(sum x^2) = " << sigma / std::sqrt(sxx));
    CHECK(inside > 0.60 * trials);
    CHECK(inside < 0.76 * trials);
    CHECK(inside2 > 0.92 * trials);
    CHECK(se_mean == doctest::Approx(sigma / std::sqrt(sxx)).epsilon(0.1));
}

TEST_CASE("test_fit_master_curve: beta, n of eq. (3.3) with alpha fixed, exact and noisy") {
    const double alpha = 8.63e-6, beta = 0.24, n = 0.44;
    std::vector<double> x, u, y;
    for (int i = 0; i < 16; ++i) {
        u.push_back(1e-5 * std::pow(10.0, 5.0 * i / 15));  // T_c/T from 1e-5 to 1
        x.push_back(i % 3 == 0 ? 0.0 : 2000.0 + 300.0 * i);  // frictionless cases have dN_c ~ 0
        y.push_back(alpha * x.back() - beta * std::pow(u.back(), n));
    }
    auto f = fit_master_curve(x, u, y, alpha);
    MESSAGE("exact data: beta = " << f.beta << ", n = " << f.n << " after " << f.iterations << " iterations");
    CHECK(f.converged);
    CHECK(f.beta == doctest::Approx(beta).epsilon(1e-9));
    CHECK(f.n == doctest::Approx(n).epsilon(1e-9));
    // from a poor start (beta = 1, n = 1.5) Levenberg-Marquardt walks to the same minimum
    f = fit_master_curve(x, u, y, alpha, 200, Eigen::Vector2d(1.0, 1.5));
    MESSAGE("exact data from (1, 1.5): beta = " << f.beta << ", n = " << f.n << " after " << f.iterations << " iterations");
    CHECK(f.converged);
    CHECK(f.beta == doctest::Approx(beta).epsilon(1e-8));
    CHECK(f.n == doctest::Approx(n).epsilon(1e-8));
    // noise sigma = 0.01 on dy/L: coverage of the covariance errors over 300 data sets
    rng g(7);
    const int trials = 300;
    int in_b = 0, in_n = 0;
    double bsum = 0, nsum = 0, se_b = 0, se_n = 0;
    for (int k = 0; k < trials; ++k) {
        std::vector<double> yn(y);
        for (double& v : yn) v += 0.01 * normal(g);
        f = fit_master_curve(x, u, yn, alpha);
        CHECK(f.converged);
        in_b += std::abs(f.beta - beta) < f.beta_se;
        in_n += std::abs(f.n - n) < f.n_se;
        bsum += f.beta / trials;
        nsum += f.n / trials;
        se_b += f.beta_se / trials;
        se_n += f.n_se / trials;
    }
    MESSAGE("noisy: mean beta = " << bsum << " (se " << se_b << "), mean n = " << nsum << " (se " << se_n << "); within 1 se: beta "
                                  << in_b << "/" << trials << ", n " << in_n << "/" << trials);
    CHECK(in_b > 0.58 * trials);
    CHECK(in_b < 0.78 * trials);
    CHECK(in_n > 0.58 * trials);
    CHECK(in_n < 0.78 * trials);
    CHECK(bsum == doctest::Approx(beta).epsilon(0.05));
    CHECK(nsum == doctest::Approx(n).epsilon(0.05));
}
