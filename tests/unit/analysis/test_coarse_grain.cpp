// Exact sphere-box overlap volume against an independent quadrature, and the
// coarse-grained fields built on it (tellin/analysis/sphere_box.hpp,
// tellin/analysis/coarse_grain.hpp).
#include <tellin/analysis/box_overlap.hpp>
#include <tellin/analysis/coarse_grain.hpp>
#include <tellin/analysis/coarse_grain_io.hpp>
#include <tellin/analysis/sphere_box.hpp>
#include <tellin/io/hdf5_file.hpp>

#include <Eigen/Geometry>
#include <doctest/doctest.h>
#include <fmt/core.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>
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

// ---- coarse-grained fields --------------------------------------------------

namespace {

// A simple cubic lattice of spacing a (radius r < a/2) filling [lo, hi].
analysis::particle_frame cubic_lattice(const vec3& lo, const vec3& hi, double a, double r, const vec3& first) {
    analysis::particle_frame f;
    for (double z = first.z(); z < hi.z(); z += a)
        for (double y = first.y(); y < hi.y(); y += a)
            for (double x = first.x(); x < hi.x(); x += a) {
                const vec3 p(x, y, z);
                if ((p.array() < lo.array()).any()) continue;
                f.position.push_back(p);
                f.velocity.push_back(vec3::Zero());
                f.radius.push_back(r);
                f.id.push_back(f.id.size());
            }
    return f;
}

constexpr double mm = 1e-3;

// Grid of 7 x 5 x 3 bins of edge 2a at an arbitrary offset, and a lattice
// that covers it with a margin: every bin then holds exactly the solid of 8
// lattice cells, phi = (4/3 pi r^3) / a^3.
struct lattice_case {
    double a = 1 * mm, r = 0.45 * mm;
    analysis::grid g;
    analysis::particle_frame f;
    lattice_case() {
        g.origin = vec3(0.3137, -0.2718, 0.1414) * mm;
        g.bin = vec3::Constant(2 * a);
        g.n = {7, 5, 3};
        const vec3 top = g.origin + g.bin.cwiseProduct(vec3(g.n[0], g.n[1], g.n[2]));
        f = cubic_lattice(g.origin - vec3::Constant(2 * a), top + vec3::Constant(2 * a), a, r,
                          g.origin - vec3::Constant(2 * a) + vec3(0.123, 0.456, 0.789) * mm);
    }
};

}  // namespace

TEST_CASE("coarse-graining: packing fraction of a cubic lattice, uniform velocity reproduced") {
    lattice_case L;
    const vec3 v0(0.0123, -0.0456, 0.0789);
    for (auto& v : L.f.velocity) v = v0;
    const auto F = analysis::coarse_grain(L.f, L.g);
    const double phi = ball(L.r) / (L.a * L.a * L.a);
    double worst_phi = 0, worst_v = 0;
    for (std::size_t b = 0; b < L.g.size(); ++b) {
        worst_phi = std::max(worst_phi, relative(F.phi[b], phi));
        worst_v = std::max(worst_v, (F.velocity[b] - v0).norm() / v0.norm());
        CHECK(F.valid[b] == 1);
    }
    CHECK(worst_phi < 1e-12);
    CHECK(worst_v < 1e-14);
    MESSAGE("cubic lattice, phi = " << phi << ": worst relative error of phi " << worst_phi
                                    << ", of a uniform velocity " << worst_v);

    // Shifting particles and grid together (the swimmer's frame) changes nothing.
    analysis::particle_frame moved = L.f;
    const vec3 shift(0, 3.21 * mm, 0);
    for (auto& p : moved.position) p += shift;
    const auto G = analysis::coarse_grain(moved, L.g, shift);
    for (std::size_t b = 0; b < L.g.size(); ++b) CHECK(G.phi[b] == doctest::Approx(F.phi[b]).epsilon(1e-12));

    // A grid half outside the lattice: the outer half is empty, not valid.
    analysis::grid half = L.g;
    half.origin.x() = L.g.origin.x() + 4 * L.g.bin.x();
    const auto H = analysis::coarse_grain(L.f, half);
    CHECK(H.phi[half.index(0, 2, 1)] == doctest::Approx(phi).epsilon(1e-12));
    CHECK(H.phi[half.index(6, 2, 1)] == 0);
    CHECK(H.valid[half.index(6, 2, 1)] == 0);
}

