// Exact sphere-box overlap volume against an independent quadrature, and the
// coarse-grained fields built on it (tellin/analysis/sphere_box.hpp,
// tellin/analysis/coarse_grain.hpp).
#include <tellin/analysis/sphere_box.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace tellin;
using analysis::sphere_box_volume;

namespace {

constexpr double pi = std::numbers::pi;
double ball(double r) { return 4.0 / 3.0 * pi * r * r * r; }

// ---- the independent answer: nested Gauss-Legendre quadrature -------------
//
// The overlap volume is integrated slice by slice in z; each slice (a disk of
// radius rho cut by the bin's rectangle) is integrated in x of the chord
// length in y. Substitutions x = rho sin t and z = r sin s remove the
// square-root endpoints of the disk and of the ball, and every kink of the
// integrands (where a chord or a slice meets a bin face, edge or corner) is a
// breakpoint, so the inner integral is of a smooth function on each piece
// (fixed 24-point rule, exact to rounding) and the outer one is adaptive.
// Nothing here shares code or formulas with sphere_box.hpp.

struct gauss_legendre {
    std::vector<double> x, w;  // on [-1, 1]
    explicit gauss_legendre(int n) : x(n), w(n) {
        for (int i = 0; i < n; ++i) {
            double t = std::cos(pi * (i + 0.75) / (n + 0.5));  // Newton from the asymptotic root
            double dp = 1;
            for (int it = 0; it < 100; ++it) {
                double p0 = 1, p1 = t;  // P_{n-1}, P_n by the three-term recurrence
                for (int k = 2; k <= n; ++k) {
                    const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n * (t * p1 - p0) / (t * t - 1);
                const double dt = p1 / dp;
                t -= dt;
                if (std::abs(dt) < 1e-15) break;
            }
            x[i] = t;
            w[i] = 2 / ((1 - t * t) * dp * dp);
        }
    }
    double operator()(const std::function<double(double)>& f, double a, double b) const {
        const double m = (a + b) / 2, h = (b - a) / 2;
        double s = 0;
        for (std::size_t i = 0; i < x.size(); ++i) s += w[i] * f(m + h * x[i]);
        return s * h;
    }
};

const gauss_legendre& rule() {
    static const gauss_legendre g(24);
    return g;
}

// Bisect until halving changes the 24-point answer by less than tol (the
// refinement then concentrates at the fractional-power endpoints).
double adapt(const std::function<double(double)>& f, double a, double b, double whole, double tol, int depth) {
    const double m = (a + b) / 2;
    const double l = rule()(f, a, m), r = rule()(f, m, b);
    if (depth > 30 || std::abs(l + r - whole) <= tol + 1e-14 * std::abs(l + r)) return l + r;
    return adapt(f, a, m, l, tol, depth + 1) + adapt(f, m, b, r, tol, depth + 1);
}

// Integral of f over [a, b] split at the breakpoints `cuts` inside it.
double piecewise(const std::function<double(double)>& f, double a, double b, std::vector<double> cuts, double tol) {
    // tol = 0: one fixed rule per piece (smooth pieces); else adaptive.
    cuts.push_back(a);
    cuts.push_back(b);
    std::sort(cuts.begin(), cuts.end());
    double s = 0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double lo = std::clamp(cuts[k], a, b), hi = std::clamp(cuts[k + 1], a, b);
        if (hi <= lo) continue;
        s += tol > 0 ? adapt(f, lo, hi, rule()(f, lo, hi), tol, 0) : rule()(f, lo, hi);
    }
    return s;
}

// Area of the disk of radius rho (centre 0) inside [x0, x1] x [y0, y1].
double disk_rectangle_area(double rho, double x0, double x1, double y0, double y1) {
    if (rho <= 0) return 0;
    const double a = std::asin(std::clamp(x0 / rho, -1.0, 1.0)), b = std::asin(std::clamp(x1 / rho, -1.0, 1.0));
    if (b <= a) return 0;
    auto f = [&](double t) {
        const double w = rho * std::cos(t);  // half chord at x = rho sin t
        return rho * std::cos(t) * std::max(0.0, std::min(y1, w) - std::max(y0, -w));
    };
    std::vector<double> cuts;
    for (double y : {y0, y1})
        if (std::abs(y) < rho) {
            cuts.push_back(std::acos(std::abs(y) / rho));
            cuts.push_back(-std::acos(std::abs(y) / rho));
        }
    return piecewise(f, a, b, cuts, 0);
}

double quadrature_volume(const vec3& c, double r, const vec3& lo, const vec3& hi) {
    const vec3 l = lo - c, h = hi - c;
    const double s0 = std::asin(std::clamp(l.z() / r, -1.0, 1.0)), s1 = std::asin(std::clamp(h.z() / r, -1.0, 1.0));
    if (s1 <= s0) return 0;
    auto f = [&](double s) {
        const double z = r * std::sin(s);
        const double rho = std::sqrt(std::max(r * r - z * z, 0.0));
        return r * std::cos(s) * disk_rectangle_area(rho, l.x(), h.x(), l.y(), h.y());
    };
    // Slices change shape where the disk radius passes a face (|x|, |y|) or
    // an edge (sqrt(x^2 + y^2)) of the bin.
    std::vector<double> cuts;
    for (double x : {l.x(), h.x()})
        for (double y : {l.y(), h.y()})
            for (double q : {std::abs(x), std::abs(y), std::hypot(x, y)})
                if (q < r) {
                    const double s = std::acos(q / r);  // z = r sin(s) = sqrt(r^2 - q^2)
                    cuts.push_back(s);
                    cuts.push_back(-s);
                }
    return piecewise(f, s0, s1, cuts, 1e-17 * r * r * r);
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

}  // namespace

TEST_CASE("sphere-box volume: closed form against nested quadrature, named cases") {
    const vec3 lo = vec3::Zero(), hi = vec3::Ones();  // the bin: unit cube
    struct named {
        const char* what;
        vec3 c;
        double r;
    };
    const named cases[] = {
        {"centred in the bin", vec3(0.5, 0.5, 0.5), 0.3},
        {"crossing one face", vec3(0.5, 0.5, 0.9), 0.3},
        {"crossing an edge", vec3(0.9, 0.5, 0.9), 0.3},
        {"crossing a corner", vec3(0.9, 0.9, 0.9), 0.3},
        {"corner, centre outside", vec3(1.1, 1.05, 1.15), 0.3},
        {"edge, centre outside", vec3(0.4, 1.1, -0.1), 0.3},
        {"larger than the bin", vec3(0.5, 0.5, 0.5), 0.8},
        {"larger, off centre", vec3(0.3, 0.6, 0.45), 1.1},
        {"bin inside the sphere", vec3(0.5, 0.4, 0.6), 1.2},
    };
    double worst = 0;
    for (const auto& k : cases) {
        const double exact = sphere_box_volume(k.c, k.r, lo, hi);
        const double quad = quadrature_volume(k.c, k.r, lo, hi);
        const double e = relative(exact, quad);
        worst = std::max(worst, e);
        INFO(std::string(k.what) << ": closed form " << exact << ", quadrature " << quad);
        CHECK(e < 1e-9);
        CHECK(exact > 0);
    }
    MESSAGE("named cases: worst relative difference to quadrature " << worst);

    // Answers known without any integration.
    CHECK(sphere_box_volume(vec3(0.5, 0.5, 0.5), 0.3, lo, hi) == doctest::Approx(ball(0.3)).epsilon(1e-15));
    CHECK(sphere_box_volume(vec3(0.5, 0.5, 0.5), 0.9, lo, hi) == doctest::Approx(1.0).epsilon(1e-15));  // > sqrt(3)/2
    CHECK(sphere_box_volume(vec3(0.5, 0.5, 1.0), 0.3, lo, hi) == doctest::Approx(ball(0.3) / 2).epsilon(1e-14));
    CHECK(sphere_box_volume(vec3(1.0, 0.5, 1.0), 0.3, lo, hi) == doctest::Approx(ball(0.3) / 4).epsilon(1e-14));
    CHECK(sphere_box_volume(vec3(1.0, 1.0, 1.0), 0.3, lo, hi) == doctest::Approx(ball(0.3) / 8).epsilon(1e-14));
    const double h = 0.1, cap = pi * h * h * (3 * 0.3 - h) / 3;  // cap of height h
    CHECK(sphere_box_volume(vec3(0.5, 0.5, 1.2), 0.3, lo, hi) == doctest::Approx(cap).epsilon(1e-14));
    // Disjoint, including a sphere whose bounding box overlaps the bin but
    // which misses the bin's corner (distance 0.52 > r = 0.5).
    CHECK(sphere_box_volume(vec3(2, 2, 2), 0.5, lo, hi) == 0);
    CHECK(sphere_box_volume(vec3(1.3, 1.3, 1.3), 0.5, lo, hi) == 0);
    CHECK(sphere_box_volume(vec3(0.5, 0.5, 1.3), 0.3, lo, hi) == 0);  // touching
}

TEST_CASE("sphere-box volume: random spheres and bins against quadrature") {
    std::mt19937_64 gen(20160311);
    std::uniform_real_distribution<double> u(0, 1);
    double worst = 0, worst_abs = 0;
    int n_checked = 0;
    for (int t = 0; t < 300; ++t) {
        const double r = 0.2 + 1.8 * u(gen);
        const vec3 lo(u(gen) - 0.5, u(gen) - 0.5, u(gen) - 0.5);
        const vec3 hi = lo + vec3(0.1 + 2 * u(gen), 0.1 + 2 * u(gen), 0.1 + 2 * u(gen));
        const vec3 c = lo + (hi - lo).cwiseProduct(vec3(u(gen), u(gen), u(gen))) +
                       vec3(u(gen) - 0.5, u(gen) - 0.5, u(gen) - 0.5) * r;
        const double exact = sphere_box_volume(c, r, lo, hi);
        const double quad = quadrature_volume(c, r, lo, hi);
        const double v = ball(r);
        worst_abs = std::max(worst_abs, std::abs(exact - quad) / v);
        if (quad > 1e-4 * v) {  // relative error is only meaningful off tiny slivers
            ++n_checked;
            const double e = relative(exact, quad);
            worst = std::max(worst, e);
            INFO("case " << t << " r " << r << " centre " << c.transpose() << " lo " << lo.transpose() << " hi "
                         << hi.transpose() << " exact " << exact << " quad " << quad);
            CHECK(e < 1e-9);
        }
        CHECK(std::abs(exact - quad) < 1e-12 * v);
    }
    MESSAGE("random cases: " << n_checked << " with overlap > 1e-4 V, worst relative difference " << worst
                             << "; all 300: worst |difference| / V = " << worst_abs);
}

TEST_CASE("sphere-box volume: a partition of space sums to the sphere volume") {
    std::mt19937_64 gen(42);
    std::uniform_real_distribution<double> u(0, 1);
    double worst = 0;
    for (int t = 0; t < 60; ++t) {
        const double r = 0.5 + u(gen);
        const vec3 c(u(gen), u(gen), u(gen));
        // Bins from 0.07 r (hundreds of bins inside the sphere) to 2.5 r, not
        // cubes, at a random offset.
        const vec3 h = r * vec3(0.07 + 2.4 * u(gen), 0.07 + 2.4 * u(gen), 0.07 + 2.4 * u(gen));
        const vec3 o = c - vec3(r, r, r) - h.cwiseProduct(vec3(u(gen), u(gen), u(gen)));
        double sum = 0;
        for (int i = 0; o.x() + i * h.x() < c.x() + r; ++i)
            for (int j = 0; o.y() + j * h.y() < c.y() + r; ++j)
                for (int k = 0; o.z() + k * h.z() < c.z() + r; ++k) {
                    const vec3 lo = o + vec3(i * h.x(), j * h.y(), k * h.z());
                    sum += sphere_box_volume(c, r, lo, lo + h);
                }
        const double e = relative(sum, ball(r));
        worst = std::max(worst, e);
        CHECK(e < 1e-12);
    }
    MESSAGE("partition sums: worst relative difference to 4/3 pi r^3 " << worst);
}
