// core/counting_sort.hpp: the threaded stable counting sort.
#include <doctest/doctest.h>
#include <tellin/core/counting_sort.hpp>
#include <tellin/core/parallel.hpp>

#include <algorithm>
#include <random>
#include <vector>

using namespace tellin;

TEST_CASE("counting_sort: stable, the same on 1, 2 and 3 threads, against std::stable_sort") {
    std::mt19937 gen(7);
    for (std::size_t n : {0u, 1u, 5u, 1000u, 20000u}) {
        for (std::size_t keys : {1u, 3u, 500u, 40000u}) {
            std::vector<index_t> key(n);
            for (auto& k : key) k = index_t(gen() % keys);
            // reference: items ordered by key, ties by index
            std::vector<index_t> expected(n);
            for (std::size_t i = 0; i < n; ++i) expected[i] = index_t(i);
            std::stable_sort(expected.begin(), expected.end(), [&](index_t a, index_t b) { return key[std::size_t(a)] < key[std::size_t(b)]; });
            for (int threads : {1, 2, 3}) {
                omp_set_num_threads(threads);
                std::vector<index_t> start, items;
                counting_sort_workspace ws;
                counting_sort(n, keys, [&](std::size_t i) { return key[i]; }, start, items, ws, {.min_items = 0});
                REQUIRE(start.size() == keys + 1);
                CHECK(items == expected);
                CHECK(start.back() == index_t(n));
                bool bounds = true;
                for (std::size_t c = 0; c < keys; ++c)
                    for (index_t s = start[c]; s < start[c + 1]; ++s) bounds = bounds && key[std::size_t(items[std::size_t(s)])] == index_t(c);
                CHECK(bounds);
            }
        }
    }
    omp_set_num_threads(2);
}
