// particles/insertion.hpp: random insertion without overlaps, and its refusals.
#include <doctest/doctest.h>
#include <tellin/particles/insertion.hpp>
#include <tellin/particles/store.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "support.hpp"

using namespace tellin;

TEST_CASE("insert_random: a region smaller than a sphere is an error, not a sphere sticking out") {
    particle_store<false> store;
    polydisperse_spheres gen({.mean_diameter = 30e-3, .half_width = 0, .density = 1000, .seed = 1});
    const aabb box{vec3::Zero(), vec3::Constant(20e-3)};
    const std::string msg = test::message_of([&] { insert_random(store, gen, box, 1); });
    CHECK(msg.find("cannot hold a sphere of diameter") != std::string::npos);
    CHECK(store.local_count() == 0);
    polydisperse_spheres small({.mean_diameter = 5e-3, .half_width = 0, .density = 1000, .seed = 1});
    const auto rep = insert_random(store, small, box, 5);
    CHECK(rep.inserted == 5);
    for (std::size_t i = 0; i < store.local_count(); ++i) {
        CHECK((store.x[i].array() - store.radius[i] >= -1e-15).all());
        CHECK((store.x[i].array() + store.radius[i] <= 20e-3 + 1e-15).all());
    }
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
