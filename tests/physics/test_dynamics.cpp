// Many-step dynamics against conservation laws and analytic equilibria.
#include <doctest/doctest.h>
#include <tellin/particles/insertion.hpp>
#include <tellin/scene/scene.hpp>

#include <utility>

#include "support.hpp"

using namespace tellin;

namespace {
using elastic_gas = scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::no_field>;
using frictional_free = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>,
                              integrate::velocity_verlet, field::no_field>;
using frictional_incline = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>,
                                 integrate::velocity_verlet, field::gravity>;
}  // namespace

TEST_CASE("frictionless elastic gas in a box: energy drift bounded over 1e5 steps") {
    elastic_gas s;
    s.law = plugins::hertz_viscoelastic({.dissipation = 0});
    const aabb box{vec3::Zero(), vec3::Constant(8e-3)};
    s.config.domain = {vec3::Constant(-1e-3), vec3::Constant(9e-3)};
    s.walls = boundary::box_container(box, true);
    polydisperse_spheres gen({.seed = 11});
    insert_random(s.particles, gen, box, 60);
    rng g(4);
    for (auto& v : s.particles.v) v = vec3(g.uniform(-0.2, 0.2), g.uniform(-0.2, 0.2), g.uniform(-0.2, 0.2));
    s.config.dt = s.law.collision_time(0.22e-3, test::sphere_mass(0.44e-3) / 2, 0.6) / 60;
    s.initialize();
    const real e0 = s.kinetic_energy() + s.elastic_energy();
    real worst = 0, early = 0, late = 0;
    const int steps = 100000;
    for (int k = 0; k < steps; ++k) {
        s.step();
        if (k % 100 == 0) {
            const real e = s.kinetic_energy() + s.elastic_energy();
            worst = std::max(worst, std::abs(e / e0 - 1));
            if (k < steps / 10) early += e;
            if (k >= steps - steps / 10) late += e;
        }
    }
    const real drift = late / early - 1;
    MESSAGE("60 spheres, 1e5 steps at t_c/60: max |dE/E0| = " << worst << ", drift (last 10% vs first 10%) = " << drift
                                                             << ", rebuilds = " << s.neighbor_list().builds());
    CHECK(s.particles.size() == 60);
    CHECK(worst < 2e-3);
    CHECK(std::abs(drift) < 1e-3);
}

TEST_CASE("frictional collisions in free space conserve linear and angular momentum") {
    frictional_free s;
    s.config.domain = test::big_domain();
    polydisperse_spheres gen({.seed = 5});
    insert_random(s.particles, gen, {vec3::Zero(), vec3::Constant(4e-3)}, 40);
    rng g(9);
    for (auto& v : s.particles.v) v = vec3(g.uniform(-0.1, 0.1), g.uniform(-0.1, 0.1), g.uniform(-0.1, 0.1));
    for (auto& w : s.particles.rot.w) w = vec3(g.uniform(-300, 300), g.uniform(-300, 300), g.uniform(-300, 300));
    // converge the cloud so that it collides: velocities towards the centre
    for (std::size_t i = 0; i < s.particles.size(); ++i) s.particles.v[i] += 20 * (vec3::Constant(2e-3) - s.particles.x[i]);
    s.config.dt = 2e-7;
    auto momentum = [&] {
        vec3 p = vec3::Zero(), l = vec3::Zero();
        const auto& P = s.particles;
        for (std::size_t i = 0; i < P.size(); ++i) {
            p += P.mass[i] * P.v[i];
            l += P.mass[i] * P.x[i].cross(P.v[i]) + P.rot.w[i] / P.rot.inv_inertia[i];
        }
        return std::pair{p, l};
    };
    s.initialize();
    const auto [p0, l0] = momentum();
    const real ke0 = s.kinetic_energy();
    s.run(3000);
    const auto [p1, l1] = momentum();
    MESSAGE("|dP|/|P0| = " << (p1 - p0).norm() / p0.norm() << ", |dL|/|L0| = " << (l1 - l0).norm() / l0.norm()
                           << ", contacts now " << s.pair_contact_count() << ", KE lost " << 1 - s.kinetic_energy() / ke0);
    CHECK(s.kinetic_energy() < 0.99 * ke0);  // collisions did happen
    CHECK((p1 - p0).norm() <= 1e-12 * p0.norm() + 1e-18);
    CHECK((l1 - l0).norm() <= 1e-9 * l0.norm());
}

