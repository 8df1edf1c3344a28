// neighbor/verlet_list.hpp: the pair list against brute force, the rebuild criterion, ghosts, cost.
#include <doctest/doctest.h>
#include <tellin/core/random.hpp>
#include <tellin/neighbor/verlet_list.hpp>

#include <algorithm>
#include <set>

#include "clouds.hpp"

using namespace tellin;
using namespace tellin::test;

namespace {
std::set<std::pair<int, int>> brute_force(const cloud& c, real skin) {
    std::set<std::pair<int, int>> s;
    for (std::size_t i = 0; i < c.x.size(); ++i)
        for (std::size_t j = i + 1; j < c.x.size(); ++j)
            if ((c.x[i] - c.x[j]).norm() < c.r[i] + c.r[j] + skin) s.insert({int(i), int(j)});
    return s;
}
}  // namespace

TEST_CASE("verlet_list: same pairs as brute force for polydisperse radii") {
    const auto c = random_cloud(1500, 12e-3, 3);
    neighbor::verlet_list list;
    list.skin = 0.1e-3;
    list.build(c.x, c.r, c.x.size(), {vec3::Zero(), vec3::Constant(12e-3)}, 0.8e-3);
    std::set<std::pair<int, int>> got;
    for (std::size_t k = 0; k < list.size(); ++k) {
        CHECK(list.first()[k] < list.second()[k]);
        got.insert({list.first()[k], list.second()[k]});
    }
    CHECK(got.size() == list.size());  // no duplicates
    CHECK(got == brute_force(c, 0.1e-3));
    // transpose: every entry appears exactly once under its second particle
    std::size_t count = 0;
    for (std::size_t j = 0; j < c.x.size(); ++j)
        for (auto q = list.transpose_row()[j]; q < list.transpose_row()[j + 1]; ++q) {
            CHECK(list.second()[list.transpose_entries()[q]] == index_t(j));
            ++count;
        }
    CHECK(count == list.size());
}

TEST_CASE("verlet_list: touching first within each tile, the same entries, each part in row order") {
    // random clouds overlap heavily: many pairs touch, many lie within the skin only
    const auto c = random_cloud(1500, 12e-3, 3);
    const aabb box{vec3::Zero(), vec3::Constant(12e-3)};
    neighbor::verlet_list rows, tiled;
    rows.skin = tiled.skin = 0.3e-3;
    rows.build(c.x, c.r, c.x.size(), box, 0.8e-3);
    const std::size_t tile = 100;
    tiled.build(c.x, c.r, c.x.size(), box, 0.8e-3, tile);
    CHECK(rows.rows_by_particle());
    CHECK_FALSE(tiled.rows_by_particle());
    REQUIRE(tiled.size() == rows.size());
    CHECK(tiled.row() == rows.row());  // the same ranges
    auto touches = [&](const neighbor::verlet_list& l, std::size_t k) {
        const auto i = std::size_t(l.first()[k]), j = std::size_t(l.second()[k]);
        return (c.x[i] - c.x[j]).norm() < c.r[i] + c.r[j];
    };
    std::size_t touching = 0, apart = 0;
    for (std::size_t p0 = 0; p0 < c.x.size(); p0 += tile) {
        const auto k0 = std::size_t(rows.row()[p0]), k1 = std::size_t(rows.row()[std::min(c.x.size(), p0 + tile)]);
        // the expected order: the range's touching entries in row order, then the others
        std::vector<std::pair<index_t, index_t>> expect;
        for (const bool part : {true, false})
            for (std::size_t k = k0; k < k1; ++k)
                if (touches(rows, k) == part) expect.emplace_back(rows.first()[k], rows.second()[k]);
        std::vector<std::pair<index_t, index_t>> got;
        bool apart_seen = false;
        for (std::size_t k = k0; k < k1; ++k) {
            got.emplace_back(tiled.first()[k], tiled.second()[k]);
            CHECK(std::size_t(tiled.first()[k]) >= p0);
            CHECK(std::size_t(tiled.first()[k]) < p0 + tile);
            const bool t = touches(tiled, k);
            CHECK_FALSE((t && apart_seen));  // no touching entry after an apart one
            apart_seen |= !t;
            (t ? touching : apart) += 1;
        }
        CHECK(got == expect);
    }
    CHECK(touching > 1000);
    CHECK(apart > 1000);
    // the transpose follows the new order
    for (std::size_t j = 0; j < c.x.size(); ++j)
        for (auto q = tiled.transpose_row()[j]; q < tiled.transpose_row()[j + 1]; ++q)
            CHECK(tiled.second()[tiled.transpose_entries()[q]] == index_t(j));
    // restored from its entries, the list keeps their order
    neighbor::verlet_list back;
    back.restore(tiled.first(), tiled.second(), tiled.reference_positions());
    CHECK(back.first() == tiled.first());
    CHECK(back.second() == tiled.second());
    CHECK(back.row() == tiled.row());
    CHECK_FALSE(back.rows_by_particle());
}

TEST_CASE("verlet_list: rebuild criterion is half the skin") {
    cloud c = random_cloud(50, 5e-3, 5);
    neighbor::verlet_list list;
    list.skin = 0.2e-3;
    list.build(c.x, c.r, c.x.size(), {vec3::Zero(), vec3::Constant(5e-3)}, 0.8e-3);
    CHECK_FALSE(list.needs_rebuild(c.x));
    c.x[7].x() += 0.099e-3;
    CHECK_FALSE(list.needs_rebuild(c.x));
    c.x[7].x() += 0.002e-3;
    CHECK(list.needs_rebuild(c.x));
    c.x[7].x() = std::nan("");
    CHECK(list.needs_rebuild(c.x));  // a NaN must never hide behind a false comparison
}

TEST_CASE("verlet_list: ghosts pair with owned particles only") {
    cloud c;
    c.x = {vec3(0, 0, 0), vec3(0.5e-3, 0, 0), vec3(1e-3, 0, 0)};
    c.r = {0.4e-3, 0.4e-3, 0.4e-3};
    neighbor::verlet_list list;
    list.skin = 0;
    list.build(c.x, c.r, 1, {vec3::Constant(-2e-3), vec3::Constant(2e-3)}, 0.4e-3);  // 1 owned, 2 ghosts
    REQUIRE(list.size() == 1);  // (0,1); the ghost pair (1,2) is not listed
    CHECK(list.first()[0] == 0);
    CHECK(list.second()[0] == 1);
}

TEST_CASE("cost of the build is linear in N") {
    // Same density, 8x the particles: the number of entries per particle is constant.
    auto a = random_cloud(1000, 10e-3, 1), b = random_cloud(8000, 20e-3, 1);
    neighbor::verlet_list la, lb;
    la.skin = lb.skin = 0.1e-3;
    la.build(a.x, a.r, a.x.size(), {vec3::Zero(), vec3::Constant(10e-3)}, 0.8e-3);
    lb.build(b.x, b.r, b.x.size(), {vec3::Zero(), vec3::Constant(20e-3)}, 0.8e-3);
    CHECK(double(lb.size()) / 8000 == doctest::Approx(double(la.size()) / 1000).epsilon(0.15));
}
