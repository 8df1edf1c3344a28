// particles/store.hpp: the particle store's fields, add/remove/permute, invalid input.
#include <doctest/doctest.h>
#include <tellin/particles/store.hpp>

#include <numbers>

using namespace tellin;

TEST_CASE("particle_store: rotation arrays exist only when asked for") {
    static_assert(!particle_store<false>::has_rotation && particle_store<true>::has_rotation);
    static_assert(sizeof(particle_store<false>) < sizeof(particle_store<true>));
    static_assert(std::is_empty_v<detail::rotation_fields<false>>);
    CHECK(particle_store<false>::bytes_per_particle() == 3 * 24 + 3 * 8 + 8);
    CHECK(particle_store<true>::bytes_per_particle() == 3 * 24 + 3 * 8 + 8 + 2 * 24 + 8);
}

TEST_CASE("particle_store: add, remove and permute keep every field consistent") {
    particle_store<true> p;
    for (int i = 0; i < 10; ++i) p.add(vec3(i, 0, 0), vec3(0, i, 0), 1e-3 * (1 + 0.1 * i), 1000);
    CHECK(p.size() == 10);
    CHECK(p.mass[0] == doctest::Approx(1000 * 4.0 / 3.0 * std::numbers::pi * 1e-9));
    CHECK(p.rot.inv_inertia[0] == doctest::Approx(1 / (0.4 * p.mass[0] * 1e-6)));
    const auto removed = p.remove_if([&](std::size_t i) { return p.id[i] % 3 == 0; });
    CHECK(removed == 4);
    REQUIRE(p.size() == 6);
    for (std::size_t i = 0; i < p.size(); ++i) {
        CHECK(p.x[i].x() == doctest::Approx(double(p.id[i])));
        CHECK(p.v[i].y() == doctest::Approx(double(p.id[i])));
    }
    std::vector<std::size_t> perm{5, 4, 3, 2, 1, 0};
    const auto last = p.id[5];
    p.permute(perm);
    CHECK(p.id[0] == last);
    CHECK(p.x[0].x() == doctest::Approx(double(last)));
    CHECK(p.rot.w.size() == 6);
    CHECK(p.next_id() == 10);  // ids are never reused
}

TEST_CASE("particle_store: invalid particles are rejected") {
    particle_store<false> p;
    CHECK_THROWS_AS(p.add(vec3::Zero(), vec3::Zero(), -1e-3, 1000), input_error);
    CHECK_THROWS_AS(p.add(vec3::Zero(), vec3::Zero(), 1e-3, 0), input_error);
}