TEST_CASE("sphere at rest on a wall under gravity: Hertz equilibrium overlap") {
    scene<contact_model<plugins::hertz_viscoelastic>> s;
    const real r = 0.5e-3, m = test::sphere_mass(r);
    s.config.domain = test::big_domain();
    s.walls = {boundary::plane(vec3::Zero(), vec3::UnitZ(), "floor")};
    s.particles.add(vec3(0, 0, r), vec3::Zero(), r, test::rho);
    s.config.dt = 1e-6;
    s.run(60000);
    const real es = 1e6 / (1 - 0.34 * 0.34);
    const real expected = std::pow(1.5 * m * 9.81 / (es * std::sqrt(r)), 2.0 / 3.0);
    const real got = r - s.particles.x[0].z();
    MESSAGE("equilibrium overlap " << got << " m, Hertz " << expected << " m, rel. err " << got / expected - 1);
    CHECK(got == doctest::Approx(expected).epsilon(1e-6));
}

TEST_CASE("sphere on an incline: rolls without slip below tan(beta) = 3.5 mu, slides above") {
    const real mu = 0.4, r = 0.5e-3, g = 9.81;
    for (real beta_deg : {20.0, 70.0}) {
        const real beta = beta_deg * test::pi / 180;
        frictional_incline s;
        s.friction_pw = plugins::mindlin_coulomb({.friction_coefficient = mu});
        s.field.g = g * vec3(std::sin(beta), 0, -std::cos(beta));
        s.config.domain = test::big_domain();
        s.walls = {boundary::plane(vec3::Zero(), vec3::UnitZ(), "incline")};
        const real m = test::sphere_mass(r), es = 1e6 / (1 - 0.34 * 0.34);
        const real xi = std::pow(1.5 * m * g * std::cos(beta) / (es * std::sqrt(r)), 2.0 / 3.0);
        s.particles.add(vec3(0, 0, r - xi), vec3::Zero(), r, test::rho);
        s.config.dt = 1e-6;
        s.run(5000);
        const real v1 = s.particles.v[0].x(), w1 = s.particles.rot.w[0].y(), t1 = s.time;
        s.run(10000);
        const real a = (s.particles.v[0].x() - v1) / (s.time - t1);
        const real alpha = (s.particles.rot.w[0].y() - w1) / (s.time - t1);
        const real slip = s.particles.v[0].x() - r * s.particles.rot.w[0].y();
        if (std::tan(beta) < 3.5 * mu) {
            MESSAGE("beta " << beta_deg << ": a = " << a << " (rolling 5/7 g sin b = " << 5.0 / 7 * g * std::sin(beta)
                            << "), slip speed " << slip);
            CHECK(a == doctest::Approx(5.0 / 7 * g * std::sin(beta)).epsilon(1e-2));
            CHECK(std::abs(slip) < 1e-3 * s.particles.v[0].x());
        } else {
            const real a_ref = g * (std::sin(beta) - mu * std::cos(beta));
            const real alpha_ref = 2.5 * mu * g * std::cos(beta) / r;
            MESSAGE("beta " << beta_deg << ": a = " << a << " (sliding " << a_ref << "), alpha = " << alpha << " (" << alpha_ref << ")");
            CHECK(a == doctest::Approx(a_ref).epsilon(1e-3));
            CHECK(alpha == doctest::Approx(alpha_ref).epsilon(1e-3));
        }
    }
}

