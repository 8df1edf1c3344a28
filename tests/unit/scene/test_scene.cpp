// scene/scene.hpp: what a scene type stores, bit-identity across threads and step()/run(n), refusals, bodies.
#include <doctest/doctest.h>
#include <tellin/integrate/symplectic_euler.hpp>
#include <tellin/particles/insertion.hpp>
#include <tellin/particles/store.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <omp.h>

#include "scene_runs.hpp"
#include "support.hpp"
#include "winged_bed.hpp"

using namespace tellin;

namespace {
using test::two_wings;
using base = test::winged_bed;
using medium_frictionless = rebind_friction_t<base, friction::frictionless>;
using all_frictionless = scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::gravity,
                               boundary::box<>, two_wings>;

// no bodies: its pair pass integrates ahead within run(n)
using bed_only = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>>;

using test::small_bed;

template <class Scene>
std::vector<vec3> run_with_threads(int threads, std::uint64_t steps, bool one_step_at_a_time = false) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    Scene s;
    s.config.parallel.min_items = 0;  // thread every loop, however small
    small_bed(s, 400);
    if constexpr (Scene::body_count > 0) {
        auto& b = std::get<0>(s.bodies);
        b.origin0 = vec3(3e-3, 2e-3, 4e-3);
        b.mass = 1e-4;
        auto& w = std::get<0>(b.parts);
        w.shape = body::plate(vec3(0.5e-3, 1.5e-3, 1.5e-3));
        w.motion.offset = vec3(0, 1.5e-3, 0);
        w.motion.angle = [](real t) { return 20.0 * t; };
        w.motion.rate = [](real) { return 20.0; };
    }
    if (one_step_at_a_time) {
        for (std::uint64_t k = 0; k < steps; ++k) s.step();
    } else {
        s.run(steps);
    }
    omp_set_num_threads(before);
    // positions, velocities and spins: within run(n) the store's copy of
    // them lags behind the packed rows and must be current again after it
    return test::state_by_id(s);
}
}  // namespace

// What a scene does not use it does not store.
static_assert(std::is_empty_v<pair_state_t<medium_frictionless>>);
static_assert(std::is_same_v<pair_state_t<base>, vec3>);
static_assert(std::is_same_v<medium_frictionless::wall_history_type, vec3>);  // walls stay frictional
static_assert(std::is_empty_v<medium_frictionless::body_history_type>);
static_assert(medium_frictionless::has_rotation);  // wall friction still spins particles
static_assert(!all_frictionless::has_rotation);
static_assert(std::is_empty_v<detail::rotation_fields<all_frictionless::has_rotation>>);
static_assert(sizeof(contact_history<empty>) <= 1);
static_assert(std::is_same_v<rebind_integrator_t<base, integrate::symplectic_euler>::integrator_type,
                             integrate::symplectic_euler>);

TEST_CASE("frictionless medium: no pair history, fewer bytes per particle") {
    base a;
    medium_frictionless b;
    all_frictionless c;
    for (auto* s : {&a.particles}) (void)s;
    small_bed(a, 200);
    small_bed(b, 200);
    small_bed(c, 200);
    a.run(20);
    b.run(20);
    c.run(20);
    CHECK(b.pair_history().bytes() == 0);
    CHECK(a.pair_history().bytes() == a.neighbor_list().size() * sizeof(vec3));
    CHECK(c.bytes_per_particle() < b.bytes_per_particle());
    CHECK(b.bytes_per_particle() < a.bytes_per_particle());
    MESSAGE("bytes/particle: frictional " << a.bytes_per_particle() << ", frictionless medium "
                                          << b.bytes_per_particle() << ", all frictionless " << c.bytes_per_particle());
}

TEST_CASE("results are bit-identical for 1 and 2 threads") {
    const auto one = run_with_threads<base>(1, 600);
    const auto two = run_with_threads<base>(2, 600);
    REQUIRE(one.size() == two.size());
    CHECK(one == two);
}

TEST_CASE("run(n) (fused kick passes) is bit-identical to n calls of step()") {
    const auto fused = run_with_threads<base>(2, 600);
    const auto stepped = run_with_threads<base>(2, 600, true);
    REQUIRE(fused.size() == stepped.size());
    CHECK(fused == stepped);
}

TEST_CASE("the scene refuses an unsafe time step, naming dt and the limit") {
    base s;
    small_bed(s, 50);
    const auto rep = s.time_step();
    s.config.dt = 2 * rep.limit();
    CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("exceeds"), input_error);
    s.config.allow_unsafe_dt = true;
    CHECK_NOTHROW(s.initialize());
}

TEST_CASE("a particle leaving the domain is removed and counted, not a crash") {
    scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::no_field> s;
    s.config.domain = {vec3::Zero(), vec3::Constant(10e-3)};
    s.particles.add(vec3(5e-3, 5e-3, 5e-3), vec3(0, 0, 1.0), 0.5e-3, test::rho);
    s.particles.add(vec3(2e-3, 2e-3, 2e-3), vec3::Zero(), 0.5e-3, test::rho);
    s.config.characteristic_speed = 1.0;
    s.run(2000);  // 1 m/s for 20 ms: far outside
    CHECK(s.removed_outside == 1);
    CHECK(s.particles.size() == 1);
    CHECK(s.particles.id[0] == 1);
}

