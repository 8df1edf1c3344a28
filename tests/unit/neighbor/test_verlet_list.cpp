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
