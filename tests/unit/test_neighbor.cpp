#include <doctest/doctest.h>
#include <tellin/contact/history.hpp>
#include <tellin/core/random.hpp>
#include <tellin/neighbor/verlet_list.hpp>

#include <algorithm>
#include <omp.h>
#include <random>
#include <set>

using namespace tellin;

namespace {
struct cloud {
    std::vector<vec3> x;
    std::vector<real> r;
};
cloud random_cloud(int n, real box, std::uint64_t seed) {
    rng g(seed);
    cloud c;
    for (int i = 0; i < n; ++i) {
        c.x.emplace_back(g.uniform(0, box), g.uniform(0, box), g.uniform(0, box));
        c.r.push_back(g.uniform(0.2e-3, 0.8e-3));  // strongly polydisperse
    }
    return c;
}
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

TEST_CASE("contact_history: carried across reordering by ids, orientation kept") {
    contact_history<vec3> h;
    h.resize(3);
    h[0] = vec3(1, 2, 3);  // pair (id 5, id 9)
    h[2] = vec3(4, 5, 6);  // pair (id 9, id 2)
    std::vector<std::pair<particle_id, particle_id>> old{{5, 9}, {1, 2}, {9, 2}};
    const auto saved = h.save([&](std::size_t k) { return old[k]; });
    CHECK(saved.size() == 2);  // the fresh entry is dropped
    std::vector<std::pair<particle_id, particle_id>> now{{2, 9}, {7, 8}, {9, 5}, {3, 4}};
    h.restore(saved, now.size(), [&](std::size_t k) { return now[k]; });
    CHECK(h[0] == vec3(-4, -5, -6));  // (9,2) seen as (2,9): delta of 2 relative to 9
    CHECK(h[1] == vec3::Zero());
    CHECK(h[2] == vec3(-1, -2, -3));
    CHECK(h[3] == vec3::Zero());
    contact_history<empty> none;
    CHECK(none.bytes() == 0);
}

TEST_CASE("contact_history::save_into: grouped by the smaller id in list order, the same on 1 and 2 threads") {
    const std::size_t min_items = parallel_min_items;
    const int max_threads = omp_get_max_threads();
    parallel_min_items = 0;
    std::mt19937 gen(3);
    const std::size_t m = 20000, ids = 3000;
    contact_history<vec3> h;
    h.resize(m);
    std::vector<std::pair<particle_id, particle_id>> pairs(m);
    for (std::size_t k = 0; k < m; ++k) {
        pairs[k] = {gen() % ids, gen() % ids};
        if (gen() % 3 != 0) h[k] = vec3(double(k), 1, -1);  // a third stay fresh
    }
    // the expected: active entries, canonical orientation, stable by the smaller id
    struct row { particle_id a, b; vec3 v; std::size_t k; };
    std::vector<row> expected;
    for (std::size_t k = 0; k < m; ++k) {
        if (h[k].isZero(0)) continue;
        auto [a, b] = pairs[k];
        expected.push_back(a <= b ? row{a, b, h[k], k} : row{b, a, -h[k], k});
    }
    std::stable_sort(expected.begin(), expected.end(), [](const row& x, const row& y) { return x.a < y.a; });
    for (int threads : {1, 2}) {
        for (std::size_t bound : {std::size_t(0), ids}) {
            omp_set_num_threads(threads);
            contact_history<vec3>::saved_set out;
            history_sort_workspace ws;
            h.save_into([&](std::size_t k) { return pairs[k]; }, out, ws, bound);
            REQUIRE(out.size() == expected.size());
            bool same = true;
            for (std::size_t s = 0; s < expected.size(); ++s)
                same = same && out.entries[s].a == expected[s].a && out.entries[s].b == expected[s].b && out.entries[s].h == expected[s].v;
            CHECK(same);
            // every entry lies in its group's range
            bool grouped = true;
            for (std::size_t s = 0; s < expected.size(); ++s) {
                const auto a = expected[s].a;
                grouped = grouped && std::size_t(out.start[a]) <= s && s < std::size_t(out.start[a + 1]);
            }
            CHECK(grouped);
        }
    }
    omp_set_num_threads(max_threads);
    parallel_min_items = min_items;
}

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