TEST_CASE("a non-finite state is an error naming the particle, never silent NaN") {
    scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::no_field> s;
    s.config.domain = {vec3::Zero(), vec3::Constant(10e-3)};
    s.particles.add(vec3(5e-3, 5e-3, 5e-3), vec3::Zero(), 0.5e-3, test::rho);
    s.run(2);
    s.particles.v[0].x() = std::nan("");
    CHECK_THROWS_WITH_AS(s.run(5), doctest::Contains("non-finite"), error);
}

TEST_CASE("a buried plate carries the bed's weight on its top face") {
    base s;
    const aabb box{vec3::Zero(), vec3(6e-3, 6e-3, 20e-3)};
    s.config.domain = {vec3(-1e-3, -1e-3, -1e-3), vec3(7e-3, 7e-3, 25e-3)};
    s.walls.place(box);
    auto& b = std::get<0>(s.bodies);
    b.free = false;
    b.origin0 = vec3(3e-3, 3e-3, 3e-3);
    std::get<0>(b.parts).shape = body::plate(vec3(2.5e-3, 0.5e-3, 0.5e-3));
    std::get<1>(b.parts).shape = body::plate(vec3(2.5e-3, 0.5e-3, 0.5e-3));
    std::get<1>(b.parts).motion.offset = vec3(0, 0, 20e-3);  // the second plate stays above the bed
    s.initialize();                                          // places the parts
    const auto& lower = std::get<0>(b.parts);
    polydisperse_spheres gen({.seed = 3});
    insert_random(s.particles, gen, box, 400, [&](const vec3& p, real r) {
        return lower.shape.closest(lower.rotation.transpose() * (p - lower.origin)).distance > r;
    });
    s.particles_changed();
    s.run(20000);
    // the bed rests on the plate's top face (+z, index 4)
    CHECK(lower.faces[4].force.z() < 0);
    CHECK(std::abs(lower.faces[4].force.z()) > 10 * std::abs(lower.faces[5].force.z()));
    CHECK(std::get<1>(b.parts).total().force.norm() == 0);
    const real weight_on_plate = -lower.total().force.z();
    MESSAGE("weight carried by the buried plate: " << weight_on_plate << " N; top face " << -lower.faces[4].force.z()
                                                   << " N, bottom face " << -lower.faces[5].force.z() << " N");
    CHECK(weight_on_plate > 0);
}

TEST_CASE("integrating ahead in the pair pass (no bodies) is bit-identical to separate passes") {
    // run(n) integrates each step's particles tile by tile in the pair
    // pass: on one thread right after each tile, on several after the
    // barrier (four tiles here: shares of 2 + 2 and 1 + 1 + 2); step()
    // keeps the separate pass
    const auto ahead = run_with_threads<bed_only>(1, 600);
    const auto stepped = run_with_threads<bed_only>(1, 600, true);
    REQUIRE(ahead.size() == stepped.size());
    CHECK(ahead == stepped);
    for (int threads : {2, 3}) {
        const auto several = run_with_threads<bed_only>(threads, 600);
        REQUIRE(ahead.size() == several.size());
        CHECK_MESSAGE(ahead == several, threads << " threads");
    }
}

TEST_CASE("scene: a domain with lo > hi is refused; particles leaving it are counted, or an error") {
    using bed = scene<contact_model<plugins::hertz_viscoelastic, friction::frictionless>>;
    bed s;
    s.config.domain = {vec3::Constant(1), vec3::Constant(-1)};
    s.particles.add(vec3::Zero(), vec3::Zero(), 1e-3, 1000);
    CHECK(test::message_of([&] { s.initialize(); }).find("must be below hi") != std::string::npos);
    bed t;
    t.config.domain = {vec3::Constant(-0.01), vec3::Constant(0.01)};
    t.config.on_leaving_domain = bed::settings::outside_policy::count;
    t.particles.add(vec3(0.0095, 0, 0), vec3(10, 0, 0), 1e-3, 1000);  // leaves within a few steps
    t.particles.add(vec3(-0.005, 0, 0), vec3::Zero(), 1e-3, 1000);
    t.config.allow_unsafe_dt = true;
    t.initialize();
    t.run(200);
    CHECK(t.removed_outside == 1);
    CHECK(t.particles.local_count() == 1);
    bed u = bed{};
    u.config = t.config;
    u.config.on_leaving_domain = bed::settings::outside_policy::fail;
    u.particles.add(vec3(0.0095, 0, 0), vec3(10, 0, 0), 1e-3, 1000);
    u.initialize();
    CHECK(test::message_of([&] { u.run(200); }).find("left the domain") != std::string::npos);
}
