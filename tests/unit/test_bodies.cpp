// Integrators compared on one impact, a free body's momentum, insertion and
// deletion, and the configuration front end.
#include <doctest/doctest.h>
#include <tellin/app/options.hpp>
#include <tellin/contact/restitution.hpp>
#include <tellin/integrate/symplectic_euler.hpp>
#include <tellin/integrate/velocity_verlet_predictor.hpp>
#include <tellin/particles/insertion.hpp>

#include <filesystem>
#include <fstream>

#include "support.hpp"

using namespace tellin;

namespace {
// A sphere oscillating on a wall under gravity, always in contact (elastic
// Hertz, smooth force): its height after 3 ms, a smooth function of dt.
template <class Integrator>
real height_after(real dt, real dissipation = 0) {
    scene<contact_model<plugins::hertz_viscoelastic>, Integrator, field::gravity> s;
    s.law = plugins::hertz_viscoelastic({.dissipation = dissipation});
    const real r = 0.5e-3;
    s.config.domain = test::big_domain();
    s.walls = {boundary::plane(vec3::Zero(), vec3::UnitZ(), "floor")};
    s.particles.add(vec3(0, 0, r - 1e-6), vec3(0, 0, 1e-3), r, test::rho);
    s.config.dt = dt;
    s.run(std::uint64_t(std::llround(3e-3 / dt)));
    return s.particles.x[0].z();
}
}  // namespace

TEST_CASE_TEMPLATE("integrators converge at their stated order", I, integrate::velocity_verlet,
                   integrate::symplectic_euler, integrate::velocity_verlet_predictor) {
    const real dt = 2e-6;
    const real ref = height_after<I>(dt / 64);
    const real e1 = std::abs(height_after<I>(dt) - ref), e2 = std::abs(height_after<I>(dt / 2) - ref),
               e3 = std::abs(height_after<I>(dt / 4) - ref);
    const real order = 0.5 * std::log2(e1 / e3);
    MESSAGE(std::string(I::name) << ": height error " << e1 << " / " << e2 << " / " << e3
                                 << " at dt = 2, 1, 0.5 us; observed order " << order);
    CHECK(order > I::order - 0.3);
    CHECK(order < I::order + 0.3);
}

TEST_CASE("damped contact (eq. 2.2): velocity Verlet drops to first order, the predictor keeps second") {
    const real dt = 2e-6, a = 1.63e-5 * 10;  // strong damping makes the lag visible
    auto order_of = [&](auto tag) {
        using I = decltype(tag);
        const real ref = height_after<I>(dt / 64, a);
        const real e1 = std::abs(height_after<I>(dt, a) - ref), e3 = std::abs(height_after<I>(dt / 4, a) - ref);
        return 0.5 * std::log2(e1 / e3);
    };
    const real vv = order_of(integrate::velocity_verlet{}), pred = order_of(integrate::velocity_verlet_predictor{});
    MESSAGE("damped sphere on a wall: observed order velocity_verlet " << vv << ", velocity_verlet_predictor " << pred);
    CHECK(vv < 1.6);
    CHECK(pred > 1.8);
    CHECK(pred > vv + 0.4);
}

TEST_CASE("a free body hit by a sphere: momentum along the free axis is conserved") {
    using plate_part = body::part<body::plate, body::fixed_motion>;
    using block = body::compound_body<plate_part>;
    scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::no_field, block> s;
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

TEST_CASE("random insertion places non-overlapping spheres; the deletion plane cuts the surface") {
    scene<contact_model<plugins::hertz_viscoelastic>> s;
    const aabb box{vec3::Zero(), vec3(8e-3, 8e-3, 20e-3)};
    s.config.domain = {vec3::Constant(-1e-3), vec3(9e-3, 9e-3, 21e-3)};
    s.walls = boundary::box_container(box);
    polydisperse_spheres gen({.seed = 2});
    const auto rep = insert_random(s.particles, gen, box, 500);
    CHECK(rep.inserted + rep.failed == 500);
    CHECK(rep.inserted > 450);
    const auto& P = s.particles;
    bool overlap = false, inside = true;
    for (std::size_t i = 0; i < P.size(); ++i) {
        inside = inside && (P.x[i].array() - P.radius[i] >= box.lo.array()).all() &&
                 (P.x[i].array() + P.radius[i] <= box.hi.array()).all();
        for (std::size_t j = i + 1; j < P.size(); ++j)
            overlap = overlap || (P.x[i] - P.x[j]).norm() < P.radius[i] + P.radius[j];
    }
    CHECK_FALSE(overlap);
    CHECK(inside);
    s.initialize();
    deletion_plane plane{.height = 20e-3, .speed = 1.0, .stop_height = 6e-3};
    const std::size_t before = P.size();
    while (!plane.done()) {
        s.step();
        plane.advance(s, s.config.dt);
    }
    bool above = false;
    for (std::size_t i = 0; i < P.size(); ++i) above = above || P.x[i].z() + P.radius[i] > 6e-3;
    CHECK_FALSE(above);
    CHECK(plane.deleted == before - P.size());
    CHECK(plane.deleted > 0);
}

TEST_CASE("options: defaults < config file < flags; unknown keys and out-of-range values are errors") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / "tellin_options_test";
    fs::create_directories(dir);
    auto parse = [&](std::vector<std::string> args, double& mu, int& n) {
        app::options o("prog", "test");
        o.add("contact.mu", mu, "friction", 0, 10);
        o.add("n", n, "count", 1, 100);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        return o.parse(int(argv.size()), argv.data());
    };
    std::ofstream(dir / "ok.toml") << "n = 5\n[contact]\nmu = 0.3\n";
    std::ofstream(dir / "bad.toml") << "n = 5\nbogus = 1\n";
    std::ofstream(dir / "wrong.toml") << "n = 'five'\n";
    double mu = 0.4;
    int n = 3;
    CHECK(parse({"prog"}, mu, n));
    CHECK(mu == 0.4);
    CHECK(parse({"prog", "--config", (dir / "ok.toml").string()}, mu, n));
    CHECK(mu == 0.3);
    CHECK(n == 5);
    CHECK(parse({"prog", "--config", (dir / "ok.toml").string(), "--n", "7"}, mu, n));
    CHECK(n == 7);
    CHECK_THROWS_WITH_AS(parse({"prog", "--config", (dir / "bad.toml").string()}, mu, n), doctest::Contains("bogus"), input_error);
    CHECK_THROWS_WITH_AS(parse({"prog", "--config", (dir / "wrong.toml").string()}, mu, n), doctest::Contains("wrong type"), input_error);
    CHECK_THROWS_WITH_AS(parse({"prog", "--contact.mu", "-1"}, mu, n), doctest::Contains("out of range [0, 10]"), input_error);
    CHECK_THROWS_AS(parse({"prog", "--nonsense", "1"}, mu, n), input_error);
    CHECK_THROWS_AS(parse({"prog", "--n", "x"}, mu, n), input_error);
    CHECK_THROWS_AS(parse({"prog", "--config", (dir / "missing.toml").string()}, mu, n), input_error);
    fs::remove_all(dir);
}
