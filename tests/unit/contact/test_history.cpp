// contact/history.hpp: tangential histories carried by ids across reordering and saved in a fixed order.
#include <doctest/doctest.h>
#include <tellin/contact/history.hpp>

#include <algorithm>
#include <random>

#include <omp.h>

using namespace tellin;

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
    const int max_threads = omp_get_max_threads();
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
            h.save_into([&](std::size_t k) { return pairs[k]; }, out, ws, bound, {.min_items = 0});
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
}
