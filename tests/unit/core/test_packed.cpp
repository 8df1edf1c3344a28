// core/packed.hpp: staging packed particles into kernel lanes.
#include <doctest/doctest.h>
#include <tellin/core/packed.hpp>

#include <algorithm>
#include <random>
#include <vector>

using namespace tellin;

TEST_CASE("stage_block transposes packed particles into lanes exactly") {
    constexpr std::size_t groups = 3, lanes = 64, n = 500;
    std::vector<quad> packed(n * groups);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (auto& q : packed) q = {u(rng), u(rng), u(rng), u(rng)};
    std::vector<index_t> idx(lanes);
    std::uniform_int_distribution<int> pick(0, int(n) - 1);
    for (auto& i : idx) i = index_t(pick(rng));
    idx[3] = idx[4];  // repeated particles (rows of one particle)
    staged_block<groups, lanes> out{};
    stage_block(packed.data(), idx.data(), out);
    for (std::size_t t = 0; t < lanes; ++t)
        for (std::size_t g = 0; g < groups; ++g) {
            const quad& q = packed[std::size_t(idx[t]) * groups + g];
            CHECK(out.row[4 * g + 0][t] == q.a);
            CHECK(out.row[4 * g + 1][t] == q.b);
            CHECK(out.row[4 * g + 2][t] == q.c);
            CHECK(out.row[4 * g + 3][t] == q.d);
        }
}
