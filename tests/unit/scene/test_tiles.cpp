// scene/tiles.hpp: the tile size and the crossing entries (their slots and
// the loads they bring their second particles) against a count over the list.
#include <doctest/doctest.h>
#include <tellin/neighbor/verlet_list.hpp>
#include <tellin/scene/tiles.hpp>

#include <vector>

#include "../neighbor/clouds.hpp"

using namespace tellin;

TEST_CASE("pair_pass_tile_size: a multiple of 4 tiles, at least 16 above 32k particles, at most 16384 each") {
    for (std::size_t n : {1u, 100u, 400u, 8000u, 32000u, 128000u, 512000u}) {
        const std::size_t size = pair_pass_tile_size(n), tiles = (n + size - 1) / size;
        CHECK(size <= max_tile_particles);
        if (n >= 4) CHECK(tiles % 4 == 0);
        if (n >= min_tiles * min_tile_particles) CHECK(tiles >= min_tiles);
    }
}

TEST_CASE("crossing_loads: every entry into a later tile, in list order, its load added to its second particle") {
    const auto c = test::random_cloud(3000, 14e-3, 11);
    neighbor::verlet_list list;
    list.skin = 0.1e-3;
    const std::size_t n = c.x.size(), tile = 400;  // 8 tiles
    list.build(c.x, c.r, n, {vec3::Zero(), vec3::Constant(14e-3)}, 0.8e-3, tile);
    crossing_loads<false> crossing;
    crossing.build(list, n, tile);

    // by brute force over the list: the entries whose second particle lies in
    // a later tile than their first
    std::size_t expected = 0;
    for (std::size_t k = 0; k < list.size(); ++k) {
        const auto i = std::size_t(list.first()[k]), j = std::size_t(list.second()[k]);
        if (i / tile == j / tile) continue;
        REQUIRE(i / tile < j / tile);  // second > first always
        ++expected;
    }
    CHECK(crossing.size() == expected);
    CHECK(expected > 0);

    // each slot gets a load that names its entry and slot
    auto load_of = [](std::size_t k, std::size_t s) { return vec3(real(k), 1, -real(s)); };
    constexpr std::size_t no_slot = std::size_t(-1);
    std::vector<std::size_t> slot_of(list.size(), no_slot);
    const std::size_t tiles = (n + tile - 1) / tile;
    std::size_t slots = 0;
    for (std::size_t t = 0; t < tiles; ++t) {
        // the slots of tile t are its entries that cross, in list order
        const auto [s0, s1] = crossing.tile_slots(t);
        CHECK(s0 == slots);
        for (std::size_t s = s0; s < s1; ++s) {
            const std::size_t k = crossing.entry(s);
            CHECK(std::size_t(list.first()[k]) / tile == t);
            CHECK(std::size_t(list.second()[k]) / tile > t);
            if (s > s0) CHECK(k > crossing.entry(s - 1));
            slot_of[k] = s;
            crossing.put(s, load_of(k, s), vec3::Zero());
        }
        slots = s1;
    }
    CHECK(slots == expected);

    // the loads left in the slots arrive at their receivers, summed in list order
    std::vector<vec3> f(n, vec3::Zero()), expected_f(n, vec3::Zero());
    for (std::size_t j = 0; j < n; ++j)
        for (auto q = list.transpose_row()[j]; q < list.transpose_row()[j + 1]; ++q) {
            const auto k = std::size_t(list.transpose_entries()[q]);
            if (std::size_t(list.first()[k]) / tile == j / tile) continue;
            REQUIRE(slot_of[k] != no_slot);
            expected_f[j] -= load_of(k, slot_of[k]);
        }
    for (std::size_t t = 0; t < tiles; ++t) crossing.add_tile(t, f.data(), nullptr);
    CHECK(f == expected_f);
}
