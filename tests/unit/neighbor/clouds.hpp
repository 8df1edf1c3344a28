#pragma once
// Random clouds of strongly polydisperse spheres for the neighbour tests.
#include <tellin/core/random.hpp>
#include <tellin/core/types.hpp>

#include <cstdint>
#include <vector>

namespace tellin::test {

struct cloud {
    std::vector<vec3> x;
    std::vector<real> r;
};

inline cloud random_cloud(int n, real box, std::uint64_t seed) {
    rng g(seed);
    cloud c;
    for (int i = 0; i < n; ++i) {
        c.x.emplace_back(g.uniform(0, box), g.uniform(0, box), g.uniform(0, box));
        c.r.push_back(g.uniform(0.2e-3, 0.8e-3));  // strongly polydisperse
    }
    return c;
}

}  // namespace tellin::test
