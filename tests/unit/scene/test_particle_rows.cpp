// scene/particle_rows.hpp alone (no scene): the rows hold what the store
// and the contact velocities give them, and the store is written back from
// them only when it lags (the one rule of authority within a run).
#include <doctest/doctest.h>
#include <tellin/particles/store.hpp>
#include <tellin/scene/particle_rows.hpp>

#include <cstddef>
#include <vector>

#include "support.hpp"

using namespace tellin;

namespace {

// the scene's loop over thread shares, here one range
struct serial_tiles {
    template <class Body>
    void operator()(std::size_t n, Body&& body) const {
        body(std::size_t(0), n);
    }
};

particle_store<true> three_particles() {
    particle_store<true> P;
    for (int k = 0; k < 3; ++k) {
        P.add(vec3(k, 2 * k, -k) * 1e-3, vec3(0.1 * k, 0, 0.2), 0.5e-3 * (1 + 0.1 * k), test::rho);
        P.rot.w[std::size_t(k)] = vec3(1, k, 0);
    }
    return P;
}

}  // namespace

TEST_CASE("particle_rows: pack holds x, r, m and the velocities the contact laws see") {
    const auto P = three_particles();
    const std::vector<vec3> seen_v{vec3(1, 2, 3), vec3(4, 5, 6), vec3(7, 8, 9)};
    const std::vector<vec3> seen_w{vec3(-1, 0, 0), vec3(0, -1, 0), vec3(0, 0, -1)};
    particle_rows<true> rows;
    rows.pack(P, seen_v.data(), seen_w.data(), serial_tiles{});
    REQUIRE(rows.sized_for(P.size()));
    for (std::size_t i = 0; i < P.size(); ++i) {
        CHECK(rows.position(i) == P.x[i]);
        CHECK(rows.velocity(i) == seen_v[i]);
        CHECK(rows.spin(i) == seen_w[i]);
        CHECK(rows.data()[i * rows.groups].d == P.radius[i]);
        CHECK(rows.data()[i * rows.groups + 1].d == P.mass[i]);
    }
    // rows that hold this evaluation's values already are not packed again
    rows.kick_drift_done(true, false, true);
    const std::vector<vec3> other(3, vec3(9, 9, 9));
    rows.pack(P, other.data(), other.data(), serial_tiles{});
    CHECK(rows.velocity(0) == seen_v[0]);
    // ... until the particles are reordered
    rows.reordered();
    rows.pack(P, other.data(), other.data(), serial_tiles{});
    CHECK(rows.velocity(0) == other[0]);
}

TEST_CASE("particle_rows: sync writes the store back only while it lags behind the rows") {
    auto P = three_particles();
    particle_rows<true> rows;
    rows.pack(P, P.v.data(), P.rot.w.data(), serial_tiles{});
    // a step of a run that integrated in the rows alone: the store lags
    const vec3 x1(5e-3, 5e-3, 5e-3), v1(-0.3, 0.1, 0), w1(0, 0, 7);
    particle_rows<true>::layout::pack(rows.data(), 1, to_v3(x1), to_v3(v1), to_v3(w1), P.radius[1], P.mass[1]);
    rows.kick_drift_done(true, true, true);
    REQUIRE(rows.store_lags());
    const vec3 x0 = P.x[0];
    rows.sync(P, serial_tiles{});
    CHECK_FALSE(rows.store_lags());
    CHECK(P.x[1] == x1);
    CHECK(P.v[1] == v1);
    CHECK(P.rot.w[1] == w1);
    CHECK(P.x[0] == x0);
    // a store that does not lag is the authority: sync leaves it alone
    P.x[1] = vec3::Zero();
    rows.sync(P, serial_tiles{});
    CHECK(P.x[1] == vec3::Zero());
}

TEST_CASE("particle_rows: without pair torques the rows hold no spin") {
    particle_store<false> P;
    P.add(vec3(1e-3, 0, 0), vec3(0, 0.5, 0), 0.5e-3, test::rho);
    particle_rows<false> rows;
    static_assert(particle_rows<false>::groups == 2);
    rows.pack(P, P.v.data(), nullptr, serial_tiles{});
    CHECK(rows.position(0) == P.x[0]);
    CHECK(rows.velocity(0) == P.v[0]);
    CHECK(rows.bytes() == 2 * sizeof(quad));
}
