// boundary/container.hpp: the container policies. A scene without walls
// stores none; a box gives the state a list of the same planes gives; a box
// face with its own friction uses it.
#include <doctest/doctest.h>
#include <tellin/boundary/container.hpp>
#include <tellin/core/random.hpp>
#include <tellin/particles/insertion.hpp>
#include <tellin/scene/scene.hpp>

#include <cmath>
#include <vector>

#include "scene_runs.hpp"
#include "support.hpp"

using namespace tellin;

namespace {
using frictional = contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>;
// frictionless medium, frictional walls: only the walls make particles spin
using smooth_medium = contact_model<plugins::hertz_viscoelastic, friction::frictionless, plugins::mindlin_coulomb>;

template <class Model, class Container>
using bed = scene<Model, integrate::velocity_verlet, field::gravity, Container>;
}  // namespace

// A scene without walls keeps no wall, no wall contact and no wall history,
// and its particles do not spin for the walls' friction.
static_assert(!bed<frictional, boundary::none>::has_walls);
static_assert(std::is_empty_v<bed<frictional, boundary::none>::walls_type>);
static_assert(std::is_empty_v<bed<frictional, boundary::none>::wall_contact_list>);
static_assert(std::is_empty_v<bed<frictional, boundary::none>::wall_history_type>);
static_assert(sizeof(bed<frictional, boundary::none>) < sizeof(bed<frictional, boundary::planes>));
static_assert(!bed<smooth_medium, boundary::none>::has_rotation);
static_assert(bed<smooth_medium, boundary::planes>::has_rotation);
static_assert(bed<smooth_medium, boundary::box<>>::has_rotation);
// a box's faces are counted at compile time
static_assert(bed<frictional, boundary::box<>>::walls_type::size() == 5);
static_assert(bed<frictional, boundary::box<true>>::walls_type::size() == 6);
static_assert(boundary::Container<boundary::none> && boundary::Container<boundary::planes> &&
              boundary::Container<boundary::box<>>);

namespace {
/// Positions, velocities and spins of a small frictional bed dropped into a
/// 6 x 6 mm box for `steps` steps.
template <class Scene>
std::vector<vec3> dropped(std::uint64_t steps, bool track_energy) {
    Scene s;
    s.config.track_energy = track_energy;  // the walls' scalar path instead of the vectorised one
    test::small_bed(s, 300, 5);
    s.run(steps);
    std::vector<vec3> out;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        out.push_back(s.particles.x[i]);
        out.push_back(s.particles.v[i]);
        out.push_back(s.particles.rot.w[i]);
    }
    return out;
}
}  // namespace

TEST_CASE("a box gives the state its five planes give as a list, bit for bit") {
    for (const bool track : {false, true}) {
        CAPTURE(track);
        const auto as_box = dropped<bed<frictional, boundary::box<>>>(1500, track);
        const auto as_list = dropped<bed<frictional, boundary::planes>>(1500, track);
        REQUIRE(as_box.size() == as_list.size());
        CHECK(as_box == as_list);
    }
}

TEST_CASE("a scene without walls gives the state of one with an empty list of planes") {
    auto gas = [](auto s) {
        s.config.domain = test::big_domain();
        s.field.g = vec3::Zero();
        rng r(3);
        for (int k = 0; k < 64; ++k)  // a 4 x 4 x 4 lattice of spacing 0.7 mm, random velocities: they collide
            s.particles.add(0.7e-3 * vec3(k % 4, (k / 4) % 4, k / 16),
                            vec3(0.1 * (r.uniform() - 0.5), 0.1 * (r.uniform() - 0.5), 0.1 * (r.uniform() - 0.5)),
                            0.3e-3, test::rho);
        s.config.characteristic_speed = 0.2;
        s.run(3000);
        std::vector<vec3> out;
        for (std::size_t i = 0; i < s.particles.size(); ++i) out.push_back(s.particles.x[i]);
        return out;
    };
    const auto none = gas(bed<frictional, boundary::none>{});
    const auto empty_list = gas(bed<frictional, boundary::planes>{});
    REQUIRE(none.size() == 64);  // none left the domain
    CHECK(none == empty_list);
    bed<frictional, boundary::none> s;
    CHECK(s.wall_contacts().size() == 0);
}

// A sphere launched sliding along the floor, without spin: with Coulomb
// friction mu it slows at mu g while it spins up, and rolls without slipping
// from v = 5/7 v0 on (a solid sphere; rolling resistance is not modelled).
// With the floor's own friction set to 0 it slides on at v0.
TEST_CASE("a box face with its own friction: a frictionless floor in a frictional box") {
    auto slide = [](bool smooth_floor, bool track_energy) {
        bed<frictional, boundary::box<>> s;
        const aabb box{vec3::Zero(), vec3(40e-3, 10e-3, 10e-3)};
        s.config.domain = {vec3::Constant(-1e-3), vec3(41e-3, 11e-3, 11e-3)};
        s.config.track_energy = track_energy;
        s.walls.place(box);
        if (smooth_floor) s.walls.friction[boundary::bottom] = plugins::mindlin_coulomb({.friction_coefficient = 0});
        const real r = 0.5e-3, v0 = 0.1;
        // resting overlap under its weight, so that it starts in contact
        s.particles.add(vec3(5e-3, 5e-3, r - 1.3e-7), vec3(v0, 0, 0), r, test::rho);
        s.config.characteristic_speed = v0;
        s.run(20000);  // 0.2 s: rolling after t = 2 v0 / (7 mu g) = 7.3 ms
        return s.particles.v[0].x() / v0;
    };
    for (const bool track : {false, true}) {
        CAPTURE(track);
        CHECK(slide(true, track) == doctest::Approx(1.0).epsilon(1e-6));
        CHECK(slide(false, track) == doctest::Approx(5.0 / 7.0).epsilon(0.01));
    }
}

TEST_CASE("a box that was never placed is an error naming the call") {
    bed<frictional, boundary::box<>> s;
    s.config.domain = test::big_domain();
    s.particles.add(vec3::Zero(), vec3::Zero(), 0.5e-3, test::rho);
    CHECK_THROWS_WITH_AS(s.initialize(), doctest::Contains("s.walls.place"), error);
}
