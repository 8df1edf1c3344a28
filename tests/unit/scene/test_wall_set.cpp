// scene/wall_set.hpp alone (no scene): candidate selection within a skin,
// the re-selection criterion, a tile's contacts against Hertz's closed form,
// and the histories kept by particle id.
#include <doctest/doctest.h>
#include <tellin/boundary/container.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/particles/store.hpp>
#include <tellin/scene/packed_rows.hpp>
#include <tellin/scene/wall_set.hpp>

#include <cmath>
#include <vector>

#include "support.hpp"

using namespace tellin;

namespace {

// The store as the particle side of the wall kernel's loads.
template <class Store>
struct store_side {
    Store* p;
    [[nodiscard]] vec3 spin(std::size_t i) const {
        if constexpr (Store::has_rotation)
            return p->rot.w[i];
        else
            return vec3::Zero();
    }
    void add_force(std::size_t i, const vec3& f) const { p->f[i] += f; }
    void add_torque(std::size_t i, const vec3& t) const {
        if constexpr (Store::has_rotation) p->rot.t[i] += t;
    }
};

template <bool Spin, class Store>
std::vector<quad> rows_of(const Store& P) {
    std::vector<quad> q(P.size() * packed_rows<Spin>::groups);
    for (std::size_t i = 0; i < P.size(); ++i) {
        v3 w{};
        if constexpr (Spin) w = to_v3(P.rot.w[i]);
        packed_rows<Spin>::pack(q.data(), i, to_v3(P.x[i]), to_v3(P.v[i]), w, P.radius[i], P.mass[i]);
    }
    return q;
}

std::vector<boundary::plane> floor_plane() { return {boundary::plane(vec3::Zero(), vec3::UnitY(), "floor")}; }

}  // namespace

TEST_CASE("wall_set: the candidates are the particles within a skin of the plane, in index order") {
    using walls = wall_set<boundary::planes, friction::frictionless>;
    const auto planes = floor_plane();
    particle_store<false> P;
    const real r = 0.5e-3, skin = 0.1e-3;
    for (real gap : {0.05e-3, 0.3e-3, -0.01e-3, 0.099e-3, 0.101e-3})
        P.add(vec3(0, r + gap, 0), vec3::Zero(), r, test::rho);
    walls ws;
    std::vector<char> flags;
    ws.select(planes, P, skin, {}, flags, parallel_policy{});
    REQUIRE(ws.contacts().size() == 1);
    CHECK(ws.contacts()[0].particle == std::vector<index_t>{0, 2, 3});
    CHECK(ws.reference(0) == planes[0].point);
    // a wall that moved more than half a skin since needs a new selection
    auto moved = planes;
    moved[0].point.y() = 0.4 * skin;
    CHECK_FALSE(ws.moved(moved, 0.5 * skin));
    moved[0].point.y() = 0.6 * skin;
    CHECK(ws.moved(moved, 0.5 * skin));
}

TEST_CASE("wall_set: a tile's contacts give Hertz's force to its own particles only") {
    using walls = wall_set<boundary::planes, friction::frictionless>;
    plugins::hertz_viscoelastic law;
    const friction::frictionless none;
    const auto planes = floor_plane();
    particle_store<false> P;
    const real r = 0.5e-3, xi = 2e-6;
    for (int k = 0; k < 40; ++k) P.add(vec3(k * 1.1e-3, r - xi, 0), vec3::Zero(), r, test::rho);
    walls ws;
    std::vector<char> flags;
    ws.select(planes, P, 0.1e-3, {}, flags, parallel_policy{});
    const auto rows = rows_of<false>(P);
    walls::lanes_type<packed_rows<false>::groups> lanes{};
    store_side<particle_store<false>> side{&P};
    ws.tile_contacts<false>(
        planes, law, [&](std::size_t) -> const friction::frictionless& { return none; }, rows.data(), side,
        no_energy_sampler{}, 3, 37, 1e-5, lanes);
    const real F = 2.0 / 3.0 * law.reduced_modulus() * std::sqrt(r * xi) * xi;  // eq. (2.1), R = r on a plane
    for (std::size_t i = 0; i < P.size(); ++i) {
        const bool in_tile = i >= 3 && i < 37;
        CHECK(P.f[i].y() == doctest::Approx(in_tile ? F : 0).epsilon(1e-13));
        CHECK(P.f[i].x() == 0);
        CHECK(ws.contacts()[0].force[i] == P.f[i]);
    }
}

TEST_CASE("wall_set: an open contact's friction history follows its particle's id through a reordering") {
    using friction_law = plugins::mindlin_coulomb;
    using walls = wall_set<boundary::planes, friction_law>;
    plugins::hertz_viscoelastic law;
    const friction_law fr;
    const auto planes = floor_plane();
    particle_store<true> P;
    const real r = 0.5e-3, xi = 2e-6;
    P.add(vec3(0, r - xi, 0), vec3(0.01, 0, 0), r, test::rho);
    P.add(vec3(2e-3, r - xi, 0), vec3(0, 0, -0.03), r, test::rho);
    P.add(vec3(4e-3, 2 * r, 0), vec3::Zero(), r, test::rho);  // not a candidate
    walls ws;
    std::vector<char> flags;
    ws.select(planes, P, 0.1e-3, {}, flags, parallel_policy{});
    const auto rows = rows_of<true>(P);
    walls::lanes_type<packed_rows<true>::groups> lanes{};
    store_side<particle_store<true>> side{&P};
    ws.tile_contacts<false>(
        planes, law, [&](std::size_t) -> const friction_law& { return fr; }, rows.data(), side, no_energy_sampler{}, 0,
        P.size(), 1e-5, lanes);
    const auto& bc = ws.contacts()[0];
    REQUIRE(bc.size() == 2);
    const std::vector<vec3> before{bc.history.values[0], bc.history.values[1]};  // ids 0 and 1
    CHECK(before[0].norm() > 0);
    CHECK((before[0] - before[1]).norm() > 0);
    CHECK(P.rot.t[0].norm() > 0);  // the tangential force's torque
    history_sort_workspace sort;
    walls::saved_list saved;
    ws.save_histories(P.id, saved, sort, std::size_t(P.next_id()), parallel_policy{});
    P.permute({2, 1, 0});
    ws.select(planes, P, 0.1e-3, saved, flags, parallel_policy{});
    const auto& after = ws.contacts()[0];
    REQUIRE(after.size() == 2);
    for (std::size_t k = 0; k < after.size(); ++k) CHECK(after.history.values[k] == before[P.id[after.particle[k]]]);
}