TEST_CASE("coarse-graining: phase average over frames, thread count does not matter") {
    lattice_case L;
    analysis::field_accumulator acc(L.g);
    analysis::particle_frame f1 = L.f, f2 = L.f;
    const vec3 dy(0, 1.7 * mm, 0);
    for (auto& p : f2.position) p += dy;  // the swimmer moved by dy between cycles
    for (auto& v : f1.velocity) v = vec3(1, 0, 0);
    for (auto& v : f2.velocity) v = vec3(3, 0, 0);
    acc.add(f1);
    acc.add(f2, dy);
    const auto F = acc.finish();
    CHECK(F.frames == 2);
    const double phi = ball(L.r) / (L.a * L.a * L.a);
    for (std::size_t b = 0; b < L.g.size(); ++b) {
        CHECK(F.phi[b] == doctest::Approx(phi).epsilon(1e-12));
        CHECK(F.velocity[b].x() == doctest::Approx(2.0).epsilon(1e-14));
    }

    // Random polydisperse spheres, bins smaller than some of them: the
    // sums are bit-identical for 1 and 2 threads (forced parallel).
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<double> u(0, 1);
    analysis::particle_frame R;
    for (int p = 0; p < 3000; ++p) {
        R.position.push_back(L.g.origin + vec3(u(gen) * 14, u(gen) * 10, u(gen) * 6) * mm);
        R.velocity.push_back(vec3(u(gen), u(gen), u(gen)));
        R.radius.push_back((0.3 + 1.5 * u(gen)) * mm);
        R.id.push_back(p);
    }
    std::vector<analysis::coarse_fields> out;
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        out.push_back(analysis::coarse_grain(R, L.g, vec3::Zero(), 0, {.min_items = 0}));  // threaded however small
    }
    CHECK(std::memcmp(out[0].phi.data(), out[1].phi.data(), out[0].phi.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(out[0].velocity.data(), out[1].velocity.data(), out[0].velocity.size() * sizeof(vec3)) == 0);
    // Total solid inside the grid: every sphere here lies inside it... up to
    // the ones sticking out; compare with the sum of exact volumes clipped
    // to the grid's box.
    const vec3 top = L.g.origin + L.g.bin.cwiseProduct(vec3(L.g.n[0], L.g.n[1], L.g.n[2]));
    double clipped = 0, binned = 0;
    for (std::size_t p = 0; p < R.size(); ++p) clipped += sphere_box_volume(R.position[p], R.radius[p], L.g.origin, top);
    for (double x : out[0].phi) binned += x * L.g.bin_volume();
    CHECK(binned == doctest::Approx(clipped).epsilon(1e-12));
    MESSAGE("3000 random spheres: binned solid / solid inside the grid - 1 = " << binned / clipped - 1);
}

