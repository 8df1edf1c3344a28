// scene/body_set.hpp alone (no scene): the free coordinate's integration,
// the contact with a part against Hertz's closed form, the face and axial
// sums, the re-selection criterion and the histories kept by particle id.
#include <doctest/doctest.h>
#include <tellin/friction/frictionless.hpp>
#include <tellin/integrate/velocity_verlet.hpp>
#include <tellin/particles/store.hpp>
#include <tellin/scene/body_set.hpp>

#include <cmath>
#include <vector>

#include "support.hpp"

using namespace tellin;

namespace {

using plate_part = body::part<body::plate, body::fixed_motion>;
using block = body::compound_body<plate_part>;

// The particle side a scene's force evaluation gives the body set: here the
// store's values, the loads added to the store.
template <class Store>
struct store_side {
    static constexpr bool rotation = Store::has_rotation;
    Store* p;
    [[nodiscard]] real radius(std::size_t i) const { return p->radius[i]; }
    [[nodiscard]] real mass(std::size_t i) const { return p->mass[i]; }
    [[nodiscard]] vec3 position(std::size_t i) const { return p->x[i]; }
    [[nodiscard]] vec3 velocity(std::size_t i) const { return p->v[i]; }
    [[nodiscard]] vec3 spin(std::size_t i) const {
        if constexpr (rotation)
            return p->rot.w[i];
        else
            return vec3::Zero();
    }
    [[nodiscard]] vec3 energy_velocity(std::size_t i) const { return velocity(i); }
    [[nodiscard]] vec3 energy_spin(std::size_t i) const { return spin(i); }
    void add_force(std::size_t i, const vec3& f) const { p->f[i] += f; }
    void add_torque(std::size_t i, const vec3& t) const {
        if constexpr (rotation) p->rot.t[i] += t;
    }
};

struct no_split {
    std::vector<char> allgather(const std::vector<char>& b) const { return b; }
};

std::tuple<block> plate_at_origin() {
    std::tuple<block> bodies;
    auto& b = std::get<0>(bodies);
    b.free = true;
    b.mass = 2e-6;
    std::get<0>(b.parts).shape = body::plate(vec3(2e-3, 0.5e-3, 2e-3));
    b.update_pose(0);
    return bodies;
}

}  // namespace

TEST_CASE("body_set: a free coordinate under a constant axial load moves as s0 + v0 t + F t^2 / (2 m)") {
    using bodies_set = body_set<friction::frictionless, block>;
    auto bodies = plate_at_origin();
    auto& b = std::get<0>(bodies);
    b.s = 1e-3;
    b.s_dot = -0.02;
    b.axial_force = 3e-5;
    const real dt = 1e-5;
    const int n = 1000;
    for (int k = 0; k < n; ++k) bodies_set::kick_drift<integrate::velocity_verlet>(bodies, dt, k > 0);
    bodies_set::closing_kick<integrate::velocity_verlet>(bodies, dt);
    const real t = n * dt, a = b.axial_force / b.mass;
    CHECK(b.s == doctest::Approx(1e-3 - 0.02 * t + 0.5 * a * t * t).epsilon(1e-12));
    CHECK(b.s_dot == doctest::Approx(-0.02 + a * t).epsilon(1e-12));
    // a prescribed body's coordinate is the scene's to place, not to integrate
    b.free = false;
    const real s = b.s;
    bodies_set::kick_drift<integrate::velocity_verlet>(bodies, dt, true);
    CHECK(b.s == s);
}