namespace {
struct budget_run {
    real worst = 0, released = 0;
    frictional_incline::energy_budget e;
};
budget_run settle_with_budget(bool moving_wall, real dt, sum_order order) {
    frictional_incline s;  // frictional, gravity
    s.config.pair_sum_order = order;  // ids: the budget's sums are exact (core/exact_sum.hpp)
    const aabb box{vec3::Zero(), vec3(6e-3, 6e-3, 12e-3)};
    s.config.domain = {vec3::Constant(-1e-3), vec3(7e-3, 7e-3, 14e-3)};
    s.walls = boundary::box_container(box);
    if (moving_wall) s.walls[1].velocity = vec3(0.02, 0, 0);  // the x_lo wall pushes into the bed
    s.config.track_energy = true;
    polydisperse_spheres gen({.seed = 8});
    insert_random(s.particles, gen, box, 250);
    s.config.dt = dt;
    s.initialize();
    const real b0 = s.energy_balance(), pe0 = s.potential_energy();
    budget_run out;
    const int chunk = int(std::lround(1e-3 / dt));
    for (int k = 0; k < 40; ++k) {
        s.run(chunk);
        out.worst = std::max(out.worst, std::abs(s.energy_balance() - b0));
    }
    out.released = pe0 - s.potential_energy();
    out.e = s.energy;
    return out;
}
}  // namespace

TEST_CASE("energy budget closes for a frictional bed settling in a box, and with a moving wall, in both sum orders") {
    for (auto [moving_wall, order] : {std::pair{false, sum_order::tiles}, std::pair{true, sum_order::tiles},
                                      std::pair{false, sum_order::ids}, std::pair{true, sum_order::ids}}) {
        const std::string order_name = to_string(order);
        CAPTURE(order_name);
        const auto a = settle_with_budget(moving_wall, 2e-6, order), b = settle_with_budget(moving_wall, 1e-6, order);
        const auto& e = a.e;
        const real scale = a.released + std::abs(e.prescribed_work);
        MESSAGE(std::string(moving_wall ? "moving wall" : "static box") << ", sum order " << std::string(to_string(order)) << ": PE released " << a.released << " J, dissipated normal "
                << e.dissipated_normal << " J, tangential " << e.dissipated_tangential << " J, stored tangential "
                << e.tangential_stored << " J, prescribed work " << e.prescribed_work << " J; worst imbalance "
                << a.worst / scale << " (dt = 2 us), " << b.worst / scale << " (1 us) of the energy released, order "
                << std::log2(a.worst / b.worst));
        CHECK(a.released > 0);
        CHECK(e.dissipated_normal > 0);
        CHECK(e.dissipated_tangential > 0);
        CHECK(a.worst < 1e-3 * scale);
        CHECK(a.worst > 2.0 * b.worst);  // an integrator error, not a missing term: it falls faster than dt
        if (moving_wall) CHECK(e.prescribed_work > 0);
        else CHECK(e.prescribed_work == 0);
    }
}

TEST_CASE("a fixed sphere holds its place; a sphere resting on it sits at the Hertz overlap, also with friction") {
    // Sphere-sphere Hertz contact of equal radii: R_eff = r / 2, so
    // m g = (2/3) E* sqrt(r / 2) xi^(3/2). The fixed sphere floats in space
    // under gravity: only its zero inverse mass keeps it there.
    const real r = 0.5e-3, m = test::sphere_mass(r);
    const real es = 1e6 / (1 - 0.34 * 0.34);
    const real expected = std::pow(1.5 * m * 9.81 / (es * std::sqrt(r / 2)), 2.0 / 3.0);
    auto settle = [&](auto s) {
        s.config.domain = test::big_domain();
        const vec3 anchor(1e-4, -2e-4, 0);
        s.particles.add(anchor, vec3::Zero(), r, test::rho);
        s.particles.fix(0);
        s.particles.add(anchor + vec3(0, 0, 2 * r), vec3::Zero(), r, test::rho);
        s.config.dt = 1e-6;
        s.run(60000);
        CHECK(s.particles.fixed(0));
        CHECK_FALSE(s.particles.fixed(1));
        CHECK(s.particles.x[0] == anchor);  // not a bit moved
        CHECK(s.particles.v[0] == vec3::Zero());
        const real got = 2 * r - (s.particles.x[1] - s.particles.x[0]).norm();
        CHECK(got == doctest::Approx(expected).epsilon(1e-6));
        CHECK(std::isfinite(s.kinetic_energy()));
    };
    settle(scene<contact_model<plugins::hertz_viscoelastic>>{});
    settle(scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>>{});
}
