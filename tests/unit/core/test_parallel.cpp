// core/parallel.hpp: work-stealing chunk loops and cost balancing.
#include <doctest/doctest.h>
#include <tellin/core/parallel.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

using namespace tellin;

TEST_CASE("chunk_queue hands out every chunk exactly once, own share first") {
    parallel::chunk_queue q;
    for (std::size_t chunks : {0u, 1u, 7u, 64u, 1000u}) {
        for (int shares : {1, 2, 3, 5}) {
            q.reset(chunks, shares);
            std::vector<int> seen(chunks, 0);
            // a single caller drains everything: its own share in order, then the others from their backs
            std::vector<std::int64_t> order;
            for (std::int64_t c; (c = q.next(0)) >= 0;) {
                ++seen[std::size_t(c)];
                order.push_back(c);
            }
            for (auto s : seen) CHECK(s == 1);
            const std::size_t own = chunks / std::size_t(shares);
            for (std::size_t k = 0; k < own && k < order.size(); ++k) CHECK(order[k] == std::int64_t(k));
            if (shares > 1 && chunks > own + 1) {
                // then share 1's last chunk
                CHECK(order[own] == std::int64_t(chunks * 2 / std::size_t(shares)) - 1);
            }
        }
    }
}

TEST_CASE("for_chunks covers [0, n) once with two threads, also when one thread is slow") {
    parallel::chunk_queue q;
    for (std::size_t n : {1u, 100u, 4097u, 20000u}) {
        std::vector<std::atomic<int>> hits(n);
        std::atomic<int> by_slow{0}, by_fast{0};
        parallel::for_chunks(q, n, 64, true, [&](std::size_t b, std::size_t e) {
            const bool slow = omp_get_thread_num() == 0;
            if (slow) std::this_thread::sleep_for(std::chrono::microseconds(200));  // a busy vCPU
            (slow ? by_slow : by_fast) += int(e - b);
            for (std::size_t i = b; i < e; ++i) hits[i]++;
        });
        for (auto& h : hits) CHECK(h.load() == 1);
        if (n >= 20000 && omp_get_max_threads() > 1) {
            // the fast thread took more than its half: it stole from the slow one
            CHECK(by_fast.load() > int(n / 2));
        }
    }
}

TEST_CASE("chunk_queue with given shares: each thread starts at its own bounds; bad bounds give equal shares") {
    parallel::chunk_queue q;
    q.reset(10, 2, std::vector<std::size_t>{0, 7, 10});
    CHECK(q.next(1) == 7);  // share 1 is [7, 10)
    CHECK(q.next(0) == 0);
    std::vector<int> seen(10, 0);
    seen[7] = seen[0] = 1;
    for (std::int64_t c; (c = q.next(1)) >= 0;) ++seen[std::size_t(c)];
    for (auto s : seen) CHECK(s == 1);
    // bounds that do not end at the chunk count, or are for another thread count
    for (const auto& bad : {std::vector<std::size_t>{0, 7, 9}, std::vector<std::size_t>{0, 3, 6, 10}, std::vector<std::size_t>{}}) {
        q.reset(10, 2, bad);
        CHECK(q.next(1) == 5);
    }
}

TEST_CASE("balance_shares cuts at equal cost and keeps its cuts against small changes") {
    std::vector<std::size_t> starts, ws;
    // equal costs: the middle
    parallel::balance_shares(std::vector<double>(8, 1.0), 2, starts, ws);
    CHECK(starts == std::vector<std::size_t>{0, 4, 8});
    // the first half twice as costly: the cut moves to balance 2+2+2 against 2+1+1+1+1
    const std::vector<double> skewed{2, 2, 2, 2, 1, 1, 1, 1};
    parallel::balance_shares(skewed, 2, starts, ws);
    CHECK(starts == std::vector<std::size_t>{0, 3, 8});
    // a cut that would gain less than a quarter of an average chunk stays
    // (each move migrates a chunk's data between cores): {0, 4, 8} would
    // make the largest share 4.0 instead of 4.2, a gain of 0.2 < 0.225
    starts = {0, 3, 8};
    const std::vector<double> nearly{1, 1, 1, 0.2, 1, 1, 1, 1};
    parallel::balance_shares(nearly, 2, starts, ws);
    CHECK(starts == std::vector<std::size_t>{0, 3, 8});
    // a larger gain moves it: 1+1+0.2+0.2+1 against 3 (largest share 4.2 -> 3.4)
    const std::vector<double> clearly{1, 1, 0.2, 0.2, 1, 1, 1, 1};
    parallel::balance_shares(clearly, 2, starts, ws);
    CHECK(starts == std::vector<std::size_t>{0, 5, 8});
    // three shares of equal cost
    parallel::balance_shares(std::vector<double>(9, 1.0), 3, starts, ws);
    CHECK(starts == std::vector<std::size_t>{0, 3, 6, 9});
    // every chunk is in exactly one share, also when one chunk dominates
    parallel::balance_shares(std::vector<double>{100, 1, 1, 1}, 3, starts, ws);
    REQUIRE(starts.size() == 4);
    CHECK(starts.front() == 0);
    CHECK(starts.back() == 4);
    for (std::size_t s = 0; s + 1 < starts.size(); ++s) CHECK(starts[s] <= starts[s + 1]);
}