TEST_CASE("strain rate: rigid rotation gives zero, pure shear and extension the known gamma_dot") {
    lattice_case L;
    const vec3 Omega(0.3, -1.1, 0.7), V(0.01, 0.02, -0.03);  // rad/s, m/s
    for (std::size_t p = 0; p < L.f.size(); ++p) L.f.velocity[p] = Omega.cross(L.f.position[p]) + V;
    const auto R = analysis::coarse_grain(L.f, L.g);
    double worst_rot = 0;
    for (double g : R.gamma_dot) worst_rot = std::max(worst_rot, g / Omega.norm());
    CHECK(worst_rot < 1e-10);

    const double shear = 2.5;  // 1/s
    for (std::size_t p = 0; p < L.f.size(); ++p) L.f.velocity[p] = vec3(shear * L.f.position[p].y(), 0, 0);
    const auto S = analysis::coarse_grain(L.f, L.g);
    double worst_shear = 0;
    for (double g : S.gamma_dot) worst_shear = std::max(worst_shear, relative(g, shear));  // sqrt(2 D':D') = shear
    CHECK(worst_shear < 1e-9);
    MESSAGE("lattice fields: rigid rotation gamma_dot / |Omega| <= " << worst_rot
                                                                    << "; simple shear: worst relative error "
                                                                    << worst_shear);

    // On an analytic cell-centred field (edges one-sided, also exact for a
    // linear field): pure shear, and plane extension u = (e x, -e y, 0)
    // with D' = diag(e, -e, 0), gamma_dot = sqrt(2 * 2 e^2) = 2 e.
    analysis::grid g = analysis::grid::centred(vec3(0.01, 0.02, 0.03), vec3(0.01, 0.008, 0.006), 0.002);
    std::vector<vec3> u(g.size());
    const double e = 0.8;
    for (index_t k = 0; k < g.n[2]; ++k)
        for (index_t j = 0; j < g.n[1]; ++j)
            for (index_t i = 0; i < g.n[0]; ++i) {
                const vec3 c = g.centre(i, j, k);
                u[g.index(i, j, k)] = vec3(e * c.x(), -e * c.y(), 0);
            }
    const auto D = analysis::strain_rate_tensors(g, u);
    for (const auto& d : D) {
        CHECK(analysis::shear_rate(d) == doctest::Approx(2 * e).epsilon(1e-12));
        CHECK(analysis::second_invariant(d) == doctest::Approx(e * e).epsilon(1e-12));  // J2 = gamma_dot^2 / 4
    }
    mat3 simple = mat3::Zero();
    simple(0, 1) = simple(1, 0) = shear / 2;
    CHECK(analysis::shear_rate(simple) == doctest::Approx(shear).epsilon(1e-15));
    // An isotropic expansion has no deviator.
    CHECK(analysis::shear_rate(mat3::Identity() * 3.0) == doctest::Approx(0.0));
}

TEST_CASE("grid: centred has a bin centred on the centre, odd counts, covers the extent") {
    const vec3 c(0.001, -0.002, 0.0325), ext(0.055, 0.040, 0.025);
    const auto g = analysis::grid::centred(c, ext, 0.002);
    for (int a = 0; a < 3; ++a) {
        CHECK(g.n[a] % 2 == 1);
        CHECK(g.n[a] * g.bin[a] >= ext[a] - 1e-15);
        CHECK(g.n[a] * g.bin[a] < ext[a] + 2 * g.bin[a]);
    }
    const vec3 mid = g.centre(g.n[0] / 2, g.n[1] / 2, g.n[2] / 2);
    CHECK((mid - c).norm() < 1e-15);
    CHECK(g.layer(2, c.z()) == g.n[2] / 2);
    CHECK(g.layer(2, g.origin.z() - 1e-9) == -1);
    CHECK_THROWS(analysis::grid::centred(c, ext, 0));
}

