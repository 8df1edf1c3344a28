// scene/bed_preparation.hpp: the protocol on a small box of spheres (its
// phases, the cut at H, the kinetic-energy criterion), and a preparation
// continued from a checkpoint taken mid-way ending on the same bed, bit for
// bit, as one made in one go.
#include <doctest/doctest.h>
#include <tellin/particles/generator.hpp>
#include <tellin/scene/bed_preparation.hpp>
#include <tellin/scene/scene.hpp>

#include <optional>

#include "support.hpp"

using namespace tellin;

namespace {

using box_scene =
    scene<contact_model<plugins::hertz_viscoelastic>, integrate::velocity_verlet, field::gravity, boundary::box<>>;

constexpr real d = 1e-3, width = 6e-3, cut = 4e-3;

box_scene empty_box() {
    box_scene s;
    s.law.params.youngs_modulus = 1e6;
    s.config.dt = 1e-5;
    s.config.skin = 0.15 * d;
    s.config.characteristic_speed = 0.5;
    const aabb box{vec3(0, 0, 0), vec3(width, width, 4 * cut)};
    s.walls.place(box);
    s.config.domain = {box.lo - vec3::Constant(d), box.hi + vec3::Constant(d)};
    return s;
}

std::size_t inserted = 0;
void fill(box_scene& s) {
    polydisperse_spheres gen({.mean_diameter = d, .half_width = 0.1 * d, .density = test::rho, .seed = 5});
    inserted = insert_random(s.particles, gen, {vec3::Zero(), vec3(width, width, 3 * cut)}, 220).inserted;
}

const bed_protocol protocol{.diameter = d,
                            .settle_threshold = 1e-2,
                            .settle_max = 0.3,
                            .cut_height = cut,
                            .plane_speed = 0.1,
                            .equilibrate_threshold = 1e-3,
                            .equilibrate_max = 0.15,
                            .min_settle_time = 0.02,
                            .check_every = 200};

}  // namespace

TEST_CASE("bed preparation: inserted, settled, cut at H and equilibrated to its criterion") {
    auto s = empty_box();
    preparation_state st;
    prepare_bed(s, protocol, fill, st, {}, true);
    CHECK(st.phase == preparation_state::done);
    CHECK(st.deleted > 0);
    CHECK(inserted > 150);
    CHECK(s.particles.size() + st.deleted == inserted);
    real top = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
        top = std::max(top, s.particles.x[i].z() + s.particles.radius[i]);
    // the plane removed every sphere that reached above H; relieved of
    // what lay above, the bed may rise a little as it equilibrates
    CHECK(top <= cut + 0.2 * d);
    CHECK(top > cut - 2 * d);
    CHECK((mean_ke_ratio(s, d) < protocol.equilibrate_threshold ||
           s.time >= protocol.equilibrate_max + protocol.min_settle_time));
}

TEST_CASE("bed preparation: continued from a mid-way checkpoint, the same bed bit for bit") {
    auto whole = empty_box();
    preparation_state st_whole;
    prepare_bed(whole, protocol, fill, st_whole, {}, true);

    // every safe point checkpoints (interval 0); the copy taken at the 4th
    // (in the deletion plane's phase or before) is where a stopped run goes on
    auto s = empty_box();
    std::optional<box_scene> saved_scene;
    std::optional<preparation_state> saved_state;
    int points = 0;
    const preparation_checkpoints ck{.checkpoint =
                                         [&](preparation_state now) {
                                             if (++points != 4) return;
                                             saved_scene = s;
                                             saved_state = now;
                                         },
                                     .interval_s = 0,
                                     .where = "memory"};
    preparation_state st;
    prepare_bed(s, protocol, fill, st, ck, true);
    REQUIRE(saved_state);
    CHECK(saved_state->phase != preparation_state::insert);
    box_scene resumed = *saved_scene;
    prepare_bed(resumed, protocol, fill, *saved_state, {}, true);
    CHECK(saved_state->phase == preparation_state::done);
    REQUIRE(resumed.particles.size() == whole.particles.size());
    CHECK(resumed.step_count == whole.step_count);
    bool same = true;
    for (std::size_t i = 0; i < whole.particles.size(); ++i)
        same = same && resumed.particles.x[i] == whole.particles.x[i] && resumed.particles.v[i] == whole.particles.v[i];
    CHECK(same);
    CHECK(saved_state->deleted == st_whole.deleted);
}
