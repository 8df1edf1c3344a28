// neighbor/cell_list.hpp: the 27-cell neighbourhood.
#include <doctest/doctest.h>
#include <tellin/core/random.hpp>
#include <tellin/neighbor/verlet_list.hpp>

#include <algorithm>
#include <set>

#include "clouds.hpp"

using namespace tellin;
using namespace tellin::test;

TEST_CASE("cell_list: for_each_near visits exactly the particles of the 27 cells around a cell") {
    const auto c = random_cloud(800, 6e-3, 11);
    neighbor::cell_list cells;
    cells.build(c.x, c.x.size(), {vec3::Zero(), vec3::Constant(6e-3)}, 1.1e-3);
    for (std::size_t i = 0; i < c.x.size(); i += 37) {
        const auto ci = cells.coords(c.x[i]);
        std::set<index_t> expected;
        for (std::size_t j = 0; j < c.x.size(); ++j) {
            const auto cj = cells.coords(c.x[j]);
            if (std::abs(ci[0] - cj[0]) <= 1 && std::abs(ci[1] - cj[1]) <= 1 && std::abs(ci[2] - cj[2]) <= 1)
                expected.insert(index_t(j));
        }
        std::vector<index_t> got;
        cells.for_each_near(ci, [&](index_t j) { got.push_back(j); });
        CHECK(std::set<index_t>(got.begin(), got.end()) == expected);
        CHECK(got.size() == expected.size());  // each once
    }
}