TEST_CASE("coarse-grained output: HDF5 + XDMF readable back, CSV slice") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / fmt::format("tellin_cg_{}", ::getpid());
    fs::create_directories(dir);
    lattice_case L;
    for (std::size_t p = 0; p < L.f.size(); ++p) L.f.velocity[p] = vec3(2.0 * L.f.position[p].y(), 0, 0.5);
    const auto F = analysis::coarse_grain(L.f, L.g);
    const std::string h5 = (dir / "fields.h5").string();
    analysis::write_fields(F, h5, vec3(0, 0.01, 0), 1.5);
    REQUIRE(fs::exists(h5));
    REQUIRE(fs::exists(dir / "fields.xdmf"));

    const auto f = io::hdf5_file::open(h5);
    using dims = std::vector<hsize_t>;
    CHECK(f.read_attribute<std::string>("/", "format") == "tellin-fields");
    CHECK(f.dims("fields/phi") == dims{3, 5, 7});
    CHECK(f.dims("fields/velocity") == dims{3, 5, 7, 3});
    CHECK(f.dims("fields/gamma_dot") == dims{3, 5, 7});
    CHECK(f.dims("fields/valid") == dims{3, 5, 7});
    const auto origin = f.read<double>("grid/origin");
    CHECK(origin[1] == doctest::Approx(L.g.origin.y() + 0.01));
    CHECK(f.read<std::int32_t>("grid/counts") == std::vector<std::int32_t>{7, 5, 3});
    // Values round-trip (C order, x fastest).
    std::vector<double> vel(3 * L.g.size());
    {
        auto d = f.open_dataset("fields/velocity");
        REQUIRE(H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, vel.data()) >= 0);
    }
    const std::size_t b = L.g.index(4, 3, 2);
    CHECK(vel[3 * b] == F.velocity[b].x());
    CHECK(vel[3 * b + 2] == F.velocity[b].z());
    // and the reader gives the fields back as written
    double t = 0;
    const auto back = analysis::read_fields(h5, &t);
    CHECK(t == 1.5);
    CHECK(back.frames == F.frames);
    CHECK(back.grid.n == F.grid.n);
    CHECK(back.grid.origin.y() == doctest::Approx(L.g.origin.y() + 0.01));
    CHECK(back.phi == F.phi);
    CHECK(back.velocity == F.velocity);
    CHECK(back.gamma_dot == F.gamma_dot);
    CHECK(back.valid == F.valid);
    CHECK_THROWS_AS(analysis::read_fields((dir / "fields.xdmf").string()), io_error);

    // Every dataset the sidecar names exists, with the shape it declares.
    std::ifstream in(dir / "fields.xdmf");
    std::stringstream text;
    text << in.rdbuf();
    const std::string x = text.str();
    CHECK(x.find("3DCoRectMesh") != std::string::npos);
    CHECK(x.find("Dimensions=\"4 6 8\"") != std::string::npos);  // nodes, z y x
    const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):/([^<]+)</DataItem>");
    int n_items = 0;
    for (auto it = std::sregex_iterator(x.begin(), x.end(), item); it != std::sregex_iterator(); ++it) {
        ++n_items;
        CHECK((*it)[2].str() == "fields.h5");
        const std::string name = (*it)[3].str();
        REQUIRE(f.exists(name));
        std::string shape;
        for (auto d : f.dims(name)) {
            if (!shape.empty()) shape += ' ';
            shape += std::to_string(d);
        }
        CHECK(shape == (*it)[1].str());
    }
    CHECK(n_items == 4);

    // The mid-plane slice (x-y through the central layer) as CSV.
    const double zmid = L.g.centre(0, 0, 1).z();
    const auto s = analysis::slice(F, 2, zmid);
    CHECK(s.nu == 7);
    CHECK(s.nw == 5);
    CHECK(s.coordinate == doctest::Approx(zmid));
    CHECK(s.velocity[s.at(4, 3)].x() == F.velocity[L.g.index(4, 3, 1)].x());
    const std::string csv = (dir / "slice.csv").string();
    analysis::write_slice_csv(s, csv);
    std::ifstream c(csv);
    std::string line;
    int rows = 0;
    std::getline(c, line);
    CHECK(line == "x,y,z,phi,ux,uy,uz,gamma_dot,valid");
    while (std::getline(c, line)) ++rows;
    CHECK(rows == 35);
    CHECK_THROWS(analysis::slice(F, 2, 1.0));

    // A temporal collection over two fields files (the second moved with
    // the swimmer), each referenced relative to the series file.
    const std::string h5b = (dir / "sub" / "fields_b.h5").string();
    fs::create_directories(dir / "sub");
    analysis::write_fields(F, h5b, vec3(0, 0.02, 0), 2.5);
    const std::string series = (dir / "series.xdmf").string();
    analysis::write_fields_series({h5, h5b}, {}, series);
    std::ifstream sin(series);
    std::stringstream st;
    st << sin.rdbuf();
    const std::string sx = st.str();
    CHECK(sx.find("CollectionType=\"Temporal\"") != std::string::npos);
    CHECK(sx.find("<Time Value=\"2.5\"/>") != std::string::npos);
    int refs = 0;
    for (auto it = std::sregex_iterator(sx.begin(), sx.end(), item); it != std::sregex_iterator(); ++it) {
        ++refs;
        CHECK(fs::exists(dir / (*it)[2].str()));
    }
    CHECK(refs == 8);
    CHECK(sx.find("sub/fields_b.h5:/fields/phi") != std::string::npos);
    CHECK_THROWS_AS(analysis::write_fields_series({csv}, {}, series), io_error);  // not HDF5
    fs::remove_all(dir);
}