TEST_CASE("body_set: a sphere pressed into a plate feels Hertz's force, and the plate's face and axis the reaction") {
    using bodies_set = body_set<friction::frictionless, block>;
    plugins::hertz_viscoelastic law;
    auto bodies = plate_at_origin();
    particle_store<false> P;
    const real r = 0.5e-3, xi = 1e-5;
    P.add(vec3(0.3e-3, -0.5e-3 - r + xi, 0.1e-3), vec3::Zero(), r, test::rho);  // under the -y face
    P.add(vec3(0, 5e-3, 0), vec3::Zero(), r, test::rho);                        // far above it
    P.f.assign(P.size(), vec3::Zero());
    bodies_set bs;
    std::vector<char> flags;
    bs.select(bodies, P, 0.15e-3, {}, false, flags, parallel_policy{});
    std::size_t candidates = 0;
    bs.for_each_part(bodies, [&](auto&, auto& bc, auto&) { candidates += bc.size(); });
    CHECK(candidates == 1);
    store_side<particle_store<false>> side{&P};
    no_split* alone = nullptr;
    bs.contacts(bodies, law, friction::frictionless{}, side, P.id, 1e-5, true, parallel_policy{}, alone);
    bodies_set::sum_loads(bodies);
    // eq. (2.1) with R = r for a sphere on a flat face: F = 2/3 E* sqrt(r xi) xi
    const real F = 2.0 / 3.0 * law.reduced_modulus() * std::sqrt(r * xi) * xi;
    CHECK(P.f[0].y() == doctest::Approx(-F).epsilon(1e-13));
    CHECK(P.f[0].x() == 0);
    CHECK(P.f[1].norm() == 0);
    const auto& part = std::get<0>(std::get<0>(bodies).parts);
    CHECK(part.faces[3].force.y() == doctest::Approx(F).epsilon(1e-13));  // face -y
    CHECK(std::get<0>(bodies).axial_force == doctest::Approx(F).epsilon(1e-13));
    // at rest: nothing dissipated, no work of a prescribed motion
    bs.for_each_part(bodies, [&](auto&, auto& bc, auto&) {
        REQUIRE(bc.energy.size() == 1);
        CHECK(bc.energy[0][0] == 0);
        CHECK(bc.energy[0][3] == 0);
    });
}

TEST_CASE("body_set: a part needs new candidates once it moved more than half the skin") {
    using bodies_set = body_set<friction::frictionless, block>;
    auto bodies = plate_at_origin();
    particle_store<false> P;
    P.add(vec3(0, -1.1e-3, 0), vec3::Zero(), 0.5e-3, test::rho);
    bodies_set bs;
    std::vector<char> flags;
    bs.select(bodies, P, 0.15e-3, {}, false, flags, parallel_policy{});
    const real half_skin = 0.05e-3;
    auto& b = std::get<0>(bodies);
    b.s = 0.8 * half_skin;
    bodies_set::place(bodies, 0);
    CHECK_FALSE(bs.moved(bodies, half_skin));
    b.s = 1.2 * half_skin;
    bodies_set::place(bodies, 0);
    CHECK(bs.moved(bodies, half_skin));
}

TEST_CASE("body_set: an open contact's friction history follows its particle's id through a reordering") {
    using friction_law = plugins::mindlin_coulomb;
    using bodies_set = body_set<friction_law, block>;
    plugins::hertz_viscoelastic law;
    friction_law fr;
    auto bodies = plate_at_origin();
    particle_store<true> P;
    const real r = 0.5e-3, xi = 1e-5;
    P.add(vec3(-1e-3, -0.5e-3 - r + xi, 0), vec3(0.01, 0, 0), r, test::rho);
    P.add(vec3(1e-3, -0.5e-3 - r + xi, 0), vec3(0, 0, -0.02), r, test::rho);
    P.f.assign(P.size(), vec3::Zero());
    P.rot.t.assign(P.size(), vec3::Zero());
    bodies_set bs;
    std::vector<char> flags;
    bs.select(bodies, P, 0.15e-3, {}, false, flags, parallel_policy{});
    store_side<particle_store<true>> side{&P};
    no_split* alone = nullptr;
    bs.contacts(bodies, law, fr, side, P.id, 1e-5, false, parallel_policy{}, alone);
    std::vector<vec3> before;  // by id
    bs.for_each_part(bodies, [&](auto&, auto& bc, auto&) {
        for (std::size_t k = 0; k < bc.size(); ++k) before.push_back(bc.history[k]);
    });
    REQUIRE(before.size() == 2);
    CHECK(before[0].norm() > 0);
    CHECK((before[0] - before[1]).norm() > 0);
    history_sort_workspace ws;
    const auto saved = bs.save_histories(bodies, P.id, ws, std::size_t(P.next_id()), parallel_policy{});
    P.permute({1, 0});
    bs.select(bodies, P, 0.15e-3, saved, false, flags, parallel_policy{});
    bs.for_each_part(bodies, [&](auto&, auto& bc, auto&) {
        REQUIRE(bc.size() == 2);
        for (std::size_t k = 0; k < bc.size(); ++k) CHECK(bc.history[k] == before[P.id[bc.particle[k]]]);
    });
}