TEST_CASE("box overlap: the separating-axis test against named cases and sampled points") {
    using analysis::oriented_box;
    const vec3 lo(0, 0, 0), hi(1, 1, 1);
    oriented_box b;
    b.half = vec3(0.5, 0.5, 0.5);
    b.centre = vec3(1.9, 0.5, 0.5);
    CHECK_FALSE(analysis::intersects(b, lo, hi));  // 0.4 apart along x
    b.centre = vec3(1.4, 0.5, 0.5);
    CHECK(analysis::intersects(b, lo, hi));
    // a square turned 45 deg about z near the bin's corner: its bounding box
    // overlaps the bin, the square does not (separated along its own diagonal axis)
    b.axes = Eigen::AngleAxis<double>(std::numbers::pi / 4, vec3::UnitZ()).toRotationMatrix();
    b.half = vec3(0.5, 0.5, 0.5);
    b.centre = vec3(1.0, 1.0, 0.5) + vec3(1, 1, 0).normalized() * (0.5 + 0.05);  // its face 0.05 short of the corner
    CHECK_FALSE(analysis::intersects(b, lo, hi));
    b.centre = vec3(1.0, 1.0, 0.5) + vec3(1, 1, 0).normalized() * (0.5 - 0.02);  // its face 0.02 past the corner
    CHECK(analysis::intersects(b, lo, hi));
    // the box rebuilt from its own corners
    const auto c = b.corners();
    std::vector<vec3> pts(c.begin(), c.end());
    pts.insert(pts.end(), c.begin(), c.end());  // duplicates, as in a triangle mesh
    const auto r = analysis::box_from_corners(pts);
    CHECK((r.centre - b.centre).norm() < 1e-12);
    CHECK((r.half - b.half).norm() < 1e-12);
    // random thin plates: a sampled point of the plate inside the bin means they intersect
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 2);
    int agreed = 0;
    for (int trial = 0; trial < 300; ++trial) {
        oriented_box p;
        p.centre = vec3(u(rng), u(rng), u(rng));
        p.axes = Eigen::AngleAxis<double>(u(rng) * 3, vec3(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
        p.half = vec3(0.05, 0.6, 0.6);
        bool sampled_inside = false;
        for (int i = -4; i <= 4 && !sampled_inside; ++i)
            for (int j = -10; j <= 10 && !sampled_inside; ++j)
                for (int k = -10; k <= 10 && !sampled_inside; ++k) {
                    const vec3 q = p.centre + p.axes * vec3(p.half.x() * i / 4, p.half.y() * j / 10, p.half.z() * k / 10);
                    sampled_inside = (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all();
                }
        const bool sat = analysis::intersects(p, lo, hi);
        if (sampled_inside) CHECK(sat);
        agreed += sat == sampled_inside;
    }
    CHECK(agreed > 270);  // the rest: thin overlaps the sampling misses
}
